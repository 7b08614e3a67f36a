// The shared harness of the plugin tests (namespace saccade::test): loads a plugin library
// through the real ABI (host::Registry), creates node instances from textual params, collects
// their log lines, builds image/map/audio/vector/objects packets, runs one call or drains a
// source, reads packets back, compares cv::Mats, and runs numpy/scipy references with
// /usr/bin/python3.
//
// Each test target states what it tests: the library goes to Harness's constructor, or the
// target defines SACCADE_TEST_PLUGIN (the plugin under test: Harness's default); the scratch
// root goes to scratch_dir(root, name), or the target defines SACCADE_TEST_DIR.
#pragma once

#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>
#include <saccade/opencv.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace saccade::test {

namespace fs = std::filesystem;
using host::NodeInstance;
using host::PacketRef;

struct Harness {
  // Loads `library` (a plugin .so path).
  explicit Harness(const std::string& library)
      : packets(std::make_shared<host::PacketFactory>()) {
    registry.add_library(library);
  }
#ifdef SACCADE_TEST_PLUGIN
  Harness() : Harness(SACCADE_TEST_PLUGIN) {}
#endif

  // A created, not yet started instance of `id` with params given as text ("0.8", "true",
  // "area", "[0.6, 0.3]"); its output images have rows padded to `row_alignment` bytes.
  std::unique_ptr<NodeInstance> create(const std::string& id,
                                       const std::map<std::string, std::string>& params = {},
                                       uint32_t row_alignment = 1) {
    auto info = registry.find(id);
    REQUIRE_MESSAGE(info, "node " << id << " not found");
    host::ParamValues values(*info->descriptor);
    for (const auto& [name, text] : params) {
      const std::string problem = values.set(name, text);
      REQUIRE_MESSAGE(problem.empty(), problem);
    }
    host::InstanceOptions options;
    options.name = id;
    options.row_alignment = row_alignment;
    options.log = [this](const std::string&, int32_t level, const std::string& line) {
      logs.push_back(std::to_string(level) + ":" + line);
    };
    return std::make_unique<NodeInstance>(info, values.c_values(), packets, options);
  }

  // A created and started instance (see create).
  std::unique_ptr<NodeInstance> make(const std::string& id,
                                     const std::map<std::string, std::string>& params = {},
                                     uint32_t row_alignment = 1) {
    auto node = create(id, params, row_alignment);
    node->start();
    return node;
  }

  // The message of the NodeError thrown by creating or starting `id` (empty if both worked).
  std::string create_error(const std::string& id,
                           const std::map<std::string, std::string>& params) {
    try {
      make(id, params);
    } catch (const host::NodeError& e) {
      return e.what();
    }
    return "";
  }

  // An image packet holding a copy of `m` (its type must match `format`), rows padded to
  // `row_alignment` bytes.
  PacketRef image(const cv::Mat& m, int32_t format, uint32_t row_alignment = 1,
                  int64_t timestamp_ns = 0) {
    PacketRef p = packets->image(next_pool++, uint32_t(m.cols), uint32_t(m.rows), format,
                                 row_alignment);
    cv::Mat dst = cv_view(*p.image());
    REQUIRE(dst.type() == m.type());
    m.copyTo(dst);
    REQUIRE(dst.data == p.image()->data);
    p->timestamp_ns = timestamp_ns;
    return p;
  }

  // A GRAY32F map packet holding a copy of `m` (CV_32FC1), rows padded to 16 bytes.
  PacketRef map(const cv::Mat& m) {
    REQUIRE(m.type() == CV_32FC1);
    return image(m, SACCADE_PIXEL_GRAY32F, 16);
  }

  // An audio packet holding `samples` (interleaved, `channels` per frame).
  PacketRef audio(const std::vector<float>& samples, uint32_t rate, uint32_t channels,
                  int64_t timestamp_ns = 0) {
    REQUIRE(channels > 0);
    REQUIRE(samples.size() % channels == 0);
    PacketRef p = packets->audio(next_pool++, rate, channels,
                                 uint32_t(samples.size() / channels));
    std::copy(samples.begin(), samples.end(), p.audio()->data);
    p->timestamp_ns = timestamp_ns;
    return p;
  }

  // A vector packet holding `values` (no element names).
  PacketRef vector(const std::vector<float>& values) {
    PacketRef p = packets->vector(next_pool++, uint32_t(values.size()), false);
    std::copy(values.begin(), values.end(), p.vector()->data);
    return p;
  }

  // An objects packet; object k gets id k, its label, its box and its attributes.
  struct Box {
    std::string label;
    float x, y, w, h;
    std::vector<std::pair<std::string, float>> attributes = {};
  };
  PacketRef objects(const std::vector<Box>& boxes) {
    PacketRef p = packets->objects(next_pool++, uint32_t(boxes.size()));
    saccade_objects_t& o = *p.objects();
    for (size_t k = 0; k < boxes.size(); ++k) {
      saccade_object_t& item = o.items[k];
      item.id = int64_t(k);
      std::snprintf(item.label, sizeof item.label, "%s", boxes[k].label.c_str());
      item.flags = SACCADE_OBJECT_HAS_BOX;
      item.box[0] = boxes[k].x;
      item.box[1] = boxes[k].y;
      item.box[2] = boxes[k].w;
      item.box[3] = boxes[k].h;
      REQUIRE(boxes[k].attributes.size() <= SACCADE_OBJECT_MAX_ATTRIBUTES);
      for (const auto& [name, value] : boxes[k].attributes) {
        saccade_attribute_t& a = item.attributes[item.attribute_count++];
        std::snprintf(a.name, sizeof a.name, "%s", name.c_str());
        a.value = value;
      }
    }
    o.count = uint32_t(boxes.size());
    return p;
  }

  // One call; inputs[i] is the packet of input port i (an empty handle = nothing this call).
  std::vector<PacketRef> run(NodeInstance& node, const std::vector<PacketRef>& inputs,
                             int64_t timestamp_ns = 0) {
    std::vector<std::vector<PacketRef>> in(inputs.size());
    for (size_t k = 0; k < inputs.size(); ++k)
      if (inputs[k]) in[k].push_back(inputs[k]);
    return node.process(in, timestamp_ns).outputs;
  }
  // One call with `in` on input port 0.
  std::vector<PacketRef> run(NodeInstance& node, const PacketRef& in, int64_t timestamp_ns = 0) {
    return run(node, std::vector<PacketRef>{in}, timestamp_ns);
  }

  // Runs a source until END_OF_STREAM (at most `limit` calls); returns the packets of output 0.
  std::vector<PacketRef> drain(NodeInstance& node, size_t limit = 10000) {
    std::vector<PacketRef> out;
    for (size_t k = 0; k < limit; ++k) {
      auto r = node.process({}, 0);
      if (r.status == SACCADE_END_OF_STREAM) return out;
      REQUIRE(r.status == SACCADE_OK);
      REQUIRE(r.outputs.size() >= 1);
      REQUIRE(r.outputs[0]);
      out.push_back(r.outputs[0]);
    }
    FAIL("no end of stream after " << limit << " calls");
    return out;
  }

  std::shared_ptr<host::PacketFactory> packets;
  host::Registry registry;
  std::vector<std::string> logs;  // "<level>:<line>" of every instance made here
  uint64_t next_pool = 1000;
};

// ---- Reading packets back

// A copy of an image packet as a tightly packed cv::Mat.
inline cv::Mat mat_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.image());
  return cv_view(*p.image()).clone();
}

// The elements of a vector packet.
inline std::vector<float> values_of(const PacketRef& p) {
  REQUIRE(p);
  const saccade_vector_t* v = p.vector();
  REQUIRE(v);
  return std::vector<float>(v->data, v->data + v->count);
}

// The element names of a vector packet ("" each when it has none).
inline std::vector<std::string> names_of(const PacketRef& p) {
  REQUIRE(p);
  const saccade_vector_t* v = p.vector();
  REQUIRE(v);
  std::vector<std::string> names;
  for (uint32_t k = 0; k < v->count; ++k)
    names.emplace_back(v->names ? v->names + k * SACCADE_NAME_SIZE : "");
  return names;
}

// The samples of an audio packet (interleaved).
inline std::vector<float> samples_of(const PacketRef& p) {
  REQUIRE(p);
  const saccade_audio_t* a = p.audio();
  REQUIRE(a);
  return std::vector<float>(a->data, a->data + size_t(a->frames) * a->channels);
}

// Value of attribute `name` of `o`, NaN if absent.
inline float attribute(const saccade_object_t& o, const std::string& name) {
  for (uint32_t k = 0; k < o.attribute_count; ++k)
    if (name == o.attributes[k].name) return o.attributes[k].value;
  return std::numeric_limits<float>::quiet_NaN();
}

// ---- Comparing

// Pearson correlation of two maps of the same size.
inline double correlation(const cv::Mat& a, const cv::Mat& b) {
  REQUIRE(a.size() == b.size());
  cv::Mat da, db;
  a.convertTo(da, CV_64F);
  b.convertTo(db, CV_64F);
  cv::Scalar ma, sa, mb, sb;
  cv::meanStdDev(da, ma, sa);
  cv::meanStdDev(db, mb, sb);
  const double cov = cv::mean((da - ma[0]).mul(db - mb[0]))[0];
  return cov / (sa[0] * sb[0]);
}

// Largest absolute difference between two Mats of one size and type.
inline double max_difference(const cv::Mat& a, const cv::Mat& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.type() == b.type());
  return cv::norm(a, b, cv::NORM_INF);
}

// Number of elements that differ by more than `tol` (NaN equals NaN; cv::norm has no such
// rule, hence the loop).
inline int count_differences(const cv::Mat& a, const cv::Mat& b, double tol = 0.0) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.type() == b.type());
  cv::Mat da, db;
  a.reshape(1).convertTo(da, CV_64F);
  b.reshape(1).convertTo(db, CV_64F);
  int n = 0;
  for (int y = 0; y < da.rows; ++y)
    for (int x = 0; x < da.cols; ++x) {
      const double u = da.at<double>(y, x), v = db.at<double>(y, x);
      if (std::isnan(u) && std::isnan(v)) continue;
      if (!(std::abs(u - v) <= tol)) ++n;
    }
  return n;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// ---- Reproducible inputs

// Uniform random image of an OpenCV type: [0, 1) for floats, the full range of 8/16-bit ints.
inline cv::Mat random_mat(int rows, int cols, int type, unsigned seed = 1) {
  cv::Mat m(rows, cols, type);
  cv::RNG rng(seed);
  if (CV_MAT_DEPTH(type) == CV_32F)
    rng.fill(m, cv::RNG::UNIFORM, 0.0, 1.0);
  else if (CV_MAT_DEPTH(type) == CV_16U)
    rng.fill(m, cv::RNG::UNIFORM, 0, 65536);
  else
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
  return m;
}

// Gaussian noise of standard deviation `stddev`.
inline std::vector<float> noise(size_t count, double stddev, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, stddev);
  std::vector<float> v(count);
  for (float& x : v) x = static_cast<float>(gauss(rng));
  return v;
}

// ---- Files

// An empty folder `name` under `root` (removed and made again).
inline fs::path scratch_dir(const fs::path& root, const std::string& name) {
  const fs::path dir = root / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}
#ifdef SACCADE_TEST_DIR
// An empty folder `name` under the test target's scratch root.
inline fs::path scratch_dir(const std::string& name) {
  return scratch_dir(fs::path(SACCADE_TEST_DIR), name);
}
#endif

inline void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file);
  out << text;
  REQUIRE_MESSAGE(out.good(), "cannot write " << file);
}

template <class T>
void write_binary(const fs::path& file, const std::vector<T>& values) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(values.data()),
            std::streamsize(values.size() * sizeof(T)));
  REQUIRE_MESSAGE(out.good(), "cannot write " << file);
}

template <class T>
std::vector<T> read_binary(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  REQUIRE_MESSAGE(in.good(), "cannot read " << file);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<T> values(bytes.size() / sizeof(T));
  if (!values.empty()) std::memcpy(values.data(), bytes.data(), values.size() * sizeof(T));
  return values;
}

// Runs `script` with /usr/bin/python3 (numpy and scipy: python3-scipy) from `dir` and returns
// what it printed. The test fails if Python is missing or the script fails.
inline std::string run_python(const fs::path& dir, const std::string& script) {
  const fs::path file = dir / "reference.py";
  write_text(file, script);
  const std::string command =
      "cd '" + dir.string() + "' && /usr/bin/python3 '" + file.string() + "' 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  REQUIRE_MESSAGE(pipe, "cannot run /usr/bin/python3");
  std::string output;
  char chunk[4096];
  size_t got;
  while ((got = std::fread(chunk, 1, sizeof chunk, pipe)) > 0) output.append(chunk, got);
  const int status = pclose(pipe);
  REQUIRE_MESSAGE(status == 0, "/usr/bin/python3 with numpy and scipy is needed (apt install "
                               "python3-scipy); the script said:\n"
                                   << output);
  return output;
}

// ---- Timing (benchmark figures, never a timed assertion)

// Microseconds of this thread's CPU time per call of `f` (given the call's index), OpenCV on
// one thread (the runner's setting), after a warm-up. CPU time rather than wall time: shared
// machines are noisy.
template <class F>
double cpu_us_per_call(F&& f, int calls = 100) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  for (int i = 0; i < 10; ++i) f(i);
  auto now = [] {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) * 1e6 + double(t.tv_nsec) * 1e-3;
  };
  const double t0 = now();
  for (int i = 0; i < calls; ++i) f(i);
  const double us = (now() - t0) / calls;
  cv::setNumThreads(threads);
  return us;
}

}  // namespace saccade::test
