// saccade.stereo.reproject against cv::reprojectImageTo3D with Q from cv::stereoRectify, against
// hand-computed poses (height, tilt, pan-tilt state, origin), and the whole stereo front end
// (disparity → reproject) on the simulator's rendered Bumblebee pair of the approach scene
// against its depth truth.
#include <saccade/sim/render.hpp>
#include <saccade/sim/scene.hpp>
#include <saccade/test/harness.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace saccade::test;

namespace {

constexpr const char* kReprojectId = "saccade.stereo.reproject";

cv::Vec3f point_at(const PacketRef& p, uint32_t u, uint32_t v) {
  const saccade_points_t& pts = *p.points();
  const float* xyz = reinterpret_cast<const float*>(
      pts.data + (size_t(v) * pts.width + u) * pts.point_stride);
  return {xyz[0], xyz[1], xyz[2]};
}

PacketRef disparity_packet(Harness& h, const cv::Mat& d, double f, double cx, double cy) {
  PacketRef p = h.map(d);
  p.image()->has_intrinsics = 1;
  p.image()->intrinsics = {f, f, cx, cy};
  return p;
}

std::string error_of(Harness& h, NodeInstance& node, const std::vector<PacketRef>& in) {
  try {
    h.run(node, in);
  } catch (const saccade::host::NodeError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("reproject: equals cv::reprojectImageTo3D with Q from cv::stereoRectify") {
  Harness h;
  const fs::path dir = scratch_dir("reproject_opencv");
  const cv::Size size(64, 48);
  const double f = 80.0;
  const cv::Mat M = (cv::Mat_<double>(3, 3) << f, 0, 31.5, 0, f, 23.5, 0, 0, 1);
  const cv::Mat D = cv::Mat::zeros(1, 5, CV_64F), R = cv::Mat::eye(3, 3, CV_64F);
  const cv::Mat T = (cv::Mat_<double>(3, 1) << -0.12, 0, 0);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(M, D, M, D, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY);
  {
    cv::FileStorage fs((dir / "stereo.yml").string(), cv::FileStorage::WRITE);
    fs << "Q" << Q;
  }
  cv::Mat disparity = random_mat(size.height, size.width, CV_32FC1, 3) * 40.0f;
  disparity.setTo(0.0f, disparity < 2.0f);  // some pixels without disparity
  auto node = h.make(kReprojectId, {{"calibration", (dir / "stereo.yml").string()}, {"height", "0"},
                           {"origin", "left"}, {"max_depth", "1000"}});
  const auto out = h.run(*node, h.map(disparity));
  cv::Mat xyz;
  cv::reprojectImageTo3D(disparity, xyz, Q, false, CV_32F);
  int compared = 0, invalid = 0;
  for (int v = 0; v < size.height; ++v)
    for (int u = 0; u < size.width; ++u) {
      const cv::Vec3f got = point_at(out[0], uint32_t(u), uint32_t(v));
      if (disparity.at<float>(v, u) == 0.0f) {
        invalid += std::isnan(got[0]) && std::isnan(got[1]) && std::isnan(got[2]);
        continue;
      }
      const cv::Vec3f c = xyz.at<cv::Vec3f>(v, u);
      // Robot frame of a level camera at the floor: x = Z, y = −X, z = −Y.
      const double tol = 1e-5 * std::abs(c[2]);
      CHECK(std::abs(got[0] - c[2]) <= tol);
      CHECK(std::abs(got[1] + c[0]) <= tol);
      CHECK(std::abs(got[2] + c[1]) <= tol);
      ++compared;
    }
  CHECK(compared > 2500);
  CHECK(invalid == int(size.area()) - compared);
}

TEST_CASE("reproject: height, tilt, offset, pan-tilt state and origin, by hand") {
  Harness h;
  // f = 200 px, principal point (100, 50), B = 0.1 m: d = 10 px is Z = 2 m.
  cv::Mat d(101, 201, CV_32FC1, cv::Scalar(10.0f));
  const auto in = disparity_packet(h, d, 200.0, 100.0, 50.0);

  SUBCASE("looking 30 degrees down from 1.2 m") {
    auto node = h.make(kReprojectId, {{"baseline", "0.1"}, {"height", "1.2"}, {"tilt", "-30"},
                             {"offset", "[0.5, 0]"}, {"origin", "left"}});
    const auto out = h.run(*node, in);
    const cv::Vec3f centre = point_at(out[0], 100, 50), right = point_at(out[0], 150, 50);
    CHECK(centre[0] == doctest::Approx(0.5 + 2 * std::cos(M_PI / 6)).epsilon(1e-5));
    CHECK(centre[1] == doctest::Approx(0.0).epsilon(1e-5));
    CHECK(centre[2] == doctest::Approx(1.2 - 2 * std::sin(M_PI / 6)).epsilon(1e-5));
    // 50 px right of the centre at 2 m: X = 0.5 m, i.e. 0.5 m to the robot's right.
    CHECK(right[1] == doctest::Approx(-0.5).epsilon(1e-5));
    CHECK(right[0] == doctest::Approx(centre[0]).epsilon(1e-5));
    // The camera vector: intrinsics, then robot_T_camera (optical z = viewing direction).
    const auto cam = values_of(out[1]);
    REQUIRE(cam.size() == 18);
    CHECK(names_of(out[1])[6] == "r00");
    CHECK(cam[0] == 200.0f);
    CHECK(cam[2] == 100.0f);
    CHECK(cam[4] == 201.0f);
    CHECK(cam[8] == doctest::Approx(std::cos(M_PI / 6)));   // r02: optical z, robot x
    CHECK(cam[14] == doctest::Approx(-std::sin(M_PI / 6)));  // r22: optical z, robot z
    CHECK(cam[17] == doctest::Approx(1.2));
  }

  SUBCASE("the pan-tilt state adds to the params; the midpoint origin shifts by B/2") {
    auto node = h.make(kReprojectId, {{"baseline", "0.1"}, {"height", "1.2"}, {"tilt", "-20"},
                             {"offset", "[0.5, 0]"}});
    PacketRef state = h.packets->vector(1, 5, true);
    const char* names[] = {"pan", "tilt", "pan_speed", "tilt_speed", "moving"};
    const float values[] = {90.0f, -10.0f, 0.0f, 0.0f, 0.0f};
    for (int k = 0; k < 5; ++k) {
      std::snprintf(state.vector()->names + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                    names[k]);
      state.vector()->data[k] = values[k];
    }
    const auto out = h.run(*node, {in, state});
    const cv::Vec3f centre = point_at(out[0], 100, 50);
    // Before the pan: (2 cos 30, B/2, −2 sin 30) from the mount; pan 90: (x, y) → (−y, x).
    CHECK(centre[0] == doctest::Approx(0.5 - 0.05).epsilon(1e-5));
    CHECK(centre[1] == doctest::Approx(2 * std::cos(M_PI / 6)).epsilon(1e-5));
    CHECK(centre[2] == doctest::Approx(0.2).epsilon(1e-5));
    // An unnamed [pan, tilt] works the same.
    const auto out2 = h.run(*node, {in, h.vector({90.0f, -10.0f})});
    CHECK(point_at(out2[0], 100, 50)[1] == doctest::Approx(centre[1]));
    CHECK(contains(error_of(h, *node, {in, h.vector({90.0f})}), "input 'pan_tilt'"));
  }

  SUBCASE("no disparity, beyond max_depth: NaN") {
    cv::Mat d2 = d.clone();
    d2.at<float>(0, 0) = 0.0f;
    d2.at<float>(0, 1) = 0.5f;  // Z = 40 m > max_depth 15 m
    auto node = h.make(kReprojectId, {{"baseline", "0.1"}});
    const auto out = h.run(*node, disparity_packet(h, d2, 200.0, 100.0, 50.0));
    CHECK(std::isnan(point_at(out[0], 0, 0)[0]));
    CHECK(std::isnan(point_at(out[0], 1, 0)[2]));
    CHECK(std::isfinite(point_at(out[0], 2, 0)[2]));
  }
}

TEST_CASE("reproject: refusals name what is wrong") {
  Harness h;
  CHECK(contains(h.create_error(kReprojectId, {{"calibration", "/nonexistent/stereo.yml"}}),
                 "param 'calibration' = '/nonexistent/stereo.yml'"));
  const fs::path dir = scratch_dir("reproject_bad");
  write_text(dir / "noq.yml", "%YAML:1.0\n---\nM1: 3\n");
  CHECK(contains(h.create_error(kReprojectId, {{"calibration", (dir / "noq.yml").string()}}),
                 "no 4x4 matrix 'Q'"));
  CHECK(contains(h.create_error(kReprojectId, {{"principal_point", "[3]"}}), "'principal_point' has 1"));
  auto node = h.make(kReprojectId);
  CHECK(contains(error_of(h, *node, {h.map(cv::Mat(4, 4, CV_32FC1, cv::Scalar(1)))}),
                 "input 'disparity' has no intrinsics"));
}

// The stereo front end on the simulator: the Bumblebee pair of configs/scenes/approach.yaml at
// 320x240 (the paper's size), rendered as saccade.drivers.bumblebee renders it (sensor noise
// on), through disparity (defaults) and reproject, against the points of the left camera's
// depth truth. Bound: a median error of 0.5 px of disparity, i.e. |δp| · f·B / z² < 0.5 — the
// sub-pixel matcher's typical accuracy on textured surfaces (the sim's own SGBM test finds a
// median below 1 px on unoccluded pixels); in metres that is 4 cm at 1.5 m and 17 cm at 3 m.
TEST_CASE("reproject: the stereo front end on the rendered approach scene vs its depth truth") {
  using namespace saccade::sim;
  Harness h;
  const Scene scene = load_scene(std::string(SACCADE_SOURCE_DIR) + "/configs/scenes/approach.yaml");
  const double t = 8.0, baseline = 0.12, deg = M_PI / 180;
  PinholeCamera left;
  left.width = 320, left.height = 240;
  left.fx = left.fy = 160.0 / std::tan(33.0 * deg);
  left.cx = 159.5, left.cy = 119.5;
  PinholeCamera right = left;
  const Iso3 centre = optical_from_mount(mount_pose(scene, "bumblebee", t));
  left.world_T_camera = centre * Eigen::Translation3d(-0.5 * baseline, 0, 0);
  right.world_T_camera = centre * Eigen::Translation3d(0.5 * baseline, 0, 0);
  const World world = world_at(scene, t);
  CameraImages l, r;
  render_camera(world, left, CameraNoise{}, 11, l);
  render_camera(world, right, CameraNoise{}, 12, r);

  auto disparity = h.make("saccade.stereo.disparity");
  auto reproject = h.make(kReprojectId, {{"height", "1.2"}, {"offset", "[0.1, 0]"}});
  auto left_packet = h.image(l.color, SACCADE_PIXEL_BGR8);
  left_packet.image()->has_intrinsics = 1;
  left_packet.image()->intrinsics = {left.fx, left.fy, left.cx, left.cy};
  const auto d = h.run(*disparity, {left_packet, h.image(r.color, SACCADE_PIXEL_BGR8)});
  const auto points = h.run(*reproject, d[0])[0];

  const double fb = left.fx * baseline;
  const Eigen::Vector3d robot_origin(2.0, 5.0, 0.0);  // the scene's robot, facing +x
  std::vector<double> errors_px, errors_m;
  int truth_pixels = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 48; u < 320; ++u) {  // right of the columns the matcher cannot search
      const float z = l.depth.at<float>(v, u);
      if (!(z > 0.0f) || z > 15.0f) continue;
      ++truth_pixels;
      const cv::Vec3f p = point_at(points, uint32_t(u), uint32_t(v));
      if (std::isnan(p[0])) continue;
      const Eigen::Vector3d cam((u - left.cx) * z / left.fx, (v - left.cy) * z / left.fy, z);
      const Eigen::Vector3d truth = left.world_T_camera * cam - robot_origin;
      const double e = (Eigen::Vector3d(p[0], p[1], p[2]) - truth).norm();
      errors_m.push_back(e);
      errors_px.push_back(e * fb / (double(z) * z));
    }
  REQUIRE(truth_pixels > 40000);
  const double valid = double(errors_px.size()) / truth_pixels;
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double median_px = median(errors_px), median_m = median(errors_m);
  MESSAGE("approach scene at 320x240, t = 8 s: " << valid * 100 << " % of the truth pixels have "
          "a point; median error " << median_m << " m, " << median_px << " px of disparity");
  CHECK(valid > 0.6);
  CHECK(median_px < 0.5);
}
