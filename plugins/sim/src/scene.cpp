// The scene file loader (schema in docs/scenes.md): reads YAML with yaml-cpp, checks every key,
// type and range, converts degrees to radians and sRGB hex colors to linear RGB, resolves
// relative paths against the scene file's folder, applies `base:` inheritance, generates ids
// for unnamed solids and the walls of each room (split around door openings). The first
// problem found is thrown as SceneError "file:line:column: message" (yaml-cpp marks are
// 0-based; messages are 1-based).
#include "saccade/sim/scene.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

namespace saccade::sim {

namespace {

namespace fs = std::filesystem;

constexpr double kWallThickness = 0.1;
constexpr double kDoorLeafThickness = 0.04;
constexpr double kSillHeight = 0.005;

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

// Where a problem is: "file:line:column", or just "file" when yaml-cpp gives no mark.
std::string location(const std::string& file, const YAML::Mark& mark) {
  if (mark.is_null() || mark.line < 0) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

// Levenshtein distance for did-you-mean; the host's did_you_mean is not linked into saccade_sim.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

std::string did_you_mean(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_distance = std::max<size_t>(2, word.size() / 3) + 1;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_distance) best_distance = d, best = c;
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

std::string join(const std::vector<std::string>& words) {
  std::string out;
  for (const auto& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

const char* type_name(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Scalar:
      return "a scalar";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an undefined value";
  }
}

std::string format_number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Solids as they are read, with where they came from for duplicate-id messages.
struct Placed {
  Solid solid;
  std::string where;
};
struct PlacedPerson {
  Person person;
  std::string where;
};
struct PlacedSound {
  SoundSource sound;
  std::string where;
};
struct PlacedRoom {
  Room room;
  std::array<std::optional<Material>, 4> side_materials;  // south, east, north, west
  std::string where;
};

// A scene being assembled from a file and its bases; walls and ids are made at the end.
struct Draft {
  Scene scene;  // scalars and robot; rooms/solids/people/sounds live below until finished
  std::vector<PlacedRoom> rooms;
  std::vector<Placed> furniture;
  std::vector<PlacedPerson> people;
  std::vector<PlacedSound> sounds;
  bool has_robot_path = false;
  std::string robot_where;  // the robot key, or the file when there is none
};

class Reader {
 public:
  Reader(std::string file, fs::path base_dir)
      : file_(std::move(file)), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& message) const {
    throw SceneError(location(file_, n.IsDefined() ? n.Mark() : YAML::Mark::null_mark()) + ": " +
                     message);
  }

  // Checks that `n` is a map whose keys are all in `allowed` (and none repeats).
  void keys(const YAML::Node& n, const std::string& what,
            const std::vector<std::string>& allowed) const {
    if (!n.IsMap())
      fail(n, what + ": expected a map with keys from " + join(allowed) + ", got " + type_name(n) +
                  (n.IsScalar() ? " '" + n.Scalar() + "'" : ""));
    std::set<std::string> seen;
    for (const auto& entry : n) {
      const YAML::Node key = entry.first;
      if (!key.IsScalar()) fail(key, what + ": keys must be names");
      const std::string& k = key.Scalar();
      if (!seen.insert(k).second) fail(key, what + ": duplicate key '" + k + "'");
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
        fail(key, what + ": unknown key '" + k + "'" + did_you_mean(k, allowed) +
                      "; allowed: " + join(allowed));
    }
  }

  // The value node of a key whose presence is required.
  YAML::Node required(const YAML::Node& map, const char* key, const std::string& what) const {
    YAML::Node v = map[key];
    if (!v.IsDefined()) fail(map, what + ": missing key '" + key + "'");
    return v;
  }

  double number(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + ": expected a number, got " + type_name(n));
    std::string t = n.Scalar();
    if (!t.empty() && t[0] == '+') t.erase(0, 1);
    double v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size() || !std::isfinite(v))
      fail(n, what + ": expected a number, got '" + n.Scalar() + "'");
    return v;
  }

  double number(const YAML::Node& n, const std::string& what, double lo, double hi) const {
    const double v = number(n, what);
    if (v < lo || v > hi)
      fail(n, what + " must be in [" + format_number(lo) + ", " + format_number(hi) + "], got " +
                  format_number(v));
    return v;
  }

  double positive(const YAML::Node& n, const std::string& what, double hi = 1e6) const {
    const double v = number(n, what);
    if (!(v > 0) || v > hi)
      fail(n, what + " must be > 0 and <= " + format_number(hi) + ", got " + format_number(v));
    return v;
  }

  int64_t integer(const YAML::Node& n, const std::string& what, int64_t lo, int64_t hi) const {
    if (!n.IsScalar()) fail(n, what + ": expected an integer, got " + type_name(n));
    const std::string& t = n.Scalar();
    int64_t v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
      fail(n, what + ": expected an integer, got '" + t + "'");
    if (v < lo || v > hi)
      fail(n, what + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                  std::to_string(v));
    return v;
  }

  uint64_t unsigned_integer(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) fail(n, what + ": expected an integer, got " + type_name(n));
    const std::string& t = n.Scalar();
    uint64_t v = 0;
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || r.ec != std::errc() || r.ptr != t.data() + t.size())
      fail(n, what + ": expected a non-negative integer, got '" + t + "'");
    return v;
  }

  bool boolean(const YAML::Node& n, const std::string& what) const {
    if (n.IsScalar()) {
      if (n.Scalar() == "true") return true;
      if (n.Scalar() == "false") return false;
    }
    fail(n, what + ": expected true or false, got " +
                (n.IsScalar() ? "'" + n.Scalar() + "'" : std::string(type_name(n))));
  }

  std::string text(const YAML::Node& n, const std::string& what, bool allow_empty = false) const {
    if (!n.IsScalar()) fail(n, what + ": expected a string, got " + type_name(n));
    if (!allow_empty && n.Scalar().empty()) fail(n, what + ": must not be empty");
    return n.Scalar();
  }

  std::string choice(const YAML::Node& n, const std::string& what,
                     const std::vector<std::string>& allowed) const {
    const std::string v = text(n, what);
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end())
      fail(n, what + ": '" + v + "' is not one of " + join(allowed) + did_you_mean(v, allowed));
    return v;
  }

  std::vector<double> numbers(const YAML::Node& n, const std::string& what, size_t min_count,
                              size_t max_count) const {
    const std::string count = min_count == max_count
                                  ? std::to_string(min_count)
                                  : std::to_string(min_count) + " or " + std::to_string(max_count);
    if (!n.IsSequence() || n.size() < min_count || n.size() > max_count)
      fail(n, what + ": expected a list of " + count + " numbers, got " +
                  (n.IsSequence() ? std::to_string(n.size()) + " items" : type_name(n)));
    std::vector<double> out;
    for (size_t i = 0; i < n.size(); ++i)
      out.push_back(number(n[i], what + "[" + std::to_string(i) + "]"));
    return out;
  }

  Vec2 vec2(const YAML::Node& n, const std::string& what) const {
    const auto v = numbers(n, what, 2, 2);
    return {v[0], v[1]};
  }
  Vec3 vec3(const YAML::Node& n, const std::string& what) const {
    const auto v = numbers(n, what, 3, 3);
    return {v[0], v[1], v[2]};
  }

  // An existing file, relative paths against the scene file's folder; returned absolute.
  std::string existing_file(const YAML::Node& n, const std::string& what) const {
    const fs::path given = text(n, what);
    const fs::path path = given.is_absolute() ? given : base_dir_ / given;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec))
      fail(n, what + ": no such file '" + path.lexically_normal().string() + "'");
    return fs::absolute(path).lexically_normal().string();
  }

  // [r, g, b] linear in 0..1, or "#rrggbb" sRGB.
  Vec3 color(const YAML::Node& n, const std::string& what) const {
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      const bool hex =
          s.size() == 7 && s[0] == '#' &&
          std::all_of(s.begin() + 1, s.end(), [](char c) { return std::isxdigit(uint8_t(c)); });
      if (!hex) fail(n, what + ": expected [r, g, b] in 0..1 or \"#rrggbb\", got '" + s + "'");
      Vec3 linear;
      for (int i = 0; i < 3; ++i) {
        const double c = std::stoi(s.substr(1 + 2 * i, 2), nullptr, 16) / 255.0;
        linear[i] = c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
      }
      return linear;
    }
    if (!n.IsSequence() || n.size() != 3)
      fail(n, what + ": expected [r, g, b] in 0..1 or \"#rrggbb\", got " + type_name(n));
    Vec3 c;
    for (int i = 0; i < 3; ++i) c[i] = number(n[i], what + "[" + std::to_string(i) + "]", 0.0, 1.0);
    return c;
  }

  Texture texture(const YAML::Node& n, const std::string& what, Texture t) const {
    static const std::vector<std::string> kinds = {"flat", "noise", "stripes", "checker",
                                                   "wood", "brick", "image"};
    auto kind_of = [&](const YAML::Node& k) {
      return static_cast<TextureKind>(
          std::find(kinds.begin(), kinds.end(), choice(k, what + ".kind", kinds)) - kinds.begin());
    };
    if (n.IsScalar()) {  // shorthand: just the kind
      t.kind = kind_of(n);
      if (t.kind == TextureKind::image)
        fail(n, what + ": an image texture needs {kind: image, image: FILE}");
      return t;
    }
    keys(n, what, {"kind", "color2", "scale", "contrast", "image"});
    if (n["image"]) {
      t.image = existing_file(n["image"], what + ".image");
      if (!cv::haveImageReader(t.image))
        fail(n["image"], what + ".image: '" + t.image + "' is not an image file OpenCV can read");
      t.kind = TextureKind::image;
    }
    if (n["kind"]) t.kind = kind_of(n["kind"]);
    if (n["color2"]) t.color2 = color(n["color2"], what + ".color2");
    if (n["scale"]) t.scale = positive(n["scale"], what + ".scale", 100.0);
    if (n["contrast"]) t.contrast = number(n["contrast"], what + ".contrast", 0.0, 1.0);
    if (t.kind == TextureKind::image && t.image.empty())
      fail(n, what + ": kind image needs an 'image' file");
    if (t.kind != TextureKind::image && !t.image.empty())
      fail(n["kind"], what + ": 'image' is only used with kind image");
    return t;
  }

  // A map {color, texture, reflectance}, or the color alone as shorthand.
  Material material(const YAML::Node& n, const std::string& what, Material m = {}) const {
    if (n.IsSequence() || (n.IsScalar() && !n.Scalar().empty() && n.Scalar()[0] == '#')) {
      m.color = color(n, what);
      return m;
    }
    keys(n, what, {"color", "texture", "reflectance"});
    if (n["color"]) m.color = color(n["color"], what + ".color");
    if (n["texture"]) m.texture = texture(n["texture"], what + ".texture", m.texture);
    if (n["reflectance"])
      m.reflectance = number(n["reflectance"], what + ".reflectance", 0.0, 100.0);
    return m;
  }

  void increasing(const YAML::Node& n, double previous, double t, size_t index,
                  const std::string& what) const {
    if (index > 0 && !(t > previous))
      fail(n, what + ": times must increase, got " + format_number(t) + " after " +
                  format_number(previous));
  }

  Room room(const YAML::Node& n, const std::string& what, PlacedRoom& placed) const {
    keys(n, what,
         {"label", "min", "max", "height", "floor", "ceiling", "walls", "wall_materials",
          "walls_auto", "doors"});
    Room r;
    r.label = text(required(n, "label", what), what + ".label");
    r.min = vec2(required(n, "min", what), what + ".min");
    r.max = vec2(required(n, "max", what), what + ".max");
    if (!(r.max.x() > r.min.x() && r.max.y() > r.min.y()))
      fail(n["max"], what + ": max must be greater than min in x and y");
    if (n["height"]) r.height = positive(n["height"], what + ".height", 20.0);
    if (n["floor"]) r.floor = material(n["floor"], what + ".floor");
    if (n["ceiling"]) r.ceiling = material(n["ceiling"], what + ".ceiling");
    if (n["walls"]) r.walls = material(n["walls"], what + ".walls");
    if (n["walls_auto"]) r.walls_auto = boolean(n["walls_auto"], what + ".walls_auto");
    static const std::vector<std::string> sides = {"south", "east", "north", "west"};
    if (const YAML::Node w = n["wall_materials"]) {
      keys(w, what + ".wall_materials", sides);
      for (size_t s = 0; s < sides.size(); ++s)
        if (w[sides[s]])
          placed.side_materials[s] =
              material(w[sides[s]], what + ".wall_materials." + sides[s], r.walls);
    }
    if (const YAML::Node doors = n["doors"]) {
      if (!doors.IsSequence())
        fail(doors, what + ".doors: expected a list, got " + type_name(doors));
      for (size_t i = 0; i < doors.size(); ++i) {
        const YAML::Node d = doors[i];
        const std::string dw = what + ".doors[" + std::to_string(i) + "]";
        keys(d, dw, {"wall", "offset", "width", "height", "open", "material"});
        Door door;
        door.wall = choice(required(d, "wall", dw), dw + ".wall", sides);
        const bool along_x = door.wall == "north" || door.wall == "south";
        const double length = along_x ? r.max.x() - r.min.x() : r.max.y() - r.min.y();
        if (d["offset"]) door.offset = number(d["offset"], dw + ".offset", 0.0, length);
        if (d["width"]) door.width = positive(d["width"], dw + ".width", length);
        if (door.offset + door.width > length + 1e-9)
          fail(d, dw + ": offset + width (" + format_number(door.offset + door.width) +
                      " m) is past the end of the " + door.wall + " wall (" +
                      format_number(length) + " m)");
        if (d["height"]) door.height = positive(d["height"], dw + ".height", r.height);
        if (door.height > r.height)
          fail(d, dw + ": door height " + format_number(door.height) + " m is above the ceiling (" +
                      format_number(r.height) + " m)");
        if (d["open"]) door.open = boolean(d["open"], dw + ".open");
        if (d["material"]) door.material = material(d["material"], dw + ".material");
        r.doors.push_back(door);
      }
    }
    return r;
  }

  Solid solid(const YAML::Node& n, const std::string& what) const {
    keys(n, what,
         {"shape", "id", "label", "center", "size", "yaw_deg", "material", "image_face", "truth"});
    Solid s;
    if (n["shape"])
      s.shape = choice(n["shape"], what + ".shape", {"box", "cylinder"}) == "box"
                    ? Solid::Shape::box
                    : Solid::Shape::cylinder;
    if (n["id"]) s.id = text(n["id"], what + ".id");
    s.label = n["label"] ? text(n["label"], what + ".label") : "object";
    const auto c = numbers(required(n, "center", what), what + ".center", 2, 3);
    s.center = {c[0], c[1], c.size() == 3 ? c[2] : 0.0};
    const YAML::Node size = required(n, "size", what);
    s.size = vec3(size, what + ".size");
    for (int i = 0; i < 3; ++i)
      if (!(s.size[i] > 0))
        fail(size[i], what + ".size: every extent must be > 0, got " + format_number(s.size[i]));
    if (n["yaw_deg"]) s.yaw = radians(number(n["yaw_deg"], what + ".yaw_deg", -360.0, 360.0));
    if (n["material"]) s.material = material(n["material"], what + ".material");
    if (n["image_face"]) {
      if (s.shape != Solid::Shape::box)
        fail(n["image_face"], what + ".image_face: only boxes have faces");
      s.image_face = choice(n["image_face"], what + ".image_face", {"+x", "-x", "+y", "-y"});
    }
    if (s.material.texture.kind == TextureKind::image && s.image_face.empty() &&
        s.shape == Solid::Shape::box)
      fail(n, what + ": an image texture needs 'image_face' (+x, -x, +y or -y)");
    if (n["truth"]) s.truth = boolean(n["truth"], what + ".truth");
    return s;
  }

  Voice voice(const YAML::Node& n, const std::string& what, Voice v = {}) const {
    keys(n, what, {"espeak", "pitch", "speed", "level_db"});
    if (n["espeak"]) v.espeak_voice = text(n["espeak"], what + ".espeak");
    if (n["pitch"]) v.pitch = int(integer(n["pitch"], what + ".pitch", 0, 99));
    if (n["speed"]) v.speed = int(integer(n["speed"], what + ".speed", 80, 500));
    if (n["level_db"]) v.level_db = number(n["level_db"], what + ".level_db", 0.0, 140.0);
    return v;
  }

  // `idle: true` (the default rates), `false`, or a map of rates per second.
  Idle idle(const YAML::Node& n, const std::string& what) const {
    Idle idle;
    if (n.IsScalar()) {
      idle.enabled = boolean(n, what);
      return idle;
    }
    if (!n.IsMap())
      fail(n, what + ": expected true, false or a map {gestures, fidgets, glances, shifts}, got " +
                  type_name(n));
    keys(n, what, {"gestures", "fidgets", "glances", "shifts"});
    idle.enabled = true;
    if (n["gestures"]) idle.gestures = number(n["gestures"], what + ".gestures", 0.0, 4.0);
    if (n["fidgets"]) idle.fidgets = number(n["fidgets"], what + ".fidgets", 0.0, 4.0);
    if (n["glances"]) idle.glances = number(n["glances"], what + ".glances", 0.0, 4.0);
    if (n["shifts"]) idle.shifts = number(n["shifts"], what + ".shifts", 0.0, 4.0);
    return idle;
  }

  Person person(const YAML::Node& n, const std::string& what) const {
    keys(n, what,
         {"id", "height", "shoulder_width", "body_depth", "head_width", "head_height", "skin",
          "hair", "shirt", "trousers", "path", "head", "voice", "speech", "idle"});
    Person p;
    if (n["id"]) p.id = text(n["id"], what + ".id");
    if (n["height"]) p.height = number(n["height"], what + ".height", 0.5, 2.5);
    if (n["shoulder_width"])
      p.shoulder_width = number(n["shoulder_width"], what + ".shoulder_width", 0.1, 1.0);
    if (n["body_depth"]) p.body_depth = number(n["body_depth"], what + ".body_depth", 0.05, 1.0);
    if (n["head_width"]) p.head_width = number(n["head_width"], what + ".head_width", 0.05, 0.4);
    if (n["head_height"])
      p.head_height = number(n["head_height"], what + ".head_height", 0.05, 0.5);
    if (n["skin"]) p.skin = color(n["skin"], what + ".skin");
    if (n["hair"]) p.hair = color(n["hair"], what + ".hair");
    p.shirt.color = {0.2, 0.3, 0.6};
    p.trousers.color = {0.1, 0.1, 0.15};
    if (n["shirt"]) p.shirt = material(n["shirt"], what + ".shirt", p.shirt);
    if (n["trousers"]) p.trousers = material(n["trousers"], what + ".trousers", p.trousers);

    const YAML::Node path = n["path"];
    if (!path.IsDefined()) fail(n, what + ": a person needs a 'path' with at least one waypoint");
    if (!path.IsSequence() || path.size() == 0)
      fail(path,
           what + ".path: expected a list of at least one waypoint {t, at, yaw_deg, posture}");
    for (size_t i = 0; i < path.size(); ++i) {
      const YAML::Node w = path[i];
      const std::string ww = what + ".path[" + std::to_string(i) + "]";
      keys(w, ww, {"t", "at", "yaw_deg", "posture"});
      Waypoint wp;
      wp.t = number(required(w, "t", ww), ww + ".t", 0.0, 1e6);
      if (i > 0) increasing(w["t"], p.path.back().t, wp.t, i, ww + ".t");
      wp.position = vec2(required(w, "at", ww), ww + ".at");
      if (w["yaw_deg"]) wp.yaw = radians(number(w["yaw_deg"], ww + ".yaw_deg", -720.0, 720.0));
      if (w["posture"])
        wp.posture = choice(w["posture"], ww + ".posture", {"standing", "sitting"}) == "sitting"
                         ? Waypoint::Posture::sitting
                         : Waypoint::Posture::standing;
      else if (i > 0)
        wp.posture = p.path.back().posture;
      p.path.push_back(wp);
    }

    if (const YAML::Node head = n["head"]) {
      if (!head.IsSequence())
        fail(head, what + ".head: expected a list of {t, yaw_deg, pitch_deg, look_at}");
      for (size_t i = 0; i < head.size(); ++i) {
        const YAML::Node k = head[i];
        const std::string kw = what + ".head[" + std::to_string(i) + "]";
        keys(k, kw, {"t", "yaw_deg", "pitch_deg", "look_at"});
        HeadKey key;
        key.t = number(required(k, "t", kw), kw + ".t", 0.0, 1e6);
        if (i > 0) increasing(k["t"], p.head.back().t, key.t, i, kw + ".t");
        if (k["yaw_deg"]) key.yaw = radians(number(k["yaw_deg"], kw + ".yaw_deg", -180.0, 180.0));
        if (k["pitch_deg"])
          key.pitch = radians(number(k["pitch_deg"], kw + ".pitch_deg", -90.0, 90.0));
        if (k["look_at"]) {
          choice(k["look_at"], kw + ".look_at", {"robot"});
          key.look_at_robot = true;
        }
        p.head.push_back(key);
      }
    }
    if (n["voice"]) p.voice = voice(n["voice"], what + ".voice");
    if (n["idle"]) p.idle = idle(n["idle"], what + ".idle");
    if (const YAML::Node speech = n["speech"]) {
      if (!speech.IsSequence())
        fail(speech, what + ".speech: expected a list of {start, end, text | wav, gap}");
      for (size_t i = 0; i < speech.size(); ++i) {
        const YAML::Node u = speech[i];
        const std::string uw = what + ".speech[" + std::to_string(i) + "]";
        keys(u, uw, {"start", "end", "text", "wav", "gap"});
        Utterance utt;
        utt.start = number(required(u, "start", uw), uw + ".start", 0.0, 1e6);
        utt.end = number(required(u, "end", uw), uw + ".end", 0.0, 1e6);
        if (!(utt.end > utt.start))
          fail(u["end"], uw + ": end (" + format_number(utt.end) + ") must be after start (" +
                             format_number(utt.start) + ")");
        if (!p.speech.empty() && utt.start < p.speech.back().end)
          fail(u["start"], uw + ": starts at " + format_number(utt.start) +
                               " before the previous utterance ends (" +
                               format_number(p.speech.back().end) + ")");
        if (u["text"].IsDefined() == u["wav"].IsDefined())
          fail(u, uw + ": give exactly one of 'text' and 'wav'");
        if (u["text"]) utt.text = text(u["text"], uw + ".text");
        if (u["wav"]) utt.wav = existing_file(u["wav"], uw + ".wav");
        if (u["gap"]) utt.gap = number(u["gap"], uw + ".gap", 0.0, 60.0);
        p.speech.push_back(utt);
      }
    }
    return p;
  }

  SoundSource sound(const YAML::Node& n, const std::string& what) const {
    keys(n, what,
         {"id", "position", "kind", "frequency", "wav", "text", "voice", "level_db", "active"});
    SoundSource s;
    if (n["id"]) s.id = text(n["id"], what + ".id");
    s.position = vec3(required(n, "position", what), what + ".position");
    static const std::vector<std::string> kinds = {"noise", "tone", "wav", "speech"};
    if (n["kind"])
      s.kind = static_cast<SoundSource::Kind>(
          std::find(kinds.begin(), kinds.end(), choice(n["kind"], what + ".kind", kinds)) -
          kinds.begin());
    if (n["frequency"]) s.frequency = number(n["frequency"], what + ".frequency", 1.0, 22000.0);
    if (n["wav"]) s.wav = existing_file(n["wav"], what + ".wav");
    if (n["text"]) s.text = text(n["text"], what + ".text");
    if (n["voice"]) s.voice = voice(n["voice"], what + ".voice");
    if (n["level_db"]) s.level_db = number(n["level_db"], what + ".level_db", 0.0, 140.0);
    if (s.kind == SoundSource::Kind::wav && s.wav.empty())
      fail(n, what + ": kind wav needs a 'wav' file");
    if (s.kind == SoundSource::Kind::speech && s.text.empty())
      fail(n, what + ": kind speech needs a 'text'");
    if (const YAML::Node active = n["active"]) {
      if (!active.IsSequence()) fail(active, what + ".active: expected a list of [start, end]");
      for (size_t i = 0; i < active.size(); ++i) {
        const std::string aw = what + ".active[" + std::to_string(i) + "]";
        const auto v = numbers(active[i], aw, 2, 2);
        if (!(v[1] > v[0])) fail(active[i], aw + ": end must be after start");
        if (!s.active.empty() && v[0] < s.active.back().second)
          fail(active[i], aw + ": intervals must be in order and not overlap");
        s.active.emplace_back(v[0], v[1]);
      }
    }
    return s;
  }

  void lighting(const YAML::Node& n, Scene& scene) const {
    keys(n, "lighting", {"ambient", "direction", "gain"});
    if (n["ambient"]) scene.ambient = number(n["ambient"], "lighting.ambient", 0.0, 1.0);
    if (n["direction"]) {
      const Vec3 d = vec3(n["direction"], "lighting.direction");
      if (d.norm() < 1e-9) fail(n["direction"], "lighting.direction: must not be zero");
      scene.light_direction = d.normalized();
    }
    if (const YAML::Node gain = n["gain"]) {
      if (!gain.IsSequence()) fail(gain, "lighting.gain: expected a list of [t, gain]");
      scene.illumination.clear();
      for (size_t i = 0; i < gain.size(); ++i) {
        const std::string gw = "lighting.gain[" + std::to_string(i) + "]";
        const auto v = numbers(gain[i], gw, 2, 2);
        if (v[0] < 0) fail(gain[i][0], gw + ": time must be >= 0");
        if (i > 0) increasing(gain[i][0], scene.illumination.back().t, v[0], i, gw);
        if (v[1] < 0 || v[1] > 100) fail(gain[i][1], gw + ": gain must be in [0, 100]");
        scene.illumination.push_back({v[0], v[1]});
      }
    }
  }

  void robot(const YAML::Node& n, Draft& draft) const {
    keys(n, "robot", {"path", "mounts", "microphone_spacing", "ego_noise_db"});
    Robot& robot = draft.scene.robot;
    draft.robot_where = location(file_, n.Mark());
    if (const YAML::Node path = n["path"]) {
      if (!path.IsSequence() || path.size() == 0)
        fail(path, "robot.path: expected a list of at least one waypoint {t, at, yaw_deg}");
      robot.path.clear();
      for (size_t i = 0; i < path.size(); ++i) {
        const YAML::Node w = path[i];
        const std::string ww = "robot.path[" + std::to_string(i) + "]";
        keys(w, ww, {"t", "at", "yaw_deg"});
        RobotKey key;
        key.t = number(required(w, "t", ww), ww + ".t", 0.0, 1e6);
        if (i > 0) increasing(w["t"], robot.path.back().t, key.t, i, ww + ".t");
        key.position = vec2(required(w, "at", ww), ww + ".at");
        key.yaw = w["yaw_deg"] ? radians(number(w["yaw_deg"], ww + ".yaw_deg", -720.0, 720.0))
                               : (i > 0 ? robot.path.back().yaw : 0.0);
        robot.path.push_back(key);
      }
      draft.has_robot_path = true;
    }
    if (const YAML::Node mounts = n["mounts"]) {
      if (!mounts.IsMap())
        fail(mounts,
             "robot.mounts: expected a map of name: {position, yaw_deg, pitch_deg, roll_deg}");
      for (const auto& entry : mounts) {
        const std::string name = text(entry.first, "robot.mounts key");
        const std::string mw = "robot.mounts." + name;
        const YAML::Node m = entry.second;
        keys(m, mw, {"position", "yaw_deg", "pitch_deg", "roll_deg"});
        Mount mount;
        if (m["position"]) mount.position = vec3(m["position"], mw + ".position");
        if (m["yaw_deg"]) mount.yaw = radians(number(m["yaw_deg"], mw + ".yaw_deg", -360.0, 360.0));
        if (m["pitch_deg"])
          mount.pitch = radians(number(m["pitch_deg"], mw + ".pitch_deg", -90.0, 90.0));
        if (m["roll_deg"])
          mount.roll = radians(number(m["roll_deg"], mw + ".roll_deg", -180.0, 180.0));
        robot.mounts[name] = mount;
      }
    }
    if (n["microphone_spacing"])
      robot.microphone_spacing = positive(n["microphone_spacing"], "robot.microphone_spacing", 2.0);
    if (n["ego_noise_db"])
      robot.ego_noise_db = number(n["ego_noise_db"], "robot.ego_noise_db", 0.0, 140.0);
  }

  // Reads this file's keys on top of `draft` (empty, or what the base files gave).
  void scene(const YAML::Node& root, Draft& draft) const {
    Scene& s = draft.scene;
    if (root["name"]) s.name = text(root["name"], "name");
    if (root["seed"]) s.seed = unsigned_integer(root["seed"], "seed");
    if (root["duration"]) s.duration = positive(root["duration"], "duration", 1e6);
    if (root["room_noise_db"])
      s.room_noise_db = number(root["room_noise_db"], "room_noise_db", 0.0, 140.0);
    if (root["lighting"]) lighting(root["lighting"], s);
    if (const YAML::Node replace = root["replace_furniture"]) {
      if (!root["base"]) fail(replace, "replace_furniture: only meaningful with 'base'");
      if (boolean(replace, "replace_furniture")) draft.furniture.clear();
    }
    auto list = [&](const char* key, auto&& each) {
      const YAML::Node items = root[key];
      if (!items) return;
      if (!items.IsSequence())
        fail(items, std::string(key) + ": expected a list, got " + type_name(items));
      for (size_t i = 0; i < items.size(); ++i)
        each(items[i], std::string(key) + "[" + std::to_string(i) + "]");
    };
    list("rooms", [&](const YAML::Node& n, const std::string& what) {
      PlacedRoom placed;
      placed.where = location(file_, n.Mark());
      placed.room = room(n, what, placed);
      draft.rooms.push_back(std::move(placed));
    });
    list("furniture", [&](const YAML::Node& n, const std::string& what) {
      draft.furniture.push_back(
          {solid(n, what), location(file_, n["id"] ? n["id"].Mark() : n.Mark())});
    });
    list("people", [&](const YAML::Node& n, const std::string& what) {
      draft.people.push_back(
          {person(n, what), location(file_, n["id"] ? n["id"].Mark() : n.Mark())});
    });
    // After the people of this file and its bases are read: it replaces each one's own.
    if (const YAML::Node idle_all = root["people_idle"]) {
      const Idle every = idle(idle_all, "people_idle");
      for (auto& placed : draft.people) placed.person.idle = every;
    }
    list("sounds", [&](const YAML::Node& n, const std::string& what) {
      draft.sounds.push_back(
          {sound(n, what), location(file_, n["id"] ? n["id"].Mark() : n.Mark())});
    });
    if (root["robot"]) robot(root["robot"], draft);
  }

  const std::string& file() const { return file_; }
  const fs::path& base_dir() const { return base_dir_; }

 private:
  std::string file_;
  fs::path base_dir_;
};

const std::vector<std::string> kTopKeys = {
    "name",      "seed",   "duration", "base",     "replace_furniture", "rooms",
    "furniture", "people", "sounds",   "lighting", "room_noise_db",     "robot",
    "people_idle"};

YAML::Node parse_yaml(const std::string& yaml, const std::string& file) {
  try {
    return YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw SceneError(location(file, e.mark) + ": " + e.msg);
  }
}

std::string read_text(const fs::path& path, const std::string& context) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw SceneError(context + path.string() +
                     ": cannot read the scene file (missing or unreadable)");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void read_root(const YAML::Node& root, const Reader& reader, std::vector<std::string>& chain,
               Draft& draft);

// Parses one file (and, first, its base chain) into `draft`; `chain` holds the files being
// read, to refuse a base that includes itself.
void read_into(const std::string& yaml, const std::string& file, const fs::path& base_dir,
               std::vector<std::string>& chain, Draft& draft) {
  const YAML::Node root = parse_yaml(yaml, file);
  const Reader reader(file, base_dir);
  try {
    read_root(root, reader, chain, draft);
  } catch (const YAML::Exception& e) {  // a subscript the checks above did not foresee
    throw SceneError(location(file, e.mark) + ": " + e.msg);
  }
}

void read_root(const YAML::Node& root, const Reader& reader, std::vector<std::string>& chain,
               Draft& draft) {
  const std::string& file = reader.file();
  if (root.IsNull()) throw SceneError(file + ":1:1: the scene file is empty");
  reader.keys(root, "scene", kTopKeys);
  if (const YAML::Node base = root["base"]) {
    const std::string base_path = reader.existing_file(base, "base");
    if (std::find(chain.begin(), chain.end(), base_path) != chain.end())
      reader.fail(base, "base: '" + base_path + "' includes itself");
    chain.push_back(base_path);
    read_into(read_text(base_path, location(file, base.Mark()) + ": base: "), base_path,
              fs::path(base_path).parent_path(), chain, draft);
    chain.pop_back();
  }
  reader.scene(root, draft);
  if (draft.robot_where.empty()) draft.robot_where = file + ":1:1";
}

// --- walls -----------------------------------------------------------------------------------

// An axis-aligned wall box: `along` is the axis the wall runs along (0 = x, 1 = y).
struct WallBox {
  int along = 0;
  double a0 = 0, a1 = 0;  // along the wall
  double c0 = 0, c1 = 0;  // across (thickness)
  double top = 0;         // the room's ceiling
  const Material* material = nullptr;
  int inward = 1;  // +1: the room is on the wall's +cross side
};

// Two rooms 0.1 m apart generate the same wall box twice, facing opposite ways. Where they
// coincide each keeps the half toward its own room, so that both sides show their own room's
// material (coincident faces would otherwise show either at random).
std::vector<WallBox> share_walls(const std::vector<WallBox>& boxes) {
  constexpr double eps = 1e-9;
  std::vector<WallBox> out;
  for (const WallBox& w : boxes) {
    std::vector<std::pair<double, double>> shared;
    std::vector<double> cuts = {w.a0, w.a1};
    for (const WallBox& o : boxes) {
      if (o.along != w.along || o.inward == w.inward) continue;
      if (std::abs(o.c0 - w.c0) > eps || std::abs(o.c1 - w.c1) > eps) continue;
      const double a0 = std::max(w.a0, o.a0), a1 = std::min(w.a1, o.a1);
      if (a1 - a0 <= eps) continue;
      shared.emplace_back(a0, a1);
      cuts.push_back(a0);
      cuts.push_back(a1);
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(
        std::unique(cuts.begin(), cuts.end(), [](double a, double b) { return b - a < eps; }),
        cuts.end());
    auto is_shared = [&](double a) {
      return std::any_of(shared.begin(), shared.end(),
                         [&](const auto& s) { return s.first < a && a < s.second; });
    };
    for (size_t i = 0; i + 1 < cuts.size();) {
      const bool half = is_shared((cuts[i] + cuts[i + 1]) / 2);
      size_t j = i + 1;
      while (j + 1 < cuts.size() && is_shared((cuts[j] + cuts[j + 1]) / 2) == half) ++j;
      WallBox piece = w;
      piece.a0 = cuts[i], piece.a1 = cuts[j];
      if (half) (w.inward > 0 ? piece.c0 : piece.c1) = (w.c0 + w.c1) / 2;
      out.push_back(piece);
      i = j;
    }
  }
  return out;
}

// A door opening in world coordinates: it cuts every parallel generated wall it overlaps
// (both walls where two rooms share a side).
struct Opening {
  int along = 0;
  double a0 = 0, a1 = 0, c0 = 0, c1 = 0, height = 0;
};

Solid box_solid(int along, double a0, double a1, double c0, double c1, double z0, double z1) {
  Solid s;
  const double x0 = along == 0 ? a0 : c0, x1 = along == 0 ? a1 : c1;
  const double y0 = along == 0 ? c0 : a0, y1 = along == 0 ? c1 : a1;
  s.center = {(x0 + x1) / 2, (y0 + y1) / 2, z0};
  s.size = {x1 - x0, y1 - y0, z1 - z0};
  return s;
}

void generate_walls(const std::vector<PlacedRoom>& rooms, std::vector<Solid>& walls,
                    std::vector<Solid>& doors, std::vector<Solid>& sills) {
  const double t = kWallThickness;
  std::vector<WallBox> boxes;
  std::vector<Opening> openings;
  for (const auto& placed : rooms) {
    const Room& r = placed.room;
    auto side_material = [&](int side) {
      return placed.side_materials[side] ? &*placed.side_materials[side] : &r.walls;
    };
    if (r.walls_auto) {
      // South and north run past the corners so that the four sides close the rectangle.
      boxes.push_back({0, r.min.x() - t, r.max.x() + t, r.min.y() - t, r.min.y(), r.height,
                       side_material(0), +1});
      boxes.push_back(
          {1, r.min.y(), r.max.y(), r.max.x(), r.max.x() + t, r.height, side_material(1), -1});
      boxes.push_back({0, r.min.x() - t, r.max.x() + t, r.max.y(), r.max.y() + t, r.height,
                       side_material(2), -1});
      boxes.push_back(
          {1, r.min.y(), r.max.y(), r.min.x() - t, r.min.x(), r.height, side_material(3), +1});
    }
    for (const Door& d : r.doors) {
      // `offset` is from the wall's left end as seen from inside the room, facing the wall.
      Opening o;
      double line = 0, outward = 0;
      if (d.wall == "north") {
        o = {0, r.min.x() + d.offset, r.min.x() + d.offset + d.width, 0, 0, d.height};
        line = r.max.y(), outward = 1;
      } else if (d.wall == "south") {
        o = {0, r.max.x() - d.offset - d.width, r.max.x() - d.offset, 0, 0, d.height};
        line = r.min.y(), outward = -1;
      } else if (d.wall == "east") {
        o = {1, r.max.y() - d.offset - d.width, r.max.y() - d.offset, 0, 0, d.height};
        line = r.max.x(), outward = 1;
      } else {
        o = {1, r.min.y() + d.offset, r.min.y() + d.offset + d.width, 0, 0, d.height};
        line = r.min.x(), outward = -1;
      }
      o.c0 = line - t, o.c1 = line + t;
      openings.push_back(o);
      // A sill over the wall's footprint: between rooms 0.1 m apart there is no floor, and the
      // renderer shows black where no room is.
      Solid sill = box_solid(o.along, o.a0, o.a1, std::min(line, line + outward * t),
                             std::max(line, line + outward * t), 0.0, kSillHeight);
      sill.label = "threshold";
      sill.material = r.floor;
      sill.truth = false;
      sills.push_back(sill);
      if (!d.open) {
        const double mid = line + outward * t / 2;
        Solid leaf = box_solid(o.along, o.a0, o.a1, mid - kDoorLeafThickness / 2,
                               mid + kDoorLeafThickness / 2, 0.0, d.height);
        leaf.label = "door";
        leaf.material = d.material;
        leaf.truth = true;
        doors.push_back(leaf);
      }
    }
  }
  constexpr double eps = 1e-9;
  for (const WallBox& w : share_walls(boxes)) {
    // Split the wall at every opening edge; each piece is open up to the highest opening over it.
    std::vector<const Opening*> cutting;
    std::vector<double> cuts = {w.a0, w.a1};
    for (const Opening& o : openings) {
      if (o.along != w.along || o.c1 <= w.c0 + eps || o.c0 >= w.c1 - eps) continue;
      if (o.a1 <= w.a0 + eps || o.a0 >= w.a1 - eps) continue;
      cutting.push_back(&o);
      cuts.push_back(std::clamp(o.a0, w.a0, w.a1));
      cuts.push_back(std::clamp(o.a1, w.a0, w.a1));
    }
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(
        std::unique(cuts.begin(), cuts.end(), [](double a, double b) { return b - a < 1e-9; }),
        cuts.end());
    // Merge neighbouring pieces with the same opening height.
    double piece_start = cuts[0], piece_open = -1;
    auto emit = [&](double a0, double a1, double open_height) {
      if (a1 - a0 < 1e-6 || open_height >= w.top) return;
      Solid s = box_solid(w.along, a0, a1, w.c0, w.c1, open_height, w.top);
      s.label = "wall";
      s.material = *w.material;
      s.truth = false;
      walls.push_back(s);
    };
    for (size_t i = 0; i + 1 < cuts.size(); ++i) {
      const double mid = (cuts[i] + cuts[i + 1]) / 2;
      double open = 0;
      for (const Opening* o : cutting)
        if (o->a0 < mid && mid < o->a1) open = std::max(open, o->height);
      if (i == 0) piece_open = open;
      if (open != piece_open) {
        emit(piece_start, cuts[i], piece_open);
        piece_start = cuts[i], piece_open = open;
      }
    }
    emit(piece_start, cuts.back(), piece_open);
  }
}

// Gives every unnamed solid "<prefix><n>" with the smallest n >= 1 not taken.
void name_solids(std::vector<Solid>& solids, std::set<std::string>& taken,
                 const std::string& fixed_prefix = "") {
  std::map<std::string, int> next;
  for (Solid& s : solids) {
    if (!s.id.empty()) continue;
    const std::string prefix = !fixed_prefix.empty()          ? fixed_prefix
                               : s.shape == Solid::Shape::box ? "box"
                                                              : "cylinder";
    int& n = next.try_emplace(prefix, 1).first->second;
    while (taken.count(prefix + std::to_string(n))) ++n;
    s.id = prefix + std::to_string(n++);
    taken.insert(s.id);
  }
}

Scene finish(Draft&& draft, const std::string& file) {
  Scene scene = std::move(draft.scene);
  scene.path = file;
  if (scene.name.empty()) scene.name = fs::path(file).stem().string();
  if (!draft.has_robot_path)
    throw SceneError(draft.robot_where +
                     ": robot: a 'path' with at least one waypoint is required");

  // Ids: solids and people share one namespace (both appear as truth objects); sounds their own.
  std::map<std::string, std::string> seen;
  auto claim = [&](const std::string& id, const std::string& where, const char* what) {
    if (id.empty()) return;
    const auto [it, fresh] = seen.emplace(id, where);
    if (!fresh)
      throw SceneError(where + ": duplicate " + what + " id '" + id + "' (first used at " +
                       it->second + ")");
  };
  for (const auto& f : draft.furniture) claim(f.solid.id, f.where, "solid");
  for (const auto& p : draft.people) claim(p.person.id, p.where, "person");
  std::map<std::string, std::string> sound_ids;
  for (const auto& s : draft.sounds) {
    if (s.sound.id.empty()) continue;
    const auto [it, fresh] = sound_ids.emplace(s.sound.id, s.where);
    if (!fresh)
      throw SceneError(s.where + ": duplicate sound id '" + s.sound.id + "' (first used at " +
                       it->second + ")");
  }

  std::set<std::string> taken;
  for (const auto& [id, where] : seen) taken.insert(id);
  std::vector<Solid> walls, doors, sills;
  generate_walls(draft.rooms, walls, doors, sills);
  for (auto& f : draft.furniture) scene.solids.push_back(std::move(f.solid));
  name_solids(scene.solids, taken);
  name_solids(walls, taken, "wall");
  name_solids(doors, taken, "door");
  name_solids(sills, taken, "sill");
  scene.solids.insert(scene.solids.end(), walls.begin(), walls.end());
  scene.solids.insert(scene.solids.end(), doors.begin(), doors.end());
  scene.solids.insert(scene.solids.end(), sills.begin(), sills.end());

  int person_number = 1;
  for (auto& p : draft.people) {
    if (p.person.id.empty()) {
      while (taken.count("person" + std::to_string(person_number))) ++person_number;
      p.person.id = "person" + std::to_string(person_number++);
      taken.insert(p.person.id);
    }
    scene.people.push_back(std::move(p.person));
  }
  std::set<std::string> sound_taken;
  for (const auto& [id, where] : sound_ids) sound_taken.insert(id);
  int sound_number = 1;
  for (auto& s : draft.sounds) {
    if (s.sound.id.empty()) {
      while (sound_taken.count("sound" + std::to_string(sound_number))) ++sound_number;
      s.sound.id = "sound" + std::to_string(sound_number++);
      sound_taken.insert(s.sound.id);
    }
    scene.sounds.push_back(std::move(s.sound));
  }
  for (auto& r : draft.rooms) scene.rooms.push_back(std::move(r.room));
  return scene;
}

}  // namespace

Scene parse_scene(const std::string& yaml, const std::string& name, const std::string& base_dir) {
  Draft draft;
  std::vector<std::string> chain;
  std::error_code ec;
  const fs::path dir = fs::absolute(base_dir.empty() ? fs::path(".") : fs::path(base_dir), ec);
  read_into(yaml, name, dir, chain, draft);
  return finish(std::move(draft), name);
}

Scene load_scene(const std::string& path) {
  const std::string yaml = read_text(path, "");
  Draft draft;
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec).lexically_normal();
  std::vector<std::string> chain = {absolute.string()};
  read_into(yaml, path, absolute.parent_path(), chain, draft);
  return finish(std::move(draft), path);
}

}  // namespace saccade::sim
