// Tests of saccade.drivers.xtion through the plugin ABI: the sim backend's sizes, formats,
// intrinsics (the 58° × 45° model computed here), timestamps and audio block lengths; the
// truth documents and objects agreeing with each other and with the scene (the walker's
// position); determinism; parameter errors. The file backend is covered by the record/replay
// round trip (roundtrip_test.cpp), the device backend by xtion_device_test.cpp.
#include "test_scene.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

using namespace saccade::test;

namespace {
const char* kXtionId = "saccade.drivers.xtion";
enum { kColor, kDepth, kAudio, kXtionTruth, kXtionObjects };
}  // namespace

TEST_CASE("xtion sim: sizes, formats, intrinsics, timestamps, audio blocks, end of stream") {
  const fs::path dir = scratch_dir("xtion_sim");
  Harness h;
  auto node = h.make(kXtionId, {{"scene", write_test_scene(dir)}, {"end", "0.2"}});
  const auto calls = run_all(*node);
  REQUIRE(calls.size() == 6);  // frames at 0, 1/30, ..., 5/30 < 0.2 s
  for (size_t i = 0; i < calls.size(); ++i) {
    const auto& out = calls[i];
    REQUIRE(out.size() == 5);
    const int64_t ts = int64_t(std::llround(i * 1e9 / 30.0));
    const saccade_image_t* color = out[kColor].image();
    REQUIRE(color);
    CHECK(color->width == 640);
    CHECK(color->height == 480);
    CHECK(color->format == SACCADE_PIXEL_BGR8);
    REQUIRE(color->has_intrinsics);
    CHECK(color->intrinsics.fx == doctest::Approx(320.0 / std::tan(29.0 * std::numbers::pi / 180)));
    CHECK(color->intrinsics.fy == doctest::Approx(240.0 / std::tan(22.5 * std::numbers::pi / 180)));
    CHECK(color->intrinsics.cx == doctest::Approx(319.5));
    CHECK(color->intrinsics.cy == doctest::Approx(239.5));
    const saccade_image_t* depth = out[kDepth].image();
    REQUIRE(depth);
    CHECK(depth->format == SACCADE_PIXEL_DEPTH16);
    CHECK(depth->width == 640);
    CHECK(depth->height == 480);
    CHECK(depth->intrinsics.fx == color->intrinsics.fx);
    const saccade_audio_t* audio = out[kAudio].audio();
    REQUIRE(audio);
    CHECK(audio->sample_rate == 44100);
    CHECK(audio->channels == 2);
    CHECK(audio->frames == 1470);
    for (int k : {kColor, kDepth, kAudio, kXtionTruth, kXtionObjects}) CHECK(out[k]->timestamp_ns == ts);
    CHECK(std::string(out[kColor]->frame_id) == "xtion");
    CHECK(std::string(out[kAudio]->frame_id) == "microphones");
  }
  // The far wall (x = 8, 7.5 m from the robot) is beyond the 6 m range: 0; the floor near the
  // robot has readings.
  const cv::Mat depth = mat_of(calls[0][kDepth]);
  CHECK(depth.at<uint16_t>(240, 320) == 0);
  CHECK(cv::countNonZero(depth.rowRange(400, 480)) > 0.9 * 80 * 640);
  CHECK(node->process({}, 0).status == SACCADE_END_OF_STREAM);
}

TEST_CASE("xtion sim: truth documents and objects describe the walker") {
  const fs::path dir = scratch_dir("xtion_truth");
  Harness h;
  auto node = h.make(kXtionId, {{"scene", write_test_scene(dir)}, {"end", "0.1"}, {"noise", "false"}});
  const auto calls = run_all(*node);
  REQUIRE(calls.size() == 3);
  for (size_t i = 0; i < calls.size(); ++i) {
    const auto doc = nlohmann::json::parse(text_of(calls[i][kXtionTruth]));
    CHECK(doc["sensor"] == "xtion");
    CHECK(doc["room"] == "office");
    CHECK(doc["t"].get<double>() == doctest::Approx(i / 30.0));
    REQUIRE(doc["people"].size() == 1);
    const auto& p = doc["people"][0];
    CHECK(p["id"] == "walker");
    // Walking along +y at 1 m/s from (4, −1): in the optical frame (camera at (0.5, 0, 1.2)
    // looking along +x) the floor point is at x = −y, y = 1.2, z = 3.5.
    const double y = -1.0 + i / 30.0;
    CHECK(p["position_camera"][0].get<double>() == doctest::Approx(-y).epsilon(1e-6));
    CHECK(p["position_camera"][1].get<double>() == doctest::Approx(1.2).epsilon(1e-6));
    CHECK(p["position_camera"][2].get<double>() == doctest::Approx(3.5).epsilon(1e-6));
    CHECK(p["visibility"].get<double>() > 0.9);
    // Walking sideways, the face is 90° from the camera direction: class C.
    CHECK(p["head_pose"] == "C");
    // The tone is always on; it lies at (5, 1, 1) − (0.5, 0, 1.2): to the left.
    REQUIRE(doc["sounds"].size() == 1);
    CHECK(doc["sounds"][0]["id"] == "radio");
    CHECK(doc["sounds"][0]["azimuth"].get<double>() == doctest::Approx(std::atan2(1.0, 4.5)).epsilon(0.1));

    const saccade_objects_t* objects = calls[i][kXtionObjects].objects();
    REQUIRE(objects);
    REQUIRE(objects->count == doc["people"].size() + doc["solids"].size());
    const saccade_object_t& o = objects->items[0];
    CHECK(std::string(o.label) == "person");
    CHECK(o.id == 0);
    CHECK(o.box[0] == doctest::Approx(p["box"][0].get<double>()));
    CHECK(o.position[2] == doctest::Approx(p["head_camera"][2].get<double>()));
    REQUIRE(o.attribute_count == 8);
    CHECK(std::string(o.attributes[5].name) == "head_pose");
    CHECK(o.attributes[5].value == 2.0f);
    bool crate = false;
    for (uint32_t k = 1; k < objects->count; ++k)
      crate = crate || (std::string(objects->items[k].label) == "box" && objects->items[k].id == 1000);
    CHECK(crate);
  }
}

TEST_CASE("xtion sim: the same seed gives the same bytes, another seed other noise") {
  const fs::path dir = scratch_dir("xtion_determinism");
  const std::string scene = write_test_scene(dir);
  Harness h;
  auto a = h.make(kXtionId, {{"scene", scene}, {"end", "0.07"}});
  auto b = h.make(kXtionId, {{"scene", scene}, {"end", "0.07"}});
  auto c = h.make(kXtionId, {{"scene", scene}, {"end", "0.07"}, {"seed", "99"}});
  const auto ra = run_all(*a), rb = run_all(*b), rc = run_all(*c);
  REQUIRE(ra.size() == 3);
  REQUIRE(rb.size() == 3);
  REQUIRE(rc.size() == 3);
  for (size_t i = 0; i < ra.size(); ++i) {
    CHECK(image_bytes(ra[i][kColor]) == image_bytes(rb[i][kColor]));
    CHECK(image_bytes(ra[i][kDepth]) == image_bytes(rb[i][kDepth]));
    const auto* x = ra[i][kAudio].audio();
    const auto* y = rb[i][kAudio].audio();
    CHECK(std::memcmp(x->data, y->data, sizeof(float) * x->frames * x->channels) == 0);
    CHECK(text_of(ra[i][kXtionTruth]) == text_of(rb[i][kXtionTruth]));
    CHECK(image_bytes(ra[i][kColor]) != image_bytes(rc[i][kColor]));
    CHECK(image_bytes(ra[i][kDepth]) != image_bytes(rc[i][kDepth]));
  }
  // A window of the scene renders the same frames as the whole run: frame 2 of [0, 0.07)
  // equals the first frame of a run starting at 2/30 s.
  auto d = h.make(kXtionId, {{"scene", scene}, {"start", "0.066"}, {"end", "0.07"}});
  const auto rd = run_all(*d);
  REQUIRE(rd.size() == 1);
  CHECK(image_bytes(rd[0][kColor]) == image_bytes(ra[2][kColor]));
  CHECK(rd[0][kColor]->timestamp_ns == ra[2][kColor]->timestamp_ns);
}

TEST_CASE("xtion: bad params are refused with clear messages") {
  const fs::path dir = scratch_dir("xtion_errors");
  Harness h;
  CHECK(contains(h.create_error(kXtionId, {}), "needs param 'scene'"));
  CHECK(contains(h.create_error(kXtionId, {{"backend", "file"}}), "needs param 'color'"));
  CHECK(contains(h.create_error(kXtionId, {{"backend", "file"}, {"color", (dir / "none").string()}}),
                 "no such file or directory"));
  write_text(dir / "bad.yaml", "name: bad\nrooms: 3\n");
  CHECK(contains(h.create_error(kXtionId, {{"scene", (dir / "bad.yaml").string()}}), "bad.yaml:"));
  const std::string scene = write_test_scene(dir);
  CHECK(contains(h.create_error(kXtionId, {{"scene", scene}, {"mount", "nose"}}), "no sensor mount 'nose'"));
  CHECK(contains(h.create_error(kXtionId, {{"scene", scene}, {"start", "2"}}), "no frame between"));
}
