// Scene state at a time, against hand-computed positions, angles and poses; idle behaviour
// against the occupancy of a Poisson process.
#include "saccade/sim/render.hpp"
#include "saccade/sim/scene.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <set>

namespace sim = saccade::sim;
using sim::Vec2;
using sim::Vec3;

namespace {


sim::Waypoint at(double t, double x, double y) {
  sim::Waypoint w;
  w.t = t;
  w.position = Vec2(x, y);
  return w;
}

sim::Scene one_walker() {
  sim::Scene scene;
  scene.name = "test";
  sim::Person p;
  p.id = "walker";
  p.height = 1.80;
  p.head_height = 0.24;
  p.path = {at(0, 0, 0), at(2, 2, 0), at(3, 2, 0), at(4, 2, 2)};
  scene.people.push_back(p);
  sim::RobotKey r;
  r.position = Vec2(4, 0);
  r.yaw = std::numbers::pi;  // facing -x, toward the walker
  scene.robot.path = {r};
  sim::Mount cam;
  cam.position = Vec3(0.1, 0, 1.2);
  cam.pitch = 0.1;
  scene.robot.mounts["pantilt"] = cam;
  return scene;
}

}  // namespace

TEST_CASE("people walk their waypoints and face where they go") {
  sim::Scene scene = one_walker();
  const sim::Person& p = scene.people[0];

  auto s = sim::person_at(scene, p, 1.0);
  CHECK(s.position.x() == doctest::Approx(1.0));
  CHECK(s.position.y() == doctest::Approx(0.0));
  CHECK(s.body_yaw == doctest::Approx(0.0));
  CHECK(s.top == doctest::Approx(1.80));
  CHECK(s.head_center.z() == doctest::Approx(1.80 - 0.12));

  // Standing still between t = 2 and 3 keeps the last direction of travel.
  s = sim::person_at(scene, p, 2.5);
  CHECK(s.position.x() == doctest::Approx(2.0));
  CHECK(s.body_yaw == doctest::Approx(0.0));

  // Walking north: yaw 90°.
  s = sim::person_at(scene, p, 3.5);
  CHECK(s.position.y() == doctest::Approx(1.0));
  CHECK(s.body_yaw == doctest::Approx(std::numbers::pi / 2));

  // Before the first and after the last waypoint the ends hold.
  CHECK(sim::person_at(scene, p, -1.0).position.x() == doctest::Approx(0.0));
  s = sim::person_at(scene, p, 10.0);
  CHECK(s.position.y() == doctest::Approx(2.0));
  CHECK(s.body_yaw == doctest::Approx(std::numbers::pi / 2));
}

TEST_CASE("an explicit yaw turns a standing person on the spot, sitting lowers the head") {
  sim::Scene scene = one_walker();
  sim::Person& p = scene.people[0];
  p.path = {at(0, 1, 1), at(2, 1, 1)};
  p.path[0].yaw = 0.0;
  p.path[1].yaw = std::numbers::pi / 2;
  p.path[1].posture = sim::Waypoint::Posture::sitting;
  auto s = sim::person_at(scene, p, 1.0);
  CHECK(s.body_yaw == doctest::Approx(std::numbers::pi / 4));
  CHECK_FALSE(s.sitting);
  s = sim::person_at(scene, p, 2.0);
  CHECK(s.sitting);
  CHECK(s.top == doctest::Approx(0.74 * 1.80));
}

TEST_CASE("head keys: offsets from the body, and looking at the robot's camera") {
  sim::Scene scene = one_walker();
  sim::Person& p = scene.people[0];
  p.path = {at(0, 0, 0)};
  p.path[0].yaw = 0.0;
  sim::HeadKey k0;
  k0.t = 0;
  k0.yaw = std::numbers::pi / 2;  // turned left
  sim::HeadKey k1;
  k1.t = 2;
  k1.look_at_robot = true;
  p.head = {k0, k1};

  auto s = sim::person_at(scene, p, 0.0);
  CHECK(s.head_yaw_world == doctest::Approx(std::numbers::pi / 2));
  // Face direction = head frame's x axis in the world.
  const Vec3 face = s.head_rotation * Vec3::UnitX();
  CHECK(face.y() == doctest::Approx(1.0));

  // The camera: robot at (4, 0) facing -x, mount 0.1 m forward → (3.9, 0, 1.2).
  s = sim::person_at(scene, p, 2.0);
  const double drop = s.head_center.z() - 1.2;
  CHECK(s.head_yaw_world == doctest::Approx(0.0));
  CHECK(s.head_pitch == doctest::Approx(std::atan2(drop, 3.9 - s.head_center.x())));
  const Vec3 look = s.head_rotation * Vec3::UnitX();
  CHECK(look.z() == doctest::Approx(-std::sin(s.head_pitch)));

  // Halfway, the yaw is halfway between 90° and 0°.
  s = sim::person_at(scene, p, 1.0);
  CHECK(s.head_yaw_world == doctest::Approx(std::numbers::pi / 4));
}

TEST_CASE("speaking intervals") {
  sim::Scene scene = one_walker();
  sim::Person& p = scene.people[0];
  sim::Utterance u;
  u.start = 1.0;
  u.end = 2.0;
  u.text = "hello";
  p.speech = {u};
  CHECK_FALSE(sim::person_at(scene, p, 0.99).speaking);
  auto s = sim::person_at(scene, p, 1.0);
  CHECK(s.speaking);
  CHECK(s.utterance == &p.speech[0]);
  CHECK_FALSE(sim::person_at(scene, p, 2.0).speaking);
}

TEST_CASE("robot and mount poses compose robot motion with the mount") {
  sim::Scene scene = one_walker();
  sim::RobotKey a, b;
  a.t = 0;
  a.position = Vec2(0, 0);
  a.yaw = 0;
  b.t = 10;
  b.position = Vec2(10, 0);
  b.yaw = std::numbers::pi / 2;
  scene.robot.path = {a, b};
  const auto robot = sim::robot_at(scene, 5.0);
  CHECK(robot.translation().x() == doctest::Approx(5.0));
  const Vec3 heading = robot.linear() * Vec3::UnitX();
  CHECK(std::atan2(heading.y(), heading.x()) == doctest::Approx(std::numbers::pi / 4));

  // Mount 0.1 m forward, 1.2 m up, pitched down by 0.1 rad: its x axis points forward-down.
  const auto mount = sim::mount_pose(scene, "pantilt", 10.0);
  CHECK(mount.translation().x() == doctest::Approx(10.0));
  CHECK(mount.translation().y() == doctest::Approx(0.1));
  CHECK(mount.translation().z() == doctest::Approx(1.2));
  const Vec3 axis = mount.linear() * Vec3::UnitX();
  CHECK(axis.y() == doctest::Approx(std::cos(0.1)));
  CHECK(axis.z() == doctest::Approx(-std::sin(0.1)));

  CHECK_THROWS_WITH_AS(sim::mount_pose(scene, "xtion", 0.0),
                       "scene 'test' has no sensor mount 'xtion' (its robot has: pantilt)",
                       std::runtime_error);
}

TEST_CASE("illumination, rooms and random streams") {
  sim::Scene scene = one_walker();
  CHECK(sim::illumination_at(scene, 3.0) == 1.0);
  scene.illumination = {{2.0, 1.0}, {4.0, 0.5}};
  CHECK(sim::illumination_at(scene, 0.0) == doctest::Approx(1.0));
  CHECK(sim::illumination_at(scene, 3.0) == doctest::Approx(0.75));
  CHECK(sim::illumination_at(scene, 9.0) == doctest::Approx(0.5));

  sim::Room kitchen;
  kitchen.label = "kitchen";
  kitchen.min = Vec2(0, 0);
  kitchen.max = Vec2(3, 4);
  sim::Room hall = kitchen;
  hall.label = "hallway";
  hall.min = Vec2(3, 0);
  hall.max = Vec2(5, 4);
  scene.rooms = {kitchen, hall};
  CHECK(sim::room_at(scene, Vec2(1, 1))->label == "kitchen");
  CHECK(sim::room_at(scene, Vec2(4, 3))->label == "hallway");
  CHECK(sim::room_at(scene, Vec2(6, 1)) == nullptr);

  // Streams differ by seed, name and index, and repeat exactly.
  std::set<uint64_t> seeds;
  for (uint64_t seed : {1, 2})
    for (const char* name : {"xtion.depth", "xtion.color"})
      for (uint64_t i : {0, 1, 2}) seeds.insert(sim::stream_seed(seed, name, i));
  CHECK(seeds.size() == 12);
  CHECK(sim::stream_seed(7, "a", 3) == sim::stream_seed(7, "a", 3));
}

namespace {

// One person standing (or sitting) at the origin facing +x, idle at the given rates, speaking
// for the first `speaking` seconds.
sim::Scene idle_person(sim::Idle idle, double speaking, bool sitting = false) {
  sim::Scene scene = one_walker();
  scene.seed = 7;
  sim::Person& p = scene.people[0];
  sim::Waypoint w = at(0, 0, 0);
  w.yaw = 0.0;
  if (sitting) w.posture = sim::Waypoint::Posture::sitting;
  p.path = {w};
  p.idle = idle;
  if (speaking > 0) {
    sim::Utterance u;
    u.start = 0.0;
    u.end = speaking;
    u.text = "hello";
    p.speech = {u};
  }
  return scene;
}

}  // namespace

TEST_CASE("idle behaviour is off unless asked for, and a pure function of the scene and t") {
  sim::Idle idle;
  sim::Scene still = idle_person(idle, 0);
  for (double t = 0; t < 60; t += 0.1) {
    const auto s = sim::person_at(still, still.people[0], t);
    CHECK(s.arm_raise[0] == 0.0);
    CHECK(s.forearm_flex[1] == 0.0);
    CHECK(s.head_yaw_world == 0.0);
    CHECK(s.position.norm() == 0.0);
  }
  idle.enabled = true;
  sim::Scene a = idle_person(idle, 0), b = idle_person(idle, 0);
  // Asked in another order, the same times give the same state.
  std::vector<double> yaws;
  for (double t = 0; t < 30; t += 0.5) yaws.push_back(sim::person_at(a, a.people[0], t).head_yaw_world);
  int moved = 0;
  for (int i = int(yaws.size()) - 1; i >= 0; --i) {
    const auto s = sim::person_at(b, b.people[0], 0.5 * i);
    CHECK(s.head_yaw_world == yaws[size_t(i)]);
    moved += s.head_yaw_world != 0.0;
  }
  CHECK(moved > 0);
  // Another seed, other movements.
  b.seed = 8;
  int differ = 0;
  for (size_t i = 0; i < yaws.size(); ++i)
    differ += sim::person_at(b, b.people[0], 0.5 * double(i)).head_yaw_world != yaws[i];
  CHECK(differ > 0);
}

TEST_CASE("idle behaviour: events at the given rates, gestures while speaking, fidgets when silent") {
  // An event lasting D that starts at rate λ covers a given time with probability
  // 1 - exp(-λ E[D]) (the occupancy of an M/G/∞ queue); the slotted draw (at most one start
  // per 0.25 s) is within 0.02 of it at these rates.
  sim::Idle idle;
  idle.enabled = true;
  idle.gestures = 0.4;  // speaking: a gesture lasts 0.7 s of rise and fall + 0.2..0.6 s held
  idle.fidgets = 0.1;   // silent: held 0.6 s longer
  idle.glances = 0.3;   // 0.5 s of turning + 0.5..2.5 s held
  idle.shifts = 0.0;
  const double span = 4000.0;
  sim::Scene scene = idle_person(idle, span);
  const sim::Person& p = scene.people[0];
  double speaking_arm = 0, silent_arm = 0, glancing = 0, samples = 0;
  double max_raise = 0, max_flex = 0;
  for (double t = 0.125; t < span; t += 0.25) {
    const auto talk = sim::person_at(scene, p, t);
    const auto quiet = sim::person_at(scene, p, t + span);
    speaking_arm += talk.forearm_flex[0] > 0 || talk.forearm_flex[1] > 0;
    silent_arm += quiet.forearm_flex[0] > 0 || quiet.forearm_flex[1] > 0;
    glancing += quiet.head_yaw_world != 0.0;
    for (int arm = 0; arm < 2; ++arm) {
      max_raise = std::max(max_raise, talk.arm_raise[arm]);
      max_flex = std::max(max_flex, talk.forearm_flex[arm]);
    }
    samples += 1;
  }
  CHECK(speaking_arm / samples == doctest::Approx(1 - std::exp(-0.4 * 1.1)).epsilon(0.03 / 0.356));
  CHECK(silent_arm / samples == doctest::Approx(1 - std::exp(-0.1 * 1.7)).epsilon(0.03 / 0.156));
  CHECK(glancing / samples == doctest::Approx(1 - std::exp(-0.3 * 2.0)).epsilon(0.03 / 0.451));
  // The largest raise and bend drawn: 30° at the shoulder, 80° at the elbow.
  CHECK(max_raise <= 0.52);
  CHECK(max_raise > 0.45);
  CHECK(max_flex <= 1.4);
  CHECK(max_flex > 1.3);
}

TEST_CASE("idle weight shifts move a standing person sideways, never a seated one") {
  sim::Idle idle;
  idle.enabled = true;
  idle.gestures = idle.fidgets = idle.glances = 0.0;
  idle.shifts = 0.5;
  sim::Scene standing = idle_person(idle, 0), sitting = idle_person(idle, 0, true);
  double largest = 0;
  for (double t = 0; t < 200; t += 0.1) {
    const auto s = sim::person_at(standing, standing.people[0], t);
    CHECK(s.position.x() == 0.0);  // facing +x: sideways is y
    largest = std::max(largest, std::abs(s.position.y()));
    CHECK(s.head_center.y() == doctest::Approx(s.position.y()));
    CHECK(sim::person_at(sitting, sitting.people[0], t).position.norm() == 0.0);
  }
  CHECK(largest > 0.03);
  CHECK(largest < 0.2);  // a few 2..4 cm shifts overlapping at most
}

TEST_CASE("a gesture bends the arm at the elbow and brings the hand in front of the body") {
  sim::Idle idle;
  idle.enabled = true;
  idle.fidgets = 1.0;
  idle.glances = idle.shifts = 0.0;
  sim::Scene scene = idle_person(idle, 0);
  scene.robot.mounts.clear();
  const sim::Person& p = scene.people[0];
  const size_t straight = sim::world_at(idle_person(sim::Idle{}, 0), 1.0).primitives.size();
  double t = 0;
  while (t < 100 && sim::person_at(scene, p, t).forearm_flex[0] < 1.0) t += 0.05;
  REQUIRE(t < 100);
  const auto s = sim::person_at(scene, p, t);
  const sim::World world = sim::world_at(scene, t);
  // The flexed left arm is an upper arm, an elbow and a forearm: two primitives more (four
  // when the right arm gestures too).
  const size_t flexed = (s.forearm_flex[0] > 0) + (s.forearm_flex[1] > 0);
  CHECK(world.primitives.size() == straight + 2 * flexed);
  // The forearm points forward and up from the elbow by raise + flex from the vertical: its
  // far end (the hand) lies in front of the body (+x).
  bool hand_in_front = false;
  for (const auto& prim : world.primitives) {
    if (prim.shape != sim::Primitive::Shape::cylinder) continue;
    const Vec3 axis = prim.world_T_local.linear() * Vec3::UnitZ();
    const double from_vertical = s.arm_raise[0] + s.forearm_flex[0];
    const Vec3 forearm(std::sin(from_vertical), 0.0, -std::cos(from_vertical));
    if (std::abs(std::abs(axis.dot(forearm)) - 1.0) < 1e-9 && prim.world_T_local.translation().y() > 0)
      hand_in_front = prim.world_T_local.translation().x() > 0.05;
  }
  CHECK(hand_in_front);
}
