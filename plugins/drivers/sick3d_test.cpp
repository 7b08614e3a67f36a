// Tests of saccade.drivers.sick3d through the plugin ABI: the sim backend's image sizes, the
// organized cloud (intensity = reflectance, ring = slice, NaN = no reading), timestamps at the
// scan starts, the range to a wall at a known distance along the centre beam, truth boxes in
// range-image pixels; the PCD reader on a hand-written ASCII file; errors.
#include "test_scene.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <numbers>

using namespace saccade::test;

namespace {
const char* kSick3dId = "saccade.drivers.sick3d";
enum { kRange, kReflectance, kPoints, kSickTruth, kSickObjects };
}  // namespace

TEST_CASE("sick3d sim: sizes, organized points, timestamps, the range to the far wall") {
  const fs::path dir = scratch_dir("sick3d_sim");
  Harness h;
  auto node = h.make(kSick3dId, {{"scene", write_test_scene(dir)}, {"scan_time", "0.4"},
                           {"end", "0.8"}, {"noise", "false"}});
  const auto scans = run_all(*node);
  REQUIRE(scans.size() == 2);
  for (size_t i = 0; i < scans.size(); ++i) {
    CAPTURE(i);
    for (int k : {kRange, kReflectance, kPoints, kSickTruth, kSickObjects})
      CHECK(scans[i][size_t(k)]->timestamp_ns == std::llround(i * 0.4e9));
    const cv::Mat range = mat_of(scans[i][kRange]), refl = mat_of(scans[i][kReflectance]);
    REQUIRE(range.size() == cv::Size(181, 210));
    CHECK(range.type() == CV_32F);
    CHECK(scans[i][kReflectance].image()->format == SACCADE_PIXEL_GRAY32F);
    const saccade_points_t* pts = scans[i][kPoints].points();
    REQUIRE(pts);
    CHECK(pts->width == 181);
    CHECK(pts->height == 210);
    REQUIRE((pts->fields & SACCADE_POINT_INTENSITY));
    REQUIRE((pts->fields & SACCADE_POINT_RING));
    for (int r = 0; r < 210; r += 13)
      for (int c = 0; c < 181; c += 7) {
        const uint8_t* p = pts->data + (size_t(r) * 181 + c) * pts->point_stride;
        float xyz[3], intensity;
        uint16_t ring;
        std::memcpy(xyz, p, 12);
        std::memcpy(&intensity, p + pts->offset_intensity, 4);
        std::memcpy(&ring, p + pts->offset_ring, 2);
        CHECK(ring == r);
        CHECK(intensity == refl.at<float>(r, c));
        if (range.at<float>(r, c) == 0) {
          CHECK(std::isnan(xyz[0]));
        } else {
          CHECK(std::sqrt(xyz[0] * xyz[0] + xyz[1] * xyz[1] + xyz[2] * xyz[2]) ==
                doctest::Approx(range.at<float>(r, c)).epsilon(1e-5));
        }
      }
    // Column 90 looks straight ahead; rows 104 and 105 are ±(60/209)° from the horizontal.
    // The far wall is at x = 8, the scanner at x = 0.5: 7.5 m / cos(tilt).
    const double tilt = 60.0 / 209 * std::numbers::pi / 180;
    CHECK(range.at<float>(104, 90) == doctest::Approx(7.5 / std::cos(tilt)).epsilon(1e-4));
    CHECK(range.at<float>(105, 90) == doctest::Approx(7.5 / std::cos(tilt)).epsilon(1e-4));
    // The crate (x 2.7..3.3, y 0.9..1.5, 0.8 high) is to the left; its top is 0.1 m above the
    // scanner, so it straddles the horizontal rows.
    const auto doc = nlohmann::json::parse(text_of(scans[i][kSickTruth]));
    bool crate = false;
    for (const auto& s : doc["solids"]) {
      if (s["id"] != "crate") continue;
      crate = true;
      const double az_near = std::atan2(1.5, 2.2) * 180 / std::numbers::pi;  // left edge of the near face
      const double column = 90 - az_near * 180.0 / 180;         // 1 column per degree
      CHECK(s["box"][0].get<double>() == doctest::Approx(column).epsilon(2.0 / column));
      CHECK(s["box"][1].get<double>() < 104);
      CHECK(s["box"][1].get<double>() + s["box"][3].get<double>() > 106);
    }
    CHECK(crate);
  }
}

TEST_CASE("sick3d file: an ASCII PCD written by hand gives range |p| and reflectance") {
  const fs::path dir = scratch_dir("sick3d_pcd");
  write_text(dir / "scan_0.pcd",
             "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\n"
             "COUNT 1 1 1 1\nWIDTH 3\nHEIGHT 2\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA ascii\n"
             "3 4 0 0.5\nnan nan nan 0\n0 0 2 1\n1 2 2 0.25\n0 -5 0 0.75\n6 0 8 0.1\n");
  Harness h;
  auto node = h.make(kSick3dId, {{"backend", "file"}, {"pcd", dir.string()}, {"scan_time", "2"}});
  const auto scans = run_all(*node);
  REQUIRE(scans.size() == 1);
  const cv::Mat range = mat_of(scans[0][kRange]), refl = mat_of(scans[0][kReflectance]);
  REQUIRE(range.size() == cv::Size(3, 2));
  const float expected[6] = {5, 0, 2, 3, 5, 10};
  const float intensity[6] = {0.5f, 0, 1, 0.25f, 0.75f, 0.1f};
  for (int k = 0; k < 6; ++k) {
    CHECK(range.at<float>(k / 3, k % 3) == doctest::Approx(expected[k]));
    CHECK(refl.at<float>(k / 3, k % 3) == intensity[k]);
  }
  CHECK(scans[0][kPoints].points()->height == 2);
  CHECK(scans[0][kSickTruth].get() == nullptr);  // no truth recorded

  write_text(dir / "scan_1.pcd",
             "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
             "POINTS 1\nDATA ascii\n1 2 3\n");
  auto again = h.make(kSick3dId, {{"backend", "file"}, {"pcd", (dir / "scan_1.pcd").string()}});
  try {
    again->process({}, 0);
    FAIL("a PCD without intensity was accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "no field 'intensity'"));
  }
  CHECK(contains(h.create_error(kSick3dId, {{"backend", "device"}}),
                 "backend 'device' needs params 'address'"));
  CHECK(contains(h.create_error(kSick3dId, {{"backend", "file"}}), "needs param 'pcd'"));
}
