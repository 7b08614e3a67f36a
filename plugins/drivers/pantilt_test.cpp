// Tests of saccade.drivers.pantilt through the plugin ABI: slew-rate kinematics against
// hand-computed positions (+30° at 60°/s is reached after 0.5 s), clamping at the PTU-46 limits
// with a warning, the camera pose (mount ∘ pan ∘ tilt) read back from the truth's sensor pose,
// the state vector, image size, bad commands and the device backend.
#include "test_scene.hpp"

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>

#include <cmath>

using namespace saccade::test;

namespace {
const char* kPantiltId = "saccade.drivers.pantilt";
enum { kImage, kState, kTruth, kObjects };

PacketRef command(Harness& h, std::vector<float> values, std::vector<std::string> names = {}) {
  PacketRef p = h.packets->vector(h.next_pool++, uint32_t(values.size()), !names.empty());
  for (size_t k = 0; k < values.size(); ++k) {
    p.vector()->data[k] = values[k];
    if (!names.empty())
      std::snprintf(p.vector()->names + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                    names[k].c_str());
  }
  return p;
}

struct State {
  float pan, tilt, pan_speed, tilt_speed, moving;
};
State state_of(const PacketRef& p) {
  REQUIRE(p.vector());
  REQUIRE(p.vector()->count == 5);
  REQUIRE(p.vector()->names);
  CHECK(std::string(p.vector()->names) == "pan");
  CHECK(std::string(p.vector()->names + 4 * SACCADE_NAME_SIZE) == "moving");
  const float* d = p.vector()->data;
  return {d[0], d[1], d[2], d[3], d[4]};
}

// The optical axis (z) of the camera in the world, from the truth document's sensor pose.
Eigen::Vector3d optical_axis(const PacketRef& truth) {
  const auto j = nlohmann::json::parse(text_of(truth));
  const auto& q = j["sensor_pose"]["quaternion"];
  const Eigen::Quaterniond r(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                             q[3].get<double>());
  return r.toRotationMatrix().col(2);
}
}  // namespace

TEST_CASE("pantilt sim: +30 deg at 60 deg/s is reached after 0.5 s; the state follows") {
  const fs::path dir = scratch_dir("pantilt_slew");
  Harness h;
  auto node = h.make(kPantiltId, {{"scene", write_test_scene(dir)}, {"width", "64"}, {"height", "48"},
                           {"end", "0.7"}, {"noise", "false"}});
  for (int k = 0; k < 21; ++k) {
    CAPTURE(k);
    std::vector<std::vector<PacketRef>> inputs(1);
    if (k == 0) inputs[0].push_back(command(h, {30.0f, 0.0f}));
    auto r = node->process(inputs, 0);
    REQUIRE(r.status == SACCADE_OK);
    const saccade_image_t* image = r.outputs[kImage].image();
    REQUIRE(image);
    CHECK(image->width == 64);
    CHECK(image->height == 48);
    CHECK(image->format == SACCADE_PIXEL_BGR8);
    CHECK(r.outputs[kState]->timestamp_ns == std::llround(k * 1e9 / 30));
    // 60 deg/s at 30 fps: 2 degrees per frame from frame 0 on, 30 degrees at frame 15 = 0.5 s.
    const State s = state_of(r.outputs[kState]);
    CHECK(s.pan == doctest::Approx(std::min(30.0, 2.0 * k)).epsilon(1e-5));
    CHECK(s.tilt == 0.0f);
    CHECK(s.pan_speed == doctest::Approx(k >= 1 && k <= 15 ? 60.0 : 0.0).epsilon(1e-4));
    CHECK(s.moving == (k < 15 ? 1.0f : 0.0f));
    // Pan turns the optical axis to the left (world +y, the robot facing +x).
    const Eigen::Vector3d z = optical_axis(r.outputs[kTruth]);
    const double pan = std::min(30.0, 2.0 * k) * M_PI / 180;
    CHECK(z.x() == doctest::Approx(std::cos(pan)).epsilon(1e-6));
    CHECK(z.y() == doctest::Approx(std::sin(pan)).epsilon(1e-6));
    CHECK(std::abs(z.z()) < 1e-9);
  }
  CHECK(node->process({{}}, 0).status == SACCADE_END_OF_STREAM);
}

TEST_CASE("pantilt sim: commands beyond the limits are clamped with a warning; tilt looks up") {
  const fs::path dir = scratch_dir("pantilt_limits");
  Harness h;
  auto node = h.make(kPantiltId, {{"scene", write_test_scene(dir)}, {"width", "32"}, {"height", "24"},
                           {"pan_speed", "1000"}, {"tilt_speed", "1000"}, {"noise", "false"}});
  std::vector<std::vector<PacketRef>> inputs(1);
  inputs[0].push_back(command(h, {200.0f, -60.0f}));
  node->process(inputs, 0);
  State s{};
  for (int k = 0; k < 10; ++k) s = state_of(node->process({{}}, 0).outputs[kState]);
  CHECK(s.pan == 159.0f);
  CHECK(s.tilt == -47.0f);
  CHECK(s.moving == 0.0f);
  bool warned = false;
  for (const auto& line : h.logs) warned = warned || contains(line, "clamped to 159");
  CHECK(warned);
  // A named command may set one axis: tilt +20 (up), pan stays.
  inputs[0] = {command(h, {20.0f}, {"tilt"})};
  node->process(inputs, 0);  // -47 → -13.7 (33.3 deg per frame)
  node->process({{}}, 0);     // → 19.7
  auto r = node->process({{}}, 0);
  s = state_of(r.outputs[kState]);
  CHECK(s.pan == 159.0f);
  CHECK(s.tilt == 20.0f);
  // Pan 159 then tilt up 20: the axis is (cos t cos p, cos t sin p, sin t).
  const Eigen::Vector3d z = optical_axis(r.outputs[kTruth]);
  const double p = 159 * M_PI / 180, t = 20 * M_PI / 180;
  CHECK(z.x() == doctest::Approx(std::cos(t) * std::cos(p)).epsilon(1e-6));
  CHECK(z.y() == doctest::Approx(std::cos(t) * std::sin(p)).epsilon(1e-6));
  CHECK(z.z() == doctest::Approx(std::sin(t)).epsilon(1e-6));
}

TEST_CASE("pantilt: bad commands, limits and the device backend give clear errors") {
  const fs::path dir = scratch_dir("pantilt_errors");
  Harness h;
  CHECK(contains(h.create_error(kPantiltId, {{"backend", "device"}}),
                 "backend 'device' needs params 'address' (the unit"));
  const std::string scene = write_test_scene(dir);
  CHECK(contains(h.create_error(kPantiltId, {{"scene", scene}, {"pan_min", "10"}, {"pan_max", "0"}}),
                 "must not exceed"));
  CHECK(contains(h.create_error(kPantiltId, {{"backend", "file"}}), "needs param 'image'"));
  auto node = h.make(kPantiltId, {{"scene", scene}, {"width", "32"}, {"height", "24"}});
  std::vector<std::vector<PacketRef>> inputs(1);
  inputs[0].push_back(command(h, {1.0f, 2.0f, 3.0f}));
  try {
    node->process(inputs, 0);
    FAIL("a 3-element command was accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "expected 2 elements"));
  }
}

TEST_CASE("pantilt file: images and recorded states are played back") {
  const fs::path dir = scratch_dir("pantilt_file");
  for (int k = 0; k < 3; ++k)
    REQUIRE(cv::imwrite((dir / (std::to_string(k) + ".png")).string(),
                        cv::Mat(24, 32, CV_8UC3, cv::Scalar(k, 2 * k, 3 * k))));
  write_text(dir / "states.jsonl",
             "{\"port\":\"vector\",\"timestamp_ns\":100,\"seq\":0,\"frame_id\":\"\",\"vector\":[1,2,0,0,0],\"names\":[\"pan\",\"tilt\",\"pan_speed\",\"tilt_speed\",\"moving\"]}\n"
             "{\"port\":\"vector\",\"timestamp_ns\":200,\"seq\":1,\"frame_id\":\"\",\"vector\":[3,4,0,0,0],\"names\":[\"pan\",\"tilt\",\"pan_speed\",\"tilt_speed\",\"moving\"]}\n");
  Harness h;
  auto node = h.make(kPantiltId, {{"backend", "file"}, {"image", dir.string()},
                           {"states", (dir / "states.jsonl").string()}});
  auto a = node->process({{}}, 0);
  auto b = node->process({{}}, 0);
  CHECK(node->process({{}}, 0).status == SACCADE_END_OF_STREAM);  // the shorter stream ends it
  CHECK(mat_of(b.outputs[kImage]).at<cv::Vec3b>(0, 0) == cv::Vec3b(1, 2, 3));
  CHECK(a.outputs[kImage]->timestamp_ns == 100);
  CHECK(b.outputs[kState]->timestamp_ns == 200);
  CHECK(state_of(b.outputs[kState]).tilt == 4.0f);
}
