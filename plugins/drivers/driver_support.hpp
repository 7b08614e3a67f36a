// Helpers shared by the driver nodes: the `backend` param and its `device` refusal, the common
// params of the sim backends (scene, seed, fps, noise, loop, start/end) and the frame clock
// they define, loading a scene with its errors as node errors, truth as text and objects
// packets, and reading the JSON lines that saccade.io.jsonl_writer records (truth and states).
#pragma once

#include "../io/io_support.hpp"

#include "device/steady_clock.hpp"
#include "saccade/sim/truth.hpp"

#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace saccade::drivers {

namespace fs = std::filesystem;
using io::frame_time_ns;
using io::set_frame_id;
using json = nlohmann::json;
using sim::Iso3;
using sim::Vec3;

inline constexpr double kDeg = std::numbers::pi / 180.0;

enum class Backend { sim, file, device };

inline Param backend_param() {
  return Param::Enum("backend", {"sim", "file", "device"}, "sim")
      .doc("Where the data comes from: sim (rendered from `scene`), file (recordings), device "
           "(the real sensor, docs/drivers.md).");
}

// The chosen backend. `device` is refused with the message every driver gives unless the node
// has a device backend (`device_supported`).
inline Backend read_backend(const Params& p, const std::string& node, bool device_supported = false) {
  const std::string b = p.get_enum_label("backend");
  if (b == "device") {
    if (!device_supported)
      throw Error(SACCADE_ERROR_UNSUPPORTED,
                  node + ": backend 'device' is not available yet in this build: use sim or file");
    return Backend::device;
  }
  return b == "file" ? Backend::file : Backend::sim;
}

// The `latency` param of every device backend: the time from capture to reception, subtracted
// from the reception time (device::steady_now_ns) for a packet's timestamp.
inline Param latency_param() {
  return Param::Float("latency", 0.0).range(0.0, 10.0).unit("s").doc(
      "device: time from capture to reception, subtracted from the steady clock at reception "
      "for the timestamp.");
}
inline int64_t latency_ns(const Params& p) {
  return int64_t(std::llround(p.get_float("latency") * 1e9));
}

// Params of every sim backend.
// `default_fps` 0: no fps param (the laser's rate is its scan time).
inline void add_sim_params(Description& d, double default_fps, const std::string& mount) {
  d.param(Param::Path("scene").doc("sim: the scene file (configs/scenes/*.yaml); required for "
                                   "the sim backend."))
      .param(Param::Int("seed", -1).min(-1).doc(
          "sim: seed of every random stream; -1 = the scene's own seed."));
  if (default_fps > 0)
    d.param(Param::Float("fps", default_fps).range(0.01, 240).unit("Hz").doc(
        "Frame rate: frame i has timestamp i / fps (scene time)."));
  d.param(Param::String("mount", mount).doc("sim: the robot's sensor mount to render from."))
      .param(Param::Bool("noise", true).doc("sim: sensor noise on (false = ideal sensor)."))
      .param(Param::Bool("loop", false).doc(
          "Start again at `start` after the last frame instead of ending the stream; "
          "timestamps keep increasing."))
      .param(Param::Float("start", 0.0).min(0.0).unit("s").doc(
          "sim: scene time of the first frame (the first frame index i with i / fps >= start)."))
      .param(Param::Float("end", 0.0).min(0.0).unit("s").doc(
          "sim: frames with scene time < end; 0 = the scene's duration."));
}

// A loaded scene with the seed override applied. Scene errors become node errors with the
// scene's "file:line:column: message".
inline sim::Scene load_scene_for(const Params& p, const std::string& node) {
  const std::string path = p.get_path("scene");
  if (path.empty())
    throw std::invalid_argument(node + ": backend 'sim' needs param 'scene' (a scene file, e.g. "
                                       "configs/scenes/living_room.yaml)");
  sim::Scene scene;
  try {
    scene = sim::load_scene(path);
  } catch (const sim::SceneError& e) {
    throw std::invalid_argument(node + ": " + e.what());
  } catch (const std::exception& e) {
    throw Error(SACCADE_ERROR_IO, node + ": scene '" + path + "': " + e.what());
  }
  const int64_t seed = p.get_int("seed");
  if (seed >= 0) scene.seed = static_cast<uint64_t>(seed);
  return scene;
}

// Frame indices of a sim stream: frame i is at scene time i / fps; the stream covers
// [first, first + count) and, when looping, starts over there with timestamps continuing.
class FrameClock {
 public:
  FrameClock() = default;
  FrameClock(double fps, double start, double end, double duration, bool loop,
             const std::string& node)
      : fps_(fps), loop_(loop) {
    const double stop = end > 0 ? end : duration;
    first_ = static_cast<uint64_t>(std::ceil(start * fps - 1e-9));
    uint64_t last = static_cast<uint64_t>(std::ceil(stop * fps - 1e-9));  // i / fps < stop
    if (last <= first_)
      throw std::invalid_argument(node + ": no frame between start = " + std::to_string(start) +
                                  " s and end = " + std::to_string(stop) + " s at " +
                                  std::to_string(fps) + " fps (end 0 = the scene's duration)");
    count_ = last - first_;
  }
  // The next frame: its scene index (seeds, scene time) and its stream index (timestamps).
  struct Tick {
    uint64_t scene_index;
    uint64_t stream_index;
    double t;              // scene time, s
    int64_t timestamp_ns;  // stream_index / fps
  };
  std::optional<Tick> next() {
    if (emitted_ >= count_ && !loop_) return std::nullopt;
    const uint64_t scene_index = first_ + emitted_ % count_;
    const uint64_t stream_index = first_ + emitted_;
    ++emitted_;
    return Tick{scene_index, stream_index, double(scene_index) / fps_,
                frame_time_ns(stream_index, fps_)};
  }
  void rewind() { emitted_ = 0; }
  double fps() const { return fps_; }
  uint64_t count() const { return count_; }

 private:
  double fps_ = 30;
  bool loop_ = false;
  uint64_t first_ = 0, count_ = 0, emitted_ = 0;
};

// --- truth packets ---------------------------------------------------------------------------

inline void set_name(char* dst, const std::string& s) {
  std::snprintf(dst, SACCADE_NAME_SIZE, "%s", s.c_str());
}

inline void add_attribute(saccade_object_t& o, const char* name, double value) {
  if (o.attribute_count >= SACCADE_OBJECT_MAX_ATTRIBUTES) return;
  saccade_attribute_t& a = o.attributes[o.attribute_count++];
  set_name(a.name, name);
  a.value = static_cast<float>(value);
}

// Solids get ids from here on, so that they never collide with people's indices.
inline constexpr int64_t kSolidIdBase = 1000;

inline int head_pose_code(const std::string& c) { return c == "A" ? 0 : c == "B" ? 1 : 2; }

// The objects view of one truth document (the same function for sim and file backends, so a
// replay gives the same objects): people (label "person", id = scene index, box = body box,
// position = head centre in the optical frame, attributes visibility, head_x/y/w/h, head_pose
// 0=A 1=B 2=C, distance, speaking) and solids (label, id = 1000 + index, box, position,
// attribute visibility).
inline void write_truth_objects(Context& ctx, const char* port, const json& truth,
                                int64_t timestamp_ns, const std::string& frame_id) {
  const auto& people = truth.at("people");
  const auto& solids = truth.at("solids");
  auto out = ctx.alloc_objects(port, std::max<uint32_t>(1, uint32_t(people.size() + solids.size())));
  out.packet->timestamp_ns = timestamp_ns;
  set_frame_id(out.packet, frame_id);
  auto item = [&](uint32_t k) -> saccade_object_t& {
    return *reinterpret_cast<saccade_object_t*>(reinterpret_cast<uint8_t*>(out->items) +
                                                size_t(k) * out->item_size);
  };
  auto fill = [](float* dst, const json& a, size_t n) {
    for (size_t k = 0; k < n; ++k) dst[k] = a[k].is_number() ? a[k].get<float>() : 0.0f;
  };
  uint32_t n = 0;
  for (const auto& p : people) {
    saccade_object_t& o = item(n++);
    o.id = p.at("index").get<int64_t>();
    set_name(o.label, "person");
    o.score = p.at("visibility").get<float>();
    o.flags = SACCADE_OBJECT_HAS_BOX | SACCADE_OBJECT_HAS_POSITION;
    fill(o.box, p.at("box"), 4);
    fill(o.position, p.at("head_camera"), 3);
    o.attribute_count = 0;
    const auto& hb = p.at("head_box");
    add_attribute(o, "visibility", p.at("visibility").get<double>());
    add_attribute(o, "head_x", hb[0].get<double>());
    add_attribute(o, "head_y", hb[1].get<double>());
    add_attribute(o, "head_w", hb[2].get<double>());
    add_attribute(o, "head_h", hb[3].get<double>());
    add_attribute(o, "head_pose", head_pose_code(p.at("head_pose").get<std::string>()));
    add_attribute(o, "distance", p.at("distance").get<double>());
    add_attribute(o, "speaking", p.at("speaking").get<bool>() ? 1.0 : 0.0);
  }
  for (const auto& s : solids) {
    saccade_object_t& o = item(n++);
    o.id = kSolidIdBase + s.at("index").get<int64_t>();
    set_name(o.label, s.at("label").get<std::string>());
    o.score = s.at("visibility").get<float>();
    o.flags = SACCADE_OBJECT_HAS_BOX | SACCADE_OBJECT_HAS_POSITION;
    fill(o.box, s.at("box"), 4);
    fill(o.position, s.at("position_camera"), 3);
    o.attribute_count = 0;
    add_attribute(o, "visibility", s.at("visibility").get<double>());
  }
  out->count = n;
}

inline void write_text(Context& ctx, const char* port, const std::string& text,
                       int64_t timestamp_ns, const std::string& frame_id) {
  auto out = ctx.set_text(port, text);
  out.packet->timestamp_ns = timestamp_ns;
  set_frame_id(out.packet, frame_id);
}

// --- recorded JSON lines (saccade.io.jsonl_writer) -------------------------------------------

struct Record {
  int64_t timestamp_ns = 0;
  std::string text;            // port "text"
  std::vector<double> vector;  // port "vector"
  std::vector<std::string> names;
};

// The records of one port ("text" or "vector") of a JSON-lines file, in file order. Throws
// saccade::Error (IO) naming the file and line when it is not what jsonl_writer writes.
inline std::vector<Record> read_records(const std::string& path, const std::string& port,
                                        const std::string& node) {
  std::ifstream in(path);
  if (!in)
    throw Error(SACCADE_ERROR_IO, node + ": '" + path + "': cannot open it (expected a JSON-lines "
                                         "file written by saccade.io.jsonl_writer)");
  std::vector<Record> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    json j;
    try {
      j = json::parse(line);
    } catch (const std::exception& e) {
      throw Error(SACCADE_ERROR_IO, node + ": '" + path + "':" + std::to_string(number) +
                                        ": not a JSON record: " + e.what());
    }
    if (!j.is_object() || !j.contains("port") || !j["port"].is_string() ||
        j["port"].get<std::string>() != port)
      continue;
    Record r;
    try {
      r.timestamp_ns = j.at("timestamp_ns").get<int64_t>();
      if (port == "text") r.text = j.at("text").get<std::string>();
      if (port == "vector") {
        for (const auto& v : j.at("vector")) r.vector.push_back(v.is_number() ? v.get<double>() : NAN);
        if (j.contains("names")) r.names = j["names"].get<std::vector<std::string>>();
      }
    } catch (const std::exception& e) {
      throw Error(SACCADE_ERROR_IO, node + ": '" + path + "':" + std::to_string(number) +
                                        ": a '" + port + "' record without the expected keys (" +
                                        e.what() + ")");
    }
    out.push_back(std::move(r));
  }
  if (out.empty())
    throw Error(SACCADE_ERROR_IO, node + ": '" + path + "': no '" + port + "' record in the file");
  return out;
}

// Parses a truth document (a recorded one: checks the keys the objects view needs).
inline json parse_truth(const std::string& text, const std::string& where) {
  json j;
  try {
    j = json::parse(text);
    (void)j.at("people");
    (void)j.at("solids");
  } catch (const std::exception& e) {
    throw Error(SACCADE_ERROR_IO, where + ": not a truth document (" + e.what() + ")");
  }
  return j;
}

inline saccade_intrinsics_t intrinsics_of(const sim::PinholeCamera& c) {
  return saccade_intrinsics_t{c.fx, c.fy, c.cx, c.cy};
}

// Copies a cv::Mat into a newly allocated image output of the same size.
inline OutputImage write_image(Context& ctx, const char* port, const cv::Mat& m, int32_t format,
                               int64_t timestamp_ns, const std::string& frame_id) {
  OutputImage out = ctx.alloc_image(port, uint32_t(m.cols), uint32_t(m.rows), format);
  cv::Mat dst = cv_view(out);
  if (dst.type() != m.type())
    throw Error(SACCADE_ERROR_INTERNAL, std::string("output '") + port + "': image of type " +
                                            cv::typeToString(m.type()) + " for " +
                                            format_name(format));
  m.copyTo(dst);
  out.packet()->timestamp_ns = timestamp_ns;
  set_frame_id(out.packet(), frame_id);
  return out;
}

}  // namespace saccade::drivers
