// Test helpers for the saliency nodes (the pattern of plugins/image/test_support.hpp): load the
// plugin library through the real ABI, create node instances with textual params, move images
// between cv::Mat and packets, and run numpy reference scripts.
#pragma once

#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>
#include <saccade/opencv.hpp>

#include <doctest/doctest.h>

#include <cstring>
#include <ctime>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace saccade::test {

using host::NodeInstance;
using host::PacketRef;

struct Harness {
  explicit Harness(const std::string& library = SACCADE_SALIENCY_PLUGIN)
      : packets(std::make_shared<host::PacketFactory>()) {
    registry.add_library(library);
  }

  // A started instance of `id` with params given as text ("0.8", "true", "area").
  std::unique_ptr<NodeInstance> make(const std::string& id,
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
    auto node = std::make_unique<NodeInstance>(info, values.c_values(), packets, options);
    node->start();
    return node;
  }

  // A packet holding a copy of `m`, rows padded to `row_alignment` bytes.
  PacketRef image(const cv::Mat& m, int32_t format, uint32_t row_alignment = 1) {
    PacketRef p = packets->image(next_pool++, uint32_t(m.cols), uint32_t(m.rows), format,
                                 row_alignment);
    cv::Mat dst = cv_view(*p.image());
    REQUIRE(dst.type() == m.type());
    m.copyTo(dst);
    REQUIRE(dst.data == p.image()->data);
    return p;
  }

  // Runs one frame with a single input packet; returns the outputs.
  std::vector<PacketRef> run(NodeInstance& node, const PacketRef& in, int64_t t = 0) {
    return node.process({{in}}, t).outputs;
  }

  std::shared_ptr<host::PacketFactory> packets;
  host::Registry registry;
  std::vector<std::string> logs;
  uint64_t next_pool = 1000;
};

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

// Microseconds of this thread's CPU time per call of `f`, OpenCV on one thread (the runner's
// setting), after a warm-up. CPU time rather than wall time: shared machines are noisy.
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

// A copy of an image packet as a tightly packed cv::Mat.
inline cv::Mat mat_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.image());
  return cv_view(*p.image()).clone();
}

// Random image of the given OpenCV type, reproducible.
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

// Number of elements that differ by more than `tol` (NaN equals NaN).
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

}  // namespace saccade::test
