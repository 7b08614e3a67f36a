// Tests of the camera truth against hand-computed geometry: a person modelled as a vertical
// cylinder (body, up to the neck) and a sphere (head, above it) at a known place in front of a pinhole camera whose
// optical frame is built here; boxes from the pinhole projection of the cylinder's tangent
// planes and rims and of the sphere's tangent planes; visibility with and without a box
// hiding half of the person; the modal person box against the hand-computed edges of two
// occluders (one hiding the left half, a low wall hiding the legs); head-pose classes from
// known head yaws; the room label.
#include "saccade/sim/truth.hpp"

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include <cmath>

using namespace saccade::sim;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Setup {
  Scene scene;
  PinholeCamera camera;
  double radius = 0.25, height = 1.75, body_top = 1.52, head_radius = 0.1, distance = 3.0,
         eye = 1.6;

  explicit Setup(double head_yaw_deg = 0.0) {
    scene.name = "truth_test";
    Room room;
    room.label = "kitchen";
    room.min = Vec2(-1, -2);
    room.max = Vec2(5, 2);
    scene.rooms.push_back(room);
    Person p;
    p.id = "alice";
    p.height = height;
    p.head_height = 0.23;
    Waypoint w;
    w.position = Vec2(distance, 0);
    w.yaw = kPi;  // facing the camera (−x)
    p.path.push_back(w);
    HeadKey k;
    k.yaw = head_yaw_deg * kPi / 180.0;
    p.head.push_back(k);
    scene.people.push_back(p);
    // 320×240, 60° horizontal field of view, square pixels, looking along world +x.
    camera.width = 320;
    camera.height = 240;
    camera.fx = camera.fy = 160.0 / std::tan(30.0 * kPi / 180.0);
    camera.cx = 159.5;
    camera.cy = 119.5;
    Mat3 R;
    R.col(0) = Vec3(0, -1, 0);  // optical x = world −y (right)
    R.col(1) = Vec3(0, 0, -1);  // optical y = down
    R.col(2) = Vec3(1, 0, 0);   // optical z = forward
    camera.world_T_camera.linear() = R;
    camera.world_T_camera.translation() = Vec3(0, 0, eye);
  }

  enum class Occluder { none, left_half, low_wall };

  World world(Occluder occluder) {
    World w;
    w.scene = &scene;
    const Person& p = scene.people[0];
    Primitive body;
    body.shape = Primitive::Shape::cylinder;
    body.world_T_local = Iso3::Identity();
    body.world_T_local.translation() = Vec3(distance, 0, body_top / 2);
    body.half = Vec3(radius, radius, body_top / 2);
    body.material = &p.shirt;
    body.owner = Owner{Owner::Kind::person_body, 0};
    w.primitives.push_back(body);
    Primitive head;
    head.shape = Primitive::Shape::ellipsoid;
    head.world_T_local = Iso3::Identity();
    head.world_T_local.translation() = person_at(scene, p, 0.0).head_center;
    head.half = Vec3(head_radius, head_radius, head_radius);
    head.material = &p.shirt;
    head.owner = Owner{Owner::Kind::person_head, 0};
    w.primitives.push_back(head);
    if (occluder != Occluder::none) {
      // left_half: a box over world y in [0, 1] in front of the person; its edge on the
      // vertical plane through the camera (y = 0) hides exactly the left half of the person.
      // low_wall: a box 1 m high over world y in [-1, 1], x in [1.9, 2.1], hiding the legs.
      const bool half = occluder == Occluder::left_half;
      Solid s;
      s.id = half ? "screen" : "wall";
      s.label = "box";
      s.center = half ? Vec3(2.0, 0.5, 0) : Vec3(2.0, 0.0, 0);
      s.size = half ? Vec3(0.2, 1.0, 2.5) : Vec3(0.2, 2.0, 1.0);
      scene.solids = {s};
      Primitive box;
      box.shape = Primitive::Shape::box;
      box.world_T_local = Iso3::Identity();
      box.world_T_local.translation() = s.center + Vec3(0, 0, s.size.z() / 2);
      box.half = s.size / 2;
      box.material = &scene.solids[0].material;
      box.owner = Owner{Owner::Kind::solid, 0};
      w.primitives.push_back(box);
    }
    return w;
  }

  FrameTruth truth(Occluder occluder = Occluder::none) {
    const World w = world(occluder);
    CameraImages images;
    CameraNoise noise;
    noise.enabled = false;
    render_camera(w, camera, noise, 1, images);
    return camera_truth(w, camera, images, "test");
  }
};

}  // namespace

TEST_CASE("truth: body and head boxes are the pinhole projection of the cylinder and sphere") {
  Setup s;
  const FrameTruth t = s.truth();
  REQUIRE(t.people.size() == 1);
  const PersonTruth& p = t.people[0];
  const double f = s.camera.fx;
  // Vertical tangent planes of the cylinder: u = cx ± f·r / sqrt(d² − r²).
  const double half_u = f * s.radius / std::sqrt(s.distance * s.distance - s.radius * s.radius);
  // The bottom rim (below the eye) is lowest at the near side, depth d − r; clipped to the image.
  const double v_bottom = s.camera.cy + f * s.eye / (s.distance - s.radius);
  // Pixel-edge coordinates: OpenCV's u lies at u + 0.5.
  CHECK(p.box[0] == doctest::Approx(s.camera.cx - half_u + 0.5).epsilon(1e-6));
  CHECK(p.box[2] == doctest::Approx(2 * half_u).epsilon(1e-6));

  // Sphere: tangent planes through the camera's y (resp. x) axis.
  const Vec3 h = s.camera.world_T_camera.inverse() * person_at(s.scene, s.scene.people[0], 0).head_center;
  auto extent = [&](double a, double z, double c, double focal, double& lo, double& hi) {
    const double mid = std::atan2(a, z), half = std::asin(s.head_radius / std::hypot(a, z));
    lo = c + focal * std::tan(mid - half) + 0.5;
    hi = c + focal * std::tan(mid + half) + 0.5;
  };
  double u0, u1, v0, v1;
  extent(h.x(), h.z(), s.camera.cx, f, u0, u1);
  extent(h.y(), h.z(), s.camera.cy, f, v0, v1);
  CHECK(p.head_box[0] == doctest::Approx(u0).epsilon(1e-6));
  CHECK(p.head_box[2] == doctest::Approx(u1 - u0).epsilon(1e-6));
  CHECK(p.head_box[1] == doctest::Approx(v0).epsilon(1e-6));
  CHECK(p.head_box[3] == doctest::Approx(v1 - v0).epsilon(1e-6));
  // The body box spans the head's top to the cylinder's bottom rim.
  REQUIRE(v_bottom + 0.5 > 240);
  CHECK(p.box[1] == doctest::Approx(v0).epsilon(1e-6));
  CHECK(p.box[1] + p.box[3] == doctest::Approx(240.0));

  CHECK(p.visibility == doctest::Approx(1.0).epsilon(0.01));
  CHECK(p.head_visibility == doctest::Approx(1.0).epsilon(0.01));
  CHECK(p.distance == doctest::Approx(h.norm()));
  CHECK(p.position_camera.z() == doctest::Approx(s.distance));
  CHECK(p.position_camera.y() == doctest::Approx(s.eye));  // floor 1.6 m below the eye
  CHECK(p.azimuth == doctest::Approx(0.0).epsilon(1e-9));
  CHECK(t.room == "kitchen");
  CHECK(t.solids.empty());
}

TEST_CASE("truth: a box hiding half of the person gives visibility 0.5, and its own box") {
  Setup s;
  const FrameTruth t = s.truth(Setup::Occluder::left_half);
  REQUIRE(t.people.size() == 1);
  CHECK(t.people[0].visibility == doctest::Approx(0.5).epsilon(0.06));
  // The modal box starts at the occluder's edge: pixel columns up to 159 (centres u < cx =
  // 159.5) are hidden, 160 is the first visible one. Its other sides are the outline's.
  const PersonTruth whole = s.truth().people[0];
  CHECK(t.people[0].box[0] == doctest::Approx(160.0));
  CHECK(t.people[0].box[0] + t.people[0].box[2] ==
        doctest::Approx(whole.box[0] + whole.box[2]).epsilon(1e-9));
  CHECK(t.people[0].box[1] == doctest::Approx(whole.box[1]).epsilon(1e-9));
  CHECK(t.people[0].box[3] == doctest::Approx(whole.box[3]).epsilon(1e-9));
  // The head box stays the projected head (amodal), half of it hidden.
  CHECK(t.people[0].head_box[2] == doctest::Approx(whole.head_box[2]).epsilon(1e-9));
  CHECK(t.people[0].head_visibility == doctest::Approx(0.5).epsilon(0.06));
  REQUIRE(t.solids.size() == 1);
  const SolidTruth& b = t.solids[0];
  CHECK(b.label == "box");
  CHECK(b.visibility == doctest::Approx(1.0).epsilon(0.01));
  // Near face at depth 1.9: left edge y = 1 → u = cx − f/1.9; right edge on the axis; top and
  // bottom beyond the image (clipped).
  CHECK(b.box[0] == doctest::Approx(s.camera.cx - s.camera.fx * 1.0 / 1.9 + 0.5).epsilon(1e-6));
  CHECK(b.box[0] + b.box[2] == doctest::Approx(s.camera.cx + 0.5).epsilon(1e-6));
  CHECK(b.box[1] == 0.0);
  CHECK(b.box[3] == 240.0);
  CHECK(b.position_world.z() == doctest::Approx(1.25));
}

TEST_CASE("truth: a low wall hiding the legs cuts the modal box at the wall's top edge") {
  Setup s;
  const FrameTruth t = s.truth(Setup::Occluder::low_wall);
  const PersonTruth whole = s.truth().people[0];
  REQUIRE(t.people.size() == 1);
  const PersonTruth& p = t.people[0];
  // The wall's silhouette ends at its far top edge (x = 2.1 m, 1 m high, 0.6 m below the eye):
  // v = cy + f · 0.6 / 2.1 = 198.7, i.e. 199.2 in pixel-edge coordinates. Rows whose centre
  // lies above it show the person: the box ends at the first hidden row, 199.
  const double v_wall = s.camera.cy + s.camera.fx * (s.eye - 1.0) / 2.1 + 0.5;
  REQUIRE(v_wall == doctest::Approx(199.2).epsilon(1e-3));
  CHECK(p.box[1] + p.box[3] == doctest::Approx(199.0));
  // Top and sides are not hidden: the outline's, as without the wall.
  CHECK(p.box[1] == doctest::Approx(whole.box[1]).epsilon(1e-9));
  CHECK(p.box[0] == doctest::Approx(whole.box[0]).epsilon(1e-9));
  CHECK(p.box[2] == doctest::Approx(whole.box[2]).epsilon(1e-9));
  // Visibility (unchanged by the box rule): the body is 2·f·r / sqrt(d² − r²) = 46.3 px wide;
  // the wall hides its rows 199–239 (41 · 46.3 = 1900 px) of about 5500 px of body and head
  // (body from its top rim at v ≈ 127, head ≈ 19 px across): 1 − 1900 / 5500 ≈ 0.65.
  CHECK(p.visibility == doctest::Approx(0.65).epsilon(0.08));
}

TEST_CASE("truth: head-pose class from the head's yaw relative to the camera") {
  CHECK(head_pose_class(0) == 'A');
  CHECK(head_pose_class(14.9) == 'A');
  CHECK(head_pose_class(15) == 'B');
  CHECK(head_pose_class(39.9) == 'B');
  CHECK(head_pose_class(40) == 'C');
  for (auto [yaw, cls] : {std::pair{0.0, 'A'}, std::pair{25.0, 'B'}, std::pair{90.0, 'C'}}) {
    Setup s(yaw);
    const FrameTruth t = s.truth();
    REQUIRE(t.people.size() == 1);
    // The head is 3.5 cm above the eye: the angle is the yaw and a 0.7° elevation.
    const double elevation = std::atan2(s.scene.people[0].height - 0.115 - s.eye, 2.98);
    const double expected =
        std::acos(std::cos(yaw * kPi / 180) * std::cos(elevation)) * 180 / kPi;
    CHECK(t.people[0].head_angle_deg == doctest::Approx(expected).epsilon(1e-3));
    CHECK(t.people[0].head_pose == cls);
  }
}

TEST_CASE("truth: room label from the sensor position; JSON keys") {
  Setup s;
  s.camera.world_T_camera.translation() = Vec3(-2, 0, 1.6);  // outside the kitchen
  FrameTruth t = s.truth();
  CHECK(t.room == "");
  t.sounds.push_back({"radio", 0.5, 2.0, 1e-4});
  const nlohmann::json j = to_json(t);
  for (const char* k : {"t", "sensor", "room", "sensor_pose", "people", "solids", "sounds"})
    CHECK_MESSAGE(j.contains(k), k);
  REQUIRE(j["people"].size() == 1);
  for (const char* k : {"index", "id", "box", "head_box", "visibility", "head_visibility",
                        "position_camera", "head_camera", "position_world", "distance",
                        "azimuth", "head_angle_deg", "head_pose", "speaking"})
    CHECK_MESSAGE(j["people"][0].contains(k), k);
  CHECK(j["people"][0]["id"] == "alice");
  CHECK(j["people"][0]["head_pose"] == "A");
  CHECK(j["sounds"][0]["id"] == "radio");
  CHECK(j["sounds"][0]["azimuth"] == 0.5);
  CHECK(j["sensor_pose"]["position"][0] == -2.0);
}
