// A small scene for the driver tests, written into the test's scratch folder: one room, a
// person walking across in front of the robot, a box, a tone, and every sensor mount.
#pragma once

#include <saccade/test/harness.hpp>

#include <string>

namespace saccade::test {

inline std::string write_test_scene(const fs::path& dir, double duration = 1.0, int seed = 7) {
  const fs::path file = dir / "scene.yaml";
  write_text(file, "name: driver_test\nseed: " + std::to_string(seed) +
                       "\nduration: " + std::to_string(duration) + R"(
rooms:
  - label: office
    min: [0, -3]
    max: [8, 3]
    floor: {color: "#8a6a4a", texture: {kind: wood, color2: "#5a3a20", scale: 0.1}}
    walls: {color: [0.7, 0.7, 0.65], texture: {kind: noise, color2: [0.1, 0.1, 0.1], scale: 0.1, contrast: 0.9}}
furniture:
  - {id: crate, label: box, center: [3, 1.2], size: [0.6, 0.6, 0.8],
     material: {color: "#3060a0", texture: checker, reflectance: 0.8}}
people:
  - id: walker
    height: 1.75
    shirt: "#c0392b"
    path:
      - {t: 0, at: [4, -1.0], yaw_deg: 90}
      - {t: 2, at: [4, 1.0]}
sounds:
  - {id: radio, kind: tone, frequency: 500, position: [5, 1, 1], level_db: 60}
robot:
  path:
    - {t: 0, at: [0.5, 0], yaw_deg: 0}
  mounts:
    xtion: {position: [0, 0, 1.2]}
    microphones: {position: [0, 0, 1.2]}
    bumblebee: {position: [0, 0, 1.3]}
    pantilt: {position: [0, 0, 1.4]}
    sick3d: {position: [0, 0, 0.7]}
)");
  return file.string();
}

// Runs a source node to its end; every call's outputs (one vector per call).
inline std::vector<std::vector<PacketRef>> run_all(NodeInstance& node, size_t limit = 1000) {
  std::vector<std::vector<PacketRef>> calls;
  for (size_t k = 0; k < limit; ++k) {
    auto r = node.process({}, 0);
    if (r.status == SACCADE_END_OF_STREAM) return calls;
    REQUIRE(r.status == SACCADE_OK);
    calls.push_back(r.outputs);
  }
  FAIL("no end of stream after " << limit << " calls");
  return calls;
}

inline std::string text_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.text());
  return std::string(p.text()->data, p.text()->length);
}

// Bytes of an image's rows (without padding), for byte-identity checks.
inline std::string image_bytes(const PacketRef& p) {
  const cv::Mat m = mat_of(p);
  return std::string(reinterpret_cast<const char*>(m.data), m.total() * m.elemSize());
}

}  // namespace saccade::test
