// saccade.control.active_view — active vision on rejection: when the classifier rejects what the
// camera sees, up to `max_attempts` looks elsewhere with a pan-tilt camera. Biron et al.
// (gist place recognition, BIRON), §3.3: a rejection means the scene is occluded (a person in
// the field of view, a camera shared with another application), so "3 attempts to resolve this
// occlusion by panning the camera away from its current field of view ... either by panning
// around a fixed angle until no rejection occurs, by moving along a trajectory trying to avoid
// typically moving humans in front of the robot or by moving the camera to the angle where the
// laser ranger (if available) detects the deepest area in the scene".
//
// Ports:
//   in  rejected  vector (required, triggers): the verdict of one classified frame. Named: the
//                 element `rejected_element` (saccade.classify.reject's {rejected, confidence});
//                 unnamed: element 0. Rejected when value >= reject_threshold; NaN = no verdict
//                 (the frame is not counted).
//   in  state     vector (optional): saccade.drivers.pantilt's state, named pan, tilt, moving
//                 (unnamed: its order, [pan, tilt, pan_speed, tilt_speed, moving])
//   in  person    objects (optional): people; those labelled `person_label` with a position
//   in  scan      image GRAY32F (optional): a laser range image (m, 0 = no reading), column c
//                 at azimuth scan_left_deg + c·(scan_right_deg − scan_left_deg)/(columns − 1)
//   out command   vector named pan, tilt (deg): only on calls where the node wants a move
//   out status    vector named state, attempt, target_pan, target_tilt, pan, every call;
//                 state 0 idle, 1 moving, 2 judging, 3 accepted, 4 gave_up
// State machine (a frame "counts" when the camera is still: state moving = 0 and pan within
// tolerance of the target; the verdict is taken from the settle_frames-th still frame on):
//   idle      no episode; verdict accepted → accepted; rejected → attempt 1 → moving
//   moving    a command is out; camera at the target and still → judging (idle if homing)
//   judging   verdict accepted → accepted; rejected → next attempt → moving, or after
//             max_attempts → gave_up (and a command home with on_give_up: home)
//   accepted  a rejected verdict → idle (N more still frames before the next episode);
//             with home_after_s > 0 and the camera away from home for that long → moving home
//   gave_up   waits for an accepted verdict → accepted
// Targets of attempt k (start = the pan where the episode began, clamped to the limits):
//   fixed_pan     start + k·step_deg (the other side, start − k·step_deg, when clamping leaves
//                 no move)
//   avoid_person  start + k·|step_deg| away from the nearest person's azimuth (last side kept
//                 while nobody is seen; fixed_pan's side before anyone was)
//   deepest       the scan column of largest median range whose azimuth lies within the pan
//                 limits and at least |step_deg| from every pan looked at in this episode
//                 (fixed_pan's target without a scan or such a column)
// Params: strategy, step_deg (30), max_attempts (3), settle_frames (5), rejected_element
//   ("rejected"), reject_threshold (0.5), home_pan, home_tilt (0, 0), pan_min, pan_max,
//   tilt_min, tilt_max (the PTU-46's −159, 159, −47, 31), tolerance_deg (0.5), move_timeout_s
//   (5), on_give_up (home|stay), home_after_s (0 = stay), person_label ("person"),
//   person_frame (camera|robot), scan_left_deg (90), scan_right_deg (−90).
//
//   look:
//     plugin: saccade.control.active_view
//     inputs: { rejected: reject.verdict, state: ptu.state, person: ptu.truth_objects }
//     params: { strategy: avoid_person, step_deg: 30, max_attempts: 3 }
//   ptu: { plugin: saccade.drivers.pantilt, inputs: { command: { from: look.command, delay: 1 } } }
#include <saccade/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace saccade::control {
namespace active_view_detail {

constexpr double kRadToDeg = 57.29577951308232;

enum class Strategy { kFixedPan = 0, kAvoidPerson = 1, kDeepest = 2 };
enum class Phase { kIdle = 0, kMoving = 1, kJudging = 2, kAccepted = 3, kGaveUp = 4 };

std::string name_at(const saccade_vector_t& v, uint32_t k) {
  const char* n = v.names + size_t(k) * SACCADE_NAME_SIZE;
  return std::string(n, strnlen(n, SACCADE_NAME_SIZE));
}

std::optional<float> named_element(const saccade_vector_t& v, const std::string& name) {
  if (!v.names) return std::nullopt;
  for (uint32_t k = 0; k < v.count; ++k)
    if (name_at(v, k) == name) return v.data[k];
  return std::nullopt;
}

std::string names_list(const saccade_vector_t& v) {
  std::string list;
  for (uint32_t k = 0; k < v.count; ++k) list += (k ? ", " : "") + name_at(v, k);
  return list.empty() ? "none" : list;
}

class ActiveView : public Node {
 public:
  static Description describe() {
    return Description("saccade.control.active_view")
        .name("Active view on rejection")
        .version("1.0.0")
        .summary("On a rejected view, up to max_attempts pan-tilt moves elsewhere: a fixed pan "
                 "step, away from a person, or toward the deepest laser direction")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Biron et al., gist place recognition with active vision (BIRON), §3.3")
        .tags({"control", "active vision", "pan-tilt"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("rejected", SACCADE_TYPE_VECTOR)
                   .doc("Verdict per classified frame: element 'rejected_element' (named) or "
                        "element 0; rejected when >= reject_threshold."))
        .input(Port::of("state", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("Pan-tilt state, named pan, tilt, moving (saccade.drivers.pantilt)."))
        .input(Port::of("person", SACCADE_TYPE_OBJECTS)
                   .optional()
                   .doc("People with positions (objects labelled person_label)."))
        .input(Port::image("scan", {SACCADE_PIXEL_GRAY32F})
                   .optional()
                   .doc("Laser range image in metres (0 = no reading); columns span "
                        "scan_left_deg..scan_right_deg."))
        .output(Port::of("command", SACCADE_TYPE_VECTOR)
                    .doc("Pan-tilt target, named pan, tilt (deg); only when a move is wanted."))
        .output(Port::of("status", SACCADE_TYPE_VECTOR)
                    .doc("state (0 idle, 1 moving, 2 judging, 3 accepted, 4 gave_up), attempt, "
                         "target_pan, target_tilt, pan."))
        .param(Param::Enum("strategy", {"fixed_pan", "avoid_person", "deepest"}, "fixed_pan")
                   .doc("Where to look on a rejection (paper §3.3's three ways)."))
        .param(Param::Float("step_deg", 30).range(-180, 180).unit("deg").doc(
            "Pan step per attempt (its sign: fixed_pan's side); deepest: the least separation "
            "from pans already looked at."))
        .param(Param::Int("max_attempts", 3).range(1, 100).doc("Attempts before giving up."))
        .param(Param::Int("settle_frames", 5).range(1, 100000).doc(
            "Still frames before a verdict counts (the camera has stopped and the classifier "
            "has seen the new view)."))
        .param(Param::String("rejected_element", "rejected")
                   .doc("Element of a named 'rejected' vector holding the verdict."))
        .param(Param::Float("reject_threshold", 0.5).doc("Rejected when the verdict >= this."))
        .param(Param::Float("home_pan", 0).range(-180, 180).unit("deg").doc("Home pan."))
        .param(Param::Float("home_tilt", 0).range(-90, 90).unit("deg").doc("Home tilt."))
        .param(Param::Float("pan_min", -159).range(-180, 180).unit("deg").doc("Pan limit."))
        .param(Param::Float("pan_max", 159).range(-180, 180).unit("deg").doc("Pan limit."))
        .param(Param::Float("tilt_min", -47).range(-90, 90).unit("deg").doc("Tilt limit."))
        .param(Param::Float("tilt_max", 31).range(-90, 90).unit("deg").doc("Tilt limit."))
        .param(Param::Float("tolerance_deg", 0.5).range(0, 45).unit("deg").doc(
            "The camera is at its target when pan and tilt are this close."))
        .param(Param::Float("move_timeout_s", 5).range(0, 3600).unit("s").doc(
            "A move not finished after this long is taken as done (with a warning); 0 = wait "
            "for ever."))
        .param(Param::Enum("on_give_up", {"home", "stay"}, "home")
                   .doc("After the last failed attempt: back to home, or stay."))
        .param(Param::Float("home_after_s", 0).range(0, 3.6e6).unit("s").doc(
            "Accepted away from home for this long: go back home; 0 = stay."))
        .param(Param::String("person_label", "person")
                   .doc("Label of the person objects; empty = every object with a position."))
        .param(Param::Enum("person_frame", {"camera", "robot"}, "camera")
                   .doc("camera: positions in the pan-tilt camera's optical frame (x right, z "
                        "forward); robot: x forward, y left, pan 0 along x."))
        .param(Param::Float("scan_left_deg", 90).range(-180, 180).unit("deg")
                   .doc("Azimuth of the scan's first column (+ = left)."))
        .param(Param::Float("scan_right_deg", -90).range(-180, 180).unit("deg")
                   .doc("Azimuth of the scan's last column."));
  }

  explicit ActiveView(const Params& p)
      : strategy_(static_cast<Strategy>(p.get_enum("strategy"))),
        step_(p.get_float("step_deg")),
        max_attempts_(int(p.get_int("max_attempts"))),
        settle_frames_(int(p.get_int("settle_frames"))),
        rejected_element_(p.get_string("rejected_element")),
        reject_threshold_(p.get_float("reject_threshold")),
        home_pan_(p.get_float("home_pan")),
        home_tilt_(p.get_float("home_tilt")),
        pan_min_(p.get_float("pan_min")),
        pan_max_(p.get_float("pan_max")),
        tilt_min_(p.get_float("tilt_min")),
        tilt_max_(p.get_float("tilt_max")),
        tolerance_(p.get_float("tolerance_deg")),
        move_timeout_ns_(int64_t(p.get_float("move_timeout_s") * 1e9)),
        home_on_give_up_(p.get_enum_label("on_give_up") == "home"),
        home_after_ns_(int64_t(p.get_float("home_after_s") * 1e9)),
        person_label_(p.get_string("person_label")),
        person_in_camera_(p.get_enum_label("person_frame") == "camera"),
        scan_left_(p.get_float("scan_left_deg")),
        scan_right_(p.get_float("scan_right_deg")) {
    if (step_ == 0) throw std::invalid_argument("param 'step_deg': must not be 0");
    if (!std::isfinite(reject_threshold_))
      throw std::invalid_argument("param 'reject_threshold': must be finite");
    if (rejected_element_.empty() || rejected_element_.size() >= SACCADE_NAME_SIZE)
      throw std::invalid_argument("param 'rejected_element': '" + rejected_element_ +
                                  "' must have 1 to " + std::to_string(SACCADE_NAME_SIZE - 1) +
                                  " bytes");
    if (pan_min_ > pan_max_ || tilt_min_ > tilt_max_)
      throw std::invalid_argument(
          "params 'pan_min'/'pan_max' (" + std::to_string(pan_min_) + ", " +
          std::to_string(pan_max_) + ") and 'tilt_min'/'tilt_max' (" + std::to_string(tilt_min_) +
          ", " + std::to_string(tilt_max_) + ") must be ordered min <= max");
    if (home_pan_ < pan_min_ || home_pan_ > pan_max_ || home_tilt_ < tilt_min_ ||
        home_tilt_ > tilt_max_)
      throw std::invalid_argument("params 'home_pan'/'home_tilt' (" + std::to_string(home_pan_) +
                                  ", " + std::to_string(home_tilt_) + ") lie outside the limits");
    if (scan_left_ == scan_right_)
      throw std::invalid_argument("params 'scan_left_deg' and 'scan_right_deg' must differ");
    looked_.reserve(size_t(max_attempts_) + 1);
    reset();
  }

  void reset() {
    phase_ = Phase::kIdle;
    attempt_ = 0;
    still_ = 0;
    homing_ = false;
    pan_ = target_pan_ = home_pan_;
    tilt_ = target_tilt_ = home_tilt_;
    start_pan_ = home_pan_;
    avoid_side_ = 0;
    looked_.clear();
    moved_at_ns_ = since_ns_ = 0;
  }

  void process(Context& ctx) {
    const Packet verdict_packet = ctx.input("rejected").latest();
    const int64_t now = verdict_packet.timestamp_ns();
    const std::optional<bool> rejected = read_verdict(verdict_packet.vector());
    const bool has_state = ctx.has("state");
    if (has_state) read_state(ctx.input("state").latest().vector());
    if (ctx.has("person")) read_people(ctx.input("person").latest().objects());
    if (ctx.has("scan")) read_scan(ctx.input("scan").latest().image());

    // A moving camera, or one short of the commanded target, sees a view in passing. Without
    // a state the camera is taken as still from the second frame after a command.
    const bool at_target = std::abs(pan_ - target_pan_) <= tolerance_ &&
                           std::abs(tilt_ - target_tilt_) <= tolerance_;
    const bool still = has_state ? !moving_ && (phase_ != Phase::kMoving || at_target)
                                 : !command_pending_;
    command_pending_ = false;
    still_ = still ? still_ + 1 : 0;
    if (!has_state) pan_ = target_pan_, tilt_ = target_tilt_;

    if (phase_ == Phase::kMoving) {
      if (still) {
        arrive(now);
      } else if (move_timeout_ns_ > 0 && now - moved_at_ns_ > move_timeout_ns_) {
        warn("the camera has not reached pan " + std::to_string(target_pan_) + ", tilt " +
             std::to_string(target_tilt_) + " deg within move_timeout_s (it is at pan " +
             std::to_string(pan_) + ", tilt " + std::to_string(tilt_) +
             "): judging from where it is");
        target_pan_ = pan_, target_tilt_ = tilt_;
        still_ = 1;
        arrive(now);
      }
    }
    if (phase_ != Phase::kMoving && still_ >= settle_frames_) {
      if (rejected)
        judge(ctx, *rejected, now);
      else if (phase_ == Phase::kAccepted)
        maybe_go_home(ctx, now);
    }
    write_status(ctx);
  }

 private:
  void judge(Context& ctx, bool rejected, int64_t now) {
    switch (phase_) {
      case Phase::kIdle:
        if (!rejected) {
          accept(now);
        } else {
          start_pan_ = pan_;
          looked_.assign(1, pan_);
          attempt_ = 0;
          next_attempt(ctx, now);
        }
        break;
      case Phase::kJudging:
        if (!rejected) {
          accept(now);
        } else if (attempt_ < max_attempts_) {
          next_attempt(ctx, now);
        } else {
          phase_ = Phase::kGaveUp;
          info("view still rejected after " + std::to_string(attempt_) +
               " attempts: giving up");
          if (home_on_give_up_ && !at_home()) command(ctx, home_pan_, home_tilt_, now);
        }
        break;
      case Phase::kAccepted:
        if (rejected) {
          phase_ = Phase::kIdle;
          still_ = 0;  // the rejection must last settle_frames more frames
        } else {
          maybe_go_home(ctx, now);
        }
        break;
      case Phase::kGaveUp:
        if (!rejected) accept(now);
        break;
      case Phase::kMoving:
        break;
    }
  }

  void accept(int64_t now) {
    if (phase_ != Phase::kAccepted) since_ns_ = now;
    phase_ = Phase::kAccepted;
  }

  bool at_home() const {
    return std::abs(pan_ - home_pan_) <= tolerance_ && std::abs(tilt_ - home_tilt_) <= tolerance_;
  }

  // Accepted away from home for home_after_s: back home (then idle: judged afresh).
  void maybe_go_home(Context& ctx, int64_t now) {
    if (home_after_ns_ == 0 || now - since_ns_ < home_after_ns_ || at_home()) return;
    homing_ = true;
    command(ctx, home_pan_, home_tilt_, now);
    phase_ = Phase::kMoving;
  }

  void arrive(int64_t now) {
    phase_ = homing_ ? Phase::kIdle : Phase::kJudging;
    homing_ = false;
    since_ns_ = now;
  }

  void next_attempt(Context& ctx, int64_t now) {
    ++attempt_;
    const double pan = attempt_target(attempt_);
    looked_.push_back(pan);
    command(ctx, pan, std::clamp(tilt_, tilt_min_, tilt_max_), now);
    phase_ = Phase::kMoving;
  }

  double clamp_pan(double pan) const { return std::clamp(pan, pan_min_, pan_max_); }

  // start + side·k·|step|, or the other side when the limits leave no move that way.
  double stepped(int k, double side) const {
    const double there = clamp_pan(start_pan_ + side * k * std::abs(step_));
    if (std::abs(there - pan_) > tolerance_) return there;
    return clamp_pan(start_pan_ - side * k * std::abs(step_));
  }

  double attempt_target(int k) {
    const double fixed_side = step_ > 0 ? 1.0 : -1.0;
    if (strategy_ == Strategy::kAvoidPerson) {
      if (person_azimuth_) avoid_side_ = *person_azimuth_ >= start_pan_ ? -1.0 : 1.0;
      return stepped(k, avoid_side_ != 0 ? avoid_side_ : fixed_side);
    }
    if (strategy_ == Strategy::kDeepest) {
      if (const std::optional<double> deepest = deepest_direction()) return *deepest;
    }
    return stepped(k, fixed_side);
  }

  // The azimuth of the deepest scan column within the pan limits and at least |step| from
  // every pan looked at in this episode; ties go to the column nearest the episode's start.
  std::optional<double> deepest_direction() const {
    std::optional<double> best;
    float best_depth = 0;
    const size_t columns = column_depth_.size();
    for (size_t c = 0; c < columns; ++c) {
      const float depth = column_depth_[c];
      if (!(depth > 0)) continue;
      const double azimuth =
          scan_left_ + double(c) * (scan_right_ - scan_left_) / double(columns - 1);
      if (azimuth < pan_min_ || azimuth > pan_max_) continue;
      bool seen = false;
      for (const double pan : looked_) seen = seen || std::abs(azimuth - pan) < std::abs(step_);
      if (seen) continue;
      if (!best || depth > best_depth ||
          (depth == best_depth && std::abs(azimuth - start_pan_) < std::abs(*best - start_pan_))) {
        best = azimuth;
        best_depth = depth;
      }
    }
    return best;
  }

  void command(Context& ctx, double pan, double tilt, int64_t now) {
    target_pan_ = clamp_pan(pan);
    target_tilt_ = std::clamp(tilt, tilt_min_, tilt_max_);
    auto out = ctx.alloc_vector("command", 2, true);
    out->data[0] = float(target_pan_);
    out->data[1] = float(target_tilt_);
    std::snprintf(out->names, SACCADE_NAME_SIZE, "%s", "pan");
    std::snprintf(out->names + SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s", "tilt");
    command_pending_ = true;
    moved_at_ns_ = now;
    still_ = 0;
  }

  void write_status(Context& ctx) const {
    static const char* names[] = {"state", "attempt", "target_pan", "target_tilt", "pan"};
    const float values[] = {float(int(phase_)), float(attempt_), float(target_pan_),
                            float(target_tilt_), float(pan_)};
    auto out = ctx.alloc_vector("status", 5, true);
    for (uint32_t k = 0; k < 5; ++k) {
      out->data[k] = values[k];
      std::snprintf(out->names + size_t(k) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                    names[k]);
    }
  }

  std::optional<bool> read_verdict(const saccade_vector_t& v) const {
    float value;
    if (v.names) {
      const std::optional<float> named = named_element(v, rejected_element_);
      if (!named)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'rejected': the named vector has no element '" + rejected_element_ +
                        "' (param 'rejected_element'); its elements: " + names_list(v));
      value = *named;
    } else {
      if (v.count == 0)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'rejected': empty vector; expected the verdict in element 0 or a "
                    "named element '" + rejected_element_ + "'");
      value = v.data[0];
    }
    if (std::isnan(value)) return std::nullopt;
    return value >= reject_threshold_;
  }

  // Named pan, tilt, moving; unnamed: saccade.drivers.pantilt's order [pan, tilt, pan_speed,
  // tilt_speed, moving].
  void read_state(const saccade_vector_t& v) {
    std::optional<float> pan, tilt, moving;
    if (v.names) {
      pan = named_element(v, "pan");
      tilt = named_element(v, "tilt");
      moving = named_element(v, "moving");
    } else if (v.count >= 2) {
      pan = v.data[0];
      tilt = v.data[1];
      if (v.count >= 5) moving = v.data[4];
    }
    if (!pan || !std::isfinite(*pan))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'state': expected a finite 'pan' (deg): a vector named pan, tilt, "
                  "moving or [pan, tilt, pan_speed, tilt_speed, moving] as "
                  "saccade.drivers.pantilt's state; got " +
                      (v.names ? "the elements " + names_list(v)
                               : std::to_string(v.count) + " unnamed elements"));
    pan_ = *pan;
    if (tilt && std::isfinite(*tilt)) tilt_ = *tilt;
    moving_ = moving && *moving >= 0.5f;
  }

  // The azimuth (deg in the pan frame, + left) of the nearest person with a position.
  void read_people(const saccade_objects_t& in) {
    if (in.count > 0 && (!in.items || in.item_size < sizeof(saccade_object_t) ||
                         in.count > in.capacity))
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'person': malformed objects packet (count " +
                                               std::to_string(in.count) + ", capacity " +
                                               std::to_string(in.capacity) + ")");
    person_azimuth_.reset();
    double nearest = std::numeric_limits<double>::infinity();
    const auto* base = reinterpret_cast<const uint8_t*>(in.items);
    for (uint32_t k = 0; k < in.count; ++k) {
      const auto& o = *reinterpret_cast<const saccade_object_t*>(base + size_t(k) * in.item_size);
      if (!(o.flags & SACCADE_OBJECT_HAS_POSITION)) continue;
      if (!person_label_.empty() &&
          std::string(o.label, strnlen(o.label, SACCADE_NAME_SIZE)) != person_label_)
        continue;
      const double x = o.position[0], y = o.position[1], z = o.position[2];
      const double distance = std::sqrt(x * x + y * y + z * z);
      if (!std::isfinite(distance) || distance >= nearest) continue;
      nearest = distance;
      person_azimuth_ = person_in_camera_ ? pan_ + std::atan2(-x, z) * kRadToDeg
                                          : std::atan2(y, x) * kRadToDeg;
    }
  }

  // Per column: the median of the valid readings (> 0, finite) over the rows.
  void read_scan(const ImageView& scan) {
    if (scan.width() < 2)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'scan': a range image needs at least 2 "
                                           "columns (azimuths), got " +
                                               std::to_string(scan.width()));
    column_depth_.assign(scan.width(), 0.0f);
    column_.reserve(scan.height());
    for (uint32_t c = 0; c < scan.width(); ++c) {
      column_.clear();
      for (uint32_t r = 0; r < scan.height(); ++r) {
        const float range = scan.row<float>(r)[c];
        if (range > 0 && std::isfinite(range)) column_.push_back(range);
      }
      if (column_.empty()) continue;
      const size_t mid = column_.size() / 2;
      std::nth_element(column_.begin(), column_.begin() + long(mid), column_.end());
      float median = column_[mid];
      if (column_.size() % 2 == 0)
        median = 0.5f * (median + *std::max_element(column_.begin(), column_.begin() + long(mid)));
      column_depth_[c] = median;
    }
  }

  Strategy strategy_;
  double step_;
  int max_attempts_, settle_frames_;
  std::string rejected_element_;
  double reject_threshold_;
  double home_pan_, home_tilt_, pan_min_, pan_max_, tilt_min_, tilt_max_, tolerance_;
  int64_t move_timeout_ns_;
  bool home_on_give_up_;
  int64_t home_after_ns_;
  std::string person_label_;
  bool person_in_camera_;
  double scan_left_, scan_right_;

  Phase phase_ = Phase::kIdle;
  int attempt_ = 0, still_ = 0;
  bool homing_ = false, moving_ = false, command_pending_ = false;
  double pan_ = 0, tilt_ = 0, target_pan_ = 0, target_tilt_ = 0, start_pan_ = 0;
  double avoid_side_ = 0;
  std::optional<double> person_azimuth_;
  std::vector<double> looked_;
  std::vector<float> column_depth_, column_;
  int64_t moved_at_ns_ = 0, since_ns_ = 0;
};

}  // namespace active_view_detail

SACCADE_NODE_CLASS(active_view_node, active_view_detail::ActiveView)

}  // namespace saccade::control
