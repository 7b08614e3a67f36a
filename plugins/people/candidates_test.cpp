// saccade.people.candidates on hand-built scenes: axis-aligned boxes seen by a level 320x240
// camera 1.2 m up (one point per pixel ray, the nearest box hit, as a stereo camera would give
// them), through saccade.people.plan_view. A person (0.5 x 0.3 m body, a 0.2 m head, 1.75 m
// tall) gives one candidate at its cell and height; two people 1 m apart give two; a table
// gives none, nor a 1 m wide cabinet (its top fails the head test); a plain 0.5 x 0.3 x 1.75 m
// box passes.
#include <saccade/test/harness.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

using namespace saccade::test;

namespace {

constexpr float kF = 246.4f, kCx = 159.5f, kCy = 119.5f, kHeight = 1.2f;

struct Box {
  cv::Vec3d min, max;
};

// A person standing at (x, y): a body of `width` (along y) x `depth` (along x) up to 1.5 m,
// and a 0.2 x 0.2 m head from 1.5 m to `top`.
std::vector<Box> person(double x, double y, double top = 1.75, double width = 0.5,
                        double depth = 0.3) {
  return {{{x - depth / 2, y - width / 2, 0.0}, {x + depth / 2, y + width / 2, 1.5}},
          {{x - 0.1, y - 0.1, 1.5}, {x + 0.1, y + 0.1, top}}};
}

// Nearest hit of the ray o + s·d (s > 0) with the boxes (slab method), or +inf.
double hit(const cv::Vec3d& o, const cv::Vec3d& d, const std::vector<Box>& boxes) {
  double best = std::numeric_limits<double>::infinity();
  for (const Box& b : boxes) {
    double near = 0, far = best;
    bool miss = false;
    for (int k = 0; k < 3 && !miss; ++k) {
      if (std::abs(d[k]) < 1e-12) {
        miss = o[k] < b.min[k] || o[k] > b.max[k];
        continue;
      }
      double t0 = (b.min[k] - o[k]) / d[k], t1 = (b.max[k] - o[k]) / d[k];
      if (t0 > t1) std::swap(t0, t1);
      near = std::max(near, t0);
      far = std::min(far, t1);
      miss = near > far;
    }
    if (!miss && near > 0) best = near;
  }
  return best;
}

// The organized cloud of the level camera at (0, 0, 1.2) looking along +x: boxes and the
// floor (z = 0); NaN where a ray hits nothing within 10 m.
PacketRef render(Harness& h, const std::vector<Box>& boxes) {
  PacketRef p = h.packets->points(h.next_pool++, 320, 240, 0);
  saccade_points_t& pts = *p.points();
  const cv::Vec3d o(0, 0, kHeight);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const cv::Vec3d d(1.0, -(u - kCx) / kF, -(v - kCy) / kF);  // optical z = 1
      double s = hit(o, d, boxes);
      if (d[2] < 0) s = std::min(s, -kHeight / d[2]);
      float* xyz = reinterpret_cast<float*>(pts.data + (size_t(v) * 320 + u) * pts.point_stride);
      const float nan = std::numeric_limits<float>::quiet_NaN();
      const cv::Vec3d q = o + s * d;
      const bool ok = s <= 10.0;
      xyz[0] = ok ? float(q[0]) : nan;
      xyz[1] = ok ? float(q[1]) : nan;
      xyz[2] = ok ? float(q[2]) : nan;
    }
  return p;
}

std::vector<float> camera() {
  return {kF, kF, kCx, kCy, 320, 240, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, kHeight};
}

struct Pipeline {
  Harness h;
  std::unique_ptr<NodeInstance> plan, candidates;
  explicit Pipeline(const std::map<std::string, std::string>& params = {}) {
    plan = h.make("saccade.people.plan_view");
    candidates = h.make("saccade.people.candidates", params);
  }
  std::vector<saccade_object_t> run(const std::vector<Box>& boxes) {
    const auto cam = h.vector(camera());
    const auto maps = h.run(*plan, {render(h, boxes), cam});
    const auto out = h.run(*candidates, {maps[0], maps[1], maps[2], cam})[0];
    const saccade_objects_t& o = *out.objects();
    std::vector<saccade_object_t> items;
    for (uint32_t k = 0; k < o.count; ++k)
      items.push_back(*reinterpret_cast<const saccade_object_t*>(
          reinterpret_cast<const uint8_t*>(o.items) + size_t(k) * o.item_size));
    return items;
  }
};

// Where the camera sees the point (x, y, z) (pixel-edge coordinates).
cv::Point2d project(double x, double y, double z) {
  return {kF * -y / x + kCx + 0.5, kF * (kHeight - z) / x + kCy + 0.5};
}

}  // namespace

TEST_CASE("candidates: one person gives one candidate at its cell and height") {
  Pipeline p;
  const auto found = p.run(person(3.0, 0.4));
  REQUIRE(found.size() == 1);
  const saccade_object_t& o = found[0];
  CHECK(std::string(o.label) == "person");
  CHECK(o.flags == (SACCADE_OBJECT_HAS_POSITION | SACCADE_OBJECT_HAS_BOX));
  // The camera sees the body's front face (x = 2.85): the occupancy centroid lies there.
  CHECK(o.position[0] == doctest::Approx(2.85).epsilon(0.03));
  CHECK(o.position[1] == doctest::Approx(0.4).epsilon(0.05));
  CHECK(o.position[2] == doctest::Approx(1.75).epsilon(0.01));
  // Occupancy: the visible surface in the height band (from 0.3 m): 0.5 m x 1.2 m of body +
  // 0.2 x 0.25 m of head.
  CHECK(attribute(o, "occupancy") == doctest::Approx(0.5 * 1.2 + 0.2 * 0.25).epsilon(0.03));
  CHECK(attribute(o, "distance") == doctest::Approx(std::hypot(o.position[0], o.position[1])).epsilon(1e-5));
  CHECK(attribute(o, "angle") == doctest::Approx(std::atan2(o.position[1], o.position[0]) * 180 / M_PI).epsilon(1e-5));
  // The head region covers the head's projection: its top centre and bottom corners.
  const cv::Rect2d box(o.box[0], o.box[1], o.box[2], o.box[3]);
  for (const cv::Point2d& q : {project(2.9, 0.4, 1.74), project(2.9, 0.32, 1.52),
                               project(2.9, 0.48, 1.52)})
    CHECK(box.contains(q));
  CHECK(box.width < 0.3 * kF / 2.85);  // not the body's width
}

TEST_CASE("candidates: two people 1 m apart give two candidates, nearest first") {
  Pipeline p;
  auto boxes = person(3.5, 0.5, 1.8);
  const auto second = person(3.0, -0.5, 1.65);
  boxes.insert(boxes.end(), second.begin(), second.end());
  const auto found = p.run(boxes);
  REQUIRE(found.size() == 2);
  CHECK(found[0].position[1] == doctest::Approx(-0.5).epsilon(0.05));
  CHECK(found[0].position[2] == doctest::Approx(1.65).epsilon(0.01));
  CHECK(found[1].position[1] == doctest::Approx(0.5).epsilon(0.05));
  CHECK(found[1].position[2] == doctest::Approx(1.8).epsilon(0.01));
}

TEST_CASE("candidates: a box-shaped person counts; a table and a cabinet do not") {
  Pipeline p;
  // A 1.2 x 0.8 m table, 0.75 m high, 2.5 m ahead: too low (and too wide on top).
  CHECK(p.run({{{2.1, -0.6, 0.0}, {2.9, 0.6, 0.75}}}).empty());
  // A 0.5 x 0.3 x 1.75 m box: person-sized, its 0.5 m top within the flexible head test.
  const auto box = p.run({{{2.85, -0.25, 0.0}, {3.15, 0.25, 1.75}}});
  REQUIRE(box.size() == 1);
  CHECK(box[0].position[0] == doctest::Approx(2.85).epsilon(0.03));
  CHECK(box[0].position[1] == doctest::Approx(0.0).epsilon(0.05));
  CHECK(box[0].position[2] == doctest::Approx(1.75).epsilon(0.01));
  CHECK(attribute(box[0], "head_width") == doctest::Approx(0.5).epsilon(0.1));
  // A 1 m wide, 1.75 m tall cabinet: person-high, but its top is no head; found once the head
  // test allows 1.2 m.
  const std::vector<Box> cabinet = {{{2.8, -0.5, 0.0}, {3.2, 0.5, 1.75}}};
  CHECK(p.run(cabinet).empty());
  Pipeline wide(std::map<std::string, std::string>{{"head_width_range", "[0.1, 1.2]"}});
  const auto found = wide.run(cabinet);
  REQUIRE(found.size() == 1);
  CHECK(attribute(found[0], "head_width") == doctest::Approx(1.0).epsilon(0.1));
  // θ_occ: the same person with a threshold above its occupancy (0.65 m²) is dropped.
  Pipeline strict(std::map<std::string, std::string>{{"min_occupancy", "0.7"}});
  CHECK(strict.run(person(3.0, 0.0)).empty());
  Pipeline loose(std::map<std::string, std::string>{{"min_occupancy", "0.6"}});
  CHECK(loose.run(person(3.0, 0.0)).size() == 1);
}

TEST_CASE("candidates: refusals name the param or input") {
  Harness h;
  CHECK(contains(h.create_error("saccade.people.candidates", {{"closing", "4"}}),
                 "'closing' = 4: must be odd"));
  CHECK(contains(h.create_error("saccade.people.candidates", {{"area_range", "[2, 1]"}}),
                 "'area_range' = [2"));
  auto node = h.make("saccade.people.candidates");
  std::string message;
  try {
    h.run(*node, {h.map(cv::Mat(4, 5, CV_32FC1, cv::Scalar(0))),
                  h.map(cv::Mat(4, 5, CV_32FC1, cv::Scalar(0))),
                  h.vector({0, 1, 0, 1, 0.2f, 5, 5}), PacketRef()});
  } catch (const saccade::host::NodeError& e) {
    message = e.what();
  }
  CHECK(contains(message, "'grid' (5x5 cells) must agree in size"));
}
