// Helpers for the renderer's tests: scenes built in code (rooms, boxes, people) and cameras
// placed by position and yaw, so the tests do not depend on the scene file loader.
#pragma once

#include "saccade/sim/render.hpp"

#include <cmath>
#include <numbers>
#include <string>

namespace saccade::sim::test {

inline double deg(double d) { return d * std::numbers::pi / 180.0; }

inline Material flat(double r, double g, double b, double reflectance = 0.5) {
  Material m;
  m.color = Vec3(r, g, b);
  m.reflectance = reflectance;
  return m;
}

inline Material noisy(double r, double g, double b, double scale, double contrast = 0.8) {
  Material m = flat(r, g, b);
  m.texture.kind = TextureKind::noise;
  m.texture.color2 = Vec3(0.05, 0.05, 0.05);
  m.texture.scale = scale;
  m.texture.contrast = contrast;
  return m;
}

// A box whose bottom-face centre is `center`.
inline Solid box(const std::string& id, const Vec3& center, const Vec3& size, const Material& m,
                 double yaw = 0.0) {
  Solid s;
  s.id = id;
  s.label = id;
  s.center = center;
  s.size = size;
  s.yaw = yaw;
  s.material = m;
  return s;
}

// A scene with the robot at the origin facing +x and nothing else.
inline Scene empty_scene() {
  Scene scene;
  scene.name = "test";
  scene.robot.path = {RobotKey{}};
  scene.illumination = {};
  return scene;
}

inline Room room(const Vec2& min, const Vec2& max, const Material& floor, double height = 2.6) {
  Room r;
  r.label = "room";
  r.min = min;
  r.max = max;
  r.height = height;
  r.floor = floor;
  r.ceiling = flat(0.8, 0.8, 0.8);
  r.walls = flat(0.7, 0.7, 0.7);
  r.walls_auto = false;
  return r;
}

// Camera optical frame for a sensor at `position` looking along yaw (and pitch, + = down).
inline Iso3 camera_pose(const Vec3& position, double yaw, double pitch = 0.0) {
  Iso3 mount = Iso3::Identity();
  mount.translation() = position;
  mount.linear() = (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()))
                       .toRotationMatrix();
  return optical_from_mount(mount);
}

inline PinholeCamera camera_at(int width, int height, double hfov_deg, const Iso3& pose) {
  const double hfov = deg(hfov_deg);
  const double vfov = 2.0 * std::atan(std::tan(0.5 * hfov) * height / width);  // square pixels
  PinholeCamera c = PinholeCamera::from_fov(width, height, hfov, vfov);
  c.world_T_camera = pose;
  return c;
}

inline uint32_t code(Owner::Kind kind, int index) { return (uint32_t(kind) << 24) | uint32_t(index); }

}  // namespace saccade::sim::test
