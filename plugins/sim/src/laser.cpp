// The simulated 3D laser scanner: a 2D scanner on a nodding mount, one slice per time step.
// Each slice is cast from the mount pose at its own time (the robot and people may move during
// the scan); range gets Gaussian noise, reflectance is the material's near-infrared reflectance
// times a mild incidence factor (0.8 + 0.2·cos incidence: diffuse surfaces return a little less
// at grazing angles), clipped to 1 so retroreflectors saturate. Points are given in the scanner
// frame at the scan start, organized slices × points like the device's output.
#include "render_detail.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace saccade::sim {

void scan_laser(const Scene& scene, const std::string& mount, double t_start,
                const LaserScanner& scanner, uint64_t noise_seed, LaserScan& out) {
  auto bad = [](const std::string& what) {
    throw std::invalid_argument("laser scanner: " + what);
  };
  if (scanner.points < 2) bad("points = " + std::to_string(scanner.points) + " (at least 2)");
  if (scanner.slices < 1) bad("slices = " + std::to_string(scanner.slices) + " (at least 1)");
  if (!(scanner.fov_h > 0 && scanner.fov_h <= 2 * M_PI))
    bad("fov_h = " + std::to_string(scanner.fov_h) + " rad (in (0, 2 pi])");
  if (!(scanner.fov_v >= 0 && scanner.fov_v < M_PI))
    bad("fov_v = " + std::to_string(scanner.fov_v) + " rad (in [0, pi))");
  if (!(scanner.max_range > 0)) bad("max_range = " + std::to_string(scanner.max_range) + " (> 0)");
  if (!(scanner.scan_time >= 0)) bad("scan_time = " + std::to_string(scanner.scan_time) + " (>= 0)");

  const int rows = scanner.slices, cols = scanner.points;
  out.range.create(rows, cols, CV_32F);
  out.reflectance.create(rows, cols, CV_32F);
  out.owner.create(rows, cols, CV_32S);
  out.points.create(rows, cols, CV_32FC3);

  const Iso3 start_T_world = mount_pose(scene, mount, t_start).inverse();
  std::vector<double> cos_az(cols), sin_az(cols);
  for (int c = 0; c < cols; ++c) {
    const double az = 0.5 * scanner.fov_h - c * scanner.fov_h / (cols - 1);
    cos_az[c] = std::cos(az);
    sin_az[c] = std::sin(az);
  }
  // Only people move: without them one world serves every slice.
  const bool moving = !scene.people.empty();
  World world = world_at(scene, t_start);
  Random random(noise_seed);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int r = 0; r < rows; ++r) {
    const double t = t_start + r * scanner.scan_time / rows;
    if (moving && r > 0) world = world_at(scene, t);
    const Iso3 world_T_mount = mount_pose(scene, mount, t);
    const Vec3 origin = world_T_mount.translation();
    const Mat3& rotation = world_T_mount.linear();
    const double tilt = rows > 1 ? 0.5 * scanner.fov_v - r * scanner.fov_v / (rows - 1) : 0.0;
    const double ct = std::cos(tilt), st = std::sin(tilt);
    float* range = out.range.ptr<float>(r);
    float* reflectance = out.reflectance.ptr<float>(r);
    int32_t* owner = out.owner.ptr<int32_t>(r);
    cv::Vec3f* points = out.points.ptr<cv::Vec3f>(r);
    for (int c = 0; c < cols; ++c) {
      const Vec3 direction = rotation * Vec3(cos_az[c] * ct, sin_az[c], cos_az[c] * st);
      Hit hit;
      double measured = 0.0;
      if (cast_ray(world, origin, direction, scanner.max_range, hit)) {
        measured = hit.distance;
        if (scanner.noise && scanner.range_sigma > 0) measured += random.normal(0.0, scanner.range_sigma);
        if (!(measured > 0.0 && measured <= scanner.max_range)) measured = 0.0;
      }
      if (measured == 0.0) {
        range[c] = reflectance[c] = 0.f;
        owner[c] = 0;
        points[c] = cv::Vec3f(nan, nan, nan);
        continue;
      }
      const double cosine = std::abs(hit.normal.dot(direction));
      const double material = hit.material ? hit.material->reflectance : 0.0;
      range[c] = float(measured);
      reflectance[c] = float(std::clamp(material * (0.8 + 0.2 * cosine), 0.0, 1.0));
      owner[c] = int32_t(detail::owner_code(hit.owner));
      const Vec3 p = start_T_world * (origin + measured * direction);
      points[c] = cv::Vec3f(float(p.x()), float(p.y()), float(p.z()));
    }
  }
}

}  // namespace saccade::sim
