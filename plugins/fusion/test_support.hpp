// Test helpers for the fusion nodes: load the plugin library through the real ABI, create
// node instances with textual params, build image packets from cv::Mat and run one call with
// several inputs. (The same pattern as the other plugin folders' harnesses.)
#pragma once

#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>
#include <saccade/opencv.hpp>

#include <doctest/doctest.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace saccade::test {

using host::NodeInstance;
using host::PacketRef;

struct Harness {
  Harness() : packets(std::make_shared<host::PacketFactory>()) {
    registry.add_library(SACCADE_TEST_PLUGIN);
  }

  // A started instance of `id` with params given as text ("0.8", "true", "[0.6, 0.3]").
  std::unique_ptr<NodeInstance> make(const std::string& id,
                                     const std::map<std::string, std::string>& params = {}) {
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
    node->start();
    return node;
  }

  // The message of the NodeError thrown by creating `id` (empty if it succeeded).
  std::string create_error(const std::string& id,
                           const std::map<std::string, std::string>& params) {
    try {
      make(id, params);
    } catch (const host::NodeError& e) {
      return e.what();
    }
    return "";
  }

  // A GRAY32F packet holding a copy of `m` (CV_32FC1), rows padded to 16 bytes.
  PacketRef map(const cv::Mat& m) {
    REQUIRE(m.type() == CV_32FC1);
    PacketRef p = packets->image(next_pool++, uint32_t(m.cols), uint32_t(m.rows),
                                 SACCADE_PIXEL_GRAY32F, 16);
    cv::Mat dst = cv_view(*p.image());
    m.copyTo(dst);
    REQUIRE(dst.data == p.image()->data);
    return p;
  }

  // One call; inputs[i] is the packet of input port i (an empty handle = nothing this call).
  std::vector<PacketRef> run(NodeInstance& node, const std::vector<PacketRef>& inputs) {
    std::vector<std::vector<PacketRef>> in(node.inputs().size());
    for (size_t k = 0; k < inputs.size(); ++k)
      if (inputs[k]) in[k].push_back(inputs[k]);
    return node.process(in, 0).outputs;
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

// The elements of a vector packet.
inline std::vector<float> values_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.vector());
  return std::vector<float>(p.vector()->data, p.vector()->data + p.vector()->count);
}

// Element names of a vector packet.
inline std::vector<std::string> names_of(const PacketRef& p) {
  REQUIRE(p.vector());
  std::vector<std::string> names;
  for (uint32_t k = 0; k < p.vector()->count; ++k)
    names.emplace_back(p.vector()->names ? p.vector()->names + k * SACCADE_NAME_SIZE : "");
  return names;
}

inline double max_difference(const cv::Mat& a, const cv::Mat& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.type() == b.type());
  return cv::norm(a, b, cv::NORM_INF);
}

}  // namespace saccade::test
