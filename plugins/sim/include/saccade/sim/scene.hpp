// The scene model of the simulator: rooms, walls, furniture, people, sound sources, lighting and
// the robot with its sensor mounts, all as plain data, plus the loader of scene files
// (configs/scenes/*.yaml, schema in docs/scenes.md) and the state of everything at a time t.
//
// Frames: the world frame has x east, y north, z up, in metres, with the floor at z = 0. Yaw is
// counter-clockwise about +z from +x; pitch is about the body's left axis, positive looking
// down; roll about the forward axis. The robot frame has x forward, y left, z up with its
// origin on the floor under the robot's centre. A mount frame is given in the robot frame; a
// sensor looks along the mount's +x. Camera optical frames follow OpenCV (x right, y down,
// z forward); see render.hpp.
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::sim {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Iso3 = Eigen::Isometry3d;

// A scene file that cannot be used: `what()` is "file:line:column: message".
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Procedural surface pattern, evaluated in surface coordinates (u, v) in metres.
enum class TextureKind {
  flat,     // the base color only
  noise,    // band-limited value noise (several octaves) between color and color2
  stripes,  // stripes of width `scale` along u
  checker,  // squares of side `scale`
  wood,     // rings and grain along u
  brick,    // bricks scale x scale/2 with mortar in color2
  image     // an image file stretched over the face (posters, signs); `image` is its path
};

struct Texture {
  TextureKind kind = TextureKind::flat;
  Vec3 color2{0.0, 0.0, 0.0};  // second color, linear RGB in [0, 1]
  double scale = 0.05;         // feature size in metres (noise cell, stripe, square, brick)
  double contrast = 0.3;       // 0..1: how far the pattern moves from color toward color2
  std::string image;           // absolute path (the loader resolves it against the scene file)
};

struct Material {
  Vec3 color{0.6, 0.6, 0.6};  // albedo, linear RGB in [0, 1]
  Texture texture;
  double reflectance = 0.5;  // laser (near-infrared) reflectance in [0, 1]; > 1 = retroreflector
};

// Named points in time, linearly interpolated; before the first key the first value holds,
// after the last the last.
template <typename T>
struct Key {
  double t = 0.0;  // seconds of scene time
  T value{};
};

struct Waypoint {
  double t = 0.0;       // seconds
  Vec2 position{0, 0};  // on the floor, world frame
  // Facing direction (rad). Unset: facing the direction of travel (toward the next waypoint,
  // or kept from the previous segment when standing still).
  std::optional<double> yaw;
  // Posture from this waypoint on.
  enum class Posture { standing, sitting } posture = Posture::standing;
};

struct HeadKey {
  double t = 0.0;
  double yaw = 0.0;    // rad, relative to the body's facing direction (+ = turned left)
  double pitch = 0.0;  // rad, + = looking down
  // When set, the head turns to look at this world point (e.g. the robot's camera) and `yaw`,
  // `pitch` are offsets added to that direction. The robot's camera is its first mount of
  // pantilt, bumblebee, xtion, else 1.2 m above the robot's origin.
  bool look_at_robot = false;
};

struct Utterance {
  double start = 0.0;  // seconds
  double end = 0.0;    // seconds; the text is repeated (with `gap` between) until end
  std::string text;    // what is said (synthesized with espeak-ng), or
  std::string wav;     // a sound file to play instead (absolute path)
  double gap = 0.3;    // seconds of silence between repetitions
};

struct Voice {
  std::string espeak_voice = "en";  // espeak-ng -v
  int pitch = 50;                   // espeak-ng -p, 0..99
  int speed = 160;                  // espeak-ng -s, words per minute
  double level_db = 60.0;           // sound pressure level at 1 m, dB SPL (speech ≈ 60)
};

// Unscripted movement on top of the scripted keys: arm gestures, glances and weight shifts
// that start at random times drawn from the scene's seed (docs/scenes.md, "Idle behaviour").
// Off by default, so a scripted scene renders exactly as written.
struct Idle {
  bool enabled = false;
  double gestures = 0.8;  // arm gestures started per second while speaking, 0..4
  double fidgets = 0.1;   // arm movements started per second while silent, 0..4
  double glances = 0.3;   // head reorientations per second, 0..4
  double shifts = 0.1;    // weight shifts per second while standing still, 0..4
};

struct Person {
  std::string id;      // unique in the scene
  double height = 1.75;        // standing, top of head, metres
  double shoulder_width = 0.45;
  double body_depth = 0.25;
  double head_width = 0.16;    // ear to ear
  double head_height = 0.23;   // chin to crown
  Vec3 skin{0.80, 0.60, 0.48};
  Vec3 hair{0.15, 0.10, 0.07};
  Material shirt;      // torso
  Material trousers;   // legs
  std::vector<Waypoint> path;        // at least one
  std::vector<HeadKey> head;         // may be empty: head straight ahead
  Voice voice;
  std::vector<Utterance> speech;     // speaking intervals
  Idle idle;
};

// Boxes and cylinders standing on (or above) the floor; yaw about the vertical axis.
struct Solid {
  enum class Shape { box, cylinder } shape = Shape::box;
  std::string id;     // unique in the scene (generated "box3" when the file gives none)
  std::string label;  // class label for truth: "chair", "bin", "door", "sign", "poster", "wall"
  Vec3 center{0, 0, 0};  // centre of the bottom face, world frame
  Vec3 size{1, 1, 1};    // box: x, y, z extents; cylinder: diameter x, diameter y, height z
  double yaw = 0.0;
  Material material;
  // For thin boxes with an image: which face shows the texture.image (+x, -x, +y, -y).
  std::string image_face;
  bool truth = true;  // reported on truth ports (walls are not, unless they ask)
};

struct Door {
  std::string wall;      // north, south, east, west
  double offset = 0.5;   // metres from the wall's left end (seen from inside) to the opening
  double width = 0.9;
  double height = 2.0;
  bool open = true;      // closed doors are a box in the opening, label "door"
  Material material;     // of a closed door leaf
};

struct Room {
  std::string label;        // "living room", "kitchen", ...; the room truth label
  Vec2 min{0, 0}, max{4, 4};  // floor rectangle, world frame
  double height = 2.6;      // ceiling height
  Material floor, ceiling, walls;
  // Walls are generated on the rectangle's four sides (thickness 0.1 m, outside the rectangle)
  // unless `walls_auto` is false; doors cut openings in them.
  bool walls_auto = true;
  std::vector<Door> doors;
};

struct SoundSource {
  std::string id;
  Vec3 position{0, 0, 1};
  enum class Kind { noise, tone, wav, speech } kind = Kind::noise;
  double frequency = 440.0;  // tone
  std::string wav;           // wav: absolute path
  std::string text;          // speech
  Voice voice;
  double level_db = 50.0;    // dB SPL at 1 m
  std::vector<std::pair<double, double>> active;  // intervals [start, end); empty = always
};

struct Mount {
  Vec3 position{0, 0, 1};  // robot frame
  double yaw = 0.0, pitch = 0.0, roll = 0.0;  // rad, robot frame
};

struct RobotKey {
  double t = 0.0;
  Vec2 position{0, 0};
  double yaw = 0.0;
};

struct Robot {
  std::vector<RobotKey> path;  // at least one
  // Named sensor mounts: "xtion", "bumblebee", "sick3d", "pantilt", "microphones".
  std::map<std::string, Mount> mounts;
  double microphone_spacing = 0.1475;  // metres, along the mount's y axis
  double ego_noise_db = 40.0;          // fan and motor noise at the microphones, dB SPL
};

struct Scene {
  std::string name;
  std::string path;         // the file it was loaded from
  uint64_t seed = 1;        // every random choice derives from it
  double duration = 10.0;   // seconds; drivers end their stream there unless looping
  std::vector<Room> rooms;
  std::vector<Solid> solids;   // furniture, signs, posters, explicit walls, generated walls
  std::vector<Person> people;
  std::vector<SoundSource> sounds;
  std::vector<Key<double>> illumination;  // global light gain over time (1 = nominal)
  double ambient = 0.35;                  // ambient share of the light
  Vec3 light_direction{0.3, 0.2, -1.0};   // direction the light travels (world), normalized
  double room_noise_db = 30.0;            // diffuse room noise, dB SPL
  Robot robot;
};

// Loads and validates a scene file. Relative paths inside it resolve against its folder.
// Throws SceneError("file:line:column: what is wrong").
Scene load_scene(const std::string& path);
// The same from YAML text; `name` is used as the file name in messages and `base_dir` for
// relative paths.
Scene parse_scene(const std::string& yaml, const std::string& name, const std::string& base_dir);

// --- state at a time -------------------------------------------------------------------------

struct PersonState {
  Vec3 position{0, 0, 0};  // on the floor, world
  double body_yaw = 0.0;   // facing direction, world
  bool sitting = false;
  double top = 1.75;       // z of the top of the head (lower when sitting)
  Vec3 head_center{0, 0, 1.6};
  Mat3 head_rotation = Mat3::Identity();  // head frame (x forward, y left, z up) in world
  double head_yaw_world = 0.0;            // world yaw of the face direction
  double head_pitch = 0.0;                // + = looking down
  bool speaking = false;
  const Utterance* utterance = nullptr;   // the one in progress, if speaking
  // Walking: the legs' swing from the vertical (rad, + = left leg forward, right leg back; the
  // arms swing the other way), a sine of the distance walked; 0 when standing or sitting.
  double gait_swing = 0.0;
  // Idle behaviour (Person::idle), per arm ([0] left, [1] right): the upper arm's forward
  // raise beyond the gait swing and the forearm's flexion at the elbow (rad); 0 hangs straight.
  double arm_raise[2] = {0.0, 0.0};
  double forearm_flex[2] = {0.0, 0.0};
};

PersonState person_at(const Scene& scene, const Person& person, double t);
Iso3 robot_at(const Scene& scene, double t);                    // world_T_robot
Iso3 mount_pose(const Scene& scene, const std::string& mount, double t);  // world_T_mount
double illumination_at(const Scene& scene, double t);
// The room whose rectangle contains the point, or nullptr.
const Room* room_at(const Scene& scene, const Vec2& xy);

// Deterministic random streams: one per (seed, stream name, index), independent of call order.
uint64_t stream_seed(uint64_t scene_seed, const std::string& stream, uint64_t index);

}  // namespace saccade::sim
