// Test helpers for the audio nodes: load the plugin library through the real ABI, create node
// instances with textual params, build audio and vector packets, collect log lines, and run
// numpy/scipy (/usr/bin/python3) as the independent reference. A copy of the pattern of
// plugins/image/test_support.hpp, with audio in place of images.
#pragma once

#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>

#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace saccade::test {

namespace fs = std::filesystem;
using host::NodeInstance;
using host::PacketRef;

struct Harness {
  Harness() : packets(std::make_shared<host::PacketFactory>()) {
    registry.add_library(SACCADE_AUDIO_PLUGIN);
  }

  // An instance of `id` with params given as text, started unless `start` is false.
  std::unique_ptr<NodeInstance> make(const std::string& id,
                                     const std::map<std::string, std::string>& params = {},
                                     bool start = true) {
    auto info = registry.find(id);
    REQUIRE_MESSAGE(info, "node " << id << " not found");
    host::ParamValues values(*info->descriptor);
    for (const auto& [name, text] : params) {
      const std::string problem = values.set(name, text);
      REQUIRE_MESSAGE(problem.empty(), problem);
    }
    host::InstanceOptions options;
    options.name = id;
    options.log = [this](const std::string&, int32_t level, const std::string& line) {
      logs.push_back(std::to_string(level) + ":" + line);
    };
    auto node = std::make_unique<NodeInstance>(info, values.c_values(), packets, options);
    if (start) node->start();
    return node;
  }

  // The message of the error thrown by creating `id` (empty if it succeeded).
  std::string create_error(const std::string& id,
                           const std::map<std::string, std::string>& params) {
    try {
      make(id, params, false);
    } catch (const host::NodeError& e) {
      return e.what();
    }
    return "";
  }

  // An audio packet holding `samples` (interleaved, channels per frame).
  PacketRef audio(const std::vector<float>& samples, uint32_t rate, uint32_t channels,
                  int64_t timestamp_ns = 0) {
    REQUIRE(samples.size() % channels == 0);
    PacketRef p = packets->audio(next_pool++, rate, channels,
                                 uint32_t(samples.size() / channels));
    if (!samples.empty()) std::memcpy(p.audio()->data, samples.data(), samples.size() * 4);
    p->timestamp_ns = timestamp_ns;
    return p;
  }

  PacketRef vector(const std::vector<float>& values) {
    PacketRef p = packets->vector(next_pool++, uint32_t(values.size()), false);
    if (!values.empty()) std::memcpy(p.vector()->data, values.data(), values.size() * 4);
    return p;
  }

  std::shared_ptr<host::PacketFactory> packets;
  host::Registry registry;
  std::vector<std::string> logs;
  uint64_t next_pool = 1000;
};

// Samples of an audio packet.
inline std::vector<float> samples_of(const PacketRef& p) {
  REQUIRE(p);
  const saccade_audio_t* a = p.audio();
  REQUIRE(a);
  return std::vector<float>(a->data, a->data + size_t(a->frames) * a->channels);
}

// Values of a vector packet.
inline std::vector<float> values_of(const PacketRef& p) {
  REQUIRE(p);
  const saccade_vector_t* v = p.vector();
  REQUIRE(v);
  return std::vector<float>(v->data, v->data + v->count);
}

// Reproducible Gaussian noise.
inline std::vector<float> noise(size_t count, double stddev, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, stddev);
  std::vector<float> v(count);
  for (float& x : v) x = static_cast<float>(gauss(rng));
  return v;
}

// An empty folder for one test, under the build tree.
inline fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::path(SACCADE_AUDIO_TEST_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// Runs a Python script with /usr/bin/python3 (numpy and scipy: python3-scipy) from `dir` and
// returns what it printed. The test fails if Python is missing or the script fails.
inline std::string run_python(const fs::path& dir, const std::string& script) {
  const fs::path file = dir / "reference.py";
  {
    std::ofstream out(file);
    out << script;
  }
  const std::string command = "cd '" + dir.string() + "' && /usr/bin/python3 '" +
                              file.string() + "' 2>&1";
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

template <class T>
void write_binary(const fs::path& file, const std::vector<T>& values) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(values.data()),
            std::streamsize(values.size() * sizeof(T)));
  REQUIRE(out.good());
}

template <class T>
std::vector<T> read_binary(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  REQUIRE_MESSAGE(in.good(), "cannot read " << file);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<T> values(bytes.size() / sizeof(T));
  std::memcpy(values.data(), bytes.data(), values.size() * sizeof(T));
  return values;
}

}  // namespace saccade::test
