// Test helpers for the evaluation nodes: load the plugin library through the real ABI, create
// node instances with textual params, build image, objects and vector packets and run one
// call with several inputs. (The same pattern as the other plugin folders' harnesses.)
#pragma once

#include <saccade/host/library.hpp>
#include <saccade/host/params.hpp>
#include <saccade/host/runtime.hpp>
#include <saccade/opencv.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <limits>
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

  // An objects packet; each object {label, box x, y, w, h, attributes}.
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
      for (const auto& [name, value] : boxes[k].attributes) {
        saccade_attribute_t& a = item.attributes[item.attribute_count++];
        std::snprintf(a.name, sizeof a.name, "%s", name.c_str());
        a.value = value;
      }
    }
    o.count = uint32_t(boxes.size());
    return p;
  }

  // A vector packet holding `values`.
  PacketRef vector(const std::vector<float>& values) {
    PacketRef p = packets->vector(next_pool++, uint32_t(values.size()), false);
    std::copy(values.begin(), values.end(), p.vector()->data);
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

// Value of attribute `name` of `o`, NaN if absent.
inline float attribute(const saccade_object_t& o, const std::string& name) {
  for (uint32_t k = 0; k < o.attribute_count; ++k)
    if (name == o.attributes[k].name) return o.attributes[k].value;
  return std::numeric_limits<float>::quiet_NaN();
}

inline double max_difference(const cv::Mat& a, const cv::Mat& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.type() == b.type());
  return cv::norm(a, b, cv::NORM_INF);
}

}  // namespace saccade::test
