// Ground truth of rendered frames (truth.hpp): per person the visible body box and the head box,
// the visible fraction (pixels of the owner buffer / pixels of an unoccluded re-cast of that
// person alone), the head-pose class, positions in the optical and world frames; per solid its
// box and visibility; the room of the sensor. Laser truth does the same in range-image pixels.
//
// Boxes are x, y, w, h in pixel-edge coordinates (pixel (i, j) covers [i, i+1) × [j, j+1), so a
// point projected at OpenCV coordinate u lies at u + 0.5), clipped to the image. The outline
// of a selection is the exact bound of its primitives: ellipsoids and the discs closing
// cylinders by their image conics (dual quadrics), boxes by their corners; an object reaching
// behind the camera falls back to the bounds of its unoccluded silhouette. A camera person box
// is modal, what an annotator draws around what can be seen: the bounds of the person's pixels
// in the owner buffer, each side moved out to the outline where it lies within a pixel of it
// (that side is not hidden, so it keeps the outline's sub-pixel position). Head and solid
// boxes are the outlines (amodal).
#include "saccade/sim/truth.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace saccade::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNear = 0.01;  // metres: closer than this to the camera plane = "behind"
constexpr double kMaxRecastRays = 60000;  // per object; larger rectangles are subsampled

using Mat4 = Eigen::Matrix4d;

struct Bounds {
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  bool empty() const { return !(x1 > x0 && y1 > y0); }
  void add(double x, double y) {
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  }
  void add(const Bounds& b) {
    if (b.x1 < b.x0) return;
    add(b.x0, b.y0);
    add(b.x1, b.y1);
  }
  Bounds clipped(int w, int h) const {
    Bounds b{std::max(x0, 0.0), std::max(y0, 0.0), std::min(x1, double(w)), std::min(y1, double(h))};
    return b;
  }
};

// Bounds of the image of a (possibly flat) ellipsoid given as a dual quadric in the camera frame,
// or nothing when it reaches behind the plane z = kNear.
std::optional<Bounds> conic_bounds(const Mat4& dual_quadric, const PinholeCamera& cam) {
  const Eigen::Vector4d near_plane(0, 0, 1, -kNear);
  // A plane misses the quadric when pi^T Q* pi < 0 (for the dual of diag(a², b², c², -1)).
  if (near_plane.dot(dual_quadric * near_plane) >= 0) return std::nullopt;
  Eigen::Matrix<double, 3, 4> P;
  P << cam.fx, 0, cam.cx, 0, 0, cam.fy, cam.cy, 0, 0, 0, 1, 0;
  const Mat3 C = P * dual_quadric * P.transpose();
  if (!(C(2, 2) < 0)) return std::nullopt;  // centre behind the camera
  // A vertical line u = s, l = (1, 0, -s), touches the conic when l^T C* l = 0.
  auto roots = [&](int i, double& lo, double& hi) {
    const double a = C(2, 2), b = -2 * C(i, 2), c = C(i, i);
    const double disc = std::max(0.0, b * b - 4 * a * c);
    const double r1 = (-b + std::sqrt(disc)) / (2 * a), r2 = (-b - std::sqrt(disc)) / (2 * a);
    lo = std::min(r1, r2);
    hi = std::max(r1, r2);
  };
  Bounds b;
  roots(0, b.x0, b.x1);
  roots(1, b.y0, b.y1);
  b.x0 += 0.5, b.x1 += 0.5, b.y0 += 0.5, b.y1 += 0.5;
  return b;
}

Mat4 dual_ellipsoid(const Iso3& camera_T_local, const Vec3& radii) {
  const Mat4 M = camera_T_local.matrix();
  const Eigen::Vector4d d(radii.x() * radii.x(), radii.y() * radii.y(), radii.z() * radii.z(), -1);
  return M * d.asDiagonal() * M.transpose();
}

// Image bounds of one primitive, or nothing when it reaches behind the camera.
std::optional<Bounds> primitive_bounds(const Primitive& p, const PinholeCamera& cam) {
  const Iso3 camera_T_local = cam.world_T_camera.inverse() * p.world_T_local;
  switch (p.shape) {
    case Primitive::Shape::ellipsoid:
    case Primitive::Shape::face_head:
      return conic_bounds(dual_ellipsoid(camera_T_local, p.half), cam);
    case Primitive::Shape::cylinder: {
      Bounds b;
      for (double z : {-p.half.z(), p.half.z()}) {
        Iso3 disc = camera_T_local;
        disc.translate(Vec3(0, 0, z));
        const auto d = conic_bounds(dual_ellipsoid(disc, Vec3(p.half.x(), p.half.y(), 0)), cam);
        if (!d) return std::nullopt;
        b.add(*d);
      }
      return b;
    }
    case Primitive::Shape::box: {
      Bounds b;
      for (int k = 0; k < 8; ++k) {
        const Vec3 corner((k & 1 ? 1 : -1) * p.half.x(), (k & 2 ? 1 : -1) * p.half.y(),
                          (k & 4 ? 1 : -1) * p.half.z());
        const Vec3 c = camera_T_local * corner;
        if (c.z() < kNear) return std::nullopt;
        b.add(cam.fx * c.x() / c.z() + cam.cx + 0.5, cam.fy * c.y() / c.z() + cam.cy + 0.5);
      }
      return b;
    }
  }
  return std::nullopt;
}

// What a truth entry is made of: primitives of the given owner kinds and index.
struct Selection {
  std::vector<Owner::Kind> kinds;
  int index;
  bool matches(const Owner& o) const {
    return o.index == index && std::find(kinds.begin(), kinds.end(), o.kind) != kinds.end();
  }
};

World only(const World& world, const Selection& s) {
  World w;
  w.scene = world.scene;
  w.t = world.t;
  w.light_gain = world.light_gain;
  for (const auto& p : world.primitives)
    if (s.matches(p.owner)) w.primitives.push_back(p);
  return w;
}

// Pixels (and their bounds) of the selection cast alone within `area` (whole image when the
// analytic bounds are unknown). Large rectangles are sampled on a coarser grid.
struct Silhouette {
  double pixels = 0;
  Bounds bounds;
};
Silhouette recast(const World& alone, const Selection& s, const PinholeCamera& cam,
                  const Bounds& area) {
  Silhouette out;
  if (alone.primitives.empty()) return out;
  const int i0 = std::max(0, int(std::ceil(area.x0 - 0.5))), i1 = std::min(cam.width - 1, int(std::floor(area.x1 - 0.5)));
  const int j0 = std::max(0, int(std::ceil(area.y0 - 0.5))), j1 = std::min(cam.height - 1, int(std::floor(area.y1 - 0.5)));
  if (i1 < i0 || j1 < j0) return out;
  const double n = double(i1 - i0 + 1) * double(j1 - j0 + 1);
  const int step = std::max(1, int(std::ceil(std::sqrt(n / kMaxRecastRays))));
  const Mat3 R = cam.world_T_camera.linear();
  const Vec3 origin = cam.world_T_camera.translation();
  Hit hit;
  for (int j = j0; j <= j1; j += step)
    for (int i = i0; i <= i1; i += step) {
      const Vec3 d = R * Vec3((i - cam.cx) / cam.fx, (j - cam.cy) / cam.fy, 1.0).normalized();
      if (cast_ray(alone, origin, d, cam.max_distance, hit) && s.matches(hit.owner)) {
        out.pixels += double(step) * step;
        out.bounds.add(i, j);
        out.bounds.add(i + step, j + step);
      }
    }
  out.bounds = out.bounds.clipped(cam.width, cam.height);
  return out;
}

// Box (analytic when possible) and visibility of a selection.
struct Seen {
  Bounds box;
  double visibility = 0;
};

// The modal box: the bounds of the visible pixels, each side replaced by the outline's (the
// analytic one, or the unoccluded silhouette's) where it is within a pixel of it.
Bounds modal_box(const Bounds& pixels, const Seen& outline) {
  if (pixels.empty() || outline.box.empty()) return pixels;
  const Bounds& o = outline.box;
  Bounds b = pixels;
  b.x0 = pixels.x0 < o.x0 + 1 ? o.x0 : pixels.x0;
  b.y0 = pixels.y0 < o.y0 + 1 ? o.y0 : pixels.y0;
  b.x1 = pixels.x1 > o.x1 - 1 ? o.x1 : pixels.x1;
  b.y1 = pixels.y1 > o.y1 - 1 ? o.y1 : pixels.y1;
  return b;
}

Seen measure(const World& world, const Selection& s, const PinholeCamera& cam, double visible) {
  Seen out;
  Bounds analytic;
  bool exact = true;
  for (const auto& p : world.primitives) {
    if (!s.matches(p.owner)) continue;
    const auto b = primitive_bounds(p, cam);
    if (!b) {
      exact = false;
      break;
    }
    analytic.add(*b);
  }
  if (visible <= 0) {  // hidden: the outline's box, when known, and no visibility
    if (exact) out.box = analytic.clipped(cam.width, cam.height);
    return out;
  }
  const World alone = only(world, s);
  const Bounds full{0, 0, double(cam.width), double(cam.height)};
  const Silhouette sil = recast(alone, s, cam, exact ? analytic.clipped(cam.width, cam.height) : full);
  out.box = exact ? analytic.clipped(cam.width, cam.height) : sil.bounds;
  out.visibility = std::clamp(sil.pixels > 0 ? visible / sil.pixels : 1.0, 0.0, 1.0);
  return out;
}

void set_box(double (&dst)[4], const Bounds& b) {
  if (b.empty()) {
    dst[0] = dst[1] = dst[2] = dst[3] = 0;
    return;
  }
  dst[0] = b.x0;
  dst[1] = b.y0;
  dst[2] = b.x1 - b.x0;
  dst[3] = b.y1 - b.y0;
}

std::string room_label(const Scene& scene, const Vec3& p) {
  const Room* r = room_at(scene, Vec2(p.x(), p.y()));
  return r ? r->label : "";
}

Vec3 solid_centre(const Solid& s) { return s.center + Vec3(0, 0, 0.5 * s.size.z()); }

nlohmann::json vec(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }
nlohmann::json box4(const double (&b)[4]) { return nlohmann::json::array({b[0], b[1], b[2], b[3]}); }

// Direction of the beam of row r, column c in the scanner frame (x forward, y left, z up): the
// scan plane of a 2D scanner nodded about its y axis by the row's tilt (see render.hpp).
Vec3 beam_direction(const LaserScanner& s, int row, int col) {
  const double tilt = s.fov_v / 2 - row * s.fov_v / std::max(1, s.slices - 1);
  const double azimuth = s.fov_h / 2 - col * s.fov_h / std::max(1, s.points - 1);
  return Vec3(std::cos(azimuth) * std::cos(tilt), std::sin(azimuth),
              std::cos(azimuth) * std::sin(tilt));
}

}  // namespace

char head_pose_class(double angle_deg) {
  const double a = std::abs(angle_deg);
  return a < kHeadPoseFrontalDeg ? 'A' : a < kHeadPoseTurnedDeg ? 'B' : 'C';
}

FrameTruth camera_truth(const World& world, const PinholeCamera& camera,
                        const CameraImages& images, const std::string& sensor) {
  const Scene& scene = *world.scene;
  FrameTruth truth;
  truth.t = world.t;
  truth.sensor = sensor;
  truth.world_T_sensor = camera.world_T_camera;
  const Vec3 eye = camera.world_T_camera.translation();
  truth.room = room_label(scene, eye);
  const Iso3 camera_T_world = camera.world_T_camera.inverse();

  // Visible pixels per owner, from the rendered owner buffer, and their bounds per person.
  std::vector<double> body(scene.people.size(), 0), head(scene.people.size(), 0),
      solid(scene.solids.size(), 0);
  std::vector<Bounds> seen_bounds(scene.people.size());
  CV_Assert(images.owner.type() == CV_32S);
  for (int y = 0; y < images.owner.rows; ++y) {
    const int32_t* row = images.owner.ptr<int32_t>(y);
    for (int x = 0; x < images.owner.cols; ++x) {
      if (!row[x]) continue;
      const auto kind = Owner::Kind(uint32_t(row[x]) >> 24);
      const size_t index = size_t(row[x] & 0xffffff);
      const bool person_body = kind == Owner::Kind::person_body && index < body.size();
      const bool person_head = kind == Owner::Kind::person_head && index < head.size();
      if (person_head) head[index] += 1;
      if (person_body || person_head) {
        body[index] += 1;
        seen_bounds[index].add(x, y);
        seen_bounds[index].add(x + 1, y + 1);
      }
      if (kind == Owner::Kind::solid && index < solid.size()) solid[index] += 1;
    }
  }

  for (size_t i = 0; i < scene.people.size(); ++i) {
    if (body[i] <= 0) continue;
    const Person& person = scene.people[i];
    const PersonState state = person_at(scene, person, world.t);
    const Selection whole{{Owner::Kind::person_body, Owner::Kind::person_head}, int(i)};
    const Selection head_only{{Owner::Kind::person_head}, int(i)};
    const Seen all = measure(world, whole, camera, body[i]);
    const Seen face = measure(world, head_only, camera, head[i]);
    if (all.visibility <= 0) continue;
    PersonTruth p;
    p.index = int(i);
    p.id = person.id;
    set_box(p.box, modal_box(seen_bounds[i], all));
    set_box(p.head_box, face.box);
    p.visibility = all.visibility;
    p.head_visibility = face.visibility;
    p.position_world = state.position;
    p.position_camera = camera_T_world * state.position;
    p.head_camera = camera_T_world * state.head_center;
    p.distance = p.head_camera.norm();
    p.azimuth = std::atan2(-p.head_camera.x(), p.head_camera.z());
    const Vec3 face_dir = state.head_rotation.col(0).normalized();
    const Vec3 to_camera = (eye - state.head_center).normalized();
    p.head_angle_deg = std::acos(std::clamp(face_dir.dot(to_camera), -1.0, 1.0)) * 180.0 / kPi;
    p.head_pose = head_pose_class(p.head_angle_deg);
    p.speaking = state.speaking;
    truth.people.push_back(std::move(p));
  }

  for (size_t j = 0; j < scene.solids.size(); ++j) {
    const Solid& s = scene.solids[j];
    if (!s.truth || solid[j] <= 0) continue;
    const Seen seen = measure(world, Selection{{Owner::Kind::solid}, int(j)}, camera, solid[j]);
    if (seen.visibility <= 0) continue;
    SolidTruth t;
    t.index = int(j);
    t.id = s.id;
    t.label = s.label;
    set_box(t.box, seen.box);
    t.visibility = seen.visibility;
    t.position_world = solid_centre(s);
    t.position_camera = camera_T_world * t.position_world;
    truth.solids.push_back(std::move(t));
  }
  return truth;
}

FrameTruth laser_truth(const Scene& scene, const std::string& mount, double t_start,
                       const LaserScanner& scanner, const LaserScan& scan) {
  FrameTruth truth;
  truth.t = t_start;
  truth.sensor = mount;
  truth.world_T_sensor = mount_pose(scene, mount, t_start);
  truth.room = room_label(scene, truth.world_T_sensor.translation());
  const Iso3 sensor_T_world = truth.world_T_sensor.inverse();

  // Visible readings and their bounds per owner.
  struct Count {
    double n = 0;
    Bounds b;
  };
  std::vector<Count> people(scene.people.size()), solids(scene.solids.size());
  for (int r = 0; r < scan.owner.rows; ++r) {
    const int32_t* row = scan.owner.ptr<int32_t>(r);
    for (int c = 0; c < scan.owner.cols; ++c) {
      if (!row[c]) continue;
      const auto kind = Owner::Kind(uint32_t(row[c]) >> 24);
      const size_t index = size_t(row[c] & 0xffffff);
      Count* k = nullptr;
      if ((kind == Owner::Kind::person_body || kind == Owner::Kind::person_head) &&
          index < people.size())
        k = &people[index];
      if (kind == Owner::Kind::solid && index < solids.size()) k = &solids[index];
      if (!k) continue;
      k->n += 1;
      k->b.add(c, r);
      k->b.add(c + 1, r + 1);
    }
  }

  // Unoccluded readings of one selection: its primitives alone, cast along every beam of a
  // window around its visible bounds, each slice at its own time (the scanner moves with the
  // robot during a scan). Worlds are rebuilt once per block of slices.
  const int blocks = std::min(scanner.slices, 16);
  std::vector<World> worlds;
  auto slice_time = [&](int r) { return t_start + r * scanner.scan_time / scanner.slices; };
  auto world_of_block = [&](int block) -> const World& {
    if (worlds.empty()) {
      for (int k = 0; k < blocks; ++k) {
        const int mid = (2 * k + 1) * scanner.slices / (2 * blocks);
        worlds.push_back(world_at(scene, slice_time(mid)));
      }
    }
    return worlds[size_t(block)];
  };
  auto unoccluded = [&](const Selection& s, const Bounds& seen) {
    const double w = seen.x1 - seen.x0, h = seen.y1 - seen.y0;
    const int c0 = std::max(0, int(seen.x0 - w)), c1 = std::min(scanner.points, int(seen.x1 + w));
    const int r0 = std::max(0, int(seen.y0 - h)), r1 = std::min(scanner.slices, int(seen.y1 + h));
    double n = 0;
    Hit hit;
    int last_block = -1;
    World alone;
    for (int r = r0; r < r1; ++r) {
      const int block = std::min(blocks - 1, r * blocks / scanner.slices);
      if (block != last_block) {
        alone = only(world_of_block(block), s);
        last_block = block;
      }
      const Iso3 pose = mount_pose(scene, mount, slice_time(r));
      for (int c = c0; c < c1; ++c) {
        const Vec3 d = pose.linear() * beam_direction(scanner, r, c);
        if (cast_ray(alone, pose.translation(), d, scanner.max_range, hit) && s.matches(hit.owner))
          n += 1;
      }
    }
    return n;
  };

  for (size_t i = 0; i < scene.people.size(); ++i) {
    if (people[i].n <= 0) continue;
    const Person& person = scene.people[i];
    const PersonState state = person_at(scene, person, t_start);
    const double all = unoccluded({{Owner::Kind::person_body, Owner::Kind::person_head}, int(i)},
                                  people[i].b);
    PersonTruth p;
    p.index = int(i);
    p.id = person.id;
    set_box(p.box, people[i].b);
    p.visibility = std::clamp(all > 0 ? people[i].n / all : 1.0, 0.0, 1.0);
    p.head_visibility = 0;
    p.position_world = state.position;
    p.position_camera = sensor_T_world * state.position;
    p.head_camera = sensor_T_world * state.head_center;
    p.distance = p.head_camera.norm();
    p.azimuth = std::atan2(p.head_camera.y(), p.head_camera.x());
    const Vec3 face_dir = state.head_rotation.col(0).normalized();
    const Vec3 to_sensor = (truth.world_T_sensor.translation() - state.head_center).normalized();
    p.head_angle_deg = std::acos(std::clamp(face_dir.dot(to_sensor), -1.0, 1.0)) * 180.0 / kPi;
    p.head_pose = head_pose_class(p.head_angle_deg);
    p.speaking = state.speaking;
    truth.people.push_back(std::move(p));
  }
  for (size_t j = 0; j < scene.solids.size(); ++j) {
    const Solid& s = scene.solids[j];
    if (!s.truth || solids[j].n <= 0) continue;
    const double all = unoccluded({{Owner::Kind::solid}, int(j)}, solids[j].b);
    SolidTruth t;
    t.index = int(j);
    t.id = s.id;
    t.label = s.label;
    set_box(t.box, solids[j].b);
    t.visibility = std::clamp(all > 0 ? solids[j].n / all : 1.0, 0.0, 1.0);
    t.position_world = solid_centre(s);
    t.position_camera = sensor_T_world * t.position_world;
    truth.solids.push_back(std::move(t));
  }
  return truth;
}

nlohmann::json to_json(const FrameTruth& truth) {
  using nlohmann::json;
  json j;
  j["t"] = truth.t;
  j["sensor"] = truth.sensor;
  j["room"] = truth.room;
  const Eigen::Quaterniond q(truth.world_T_sensor.linear());
  j["sensor_pose"] = {{"position", vec(truth.world_T_sensor.translation())},
                      {"quaternion", json::array({q.w(), q.x(), q.y(), q.z()})}};
  j["people"] = json::array();
  for (const auto& p : truth.people)
    j["people"].push_back({{"index", p.index},
                           {"id", p.id},
                           {"box", box4(p.box)},
                           {"head_box", box4(p.head_box)},
                           {"visibility", p.visibility},
                           {"head_visibility", p.head_visibility},
                           {"position_camera", vec(p.position_camera)},
                           {"head_camera", vec(p.head_camera)},
                           {"position_world", vec(p.position_world)},
                           {"distance", p.distance},
                           {"azimuth", p.azimuth},
                           {"head_angle_deg", p.head_angle_deg},
                           {"head_pose", std::string(1, p.head_pose)},
                           {"speaking", p.speaking}});
  j["solids"] = json::array();
  for (const auto& s : truth.solids)
    j["solids"].push_back({{"index", s.index},
                           {"id", s.id},
                           {"label", s.label},
                           {"box", box4(s.box)},
                           {"visibility", s.visibility},
                           {"position_camera", vec(s.position_camera)},
                           {"position_world", vec(s.position_world)}});
  j["sounds"] = json::array();
  for (const auto& a : truth.sounds)
    j["sounds"].push_back(
        {{"id", a.id}, {"azimuth", a.azimuth}, {"distance", a.distance}, {"itd", a.itd}});
  return j;
}

}  // namespace saccade::sim
