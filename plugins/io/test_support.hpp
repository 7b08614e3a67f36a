// Test helpers once of the I/O nodes, now used only by plugins/drivers' tests (through their
// include path): the io tests use the shared tests/support/include/saccade/test/harness.hpp,
// and this file goes once the drivers tests do too. Loads a plugin library through the real
// ABI, creates node instances with textual params, runs sources until the end of the stream,
// builds input packets, and gives each test case its own empty scratch folder.
#pragma once

#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>
#include <saccade/opencv.hpp>

#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace saccade::test {

namespace fs = std::filesystem;
using host::NodeInstance;
using host::PacketRef;

struct Harness {
  explicit Harness(const std::string& library = SACCADE_IO_PLUGIN)
      : packets(std::make_shared<host::PacketFactory>()) {
    registry.add_library(library);
  }

  // A created instance of `id` with params given as text, started unless `start` is false.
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

  // The message of the NodeError thrown by creating `id` (empty if it succeeded).
  std::string create_error(const std::string& id,
                           const std::map<std::string, std::string>& params) {
    try {
      make(id, params, false);
    } catch (const host::NodeError& e) {
      return e.what();
    }
    return "";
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

  // A packet holding a copy of `m`.
  PacketRef image(const cv::Mat& m, int32_t format, int64_t timestamp_ns = 0) {
    PacketRef p = packets->image(next_pool++, uint32_t(m.cols), uint32_t(m.rows), format, 8);
    cv::Mat dst = cv_view(*p.image());
    REQUIRE(dst.type() == m.type());
    m.copyTo(dst);
    REQUIRE(dst.data == p.image()->data);
    p->timestamp_ns = timestamp_ns;
    return p;
  }

  std::shared_ptr<host::PacketFactory> packets;
  host::Registry registry;
  std::vector<std::string> logs;
  uint64_t next_pool = 1000;
};

// A copy of an image packet as a tightly packed cv::Mat.
inline cv::Mat mat_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.image());
  return cv_view(*p.image()).clone();
}

// Largest absolute difference between two Mats of one size and type.
inline double max_difference(const cv::Mat& a, const cv::Mat& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.type() == b.type());
  return cv::norm(a, b, cv::NORM_INF);
}

// An empty folder for one test, under the build tree.
inline fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::path(SACCADE_IO_TEST_DIR) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline void write_text(const fs::path& file, const std::string& text) {
  std::FILE* f = std::fopen(file.c_str(), "w");
  REQUIRE(f);
  std::fputs(text.c_str(), f);
  std::fclose(f);
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace saccade::test
