// The state of a scene at a time t: where each person stands and looks, whether they speak,
// where the robot and its sensor mounts are, the light level and the room at a point; and the
// deterministic seeding of every random stream. Everything is a pure function of (scene, t).
#include "saccade/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

namespace saccade::sim {
namespace {


double wrap_angle(double a) {
  a = std::fmod(a + std::numbers::pi, 2.0 * std::numbers::pi);
  if (a < 0) a += 2.0 * std::numbers::pi;
  return a - std::numbers::pi;
}

// Linear interpolation of angles along the shorter way round.
double lerp_angle(double a, double b, double f) { return a + f * wrap_angle(b - a); }

// Index i of the segment [keys[i], keys[i+1]] holding t, and the fraction within it; t before
// the first key gives (0, 0), after the last (last, 0).
template <typename K>
std::pair<size_t, double> locate(const std::vector<K>& keys, double t) {
  if (keys.empty() || t <= keys.front().t) return {0, 0.0};
  if (t >= keys.back().t) return {keys.size() - 1, 0.0};
  const auto next = std::upper_bound(keys.begin(), keys.end(), t,
                                     [](double v, const K& k) { return v < k.t; });
  const size_t i = size_t(next - keys.begin()) - 1;
  const double span = keys[i + 1].t - keys[i].t;
  return {i, span > 0 ? (t - keys[i].t) / span : 0.0};
}

bool moves(const Waypoint& a, const Waypoint& b) { return (b.position - a.position).norm() > 1e-6; }
double travel_yaw(const Waypoint& a, const Waypoint& b) {
  const Vec2 d = b.position - a.position;
  return std::atan2(d.y(), d.x());
}

// Facing direction while at or after waypoint i (not moving): its own yaw, else the direction of
// the last segment travelled, else +x.
// Leg swing while walking between waypoints i and i + 1 at fraction f: a stride (two steps)
// of 0.8 body heights, a swing of 25° at 1.2 m/s and above, less when slower (a stroll swings
// less), so the legs and arms move as a real walker's do rather than gliding with the body.
double gait_swing(const std::vector<Waypoint>& path, size_t i, double f, double height) {
  double walked = 0.0;
  for (size_t j = 1; j <= i; ++j) walked += (path[j].position - path[j - 1].position).norm();
  const double segment = (path[i + 1].position - path[i].position).norm();
  walked += f * segment;
  const double duration = path[i + 1].t - path[i].t;
  const double speed = duration > 0 ? segment / duration : 0.0;
  const double amplitude = 25.0 * M_PI / 180.0 * std::min(1.0, speed / 1.2);
  const double stride = 0.8 * height;
  return amplitude * std::sin(2.0 * M_PI * walked / stride);
}

double resting_yaw(const std::vector<Waypoint>& path, size_t i) {
  if (path[i].yaw) return *path[i].yaw;
  for (size_t j = i; j > 0; --j)
    if (moves(path[j - 1], path[j])) return travel_yaw(path[j - 1], path[j]);
  return 0.0;
}

// Where people look when told to look at the robot: its camera.
Vec3 robot_eye(const Scene& scene, double t) {
  for (const char* mount : {"pantilt", "bumblebee", "xtion"})
    if (scene.robot.mounts.count(mount)) return mount_pose(scene, mount, t).translation();
  Iso3 robot = robot_at(scene, t);
  return robot * Vec3(0, 0, 1.2);
}

uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// The utterance in progress at t, or nullptr.
const Utterance* utterance_at(const Person& person, double t) {
  for (const Utterance& u : person.speech)
    if (t >= u.start && t < u.end) return &u;
  return nullptr;
}
bool speaking_at(const Person& person, double t) { return utterance_at(person, t) != nullptr; }

// 0 before `start`, a raised-cosine rise over `ramp`, 1 for `hold`, a fall over `ramp`.
double bump(double t, double start, double hold, double ramp) {
  const double x = t - start;
  if (x <= 0.0 || x >= 2.0 * ramp + hold) return 0.0;
  if (x < ramp) return 0.5 - 0.5 * std::cos(M_PI * x / ramp);
  if (x <= ramp + hold) return 1.0;
  return 0.5 + 0.5 * std::cos(M_PI * (x - ramp - hold) / ramp);
}

// The draws of one idle slot: splitmix64 steps from the slot's stream seed (seeding a Mersenne
// Twister per slot, as Random does, made person_at 45 times slower: 38 µs a call).
class SlotDraws {
 public:
  explicit SlotDraws(uint64_t seed) : state_(seed) {}
  double uniform() {
    const uint64_t bits = splitmix64(state_);
    state_ += 0x9e3779b97f4a7c15ull;
    return double(bits >> 11) * 0x1.0p-53;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  uint64_t state_;
};

// The events of a Poisson process that started in [t - lookback, t]: time is cut into slots of
// kIdleSlot seconds, and each slot holds at most one event, with probability rate × kIdleSlot,
// drawn from its own random stream, so the events are a pure function of (seed, stream, slot)
// and do not depend on which times were asked before. `event(start, random)` draws the rest.
constexpr double kIdleSlot = 0.25;  // rates are capped at 1 / kIdleSlot = 4 per second
template <typename RateAt, typename Event>
void idle_events(uint64_t seed, const std::string& stream, double t, double lookback,
                 RateAt rate_at, Event event) {
  const auto first = int64_t(std::floor(std::max(0.0, t - lookback) / kIdleSlot));
  const auto last = int64_t(std::floor(std::max(0.0, t) / kIdleSlot));
  for (int64_t k = first; k <= last; ++k) {
    SlotDraws random(stream_seed(seed, stream, uint64_t(k)));
    const double start = (double(k) + random.uniform()) * kIdleSlot;
    const double chance = random.uniform();
    if (start > t || chance >= rate_at(start) * kIdleSlot) continue;
    event(start, random);
  }
}

// Gestures: one arm (or, one time in five, both) rises forward at the shoulder by 10–30° while
// the forearm bends by 35–80°, bringing the hand in front of the body, holds, and falls back; a
// rise takes 0.35 s (a hand at about 1 m/s, as in a speaker's gesture strokes).
// Glances: the head turns by 6–20° in yaw and up to ±6° in pitch within 0.25 s and stays
// 0.5–2.5 s; half as far while speaking, when people keep looking at their listener.
// Weight shifts: the standing body moves 2–4 cm sideways over 0.8 s and stays 2–6 s.
void apply_idle(const Scene& scene, const Person& person, double t, bool walking,
                PersonState& s, double& head_yaw, double& head_pitch) {
  const Idle& idle = person.idle;
  const std::string stream = "idle/" + person.id;
  idle_events(
      scene.seed, stream + "/gesture", t, 2.0 * 0.35 + 1.2,
      [&](double at) { return speaking_at(person, at) ? idle.gestures : idle.fidgets; },
      [&](double start, SlotDraws& r) {
        const double which = r.uniform();
        const double raise = r.uniform(0.17, 0.52), flex = r.uniform(0.6, 1.4);
        const double silent_hold = speaking_at(person, start) ? 0.0 : 0.6;
        const double b = bump(t, start, r.uniform(0.2, 0.6) + silent_hold, 0.35);
        for (int arm = 0; arm < 2; ++arm) {
          if (which < 0.4 && arm == 1) continue;
          if (which >= 0.4 && which < 0.8 && arm == 0) continue;
          s.arm_raise[arm] = std::max(s.arm_raise[arm], b * raise);
          s.forearm_flex[arm] = std::max(s.forearm_flex[arm], b * flex);
        }
      });
  idle_events(
      scene.seed, stream + "/glance", t, 2.0 * 0.25 + 2.5, [&](double) { return idle.glances; },
      [&](double start, SlotDraws& r) {
        const double scale = speaking_at(person, start) ? 0.5 : 1.0;
        const double yaw = (r.uniform() < 0.5 ? -1.0 : 1.0) * r.uniform(0.10, 0.35) * scale;
        const double pitch = r.uniform(-0.1, 0.1) * scale;
        const double b = bump(t, start, r.uniform(0.5, 2.5), 0.25);
        head_yaw += b * yaw;
        head_pitch += b * pitch;
      });
  if (s.sitting || walking) return;
  double shift = 0.0;
  idle_events(
      scene.seed, stream + "/shift", t, 2.0 * 0.8 + 6.0, [&](double) { return idle.shifts; },
      [&](double start, SlotDraws& r) {
        const double side = (r.uniform() < 0.5 ? -1.0 : 1.0) * r.uniform(0.02, 0.04);
        shift += bump(t, start, r.uniform(2.0, 6.0), 0.8) * side;
      });
  s.position += shift * Vec3(-std::sin(s.body_yaw), std::cos(s.body_yaw), 0.0);
}

}  // namespace

uint64_t stream_seed(uint64_t scene_seed, const std::string& stream, uint64_t index) {
  uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a of the stream name
  for (unsigned char c : stream) h = (h ^ c) * 0x100000001b3ull;
  return splitmix64(splitmix64(splitmix64(scene_seed) ^ h) ^ index);
}

Iso3 robot_at(const Scene& scene, double t) {
  Iso3 pose = Iso3::Identity();
  const auto& path = scene.robot.path;
  if (path.empty()) return pose;
  const auto [i, f] = locate(path, t);
  const RobotKey& a = path[i];
  const RobotKey& b = path[std::min(i + 1, path.size() - 1)];
  const Vec2 xy = a.position + f * (b.position - a.position);
  pose.translation() = Vec3(xy.x(), xy.y(), 0.0);
  pose.linear() = Eigen::AngleAxisd(lerp_angle(a.yaw, b.yaw, f), Vec3::UnitZ()).toRotationMatrix();
  return pose;
}

Iso3 mount_pose(const Scene& scene, const std::string& mount, double t) {
  const auto it = scene.robot.mounts.find(mount);
  if (it == scene.robot.mounts.end()) {
    std::string known;
    for (const auto& [name, m] : scene.robot.mounts) known += (known.empty() ? "" : ", ") + name;
    throw std::runtime_error("scene '" + scene.name + "' has no sensor mount '" + mount +
                             "' (its robot has: " + (known.empty() ? "none" : known) + ")");
  }
  const Mount& m = it->second;
  Iso3 robot_T_mount = Iso3::Identity();
  robot_T_mount.translation() = m.position;
  robot_T_mount.linear() = (Eigen::AngleAxisd(m.yaw, Vec3::UnitZ()) *
                            Eigen::AngleAxisd(m.pitch, Vec3::UnitY()) *
                            Eigen::AngleAxisd(m.roll, Vec3::UnitX()))
                               .toRotationMatrix();
  return robot_at(scene, t) * robot_T_mount;
}

double illumination_at(const Scene& scene, double t) {
  const auto& keys = scene.illumination;
  if (keys.empty()) return 1.0;
  const auto [i, f] = locate(keys, t);
  const double a = keys[i].value;
  const double b = keys[std::min(i + 1, keys.size() - 1)].value;
  return a + f * (b - a);
}

const Room* room_at(const Scene& scene, const Vec2& xy) {
  for (const Room& room : scene.rooms)
    if (xy.x() >= room.min.x() && xy.x() <= room.max.x() && xy.y() >= room.min.y() &&
        xy.y() <= room.max.y())
      return &room;
  return nullptr;
}

PersonState person_at(const Scene& scene, const Person& person, double t) {
  PersonState s;
  bool walking = false;
  const auto& path = person.path;
  if (!path.empty()) {
    const auto [i, f] = locate(path, t);
    const Waypoint& a = path[i];
    const Waypoint& b = path[std::min(i + 1, path.size() - 1)];
    const Vec2 xy = a.position + f * (b.position - a.position);
    s.position = Vec3(xy.x(), xy.y(), 0.0);
    if (f > 0.0 && moves(a, b)) {
      walking = true;
      s.body_yaw = travel_yaw(a, b);
      s.gait_swing = gait_swing(path, i, f, person.height);
    } else if (f > 0.0 && a.yaw && b.yaw) {
      s.body_yaw = lerp_angle(*a.yaw, *b.yaw, f);  // turning on the spot
    } else {
      s.body_yaw = resting_yaw(path, i);
    }
    s.sitting = a.posture == Waypoint::Posture::sitting;
  }
  // Idle movement is drawn before the head is placed: a weight shift moves the whole body.
  double idle_yaw = 0.0, idle_pitch = 0.0;
  if (person.idle.enabled) apply_idle(scene, person, t, walking, s, idle_yaw, idle_pitch);
  // A seated person's crown is about 0.74 of their standing height above the floor.
  s.top = s.sitting ? 0.74 * person.height : person.height;
  const Vec3 forward(std::cos(s.body_yaw), std::sin(s.body_yaw), 0.0);
  s.head_center = s.position + 0.02 * forward + Vec3(0, 0, s.top - 0.5 * person.head_height);

  // Head direction: every key gives a world yaw and a pitch; interpolate between the two keys.
  auto key_direction = [&](const HeadKey& k) {
    if (!k.look_at_robot) return std::pair<double, double>{s.body_yaw + k.yaw, k.pitch};
    const Vec3 d = robot_eye(scene, t) - s.head_center;
    const double horizontal = std::hypot(d.x(), d.y());
    return std::pair<double, double>{std::atan2(d.y(), d.x()) + k.yaw,
                                     std::atan2(-d.z(), horizontal) + k.pitch};
  };
  double yaw = s.body_yaw, pitch = 0.0;
  if (!person.head.empty()) {
    const auto [i, f] = locate(person.head, t);
    const auto [ya, pa] = key_direction(person.head[i]);
    const auto [yb, pb] = key_direction(person.head[std::min(i + 1, person.head.size() - 1)]);
    yaw = lerp_angle(ya, yb, f);
    pitch = pa + f * (pb - pa);
  }
  yaw += idle_yaw;
  pitch += idle_pitch;
  s.head_yaw_world = wrap_angle(yaw);
  s.head_pitch = pitch;
  s.head_rotation = (Eigen::AngleAxisd(s.head_yaw_world, Vec3::UnitZ()) *
                     Eigen::AngleAxisd(s.head_pitch, Vec3::UnitY()))
                        .toRotationMatrix();

  s.utterance = utterance_at(person, t);
  s.speaking = s.utterance != nullptr;
  return s;
}

}  // namespace saccade::sim
