// The tilting laser scanner against hand-computed geometry: the range to a plane wall at each
// (tilt, azimuth) is d / (cos az · cos tilt), within the range noise; organized output sizes;
// a retroreflective sign returns more than a dark wall; points are range × the ray direction
// of their row and column.
#include "render_test_support.hpp"

#include <doctest/doctest.h>

#include <cmath>

using namespace saccade::sim;
using namespace saccade::sim::test;

namespace {

constexpr double kMountHeight = 0.5;

// A large dark wall whose face is the plane x = d, seen by a scanner at the origin (0.5 m up).
Scene laser_scene(double d) {
  Scene scene = empty_scene();
  scene.solids.push_back(box("wall", Vec3(d + 0.05, 0, -20), Vec3(0.1, 60, 40), flat(0.2, 0.2, 0.2, 0.1)));
  Mount m;
  m.position = Vec3(0, 0, kMountHeight);
  scene.robot.mounts["sick3d"] = m;
  return scene;
}

double tilt_of(const LaserScanner& s, int r) { return s.fov_v / 2 - r * s.fov_v / (s.slices - 1); }
double azimuth_of(const LaserScanner& s, int c) { return s.fov_h / 2 - c * s.fov_h / (s.points - 1); }

}  // namespace

TEST_CASE("laser: range to a known wall at every row and column within the noise") {
  const double d = 4.0;
  const Scene scene = laser_scene(d);
  LaserScanner scanner;  // 181 x 210, sigma 1 cm
  LaserScan scan;
  scan_laser(scene, "sick3d", 0.0, scanner, 9, scan);
  int hits = 0, within = 0;
  double sum = 0, sum2 = 0;
  for (int r = 0; r < scanner.slices; ++r)
    for (int c = 0; c < scanner.points; ++c) {
      const double az = azimuth_of(scanner, c), tilt = tilt_of(scanner, r);
      const double along = std::cos(az) * std::cos(tilt);  // ray's x component
      const double expected = along > 1e-9 ? d / along : INFINITY;
      const float range = scan.range.at<float>(r, c);
      if (expected > scanner.max_range - 0.1) {
        if (expected > scanner.max_range + 0.1) CHECK(range == 0.f);
        continue;
      }
      CAPTURE(r);
      CAPTURE(c);
      REQUIRE(range > 0.f);
      CHECK(uint32_t(scan.owner.at<int32_t>(r, c)) == code(Owner::Kind::solid, 0));
      const double error = range - expected;
      ++hits;
      within += std::abs(error) < 4 * scanner.range_sigma;
      sum += error, sum2 += error * error;
    }
  REQUIRE(hits > 20000);
  CHECK(within >= hits - hits / 1000);  // 4 sigma: 6e-5 of a normal falls outside
  const double mean = sum / hits, sigma = std::sqrt(sum2 / hits - mean * mean);
  CHECK(std::abs(mean) < 4 * scanner.range_sigma / std::sqrt(double(hits)));
  CHECK(sigma == doctest::Approx(scanner.range_sigma).epsilon(0.05));
  // Straight ahead (the middle column, the row nearest to level): about d.
  CHECK(std::abs(scan.range.at<float>(104, 90) - d / std::cos(tilt_of(scanner, 104))) <
        4 * scanner.range_sigma);
}

TEST_CASE("laser: organized output sizes and types") {
  Scene scene = laser_scene(2.0);
  for (auto [points, slices] : {std::pair{181, 210}, std::pair{361, 420}, std::pair{721, 420}}) {
    CAPTURE(points);
    LaserScanner scanner;
    scanner.points = points;
    scanner.slices = slices;
    LaserScan scan;
    scan_laser(scene, "sick3d", 0.0, scanner, 1, scan);
    for (const cv::Mat* m : {&scan.range, &scan.reflectance, &scan.owner, &scan.points}) {
      CHECK(m->rows == slices);
      CHECK(m->cols == points);
    }
    CHECK(scan.range.type() == CV_32F);
    CHECK(scan.reflectance.type() == CV_32F);
    CHECK(scan.owner.type() == CV_32S);
    CHECK(scan.points.type() == CV_32FC3);
  }
  LaserScanner bad;
  bad.points = 1;
  LaserScan scan;
  CHECK_THROWS_WITH_AS(scan_laser(scene, "sick3d", 0.0, bad, 1, scan),
                       doctest::Contains("points = 1"), std::invalid_argument);
}

TEST_CASE("laser: a retroreflective sign returns more than the dark wall around it") {
  Scene scene = laser_scene(3.0);
  // A 0.4 m sign on the wall, straight ahead at the scanner's height, reflectance 2 (retro).
  scene.solids.push_back(box("sign", Vec3(2.99, 0, kMountHeight - 0.2), Vec3(0.02, 0.4, 0.4),
                             flat(0.9, 0.9, 0.9, 2.0)));
  LaserScanner scanner;
  scanner.noise = false;
  LaserScan scan;
  scan_laser(scene, "sick3d", 0.0, scanner, 1, scan);
  double sign_min = 2, wall_max = -1;
  int sign_points = 0;
  for (int r = 0; r < scanner.slices; ++r)
    for (int c = 0; c < scanner.points; ++c) {
      const uint32_t owner = uint32_t(scan.owner.at<int32_t>(r, c));
      const double reflectance = scan.reflectance.at<float>(r, c);
      if (owner == code(Owner::Kind::solid, 1)) sign_min = std::min(sign_min, reflectance), ++sign_points;
      if (owner == code(Owner::Kind::solid, 0)) wall_max = std::max(wall_max, reflectance);
    }
  REQUIRE(sign_points > 10);
  CHECK(sign_min == doctest::Approx(1.0));  // clipped
  CHECK(wall_max <= 0.1 + 1e-6);           // 0.1 × (0.8 + 0.2 cos) ≤ 0.1
  CHECK(sign_min > wall_max);
  // Head-on, the wall returns its full reflectance; at 60° incidence 0.1 × (0.8 + 0.1).
  LaserScanner wide;
  wide.noise = false;
  wide.points = 3;  // azimuths +90°, 0, -90°
  wide.slices = 3;  // tilts +60°, 0, -60°
  scan_laser(laser_scene(3.0), "sick3d", 0.0, wide, 1, scan);
  CHECK(scan.reflectance.at<float>(1, 1) == doctest::Approx(0.1).epsilon(1e-5));
  CHECK(scan.reflectance.at<float>(0, 1) == doctest::Approx(0.09).epsilon(1e-5));
}

TEST_CASE("laser: points are range times the ray of their row and column") {
  const Scene scene = laser_scene(3.0);
  LaserScanner scanner;
  scanner.points = 91;
  scanner.slices = 50;
  LaserScan scan;
  scan_laser(scene, "sick3d", 0.0, scanner, 4, scan);
  int valid = 0;
  for (int r = 0; r < scanner.slices; ++r)
    for (int c = 0; c < scanner.points; ++c) {
      const float range = scan.range.at<float>(r, c);
      const cv::Vec3f p = scan.points.at<cv::Vec3f>(r, c);
      if (range == 0.f) {
        CHECK(std::isnan(p[0]));
        continue;
      }
      ++valid;
      const double az = azimuth_of(scanner, c), tilt = tilt_of(scanner, r);
      const double x = range * std::cos(az) * std::cos(tilt), y = range * std::sin(az),
                   z = range * std::cos(az) * std::sin(tilt);
      CHECK(std::abs(p[0] - x) < 1e-4);
      CHECK(std::abs(p[1] - y) < 1e-4);
      CHECK(std::abs(p[2] - z) < 1e-4);
      // The points are on the wall plane x = 3 up to the range noise.
      CHECK(std::abs(p[0] - 3.0) < 4 * scanner.range_sigma);
    }
  CHECK(valid > 1000);
}
