// The scene file loader: planted mistakes reported at their exact file:line:column, units and
// colors converted, walls generated around doors (extents computed by hand), `base:`
// inheritance, relative paths, and every committed scene in configs/scenes loading.
#include "saccade/sim/scene.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>

namespace sim = saccade::sim;
namespace fs = std::filesystem;

namespace {

const std::string kRobot = "robot:\n  path: [{t: 0, at: [0, 0]}]\n";  // lines 1-2 of each case

std::string error_of(const std::string& yaml) {
  try {
    sim::parse_scene(yaml, "s.yaml", ".");
  } catch (const sim::SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

// A solid's extents in x, y, z as [min, max] pairs (walls have yaw 0).
struct Extent {
  double x0, x1, y0, y1, z0, z1;
};
Extent extent(const sim::Solid& s) {
  return {s.center.x() - s.size.x() / 2,
          s.center.x() + s.size.x() / 2,
          s.center.y() - s.size.y() / 2,
          s.center.y() + s.size.y() / 2,
          s.center.z(),
          s.center.z() + s.size.z()};
}

std::vector<Extent> walls_of(const sim::Scene& scene) {
  std::vector<Extent> out;
  for (const auto& s : scene.solids)
    if (s.label == "wall") out.push_back(extent(s));
  return out;
}

bool has_extent(const std::vector<Extent>& walls, const Extent& e) {
  const double tol = 1e-9;
  return std::any_of(walls.begin(), walls.end(), [&](const Extent& w) {
    return std::abs(w.x0 - e.x0) < tol && std::abs(w.x1 - e.x1) < tol &&
           std::abs(w.y0 - e.y0) < tol && std::abs(w.y1 - e.y1) < tol &&
           std::abs(w.z0 - e.z0) < tol && std::abs(w.z1 - e.z1) < tol;
  });
}

// Whether any wall contains the point (strictly inside).
bool blocked(const std::vector<Extent>& walls, double x, double y, double z) {
  return std::any_of(walls.begin(), walls.end(), [&](const Extent& w) {
    return w.x0 < x && x < w.x1 && w.y0 < y && y < w.y1 && w.z0 < z && z < w.z1;
  });
}

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SACCADE_SIM_TEST_DIR) / ("scene_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

}  // namespace

TEST_CASE("scene errors name the file, line and column of the mistake") {
  struct Case {
    std::string yaml, expected_prefix, expected_text;
  };
  // Columns are 1-based positions of the offending token in its line (checked with Python's
  // str.index on each line).
  const std::vector<Case> cases = {
      // Unknown top-level key, with a suggestion.
      {kRobot + "duraton: 5\n", "s.yaml:3:1: ", "unknown key 'duraton' (did you mean 'duration'?)"},
      // Negative size: the offending number itself.
      {kRobot + "furniture:\n  - {id: a, center: [0, 0], size: [1, -1, 1]}\n",
       "s.yaml:4:39: ", "every extent must be > 0"},
      // Reflectance below 0.
      {kRobot + "furniture:\n  - center: [0, 0]\n    size: [1, 1, 1]\n    material: {reflectance: "
                "-0.2}\n",
       "s.yaml:6:29: ", "reflectance must be in [0, 100], got -0.2"},
      // Waypoint times not increasing.
      {kRobot + "people:\n  - path:\n      - {t: 2, at: [0, 0]}\n      - {t: 1, at: [1, 0]}\n",
       "s.yaml:6:13: ", "times must increase, got 1 after 2"},
      // Utterance ending before it starts.
      {kRobot +
           "people:\n  - path: [{t: 0, at: [0, 0]}]\n    speech: [{start: 3, end: 2, text: hi}]\n",
       "s.yaml:5:30: ", "end (2) must be after start (3)"},
      // Duplicate ids across furniture and people.
      {kRobot + "furniture:\n  - {id: bob, center: [0, 0], size: [1, 1, 1]}\n"
                "people:\n  - {id: bob, path: [{t: 0, at: [1, 1]}]}\n",
       "s.yaml:6:10: ", "duplicate person id 'bob' (first used at s.yaml:4:10)"},
      // A person without a path.
      {kRobot + "people:\n  - id: alice\n    height: 1.6\n",
       "s.yaml:4:5: ", "a person needs a 'path'"},
      // A robot without a path.
      {"robot:\n  mounts: {xtion: {position: [0, 0, 1]}}\n",
       "s.yaml:2:3: ", "robot: a 'path' with at least one waypoint is required"},
      // No robot at all.
      {"name: empty\n", "s.yaml:1:1: ", "robot: a 'path'"},
      // Wrong type.
      {kRobot + "people:\n  - path: [{t: 0, at: [0, 0]}]\n    height: tall\n",
       "s.yaml:5:13: ", "height: expected a number, got 'tall'"},
      // A color that is neither [r, g, b] nor #rrggbb.
      {kRobot + "rooms:\n  - {label: hall, min: [0, 0], max: [2, 2], walls: '#12345'}\n",
       "s.yaml:4:52: ", "expected [r, g, b] in 0..1 or \"#rrggbb\""},
      // Unknown key inside a nested map.
      {kRobot + "lighting: {ambient: 0.2, gian: [[0, 1]]}\n",
       "s.yaml:3:26: ", "unknown key 'gian' (did you mean 'gain'?)"},
      // A texture file that does not exist.
      {kRobot + "furniture:\n  - center: [0, 0]\n    size: [0.02, 1, 1]\n"
                "    material: {texture: {image: no/such.png}}\n",
       "s.yaml:6:33: ", "no such file"},
      // A door wider than its wall.
      {kRobot + "rooms:\n  - label: hall\n    min: [0, 0]\n    max: [2, 2]\n"
                "    doors: [{wall: north, offset: 1.5, width: 0.9}]\n",
       "s.yaml:7:13: ", "past the end of the north wall"},
      // A misspelt enumeration value.
      {kRobot + "furniture:\n  - {shape: cylindre, center: [0, 0], size: [1, 1, 1]}\n",
       "s.yaml:4:13: ", "'cylindre' is not one of box, cylinder (did you mean 'cylinder'?)"},
      // A scalar where a map belongs.
      {kRobot + "people:\n  - 5\n",
       "s.yaml:4:5: ", "people[0]: expected a map with keys from id, height"},
      // Idle behaviour: a rate out of range, a misspelt rate, neither a flag nor a map.
      {kRobot + "people:\n  - path: [{t: 0, at: [0, 0]}]\n    idle: {glances: 9}\n",
       "s.yaml:5:21: ", "idle.glances must be in [0, 4], got 9"},
      {kRobot + "people:\n  - path: [{t: 0, at: [0, 0]}]\n    idle: {gesture: 1}\n",
       "s.yaml:5:12: ", "unknown key 'gesture' (did you mean 'gestures'?)"},
      {kRobot + "people:\n  - path: [{t: 0, at: [0, 0]}]\n    idle: [1]\n",
       "s.yaml:5:11: ", "idle: expected true, false or a map {gestures, fidgets, glances, shifts}"},
      {kRobot + "people:\n  - path: [{t: 0, at: [0, 0]}]\n    idle: yes\n",
       "s.yaml:5:11: ", "idle: expected true or false, got 'yes'"},
      // YAML syntax error.
      {kRobot + "rooms: [\n", "s.yaml:4:1: ", ""},
  };
  for (const auto& c : cases) {
    CAPTURE(c.yaml);
    const std::string error = error_of(c.yaml);
    CAPTURE(error);
    CHECK(error.rfind(c.expected_prefix, 0) == 0);
    CHECK(error.find(c.expected_text) != std::string::npos);
  }
}

TEST_CASE("angles in degrees become radians; hex colors are sRGB made linear") {
  const auto scene = sim::parse_scene(
      "robot:\n"
      "  path: [{t: 0, at: [1, 2], yaw_deg: 90}, {t: 5, at: [1, 2]}]\n"
      "  mounts: {xtion: {position: [0.1, 0, 1.1], pitch_deg: 10, roll_deg: -45}}\n"
      "furniture:\n"
      "  - {center: [0, 0], size: [1, 1, 1], yaw_deg: 30, material: {color: '#808080'}}\n"
      "  - {center: [0, 0], size: [1, 1, 1], material: '#ff0a00'}\n"
      "  - {center: [0, 0], size: [1, 1, 1], material: [0.1, 0.2, 0.3]}\n",
      "s.yaml", ".");
  REQUIRE(scene.robot.path.size() == 2);
  CHECK(scene.robot.path[0].yaw == doctest::Approx(std::numbers::pi / 2));
  CHECK(scene.robot.path[1].yaw == doctest::Approx(std::numbers::pi / 2));  // kept from the previous waypoint
  const auto& mount = scene.robot.mounts.at("xtion");
  CHECK(mount.pitch == doctest::Approx(std::numbers::pi / 18));
  CHECK(mount.roll == doctest::Approx(-std::numbers::pi / 4));
  REQUIRE(scene.solids.size() == 3);
  CHECK(scene.solids[0].yaw == doctest::Approx(std::numbers::pi / 6));
  // 0x80 = 128: ((128/255 + 0.055) / 1.055)^2.4 = 0.2158605; 0x0a = 10: 10/255/12.92 = 0.0030353.
  CHECK(scene.solids[0].material.color.x() == doctest::Approx(0.2158605).epsilon(1e-6));
  CHECK(scene.solids[1].material.color.x() == doctest::Approx(1.0));
  CHECK(scene.solids[1].material.color.y() == doctest::Approx(0.0030353).epsilon(1e-4));
  CHECK(scene.solids[1].material.color.z() == doctest::Approx(0.0));
  CHECK(scene.solids[2].material.color.y() == doctest::Approx(0.2));  // lists are linear already
  // Unnamed solids get generated ids.
  CHECK(scene.solids[0].id == "box1");
  CHECK(scene.solids[2].id == "box3");
  CHECK(scene.name == "s");
}

TEST_CASE("idle behaviour: true gives the default rates, a map sets some, absent is off") {
  const auto scene = sim::parse_scene(kRobot +
                                          "people:\n"
                                          "  - {path: [{t: 0, at: [0, 0]}]}\n"
                                          "  - {path: [{t: 0, at: [1, 0]}], idle: true}\n"
                                          "  - {path: [{t: 0, at: [2, 0]}], idle: {glances: 1.5}}\n"
                                          "  - {path: [{t: 0, at: [3, 0]}], idle: false}\n",
                                      "s.yaml", ".");
  REQUIRE(scene.people.size() == 4);
  const sim::Idle defaults;
  CHECK_FALSE(scene.people[0].idle.enabled);
  CHECK(scene.people[1].idle.enabled);
  CHECK(scene.people[1].idle.gestures == defaults.gestures);
  CHECK(scene.people[2].idle.enabled);
  CHECK(scene.people[2].idle.glances == 1.5);
  CHECK(scene.people[2].idle.fidgets == defaults.fidgets);
  CHECK_FALSE(scene.people[3].idle.enabled);
}

TEST_CASE("people_idle sets every person's idle behaviour, the base's people included") {
  const fs::path dir = scratch("people_idle");
  write(dir / "base.yaml", kRobot + "people:\n  - {id: a, path: [{t: 0, at: [0, 0]}], idle: true}\n");
  write(dir / "variant.yaml", "base: base.yaml\npeople_idle: {fidgets: 2}\n"
                              "people:\n  - {id: b, path: [{t: 0, at: [1, 0]}]}\n");
  const auto scene = sim::load_scene((dir / "variant.yaml").string());
  REQUIRE(scene.people.size() == 2);
  for (const auto& p : scene.people) {
    CHECK(p.idle.enabled);
    CHECK(p.idle.fidgets == 2.0);
    CHECK(p.idle.glances == sim::Idle{}.glances);
  }
  write(dir / "still.yaml", "base: base.yaml\npeople_idle: false\n");
  CHECK_FALSE(sim::load_scene((dir / "still.yaml").string()).people[0].idle.enabled);
}

TEST_CASE("generated ids skip ids the file already uses") {
  const auto scene = sim::parse_scene(kRobot +
                                          "furniture:\n"
                                          "  - {id: box1, center: [0, 0], size: [1, 1, 1]}\n"
                                          "  - {center: [0, 0], size: [1, 1, 1]}\n"
                                          "  - {shape: cylinder, center: [0, 0], size: [1, 1, 1]}\n"
                                          "people:\n  - path: [{t: 0, at: [0, 0]}]\n",
                                      "s.yaml", ".");
  REQUIRE(scene.solids.size() == 3);
  CHECK(scene.solids[1].id == "box2");
  CHECK(scene.solids[2].id == "cylinder1");
  CHECK(scene.people.at(0).id == "person1");
}

TEST_CASE("walls are generated outside the room and split around a door") {
  // Room 4 x 3 m, 2.5 m high; a 1 m door on the north wall starting 1 m from its left (west)
  // end seen from inside, 2 m high; a closed 0.8 m door on the south wall 1 m from its left
  // end, which seen from inside (facing south) is the east end: x in [4 - 1 - 0.8, 4 - 1].
  const auto scene =
      sim::parse_scene(kRobot +
                           "rooms:\n"
                           "  - label: box room\n"
                           "    min: [0, 0]\n"
                           "    max: [4, 3]\n"
                           "    height: 2.5\n"
                           "    doors:\n"
                           "      - {wall: north, offset: 1, width: 1, height: 2}\n"
                           "      - {wall: south, offset: 1, width: 0.8, height: 2, open: false}\n",
                       "s.yaml", ".");
  const auto walls = walls_of(scene);
  CHECK(walls.size() == 8);
  // North: x in [-0.1, 1], lintel over [1, 2] from 2 to 2.5, x in [2, 4.1]; y in [3, 3.1].
  CHECK(has_extent(walls, {-0.1, 1, 3, 3.1, 0, 2.5}));
  CHECK(has_extent(walls, {1, 2, 3, 3.1, 2, 2.5}));
  CHECK(has_extent(walls, {2, 4.1, 3, 3.1, 0, 2.5}));
  // South: y in [-0.1, 0], cut at x = 2.2 .. 3.0.
  CHECK(has_extent(walls, {-0.1, 2.2, -0.1, 0, 0, 2.5}));
  CHECK(has_extent(walls, {2.2, 3.0, -0.1, 0, 2, 2.5}));
  CHECK(has_extent(walls, {3.0, 4.1, -0.1, 0, 0, 2.5}));
  // East and west span the rectangle's y only (north and south cover the corners).
  CHECK(has_extent(walls, {4, 4.1, 0, 3, 0, 2.5}));
  CHECK(has_extent(walls, {-0.1, 0, 0, 3, 0, 2.5}));
  for (const auto& s : scene.solids)
    if (s.label == "wall") CHECK_FALSE(s.truth);
  // The closed door: a 4 cm leaf in the middle of the south wall's thickness, with truth.
  const auto door = std::find_if(scene.solids.begin(), scene.solids.end(),
                                 [](const sim::Solid& s) { return s.label == "door"; });
  REQUIRE(door != scene.solids.end());
  CHECK(door->truth);
  CHECK(door->id == "door1");
  const Extent d = extent(*door);
  CHECK(d.x0 == doctest::Approx(2.2));
  CHECK(d.x1 == doctest::Approx(3.0));
  CHECK(d.y0 == doctest::Approx(-0.07));
  CHECK(d.y1 == doctest::Approx(-0.03));
  CHECK(d.z1 == doctest::Approx(2.0));
  // Each door has a 5 mm sill over its own wall's footprint, in the room's floor material.
  std::vector<Extent> sills;
  for (const auto& s : scene.solids)
    if (s.label == "threshold") {
      CHECK_FALSE(s.truth);
      sills.push_back(extent(s));
    }
  CHECK(sills.size() == 2);
  CHECK(has_extent(sills, {1, 2, 3, 3.1, 0, 0.005}));
  CHECK(has_extent(sills, {2.2, 3.0, -0.1, 0, 0, 0.005}));
}

TEST_CASE("a door on a shared side opens both rooms' walls") {
  // A: [0, 4] x [0, 3]; B: [4, 7] x [0, 3], 2.4 m high. A's east door, offset 0.5 from the
  // left end seen from inside (facing east, left = north): y in [3 - 0.5 - 1, 3 - 0.5].
  const auto scene = sim::parse_scene(
      kRobot +
          "rooms:\n"
          "  - {label: a, min: [0, 0], max: [4, 3], doors: [{wall: east, offset: 0.5, width: 1}]}\n"
          "  - {label: b, min: [4, 0], max: [7, 3], height: 2.4}\n",
      "s.yaml", ".");
  const auto walls = walls_of(scene);
  // A's east wall (x 4 .. 4.1, 2.6 high) and B's west wall (x 3.9 .. 4, 2.4 high), both cut.
  CHECK(has_extent(walls, {4, 4.1, 0, 1.5, 0, 2.6}));
  CHECK(has_extent(walls, {4, 4.1, 1.5, 2.5, 2.0, 2.6}));
  CHECK(has_extent(walls, {4, 4.1, 2.5, 3, 0, 2.6}));
  CHECK(has_extent(walls, {3.9, 4, 0, 1.5, 0, 2.4}));
  CHECK(has_extent(walls, {3.9, 4, 1.5, 2.5, 2.0, 2.4}));
  CHECK(has_extent(walls, {3.9, 4, 2.5, 3, 0, 2.4}));
  // Walking through the door at 1 m height hits nothing; beside it, both walls.
  for (double x = 3.85; x <= 4.15; x += 0.01) CHECK_FALSE(blocked(walls, x, 2.0, 1.0));
  CHECK(blocked(walls, 3.95, 1.0, 1.0));
  CHECK(blocked(walls, 4.05, 1.0, 1.0));
  CHECK(blocked(walls, 4.05, 2.0, 2.3));  // lintel

  // Rooms 0.1 m apart (the wall thickness): the two walls would coincide; each keeps the half
  // toward its own room (A: x 4.0 .. 4.05, B: 4.05 .. 4.1), with its room's material, and
  // neither enters a room.
  const auto apart =
      sim::parse_scene(kRobot +
                           "rooms:\n"
                           "  - {label: a, min: [0, 0], max: [4, 3], walls: [1, 0, 0],\n"
                           "     doors: [{wall: east, offset: 0.5, width: 1}]}\n"
                           "  - {label: b, min: [4.1, 0], max: [7, 3], walls: [0, 0, 1]}\n",
                       "s.yaml", ".");
  const auto apart_walls = walls_of(apart);
  CHECK(has_extent(apart_walls, {4.0, 4.05, 0, 1.5, 0, 2.6}));
  CHECK(has_extent(apart_walls, {4.0, 4.05, 1.5, 2.5, 2.0, 2.6}));
  CHECK(has_extent(apart_walls, {4.0, 4.05, 2.5, 3, 0, 2.6}));
  CHECK(has_extent(apart_walls, {4.05, 4.1, 0, 1.5, 0, 2.6}));
  CHECK(has_extent(apart_walls, {4.05, 4.1, 1.5, 2.5, 2.0, 2.6}));
  CHECK(has_extent(apart_walls, {4.05, 4.1, 2.5, 3, 0, 2.6}));
  for (const auto& s : apart.solids) {
    const Extent e = extent(s);
    if (std::abs(e.x0 - 4.0) < 1e-9 && std::abs(e.x1 - 4.05) < 1e-9)
      CHECK(s.material.color.x() == 1.0);
    if (std::abs(e.x0 - 4.05) < 1e-9 && std::abs(e.x1 - 4.1) < 1e-9)
      CHECK(s.material.color.z() == 1.0);
  }
  // The north and south walls coincide nowhere: still whole, 0.1 m thick.
  CHECK(has_extent(apart_walls, {-0.1, 4.1, 3, 3.1, 0, 2.6}));
  CHECK(has_extent(apart_walls, {4.0, 7.1, -0.1, 0, 0, 2.6}));
  CHECK(apart_walls.size() == 12);  // per room: three whole sides, the shared one in three pieces
  for (double y = 0.05; y < 3; y += 0.1) {
    CHECK_FALSE(blocked(apart_walls, 3.99, y, 1.0));
    CHECK_FALSE(blocked(apart_walls, 4.11, y, 1.0));
  }
  for (double x = 3.95; x <= 4.15; x += 0.01) CHECK_FALSE(blocked(apart_walls, x, 2.0, 1.0));
}

TEST_CASE("relative paths resolve against the scene file's folder; base files inherit") {
  const fs::path dir = scratch("paths");
  fs::create_directories(dir / "textures");
  REQUIRE(cv::imwrite((dir / "textures" / "poster.png").string(),
                      cv::Mat(4, 3, CV_8UC3, cv::Scalar(0, 128, 255))));
  write(dir / "textures" / "fake.png", "not an image");
  write(dir / "fake.yaml",
        "robot:\n  path: [{t: 0, at: [0, 0]}]\n"
        "furniture:\n  - {center: [0, 0], size: [0.02, 1, 1], image_face: +x,\n"
        "     material: {texture: {image: textures/fake.png}}}\n");
  write(dir / "base.yaml",
        "name: base\nseed: 7\nduration: 12\n"
        "robot:\n  path: [{t: 0, at: [1, 1]}]\n  mounts: {xtion: {position: [0, 0, 1.1]}}\n"
        "rooms:\n  - {label: hall, min: [0, 0], max: [5, 5]}\n"
        "furniture:\n"
        "  - {id: poster, center: [0, 2], size: [0.02, 1, 1], image_face: +x,\n"
        "     material: {texture: {image: textures/poster.png}}}\n"
        "  - {id: chair, center: [2, 2], size: [0.5, 0.5, 0.9]}\n");
  write(dir / "variants" / "moved.yaml",
        "base: ../base.yaml\nname: moved\nreplace_furniture: true\n"
        "furniture:\n  - {id: chair, center: [3, 3], size: [0.5, 0.5, 0.9]}\n"
        "people:\n  - {id: p, path: [{t: 0, at: [2, 2]}]}\n"
        "robot:\n  mounts: {pantilt: {position: [0, 0, 1.4]}}\n");
  write(dir / "variants" / "added.yaml",
        "base: ../base.yaml\nduration: 30\nfurniture:\n  - {id: table, center: [3, 1], size: [1, "
        "1, 0.7]}\n");
  write(dir / "loop.yaml", "base: loop.yaml\nrobot:\n  path: [{t: 0, at: [0, 0]}]\n");

  const auto base = sim::load_scene((dir / "base.yaml").string());
  REQUIRE(base.solids.size() == 2 + 4);  // two pieces, four walls
  CHECK(base.solids[0].material.texture.kind == sim::TextureKind::image);
  CHECK(fs::path(base.solids[0].material.texture.image).is_absolute());
  CHECK(fs::equivalent(base.solids[0].material.texture.image, dir / "textures" / "poster.png"));

  const auto moved = sim::load_scene((dir / "variants" / "moved.yaml").string());
  CHECK(moved.name == "moved");
  CHECK(moved.seed == 7);
  CHECK(moved.duration == 12);
  CHECK(moved.rooms.size() == 1);
  REQUIRE(moved.solids.size() == 1 + 4);
  CHECK(moved.solids[0].id == "chair");
  CHECK(moved.solids[0].center.x() == 3);
  CHECK(moved.people.size() == 1);
  CHECK(moved.robot.path.size() == 1);
  CHECK(moved.robot.mounts.size() == 2);  // mounts merge by name

  const auto added = sim::load_scene((dir / "variants" / "added.yaml").string());
  CHECK(added.name == "base");
  CHECK(added.duration == 30);
  REQUIRE(added.solids.size() == 3 + 4);
  CHECK(added.solids[2].id == "table");

  try {
    sim::load_scene((dir / "fake.yaml").string());
    FAIL("a texture that is no image loaded");
  } catch (const sim::SceneError& e) {
    CHECK(std::string(e.what()).rfind(
              (dir / "fake.yaml").string() + ":5:34: furniture[0].material.texture.image: ", 0) ==
          0);
    CHECK(std::string(e.what()).find("is not an image file OpenCV can read") != std::string::npos);
  }
  try {
    sim::load_scene((dir / "absent.yaml").string());
    FAIL("a missing scene file loaded");
  } catch (const sim::SceneError& e) {
    CHECK(std::string(e.what()).find("absent.yaml: cannot read the scene file") !=
          std::string::npos);
  }

  const std::string loop_error = [&] {
    try {
      sim::load_scene((dir / "loop.yaml").string());
    } catch (const sim::SceneError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  }();
  CHECK(loop_error.find("loop.yaml:1:7: base:") != std::string::npos);
  CHECK(loop_error.find("includes itself") != std::string::npos);

  // A base's relative texture path resolves against the base's folder, not the variant's.
  CHECK(fs::equivalent(added.solids[0].material.texture.image, dir / "textures" / "poster.png"));
}

// Distance from a floor point to a solid's footprint (box rotated by its yaw; cylinder as an
// ellipse approximated by its larger radius, the scenes' cylinders are round).
double footprint_distance(const sim::Solid& s, const sim::Vec2& p) {
  const sim::Vec2 d = p - s.center.head<2>();
  if (s.shape == sim::Solid::Shape::cylinder)
    return d.norm() - 0.5 * std::max(s.size.x(), s.size.y());
  const double c = std::cos(s.yaw), sn = std::sin(s.yaw);
  const sim::Vec2 local(c * d.x() + sn * d.y(), -sn * d.x() + c * d.y());
  const sim::Vec2 outside((std::abs(local.x()) - s.size.x() / 2),
                          (std::abs(local.y()) - s.size.y() / 2));
  return outside.cwiseMax(0.0).norm() + std::min(0.0, outside.maxCoeff());
}

// The nearest obstacle standing on the floor (walls, doors, furniture; not posters or lintels).
std::pair<double, std::string> clearance(const sim::Scene& scene, const sim::Vec2& p) {
  std::pair<double, std::string> nearest{1e9, ""};
  for (const auto& s : scene.solids)
    if (s.center.z() < 0.3 && s.label != "threshold")  // 5 mm door sills are crossed
      nearest = std::min(nearest, {footprint_distance(s, p), s.id});
  return nearest;
}

// In a room, or in the 0.1 m between two rooms' floors (a doorway through a shared wall).
bool near_a_room(const sim::Scene& scene, const sim::Vec2& p) {
  return std::any_of(scene.rooms.begin(), scene.rooms.end(), [&](const sim::Room& r) {
    return (p - p.cwiseMax(r.min).cwiseMin(r.max)).norm() <= 0.1 + 1e-9;
  });
}

// A robot path segment faster than a robot drives (docs/scenes.md: a "cut", e.g. between the
// viewpoints of a training tour) is not a drive: its frames are not meant to be used, so the
// robot's clearance is not checked on it.
constexpr double kRobotCutSpeed = 3.0;  // m/s; a robot base drives at most about 1 m/s
bool in_robot_cut(const sim::Scene& scene, double t) {
  const auto& path = scene.robot.path;
  for (size_t k = 0; k + 1 < path.size(); ++k) {
    if (t < path[k].t || t > path[k + 1].t) continue;
    const double dt = path[k + 1].t - path[k].t;
    if (dt > 0 && (path[k + 1].position - path[k].position).norm() / dt > kRobotCutSpeed)
      return true;
  }
  return false;
}

TEST_CASE("every scene in configs/scenes loads") {
  const fs::path dir = fs::path(SACCADE_SOURCE_DIR) / "configs" / "scenes";
  std::vector<fs::path> files;
  if (fs::is_directory(dir))
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& file : files) {
    CAPTURE(file.string());
    sim::Scene scene;
    CHECK_NOTHROW(scene = sim::load_scene(file.string()));
    CHECK_FALSE(scene.robot.path.empty());
    CHECK(scene.duration > 0);
    // Nobody walks through walls or furniture: the robot keeps 0.25 m, a standing person 0.15 m
    // (half a body depth) from every obstacle, and always stands in a room.
    for (double t = 0; t <= scene.duration; t += 0.1) {
      CAPTURE(t);
      const sim::Vec2 robot = sim::robot_at(scene, t).translation().head<2>();
      const auto [robot_gap, robot_obstacle] = clearance(scene, robot);
      CAPTURE(robot_obstacle);
      if (!in_robot_cut(scene, t)) {
        CHECK(robot_gap >= 0.25);
        CHECK(near_a_room(scene, robot));
      }
      for (const auto& person : scene.people) {
        const auto state = sim::person_at(scene, person, t);
        if (state.sitting) continue;
        const auto [gap, obstacle] = clearance(scene, state.position.head<2>());
        CAPTURE(person.id);
        CAPTURE(obstacle);
        CHECK(gap >= 0.15);
        CHECK(near_a_room(scene, state.position.head<2>()));
        CHECK((state.position.head<2>() - robot).norm() >= 0.6);
      }
    }
  }
}

TEST_CASE("the apartment variants differ from the apartment as their files say") {
  const std::string dir = SACCADE_SOURCE_DIR "/configs/scenes/";
  const auto base = sim::load_scene(dir + "apartment.yaml");
  const auto moved = sim::load_scene(dir + "apartment_rearranged.yaml");
  const auto person = sim::load_scene(dir + "apartment_person.yaml");
  // Same rooms, walls and tour; at least five pieces moved or turned, none lost.
  CHECK(moved.rooms.size() == 4);
  CHECK(moved.solids.size() == base.solids.size());
  CHECK(moved.robot.path.size() == base.robot.path.size());
  int changed = 0;
  for (const auto& b : base.solids) {
    const auto m = std::find_if(moved.solids.begin(), moved.solids.end(),
                                [&](const sim::Solid& s) { return s.id == b.id; });
    REQUIRE(m != moved.solids.end());
    if ((m->center - b.center).norm() > 0.05 || std::abs(m->yaw - b.yaw) > 0.05) ++changed;
  }
  CHECK(changed >= 5);
  CHECK(base.people.empty());
  REQUIRE(person.people.size() == 1);
  CHECK(person.solids.size() == base.solids.size());
  CHECK(person.duration == base.duration);
}

TEST_CASE("the annotated example in docs/scenes.md loads") {
  std::ifstream in(SACCADE_SOURCE_DIR "/docs/scenes.md");
  REQUIRE(in);
  std::string line, example;
  bool inside = false, done = false;
  while (!done && std::getline(in, line)) {
    if (!inside && line == "## Example (annotated)")
      inside = true;
    else if (inside && line == "```yaml")
      example = "\n";
    else if (inside && !example.empty() && line == "```")
      done = true;
    else if (!example.empty())
      example += line + "\n";
  }
  REQUIRE(done);
  const auto scene = sim::parse_scene(example, "scenes.md", SACCADE_SOURCE_DIR "/configs/scenes");
  CHECK(scene.name == "example");
  CHECK(scene.solids.size() == 3 + 6 + 1);  // three pieces; walls: east in three; one sill
  CHECK(scene.solids[0].id == "box1");
  CHECK(scene.people.at(0).head.at(1).look_at_robot);
  CHECK(scene.rooms.at(0).walls.texture.kind == sim::TextureKind::noise);
}
