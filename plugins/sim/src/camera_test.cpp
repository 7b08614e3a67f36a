// Pinhole rendering and the depth noise model against hand-computed geometry: the depth of a
// wall at a known distance, the floor seen at the angle the pinhole formula gives, a point
// projected where u = fx·X/Z + cx puts it, occlusion in the owner buffer, seeds, range limits
// and the rate of depth holes.
#include "render_test_support.hpp"

#include <doctest/doctest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace saccade::sim;
using namespace saccade::sim::test;

namespace {

// A wall facing the camera (at the origin, 1.2 m high, looking +x) with its face at x = d.
Scene wall_scene(double d, const Material& m = flat(0.5, 0.5, 0.5)) {
  Scene scene = empty_scene();
  scene.solids.push_back(box("wall", Vec3(d + 0.05, 0, 0), Vec3(0.1, 40, 5), m));
  return scene;
}

const Iso3 kEye = camera_pose(Vec3(0, 0, 1.2), 0.0);

}  // namespace

TEST_CASE("camera: depth of a wall at a known distance, and the floor and ceiling before it") {
  for (double d : {0.8, 2.0, 4.5}) {
    CAPTURE(d);
    Scene scene = wall_scene(d);
    scene.rooms.push_back(room(Vec2(-1, -20), Vec2(d, 20), flat(0.3, 0.3, 0.3)));
    const World world = world_at(scene, 0.0);
    const PinholeCamera cam = camera_at(80, 60, 58.0, kEye);
    CameraImages img;
    render_camera(world, cam, CameraNoise{}, 1, img);
    // The floor is hit where the ray (x, y, 1) reaches 1.2 m below the eye: z = 1.2 / y; the
    // ceiling (2.6 m) where it rises 1.4 m.
    int wall_pixels = 0, floor_pixels = 0, ceiling_pixels = 0;
    for (int v = 0; v < cam.height; ++v)
      for (int u = 0; u < cam.width; ++u) {
        const double slope = (v - cam.cy) / cam.fy;
        const double floor_z = slope > 0 ? 1.2 / slope : INFINITY;
        const double ceiling_z = slope < 0 ? (2.6 - 1.2) / -slope : INFINITY;
        CAPTURE(v);
        const float z = img.depth.at<float>(v, u);
        if (ceiling_z < d) {
          CHECK(z == doctest::Approx(ceiling_z).epsilon(1e-5));
          CHECK(uint32_t(img.owner.at<int32_t>(v, u)) == code(Owner::Kind::room, 0));
          ++ceiling_pixels;
        } else if (floor_z < d) {
          CHECK(z == doctest::Approx(floor_z).epsilon(1e-5));
          CHECK(uint32_t(img.owner.at<int32_t>(v, u)) == code(Owner::Kind::room, 0));
          ++floor_pixels;
        } else {
          CHECK(z == doctest::Approx(d).epsilon(1e-5));
          CHECK(uint32_t(img.owner.at<int32_t>(v, u)) == code(Owner::Kind::solid, 0));
          ++wall_pixels;
        }
      }
    CHECK(wall_pixels > 0);
    if (d > 2.0) CHECK(floor_pixels > 0);
    if (d > 4.0) CHECK(ceiling_pixels > 0);
  }
}

TEST_CASE("camera: depth noise has mean d and sigma k·d² in millimetres") {
  const double d = 2.0;
  const Scene scene = wall_scene(d);
  const World world = world_at(scene, 0.0);
  const PinholeCamera cam = camera_at(160, 120, 58.0, kEye);
  CameraImages img;
  render_camera(world, cam, CameraNoise{}, 1, img);
  DepthNoise noise;
  noise.hole_rate = 0.0;
  noise.edge_dropout = 0.0;
  cv::Mat mm;
  depth_to_mm(img.depth, noise, 7, mm);
  cv::Mat values;
  mm.convertTo(values, CV_64F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(values, mean, stddev);
  const double sigma = noise.k * d * d * 1000.0;  // 5.6 mm
  const double n = double(values.total());
  CHECK(cv::countNonZero(mm) == int(n));
  CHECK(std::abs(mean[0] - d * 1000.0) < 3.0 * sigma / std::sqrt(n));
  CHECK(stddev[0] == doctest::Approx(sigma).epsilon(0.04));

  // Without noise: exactly the distance in mm.
  DepthNoise off;
  off.enabled = false;
  depth_to_mm(img.depth, off, 7, mm);
  double lo, hi;
  cv::minMaxLoc(mm, &lo, &hi);
  CHECK(lo == 2000.0);
  CHECK(hi == 2000.0);
}

TEST_CASE("camera: a small plate projects where the pinhole formula says") {
  // Camera at (0, 0, 1.2) looking +x: optical X = -y, Y = -(z - 1.2), Z = x.
  const Vec3 points[] = {Vec3(3.0, 0.4, 1.5), Vec3(2.0, -0.5, 0.8), Vec3(4.0, 0.0, 1.2)};
  for (const Vec3& p : points) {
    CAPTURE(p.transpose());
    Scene scene = empty_scene();
    // A thin square plate facing the camera, so only its front face is seen.
    const double side = 0.06, thickness = 0.002;
    scene.solids.push_back(box("plate", p - Vec3(0, 0, side / 2), Vec3(thickness, side, side),
                               flat(0.9, 0.1, 0.1)));
    const PinholeCamera cam = camera_at(320, 240, 58.0, kEye);
    CameraImages img;
    render_camera(world_at(scene, 0.0), cam, CameraNoise{}, 1, img);
    const cv::Mat mask = img.owner == int(code(Owner::Kind::solid, 0));
    const cv::Moments m = cv::moments(mask, true);
    REQUIRE(m.m00 > 4);
    const double X = -p.y(), Y = -(p.z() - 1.2), Z = p.x();
    // The visible face is the near one; its centre projects at:
    const double Zf = Z - thickness / 2;
    CHECK(std::abs(m.m10 / m.m00 - (cam.fx * X / Zf + cam.cx)) < 0.6);
    CHECK(std::abs(m.m01 / m.m00 - (cam.fy * Y / Zf + cam.cy)) < 0.6);
    // Pixel count ≈ the face's projected area (f·side/Z)².
    const double expected_area = std::pow(cam.fx * side / Zf, 2);
    CHECK(m.m00 == doctest::Approx(expected_area).epsilon(0.25));
  }
}

TEST_CASE("camera: a near box hides a far one in the owner and depth buffers") {
  Scene scene = empty_scene();
  scene.solids.push_back(box("far", Vec3(4.0, 0, 0.2), Vec3(0.2, 2.0, 2.0), flat(0.2, 0.8, 0.2)));
  scene.solids.push_back(box("near", Vec3(2.0, 0, 0.9), Vec3(0.2, 0.4, 0.6), flat(0.8, 0.2, 0.2)));
  const PinholeCamera cam = camera_at(160, 120, 58.0, kEye);
  CameraImages img;
  render_camera(world_at(scene, 0.0), cam, CameraNoise{}, 1, img);
  const int cu = 80, cv_ = 60;  // the optical axis hits the near box
  CHECK(uint32_t(img.owner.at<int32_t>(cv_, cu)) == code(Owner::Kind::solid, 1));
  CHECK(img.depth.at<float>(cv_, cu) == doctest::Approx(1.9).epsilon(1e-5));
  // Beside the near box (0.4 m wide → ±0.2 m; at 0.5 m off axis) the far one is seen.
  const int side_u = int(std::lround(cam.cx + cam.fx * 0.5 / 3.9));
  CHECK(uint32_t(img.owner.at<int32_t>(cv_, side_u)) == code(Owner::Kind::solid, 0));
  CHECK(img.depth.at<float>(cv_, side_u) == doctest::Approx(3.9).epsilon(1e-5));
  // Nothing above the far box: no owner, no depth, black.
  CHECK(img.owner.at<int32_t>(0, cu) == 0);
  CHECK(img.depth.at<float>(0, cu) == 0.0f);
  // The far box is never drawn over the near one.
  const cv::Mat near_mask = img.owner == int(code(Owner::Kind::solid, 1));
  cv::Mat near_depth;
  img.depth.copyTo(near_depth, near_mask);
  double lo, hi;
  cv::minMaxLoc(near_depth, &lo, &hi, nullptr, nullptr, near_mask);
  CHECK(hi < 2.2);
}

TEST_CASE("camera: same seed gives identical images, another seed other noise") {
  const Scene scene = wall_scene(2.0, noisy(0.6, 0.5, 0.4, 0.05));
  const World world = world_at(scene, 0.0);
  const PinholeCamera cam = camera_at(64, 48, 58.0, kEye);
  CameraImages a, b, c;
  render_camera(world, cam, CameraNoise{}, 11, a);
  render_camera(world, cam, CameraNoise{}, 11, b);
  render_camera(world, cam, CameraNoise{}, 12, c);
  CHECK(cv::norm(a.color, b.color, cv::NORM_INF) == 0);
  CHECK(cv::norm(a.color, c.color, cv::NORM_INF) > 0);
  // The noise has the requested sigma: difference of two seeds has sigma·√2.
  cv::Mat diff;
  cv::subtract(a.color, c.color, diff, cv::noArray(), CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  CHECK(stddev[0] == doctest::Approx(2.0 * std::sqrt(2.0)).epsilon(0.1));
  cv::Mat mm_a, mm_b, mm_c;
  depth_to_mm(a.depth, DepthNoise{}, 5, mm_a);
  depth_to_mm(a.depth, DepthNoise{}, 5, mm_b);
  depth_to_mm(a.depth, DepthNoise{}, 6, mm_c);
  CHECK(cv::norm(mm_a, mm_b, cv::NORM_INF) == 0);
  CHECK(cv::norm(mm_a, mm_c, cv::NORM_INF) > 0);
}

TEST_CASE("camera: depth outside [min_range, max_range] is 0 mm") {
  const PinholeCamera cam = camera_at(32, 24, 58.0, kEye);
  for (double d : {0.3, 7.0}) {
    CAPTURE(d);
    CameraImages img;
    const Scene scene = wall_scene(d);
    render_camera(world_at(scene, 0.0), cam, CameraNoise{}, 1, img);
    CHECK(img.depth.at<float>(12, 16) == doctest::Approx(d).epsilon(1e-5));
    cv::Mat mm;
    depth_to_mm(img.depth, DepthNoise{}, 1, mm);
    CHECK(cv::countNonZero(mm) == 0);
  }
}

TEST_CASE("camera: depth holes appear at about hole_rate, dropouts at depth edges") {
  const Scene wall = wall_scene(2.0);
  const World world = world_at(wall, 0.0);
  const PinholeCamera cam = camera_at(320, 240, 58.0, kEye);
  CameraImages img;
  render_camera(world, cam, CameraNoise{}, 1, img);
  DepthNoise noise;
  noise.edge_dropout = 0.0;
  noise.hole_rate = 0.002;
  noise.hole_radius = 0;  // single pixels: the hole count is the seed count
  cv::Mat mm;
  depth_to_mm(img.depth, noise, 3, mm);
  const double n = double(mm.total());
  const double holes = n - cv::countNonZero(mm);
  // Binomial(n, p): within 4 standard deviations.
  CHECK(std::abs(holes - n * noise.hole_rate) < 4.0 * std::sqrt(n * noise.hole_rate));

  // Radius 2: disks of 13 pixels; zero fraction 1 - (1-p)^13 (less a little at the borders).
  noise.hole_radius = 2;
  depth_to_mm(img.depth, noise, 3, mm);
  const double fraction = 1.0 - cv::countNonZero(mm) / n;
  CHECK(fraction == doctest::Approx(1.0 - std::pow(1.0 - noise.hole_rate, 13)).epsilon(0.3));
  cv::Mat labels;
  const int blobs = cv::connectedComponents(mm == 0, labels, 8) - 1;
  CHECK(blobs > 0.7 * n * noise.hole_rate);

  // Edge dropouts: a box in front of the wall; about half of its outline is lost.
  Scene scene = wall_scene(3.0);
  scene.solids.push_back(box("box", Vec3(1.5, 0, 0.9), Vec3(0.2, 0.5, 0.6), flat(0.8, 0.2, 0.2)));
  render_camera(world_at(scene, 0.0), cam, CameraNoise{}, 1, img);
  DepthNoise edges;
  edges.hole_rate = 0.0;
  edges.edge_dropout = 0.5;
  depth_to_mm(img.depth, edges, 3, mm);
  int edge_pixels = 0, dropped = 0, inner_dropped = 0;
  for (int v = 1; v + 1 < cam.height; ++v)
    for (int u = 1; u + 1 < cam.width; ++u) {
      const float d = img.depth.at<float>(v, u);
      if (d == 0.f) continue;  // nothing there (below the wall's bottom edge)
      bool edge = false;
      for (auto [du, dv] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}})
        edge |= img.depth.at<float>(v + dv, u + du) > 0.f &&
                std::abs(img.depth.at<float>(v + dv, u + du) - d) > 0.05f;
      const bool zero = mm.at<uint16_t>(v, u) == 0;
      if (edge) edge_pixels++, dropped += zero;
      else inner_dropped += zero;
    }
  REQUIRE(edge_pixels > 100);
  CHECK(double(dropped) / edge_pixels == doctest::Approx(0.5).epsilon(0.2));
  CHECK(inner_dropped == 0);
}
