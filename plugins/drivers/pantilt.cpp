// saccade.drivers.pantilt — a color camera on a pan-tilt unit (modelled on a Directed Perception
// PTU-46: pan ±159°, tilt −47° to +31°), steered by absolute pan/tilt targets with slew-rate
// limits; rendered from a scene (`sim`), read from recordings (`file`), or a real unit (`device`:
// a FLIR / Directed Perception PTU over its ASCII protocol, or a Sony VISCA pan-tilt camera such as
// the EVI-D70 or EVI-D31, and a camera through VideoCapture).
//
// Ports:
//   in  command   vector (optional): absolute targets in degrees, [pan, tilt], or named
//                 elements "pan" and/or "tilt" (a named vector may set only one). Targets
//                 beyond the limits are clamped, with a warning.
//   out image     BGR8 (640×480 by default) with intrinsics
//   out state     vector named pan, tilt, pan_speed, tilt_speed (degrees, deg/s) and moving
//                 (1 while either axis is short of its target), at the frame's time
//   out truth     text: the frame's truth document (docs/drivers.md)
//   out truth_objects  objects, as saccade.drivers.xtion
// Kinematics: each frame the axes move toward their targets by at most speed / fps (a command
// received with frame k is reached from frame k on, at the slew rate); the camera pose is
// mount ∘ Rz(pan) ∘ Ry(−tilt): pan + = left, tilt + = up, the camera looking along the
// rotated mount +x. Frame 0 starts at `initial_pan`, `initial_tilt`.
// Params:
//   backend                     sim|file|device (default sim)
//   scene, seed, fps (30), mount ("pantilt"), noise, loop, start, end: the sim backend's
//   width, height (640, 480), hfov (deg, 60): the camera
//   pan_speed, tilt_speed       deg/s (default 60, 60)
//   pan_min, pan_max            deg (default −159, 159)
//   tilt_min, tilt_max          deg (default −47, 31)
//   initial_pan, initial_tilt   deg (default 0, 0)
//   image                       file: a video file or an image folder
//   states                      file: JSON lines of the state port (jsonl_writer); without it
//                               the state is constant at initial_pan / initial_tilt
//   truth                       file: JSON lines of the truth port
//   protocol                    device: ptu (default) or visca
//   address, baud               device: the unit, "tcp://HOST:PORT" (serial-to-Ethernet adapter,
//                               `saccade emulate ptu`) or a serial port "/dev/ttyUSB0"
//                               ("serial:/dev/ttyUSB0?baud=9600"); baud default 9600
//   visca_model, visca_address  device, visca: evi-d70 (default) or evi-d31, whose position units,
//                               ranges and speed levels are used; the camera's address 1..7 on
//                               the chain (default 1)
//   camera                      device: /dev/videoN, a camera index, or a URL / pipeline that
//                               VideoCapture opens (an IP camera's MJPEG stream)
//   latency, timeout            device: seconds between exposure and reception (subtracted from
//                               the host clock at reception); the PTU's reply timeout
// Timestamps: frame i at i·1e9/fps (file: the recorded state or truth timestamps if given;
// device: the host's steady clock when the frame arrived, minus `latency`).
// Device backend: the limits and speeds are sent to the unit (its own limits are queried and
// the tighter ones used; VISCA: the model's), and it starts at initial_pan/initial_tilt. VISCA
// speeds are levels: the lowest level not slower than pan_speed / tilt_speed, levels taken as
// proportional to the model's top speed; VISCA's pan is positive to the right, so its positions
// are negated. A PTU thread applies the
// newest command and polls the positions (integer counts: arrived = equal counts); a camera
// thread grabs frames. process() returns the newest frame with the state the unit reported at
// or before the frame's time, or SACCADE_TRY_AGAIN; no truth. A unit or camera lost is reopened
// with bounded exponential backoff while the graph keeps running; every change of state is
// logged once; counters: ptu_errors, ptu_timeouts, ptu_garbled, reconnects, frames,
// dropped_frames, camera_failures.
// The runner steps this node like a source when its command arrives through a `delay: 1` edge
// (the usual feedback loop from a gaze controller).
//
//   ptu:
//     plugin: saccade.drivers.pantilt
//     inputs: { command: { from: gaze.command, delay: 1 } }
//     params: { backend: sim, scene: ../scenes/apartment.yaml, pan_speed: 60 }
#include "driver_support.hpp"

#include "device/ptu_protocol.hpp"
#include "device/visca.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

namespace saccade::drivers {
namespace {

constexpr const char* kPantilt = "saccade.drivers.pantilt";

// --- device backend: a PTU on a ByteLink and a camera through VideoCapture --------------------

struct PtuDeviceSettings {
  std::string address;  // as given; parsed by device::parse_link_address
  int baud = 9600;
  bool visca = false;
  device::visca::Model visca_model;
  int visca_address = 1;
  std::string camera;
  double latency_s = 0, timeout_s = 0.5, fps = 30;
  int width = 640, height = 480;
  double pan_min, pan_max, tilt_min, tilt_max, pan_speed, tilt_speed, initial_pan, initial_tilt;
};

// What the unit reported: positions (counts) and the targets it was moving to, at reception.
struct PtuSample {
  int64_t t_ns = 0;
  int32_t pan = 0, tilt = 0, target_pan = 0, target_tilt = 0;
  double pan_deg = 0, tilt_deg = 0, pan_rate = 0, tilt_rate = 0;  // deg, deg/s
};


// A refusal by the unit (PTU "!", VISCA z0 6s EE FF): logged, and the next round tries again.
struct UnitRefused : std::runtime_error {
  UnitRefused(const std::string& what, std::string reply)
      : std::runtime_error(what), reply(std::move(reply)) {}
  std::string reply;  // the unit's own words or code, to log each different one once
};

// The pan-tilt unit of the device backend in integer counts of its own resolution, pan + = left.
// [PTU thread] for everything, after the link opened.
class PanTiltUnit {
 public:
  virtual ~PanTiltUnit() = default;
  virtual const char* kind() const = 0;  // "PTU", "VISCA camera": for messages
  virtual void initialize() = 0;
  virtual double pan_arcsec_per_count() const = 0;
  virtual double tilt_arcsec_per_count() const = 0;
  // Degrees to the nearest count and back, at the unit's resolution.
  int32_t pan_counts(double deg) const {
    return device::ptu_counts_from_deg(deg, pan_arcsec_per_count());
  }
  int32_t tilt_counts(double deg) const {
    return device::ptu_counts_from_deg(deg, tilt_arcsec_per_count());
  }
  double pan_deg(int32_t c) const { return device::ptu_deg_from_counts(c, pan_arcsec_per_count()); }
  double tilt_deg(int32_t c) const {
    return device::ptu_deg_from_counts(c, tilt_arcsec_per_count());
  }
  virtual int32_t pan_min() const = 0;
  virtual int32_t pan_max() const = 0;
  virtual int32_t tilt_min() const = 0;
  virtual int32_t tilt_max() const = 0;
  virtual void set_speed_deg(double pan, double tilt) = 0;  // the unit's nearest, at most these
  // New targets; `pan_changed` / `tilt_changed` say which differ from the last sent.
  virtual void move_to(int32_t pan, int32_t tilt, bool pan_changed, bool tilt_changed) = 0;
  virtual std::pair<int32_t, int32_t> position() = 0;
  struct Counts {
    uint64_t errors = 0, timeouts = 0, garbled = 0;
  };
  virtual Counts counts() const = 0;
};

class PtuUnit : public PanTiltUnit {
 public:
  PtuUnit(device::ByteLink& link, std::chrono::milliseconds timeout)
      : ptu_(link, timeout, /*attempts=*/3) {}
  const char* kind() const override { return "PTU"; }
  void initialize() override { refusals([&] { ptu_.initialize(); }); }
  double pan_arcsec_per_count() const override { return ptu_.pan_resolution_arcsec(); }
  double tilt_arcsec_per_count() const override { return ptu_.tilt_resolution_arcsec(); }
  int32_t pan_min() const override { return ptu_.pan_min(); }
  int32_t pan_max() const override { return ptu_.pan_max(); }
  int32_t tilt_min() const override { return ptu_.tilt_min(); }
  int32_t tilt_max() const override { return ptu_.tilt_max(); }
  void set_speed_deg(double pan, double tilt) override {
    int32_t pan_speed = ptu_.pan_counts(pan), tilt_speed = ptu_.tilt_counts(tilt);
    try {  // the upper speeds (PU, TU): not every firmware answers them
      pan_speed = int32_t(std::min<int64_t>(pan_speed, ptu_.query_integer("PU")));
      tilt_speed = int32_t(std::min<int64_t>(tilt_speed, ptu_.query_integer("TU")));
    } catch (const device::PtuError&) {
    }
    refusals([&] { ptu_.set_speed_counts(pan_speed, tilt_speed); });
  }
  void move_to(int32_t pan, int32_t tilt, bool pan_changed, bool tilt_changed) override {
    refusals([&] {
      if (pan_changed) ptu_.move_pan_counts(pan);
      if (tilt_changed) ptu_.move_tilt_counts(tilt);
    });
  }
  std::pair<int32_t, int32_t> position() override {
    return refusals([&] { return ptu_.position_counts(); });
  }
  Counts counts() const override {
    return {ptu_.error_replies(), ptu_.timeouts(),
            ptu_.bad_replies() + ptu_.discarded_lines() + ptu_.noisy_replies()};
  }

 private:
  template <class F>
  auto refusals(F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const device::PtuError& e) {
      throw UnitRefused(e.what(), e.reply);
    }
  }
  device::PtuClient ptu_;
};

class ViscaUnit : public PanTiltUnit {
 public:
  ViscaUnit(device::ByteLink& link, std::chrono::milliseconds timeout,
            const device::visca::Model& model, int address)
      : visca_(link, address, timeout, /*attempts=*/3), m_(model) {}
  const char* kind() const override { return "VISCA camera"; }
  void initialize() override { refusals([&] { visca_.initialize(); }); }
  // VISCA's pan is positive to the right: counts here are its positions negated.
  double pan_arcsec_per_count() const override { return m_.pan_deg_per_unit * 3600.0; }
  double tilt_arcsec_per_count() const override { return m_.tilt_deg_per_unit * 3600.0; }
  int32_t pan_min() const override { return -m_.pan_max; }
  int32_t pan_max() const override { return -m_.pan_min; }
  int32_t tilt_min() const override { return m_.tilt_min; }
  int32_t tilt_max() const override { return m_.tilt_max; }
  void set_speed_deg(double pan, double tilt) override {
    pan_level_ = device::visca::speed_level(pan, m_.pan_levels, m_.pan_max_speed);
    tilt_level_ = device::visca::speed_level(tilt, m_.tilt_levels, m_.tilt_max_speed);
  }
  // One absolute command moves both axes.
  void move_to(int32_t pan, int32_t tilt, bool, bool) override {
    refusals([&] { visca_.move_to(pan_level_, tilt_level_, int16_t(-pan), int16_t(tilt)); });
  }
  std::pair<int32_t, int32_t> position() override {
    const auto [pan, tilt] = refusals([&] { return visca_.position(); });
    return {-int32_t(pan), int32_t(tilt)};
  }
  Counts counts() const override {
    const auto& st = visca_.stats();
    return {visca_.error_replies(), visca_.timeouts(),
            st.overlong + st.garbage_bytes + visca_.stray_replies()};
  }

 private:
  template <class F>
  auto refusals(F&& f) -> decltype(f()) {
    try {
      return f();
    } catch (const device::visca::ViscaError& e) {
      char code[8];
      std::snprintf(code, sizeof code, "%02X", e.code);
      throw UnitRefused(e.what(), code);
    }
  }
  device::visca::ViscaClient visca_;
  device::visca::Model m_;
  int pan_level_ = 1, tilt_level_ = 1;
};

// The PTU and the camera of the device backend, each served by its own thread, reconnecting
// with bounded exponential backoff. [process] for take_frame/set_targets/notes, [any-thread]
// for the counters.
class PtuCameraDevice {
 public:
  explicit PtuCameraDevice(PtuDeviceSettings s)
      : s_(std::move(s)), link_(device::parse_link_address(s_.address, s_.baud)) {
    if (s_.visca)
      unit_ = std::make_unique<ViscaUnit>(link_, timeout(), s_.visca_model, s_.visca_address);
    else
      unit_ = std::make_unique<PtuUnit>(link_, timeout());
  }
  ~PtuCameraDevice() { stop(); }

  // Opens both devices once (a failure is one clear line), sends limits, speeds and the
  // initial position, then starts the threads.
  void start() {
    try {
      // A unit that answers but garbles its replies now and then gets a second and third try;
      // one that cannot be reached (LinkError) does not.
      for (int attempt = 1;; ++attempt) {
        try {
          connect_ptu();
          break;
        } catch (const device::LinkError&) {
          throw;
        } catch (const std::runtime_error&) {
          if (attempt >= 3) throw;
        }
      }
      publish_ptu_counters();
    } catch (const device::LinkInterrupted&) {
      throw;
    } catch (const std::exception& e) {
      throw Error(SACCADE_ERROR_DEVICE,
                  std::string(kPantilt) + ": backend device: cannot use the " + unit_->kind() +
                      " at '" + s_.address + "': " + e.what() +
                      " (check the address, that the unit is powered and cabled, the baud rate; "
                      "for a serial port: membership of group dialout or a udev rule)");
    }
    if (!open_camera())
      throw Error(SACCADE_ERROR_DEVICE,
                  std::string(kPantilt) + ": backend device: cannot open the camera '" + s_.camera +
                      "' with OpenCV VideoCapture (" + camera_tried() +
                      "; check that it exists (v4l2-ctl --list-devices), membership of group "
                      "video or a udev rule, the cable; for a URL that the stream is served)");
    stopping_ = false;
    ptu_thread_ = std::thread([this] { run_ptu(); });
    camera_thread_ = std::thread([this] { run_camera(); });
  }

  // Wakes both threads (a blocked read returns at once on the PTU, within the read timeout on
  // the camera) and joins them.
  void stop() {
    {
      std::lock_guard lock(mutex_);  // so that no thread misses the wake-up between test and wait
      stopping_ = true;
    }
    link_.interrupt();
    wake_.notify_all();
    if (ptu_thread_.joinable()) ptu_thread_.join();
    if (camera_thread_.joinable()) camera_thread_.join();
    link_.close();
    link_.clear_interrupt();
    capture_.release();
  }

  // The newest target in degrees (already clamped to the params' limits).
  void set_targets(double pan, double tilt) {
    std::lock_guard lock(mutex_);
    wanted_pan_ = pan;
    wanted_tilt_ = tilt;
    targets_changed_ = true;
    wake_.notify_all();
  }

  // The newest frame not yet taken, its timestamp and the unit's state at that time; waits up
  // to `wait` for one.
  bool take_frame(cv::Mat& image, int64_t& timestamp_ns, std::optional<PtuSample>& state,
                  std::chrono::milliseconds wait) {
    std::unique_lock lock(mutex_);
    if (!frame_ready_.wait_for(lock, wait, [&] { return frame_seq_ != taken_seq_; })) return false;
    cv::swap(image, newest_);
    timestamp_ns = newest_ns_;
    taken_seq_ = frame_seq_;
    state.reset();
    for (auto it = samples_.rbegin(); it != samples_.rend(); ++it)
      if (it->t_ns <= timestamp_ns) {
        state = *it;
        break;
      }
    if (!state && !samples_.empty()) state = samples_.front();
    return true;
  }

  // Log lines of the threads' state changes, for the caller to log from [process].
  std::vector<std::pair<int32_t, std::string>> take_notes() {
    std::lock_guard lock(mutex_);
    return std::exchange(notes_, {});
  }

  std::vector<Counter> counters() const {
    return {{"ptu_errors", ptu_errors_.load(),
             "commands the unit refused (PTU: '!' replies; VISCA: errors but 'canceled')"},
            {"ptu_timeouts", ptu_timeouts_.load(), "unit commands without a reply in time"},
            {"ptu_garbled", ptu_garbled_.load(),
             "unit replies with noise, unreadable values, or that answered nothing asked"},
            {"reconnects", reconnects_.load(), "times the PTU or the camera was opened again"},
            {"frames", frames_.load(), "camera frames received"},
            {"dropped_frames", dropped_.load(), "frames replaced by a newer one before use"},
            {"camera_failures", camera_failures_.load(),
             "camera reads or opens that failed (stream ended, device gone)"}};
  }

 private:
  std::chrono::milliseconds timeout() const {
    return std::chrono::milliseconds(std::max<int64_t>(10, std::llround(s_.timeout_s * 1000)));
  }

  // A state change of one of the devices, logged once (not once per failed attempt).
  void note(std::string& last, const std::string& key, int32_t level, const std::string& line) {
    if (last == key) return;
    last = key;
    std::lock_guard lock(mutex_);
    notes_.emplace_back(level, std::string(kPantilt) + ": " + line);
  }

  // Waits up to `d` or until stopping (or, with `on_command`, until a new target arrives).
  void pause(std::chrono::milliseconds d, bool on_command = false) {
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, d, [&] { return stopping_.load() || (on_command && targets_changed_); });
  }

  // Connects, initializes and configures the unit: the tighter limits, the speeds, the first
  // target (the initial position, or the newest command after a reconnection).
  void connect_ptu() {
    PanTiltUnit& u = *unit_;
    link_.close();
    link_.open(std::chrono::milliseconds(2000));
    u.initialize();
    sent_pan_ = sent_tilt_ = INT32_MIN;  // a unit met again gets its targets again
    const double pr = u.pan_arcsec_per_count(), tr = u.tilt_arcsec_per_count();
    const auto inward = [](double deg, double res, bool upper) {
      const double c = deg * 3600.0 / res;
      return int32_t(upper ? std::floor(c + 1e-9) : std::ceil(c - 1e-9));
    };
    const int32_t want_pan_lo = inward(s_.pan_min, pr, false);
    const int32_t want_pan_hi = inward(s_.pan_max, pr, true);
    const int32_t want_tilt_lo = inward(s_.tilt_min, tr, false);
    const int32_t want_tilt_hi = inward(s_.tilt_max, tr, true);
    pan_lo_ = std::max(u.pan_min(), want_pan_lo);
    pan_hi_ = std::min(u.pan_max(), want_pan_hi);
    tilt_lo_ = std::max(u.tilt_min(), want_tilt_lo);
    tilt_hi_ = std::min(u.tilt_max(), want_tilt_hi);
    if (pan_lo_ > pan_hi_ || tilt_lo_ > tilt_hi_)
      throw std::runtime_error("the unit's limits (pan " + std::to_string(u.pan_min()) + ".." +
                               std::to_string(u.pan_max()) + ", tilt " +
                               std::to_string(u.tilt_min()) + ".." + std::to_string(u.tilt_max()) +
                               " counts) do not overlap the params' limits");
    if (u.pan_min() > want_pan_lo || u.pan_max() < want_pan_hi || u.tilt_min() > want_tilt_lo ||
        u.tilt_max() < want_tilt_hi)
      note(limits_note_, "tighter", SACCADE_LOG_WARNING,
           std::string("the ") + u.kind() + "'s own limits (pan " +
               fmt_deg(u.pan_deg(u.pan_min())) + ".." + fmt_deg(u.pan_deg(u.pan_max())) + ", tilt " +
               fmt_deg(u.tilt_deg(u.tilt_min())) + ".." + fmt_deg(u.tilt_deg(u.tilt_max())) +
               " deg) are tighter than the params': targets are clamped to them");
    u.set_speed_deg(s_.pan_speed, s_.tilt_speed);
    {
      std::lock_guard lock(mutex_);
      if (!have_wanted_) {
        wanted_pan_ = s_.initial_pan;
        wanted_tilt_ = s_.initial_tilt;
        have_wanted_ = true;
      }
      targets_changed_ = true;
    }
    apply_targets();
    poll();
  }

  static std::string fmt_deg(double d) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", d);
    return b;
  }

  void apply_targets() {
    double pan, tilt;
    {
      std::lock_guard lock(mutex_);
      if (!targets_changed_) return;
      targets_changed_ = false;
      pan = wanted_pan_;
      tilt = wanted_tilt_;
    }
    const int32_t p = std::clamp(unit_->pan_counts(pan), pan_lo_, pan_hi_);
    const int32_t t = std::clamp(unit_->tilt_counts(tilt), tilt_lo_, tilt_hi_);
    try {
      if (p != sent_pan_ || t != sent_tilt_) unit_->move_to(p, t, p != sent_pan_, t != sent_tilt_);
      sent_pan_ = p;
      sent_tilt_ = t;
    } catch (...) {
      std::lock_guard lock(mutex_);
      targets_changed_ = true;  // not (all) sent: again on the next round
      throw;
    }
  }

  void poll() {
    const auto [pan, tilt] = unit_->position();
    PtuSample s;
    s.t_ns = device::steady_now_ns();
    s.pan = pan;
    s.tilt = tilt;
    s.target_pan = sent_pan_;
    s.target_tilt = sent_tilt_;
    s.pan_deg = unit_->pan_deg(pan);
    s.tilt_deg = unit_->tilt_deg(tilt);
    std::lock_guard lock(mutex_);
    if (!samples_.empty()) {
      const PtuSample& prev = samples_.back();
      const double dt = double(s.t_ns - prev.t_ns) * 1e-9;
      if (dt > 0) {
        s.pan_rate = (s.pan_deg - prev.pan_deg) / dt;
        s.tilt_rate = (s.tilt_deg - prev.tilt_deg) / dt;
      }
    }
    samples_.push_back(s);
    if (samples_.size() > 512) samples_.pop_front();
  }

  void run_ptu() {
    device::Backoff backoff;
    bool connected = true;
    while (!stopping_) {
      try {
        if (!connected) {
          connect_ptu();
          connected = true;
          ++reconnects_;
          note(ptu_note_, "ok", SACCADE_LOG_INFO,
               std::string(unit_->kind()) + " '" + s_.address + "' is back");
        }
        apply_targets();
        poll();
        note(ptu_note_, "ok", SACCADE_LOG_INFO,
             std::string(unit_->kind()) + " '" + s_.address + "' answers again");
        backoff.reset();
        publish_ptu_counters();
        pause(std::chrono::milliseconds(10), true);
      } catch (const device::LinkInterrupted&) {
        return;
      } catch (const UnitRefused& e) {
        // Refused three times in a row (the client retries): log it, keep going.
        publish_ptu_counters();
        note(ptu_note_, "error " + e.reply, SACCADE_LOG_WARNING, e.what());
        pause(backoff.next());
      } catch (const std::exception& e) {
        // LinkError, or replies lost or unreadable three times in a row: start afresh.
        publish_ptu_counters();
        if (stopping_) return;
        note(ptu_note_, "away", SACCADE_LOG_WARNING,
             std::string(unit_->kind()) + " '" + s_.address + "' lost: " + e.what() +
                 "; reconnecting");
        connected = false;
        pause(backoff.next());
      }
    }
  }

  void publish_ptu_counters() {
    const PanTiltUnit::Counts c = unit_->counts();
    ptu_errors_ = c.errors;
    ptu_timeouts_ = c.timeouts;
    ptu_garbled_ = c.garbled;
  }

  static bool is_index(const std::string& c) {
    return !c.empty() && c.size() < 4 &&
           std::all_of(c.begin(), c.end(), [](unsigned char ch) { return std::isdigit(ch); });
  }

  std::string camera_tried() const {
    const std::string& c = s_.camera;
    if (is_index(c)) return "tried camera index " + c;
    if (c.rfind("/dev/", 0) == 0) return "tried V4L2 on " + c;
    if (c.find("://") != std::string::npos) return "tried FFmpeg on the URL";
    return "tried every backend OpenCV has";
  }

  bool open_camera() {
    capture_.release();
    const std::string& c = s_.camera;
    bool ok = false;
    if (is_index(c)) {
      ok = capture_.open(std::stoi(c), cv::CAP_ANY);
    } else if (c.rfind("/dev/", 0) == 0) {
      ok = capture_.open(c, cv::CAP_V4L2);
    } else if (c.find("://") != std::string::npos) {
      // Bounded open and read, so that stop() never waits on a stream that went silent.
      ok = capture_.open(c, cv::CAP_FFMPEG,
                         {cv::CAP_PROP_OPEN_TIMEOUT_MSEC, 3000, cv::CAP_PROP_READ_TIMEOUT_MSEC, 1000});
      return ok;
    } else {
      ok = capture_.open(c, cv::CAP_ANY);
    }
    if (ok) {
      capture_.set(cv::CAP_PROP_FRAME_WIDTH, s_.width);
      capture_.set(cv::CAP_PROP_FRAME_HEIGHT, s_.height);
      capture_.set(cv::CAP_PROP_FPS, s_.fps);
    }
    return ok;
  }

  void run_camera() {
    device::Backoff backoff;
    cv::Mat frame;
    const int64_t latency_ns = std::llround(s_.latency_s * 1e9);
    while (!stopping_) {
      if (!capture_.isOpened()) {
        if (!open_camera()) {
          ++camera_failures_;
          pause(backoff.next());
          continue;
        }
        backoff.reset();
        ++reconnects_;
        note(camera_note_, "ok", SACCADE_LOG_INFO, "camera '" + s_.camera + "' is back");
      }
      if (!capture_.read(frame) || frame.empty()) {
        if (stopping_) return;
        ++camera_failures_;
        capture_.release();
        note(camera_note_, "away", SACCADE_LOG_WARNING,
             "camera '" + s_.camera + "' delivers no frames (unplugged, or the stream ended); "
             "reopening");
        continue;
      }
      const int64_t t = device::steady_now_ns() - latency_ns;
      if (frame.type() != CV_8UC3) {
        cv::Mat bgr;
        if (frame.channels() == 1) cv::cvtColor(frame, bgr, cv::COLOR_GRAY2BGR);
        else if (frame.channels() == 4) cv::cvtColor(frame, bgr, cv::COLOR_BGRA2BGR);
        else frame.convertTo(bgr, CV_8UC3);
        frame = bgr;
      }
      ++frames_;
      {
        std::lock_guard lock(mutex_);
        if (frame_seq_ != taken_seq_) ++dropped_;
        cv::swap(newest_, frame);
        newest_ns_ = t;
        ++frame_seq_;
      }
      frame_ready_.notify_all();
    }
  }

  PtuDeviceSettings s_;
  device::ByteLink link_;
  std::unique_ptr<PanTiltUnit> unit_;
  cv::VideoCapture capture_;
  std::thread ptu_thread_, camera_thread_;
  std::atomic<bool> stopping_{false};

  std::mutex mutex_;  // guards what follows up to the counters
  std::condition_variable wake_, frame_ready_;
  double wanted_pan_ = 0, wanted_tilt_ = 0;
  bool have_wanted_ = false, targets_changed_ = false;
  std::deque<PtuSample> samples_;
  cv::Mat newest_;
  int64_t newest_ns_ = 0;
  uint64_t frame_seq_ = 0, taken_seq_ = 0;
  std::vector<std::pair<int32_t, std::string>> notes_;

  // PTU thread only.
  int32_t pan_lo_ = 0, pan_hi_ = 0, tilt_lo_ = 0, tilt_hi_ = 0;
  int32_t sent_pan_ = INT32_MIN, sent_tilt_ = INT32_MIN;
  std::string ptu_note_ = "ok", camera_note_ = "ok", limits_note_;

  std::atomic<uint64_t> ptu_errors_{0}, ptu_timeouts_{0}, ptu_garbled_{0}, reconnects_{0},
      frames_{0}, dropped_{0}, camera_failures_{0};
};

class PanTilt : public Node {
 public:
  static Description describe() {
    Description d("saccade.drivers.pantilt");
    d.name("Pan-tilt color camera")
        .version("1.0.0")
        .summary("Color camera on a pan-tilt unit with slew-rate and position limits (PTU-46)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_FILTER)
        .tags({"driver", "camera", "pan-tilt", "sim", "device"})
        .flags(SACCADE_NODE_DETERMINISTIC | SACCADE_NODE_STEPPED)
        .input(Port::of("command", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("Absolute targets in degrees: [pan, tilt] or named 'pan'/'tilt'."))
        .output(Port::image("image", {SACCADE_PIXEL_BGR8}).doc("Camera image with intrinsics."))
        .output(Port::of("state", SACCADE_TYPE_VECTOR)
                    .doc("pan, tilt, pan_speed, tilt_speed (deg, deg/s), moving (0/1)."))
        .output(Port::of("truth", SACCADE_TYPE_TEXT).doc("Truth of the frame as JSON."))
        .output(Port::of("truth_objects", SACCADE_TYPE_OBJECTS).doc("Truth as objects."))
        .param(backend_param());
    add_sim_params(d, 30.0, "pantilt");
    d.param(Param::Int("width", 640).range(16, 4096).unit("px").doc("Image width."))
        .param(Param::Int("height", 480).range(16, 4096).unit("px").doc("Image height."))
        .param(Param::Float("hfov", 60.0).range(5, 150).unit("deg")
                   .doc("Horizontal field of view (square pixels)."))
        .param(Param::Float("pan_speed", 60.0).range(0.1, 1000).unit("deg/s")
                   .doc("Pan slew rate."))
        .param(Param::Float("tilt_speed", 60.0).range(0.1, 1000).unit("deg/s")
                   .doc("Tilt slew rate."))
        .param(Param::Float("pan_min", -159.0).range(-180, 180).unit("deg").doc("Pan limit."))
        .param(Param::Float("pan_max", 159.0).range(-180, 180).unit("deg").doc("Pan limit."))
        .param(Param::Float("tilt_min", -47.0).range(-90, 90).unit("deg").doc("Tilt limit (down)."))
        .param(Param::Float("tilt_max", 31.0).range(-90, 90).unit("deg").doc("Tilt limit (up)."))
        .param(Param::Float("initial_pan", 0.0).range(-180, 180).unit("deg").doc("Pan at frame 0."))
        .param(Param::Float("initial_tilt", 0.0).range(-90, 90).unit("deg").doc("Tilt at frame 0."))
        .param(Param::Path("image").doc("file: a video file or a folder of images."))
        .param(Param::Path("states").doc("file: JSON lines of the state port (jsonl_writer)."))
        .param(Param::Path("truth").doc("file: JSON lines of the truth port (jsonl_writer)."))
        .param(Param::Enum("protocol", {"ptu", "visca"}, "ptu").doc(
            "device: ptu (FLIR / Directed Perception ASCII) or visca (Sony VISCA cameras)."))
        .param(Param::String("address", "").doc(
            "device: the unit, tcp://HOST:PORT (serial-to-Ethernet adapter, `saccade emulate "
            "ptu`), a serial port /dev/ttyUSB0 or serial:/dev/ttyUSB0?baud=9600."))
        .param(Param::Enum("visca_model", {"evi-d70", "evi-d31"}, "evi-d70").doc(
            "device, visca: the camera model (position units, ranges, speed levels)."))
        .param(Param::Int("visca_address", 1).range(1, 7).doc(
            "device, visca: the camera's address on the VISCA chain."))
        .param(Param::Int("baud", 9600).range(300, 4000000).doc(
            "device: baud rate of a serial unit given without ?baud= (PTU-46 and EVI default "
            "9600)."))
        .param(Param::String("camera", "").doc(
            "device: the camera, /dev/videoN (V4L2), an index, or a URL/pipeline VideoCapture "
            "opens (an IP camera's http://.../stream.mjpg)."))
        .param(latency_param())
        .param(Param::Float("timeout", 0.5).range(0.01, 30).unit("s").doc(
            "device: how long to wait for the unit's reply to a command."));
    return d;
  }

  explicit PanTilt(const Params& p)
      : backend_(read_backend(p, kPantilt, /*device_supported=*/true)),
        mount_(p.get_string("mount")),
        noise_(p.get_bool("noise")),
        fps_(p.get_float("fps")),
        loop_(p.get_bool("loop")),
        pan_speed_(p.get_float("pan_speed")),
        tilt_speed_(p.get_float("tilt_speed")),
        pan_min_(p.get_float("pan_min")),
        pan_max_(p.get_float("pan_max")),
        tilt_min_(p.get_float("tilt_min")),
        tilt_max_(p.get_float("tilt_max")),
        initial_pan_(p.get_float("initial_pan")),
        initial_tilt_(p.get_float("initial_tilt")) {
    if (pan_min_ > pan_max_ || tilt_min_ > tilt_max_)
      throw std::invalid_argument(std::string(kPantilt) + ": pan_min (" + std::to_string(pan_min_) +
                                  ") must not exceed pan_max (" + std::to_string(pan_max_) +
                                  "), nor tilt_min (" + std::to_string(tilt_min_) +
                                  ") tilt_max (" + std::to_string(tilt_max_) + ")");
    if (initial_pan_ < pan_min_ || initial_pan_ > pan_max_ || initial_tilt_ < tilt_min_ ||
        initial_tilt_ > tilt_max_)
      throw std::invalid_argument(std::string(kPantilt) + ": initial_pan/initial_tilt (" +
                                  std::to_string(initial_pan_) + ", " +
                                  std::to_string(initial_tilt_) + ") lie outside the limits");
    const int w = int(p.get_int("width")), h = int(p.get_int("height"));
    const double f = 0.5 * w / std::tan(0.5 * p.get_float("hfov") * kDeg);
    camera_.width = w;
    camera_.height = h;
    camera_.fx = camera_.fy = f;
    camera_.cx = 0.5 * (w - 1);
    camera_.cy = 0.5 * (h - 1);
    if (backend_ == Backend::sim) {
      scene_ = load_scene_for(p, kPantilt);
      clock_ = FrameClock(fps_, p.get_float("start"), p.get_float("end"), scene_.duration, loop_,
                          kPantilt);
      try {
        (void)sim::mount_pose(scene_, mount_, 0.0);
      } catch (const std::exception& e) {
        throw std::invalid_argument(std::string(kPantilt) + ": " + e.what());
      }
    } else if (backend_ == Backend::file) {
      open_files(p);
    } else {
      PtuDeviceSettings s;
      s.address = p.get_string("address");
      s.camera = p.get_string("camera");
      if (s.address.empty() || s.camera.empty())
        throw std::invalid_argument(std::string(kPantilt) +
                                    ": backend 'device' needs params 'address' (the unit: "
                                    "tcp://HOST:PORT or /dev/ttyUSB0) and 'camera' (/dev/video0, "
                                    "an index, or a stream URL)");
      s.baud = int(p.get_int("baud"));
      s.visca = p.get_enum_label("protocol") == "visca";
      s.visca_model = *device::visca::model_named(p.get_enum_label("visca_model"));
      s.visca_address = int(p.get_int("visca_address"));
      s.latency_s = p.get_float("latency");
      s.timeout_s = p.get_float("timeout");
      s.fps = fps_;
      s.width = w;
      s.height = h;
      s.pan_min = pan_min_;
      s.pan_max = pan_max_;
      s.tilt_min = tilt_min_;
      s.tilt_max = tilt_max_;
      s.pan_speed = pan_speed_;
      s.tilt_speed = tilt_speed_;
      s.initial_pan = initial_pan_;
      s.initial_tilt = initial_tilt_;
      try {
        device_ = std::make_unique<PtuCameraDevice>(std::move(s));
      } catch (const std::invalid_argument& e) {  // the address
        throw std::invalid_argument(std::string(kPantilt) + ": param 'address': " + e.what());
      }
    }
    reset();
  }

  void start() {
    if (device_) device_->start();
  }
  void stop() {
    if (device_) device_->stop();
  }

  std::vector<Counter> counters() const override {
    return device_ ? device_->counters() : std::vector<Counter>{};
  }

  void reset() {
    clock_.rewind();
    pan_ = target_pan_ = initial_pan_;
    tilt_ = target_tilt_ = initial_tilt_;
    pan_rate_ = tilt_rate_ = 0;
    first_ = true;
    frame_ = passes_ = 0;
    if (video_.isOpened()) open_video();
  }

  saccade_status_t process(Context& ctx) {
    const Input command = ctx.input("command");
    if (command.present()) {
      take_command(command.latest());
      if (device_) device_->set_targets(target_pan_, target_tilt_);
    }
    if (backend_ == Backend::device) return process_device(ctx);
    return backend_ == Backend::sim ? process_sim(ctx) : process_file(ctx);
  }

  // One frame of motion (1 / fps) toward the targets at the slew rates.
  void step() {
    const double dt = 1.0 / fps_;
    const auto move = [dt](double& x, double target, double speed, double& rate) {
      const double before = x;
      const double limit = speed * dt;
      x += std::clamp(target - x, -limit, limit);
      rate = (x - before) / dt;
    };
    move(pan_, target_pan_, pan_speed_, pan_rate_);
    move(tilt_, target_tilt_, tilt_speed_, tilt_rate_);
  }

 private:
  void take_command(const Packet& packet) {
    const saccade_vector_t& v = packet.vector();
    std::optional<double> pan, tilt;
    if (v.names) {
      for (uint32_t k = 0; k < v.count; ++k) {
        const std::string name(v.names + size_t(k) * SACCADE_NAME_SIZE,
                               strnlen(v.names + size_t(k) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE));
        if (name == "pan") pan = v.data[k];
        if (name == "tilt") tilt = v.data[k];
      }
      if (!pan && !tilt)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'command': a named vector without 'pan' or 'tilt' elements");
    } else {
      if (v.count != 2)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'command': expected 2 elements [pan, tilt] in degrees (or named "
                    "'pan'/'tilt'), got " + std::to_string(v.count));
      pan = v.data[0];
      tilt = v.data[1];
    }
    if ((pan && !std::isfinite(*pan)) || (tilt && !std::isfinite(*tilt)))
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'command': pan/tilt must be finite numbers");
    if (pan) target_pan_ = clamp_axis("pan", *pan, pan_min_, pan_max_);
    if (tilt) target_tilt_ = clamp_axis("tilt", *tilt, tilt_min_, tilt_max_);
  }

  double clamp_axis(const char* axis, double value, double lo, double hi) const {
    const double c = std::clamp(value, lo, hi);
    if (c != value)
      warn(std::string(kPantilt) + ": " + axis + " command " + std::to_string(value) +
           " deg is beyond the limits [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "]: clamped to " + std::to_string(c));
    return c;
  }

  void advance() {
    if (!first_) step();
    first_ = false;
  }

  void write_state(Context& ctx, int64_t ts) {
    const double moving = (pan_ != target_pan_ || tilt_ != target_tilt_) ? 1.0 : 0.0;
    write_state_values(ctx, ts, {pan_, tilt_, pan_rate_, tilt_rate_, moving});
  }

  void write_state_values(Context& ctx, int64_t ts, const std::array<double, 5>& values) {
    static const char* names[] = {"pan", "tilt", "pan_speed", "tilt_speed", "moving"};
    auto out = ctx.alloc_vector("state", 5, true);
    for (uint32_t k = 0; k < 5; ++k) {
      out->data[k] = float(values[k]);
      std::snprintf(out->names + size_t(k) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s", names[k]);
    }
    out.packet->timestamp_ns = ts;
    set_frame_id(out.packet, mount_);
  }

  // --- sim -----------------------------------------------------------------------------------
  saccade_status_t process_sim(Context& ctx) {
    const auto tick = clock_.next();
    if (!tick) return SACCADE_END_OF_STREAM;
    advance();
    Iso3 head = sim::mount_pose(scene_, mount_, tick->t);
    head.rotate(Eigen::AngleAxisd(pan_ * kDeg, Vec3::UnitZ()));
    head.rotate(Eigen::AngleAxisd(-tilt_ * kDeg, Vec3::UnitY()));
    camera_.world_T_camera = sim::optical_from_mount(head);
    const sim::World world = sim::world_at(scene_, tick->t);
    sim::CameraNoise noise;
    noise.enabled = noise_;
    sim::render_camera(world, camera_, noise,
                       sim::stream_seed(scene_.seed, "pantilt.color", tick->scene_index), images_);
    const int64_t ts = tick->timestamp_ns;
    write_image(ctx, "image", images_.color, SACCADE_PIXEL_BGR8, ts, mount_)
        .set_intrinsics(intrinsics_of(camera_));
    write_state(ctx, ts);
    const json doc = sim::to_json(sim::camera_truth(world, camera_, images_, mount_));
    write_text(ctx, "truth", doc.dump(), ts, mount_);
    write_truth_objects(ctx, "truth_objects", doc, ts, mount_);
    return SACCADE_OK;
  }

  // The configured camera scaled to the size of an image from elsewhere (a file, a device).
  sim::PinholeCamera camera_for(const cv::Mat& image) const {
    sim::PinholeCamera cam = camera_;
    if (image.cols != cam.width || image.rows != cam.height) {
      const double s = double(image.cols) / cam.width;
      cam.fx *= s;
      cam.fy *= s;
      cam.cx = 0.5 * (image.cols - 1);
      cam.cy = 0.5 * (image.rows - 1);
    }
    return cam;
  }

  // --- device --------------------------------------------------------------------------------
  saccade_status_t process_device(Context& ctx) {
    for (const auto& [level, line] : device_->take_notes()) log(level, line);
    int64_t ts = 0;
    std::optional<PtuSample> state;
    // A short wait for the next frame, so that a runner polling TRY_AGAIN does not spin.
    if (!device_->take_frame(frame_image_, ts, state, std::chrono::milliseconds(20)))
      return SACCADE_TRY_AGAIN;
    write_image(ctx, "image", frame_image_, SACCADE_PIXEL_BGR8, ts, mount_)
        .set_intrinsics(intrinsics_of(camera_for(frame_image_)));
    if (state) {
      // Arrived = the unit's counts equal the targets' (no float comparison).
      const bool moving = state->pan != state->target_pan || state->tilt != state->target_tilt;
      write_state_values(ctx, ts, {state->pan_deg, state->tilt_deg, state->pan_rate,
                                   state->tilt_rate, moving ? 1.0 : 0.0});
    }
    return SACCADE_OK;
  }

  // --- file ----------------------------------------------------------------------------------
  void open_files(const Params& p) {
    image_spec_ = p.get_path("image");
    if (image_spec_.empty())
      throw std::invalid_argument(std::string(kPantilt) +
                                  ": backend 'file' needs param 'image' (a video or an image folder)");
    std::error_code ec;
    if (fs::is_directory(image_spec_, ec) || io::has_wildcard(image_spec_))
      image_files_ = io::list_files(image_spec_, {".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".tif", ".tiff"},
                                    std::string(kPantilt) + ": image");
    else if (!fs::is_regular_file(image_spec_, ec))
      throw Error(SACCADE_ERROR_IO, std::string(kPantilt) + ": image '" + image_spec_ +
                                        "': no such file or directory");
    else
      open_video();
    if (!p.get_path("states").empty())
      states_ = read_records(p.get_path("states"), "vector", std::string(kPantilt) + ": states");
    if (!p.get_path("truth").empty())
      truth_ = read_records(p.get_path("truth"), "text", std::string(kPantilt) + ": truth");
  }

  void open_video() {
    video_.release();
    if (!video_.open(image_spec_, cv::CAP_FFMPEG))
      throw Error(SACCADE_ERROR_IO, std::string(kPantilt) + ": image '" + image_spec_ +
                                        "': cannot open it as a video (nor is it a folder)");
  }

  int64_t file_timestamp(uint64_t k) const {
    const std::vector<Record>& r = !states_.empty() ? states_ : truth_;
    if (r.empty()) return frame_time_ns(k, fps_);
    const uint64_t n = r.size();
    const int64_t span = r.back().timestamp_ns - r.front().timestamp_ns;
    const int64_t step = n > 1 ? span / int64_t(n - 1) : frame_time_ns(1, fps_);
    return r[k % n].timestamp_ns + int64_t(k / n) * (span + step);
  }

  bool frames_left(uint64_t i) const {
    return !((!image_files_.empty() && i >= image_files_.size()) ||
             (!states_.empty() && i >= states_.size()) || (!truth_.empty() && i >= truth_.size()));
  }

  saccade_status_t process_file(Context& ctx) {
    if (!frames_left(frame_) || (image_files_.empty() && !video_.read(frame_image_))) {
      if (!loop_ || frame_ == 0) return SACCADE_END_OF_STREAM;
      passes_ += frame_;
      frame_ = 0;
      if (image_files_.empty()) {
        open_video();
        if (!video_.read(frame_image_)) return SACCADE_END_OF_STREAM;
      }
    }
    const uint64_t i = frame_++;
    const int64_t ts = file_timestamp(passes_ + i);
    if (!image_files_.empty()) {
      const std::string f = image_files_[i].string();
      frame_image_ = cv::imread(f, cv::IMREAD_COLOR);
      if (frame_image_.empty())
        throw Error(SACCADE_ERROR_IO, std::string(kPantilt) + ": image '" + f +
                                          "': cannot read it as an image");
    }
    write_image(ctx, "image", frame_image_, SACCADE_PIXEL_BGR8, ts, mount_)
        .set_intrinsics(intrinsics_of(camera_for(frame_image_)));
    if (!states_.empty()) {
      const Record& r = states_[i];
      auto out = ctx.alloc_vector("state", uint32_t(r.vector.size()), !r.names.empty());
      for (size_t k = 0; k < r.vector.size(); ++k) {
        out->data[k] = float(r.vector[k]);
        if (!r.names.empty() && k < r.names.size())
          std::snprintf(out->names + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                        r.names[k].c_str());
      }
      out.packet->timestamp_ns = ts;
      set_frame_id(out.packet, mount_);
    } else {
      write_state(ctx, ts);
    }
    if (!truth_.empty()) {
      const std::string& text = truth_[i].text;
      write_text(ctx, "truth", text, ts, mount_);
      write_truth_objects(ctx, "truth_objects",
                          parse_truth(text, std::string(kPantilt) + ": truth record " +
                                                std::to_string(i + 1)),
                          ts, mount_);
    }
    return SACCADE_OK;
  }

  Backend backend_;
  std::string mount_;
  bool noise_;
  double fps_;
  bool loop_;
  double pan_speed_, tilt_speed_, pan_min_, pan_max_, tilt_min_, tilt_max_;
  double initial_pan_, initial_tilt_;
  double pan_ = 0, tilt_ = 0, target_pan_ = 0, target_tilt_ = 0, pan_rate_ = 0, tilt_rate_ = 0;
  bool first_ = true;
  sim::PinholeCamera camera_;

  sim::Scene scene_;
  FrameClock clock_;
  sim::CameraImages images_;

  std::string image_spec_;
  std::vector<fs::path> image_files_;
  cv::VideoCapture video_;
  std::vector<Record> states_, truth_;
  cv::Mat frame_image_;
  uint64_t frame_ = 0, passes_ = 0;

  std::unique_ptr<PtuCameraDevice> device_;
};

}  // namespace

SACCADE_NODE_CLASS(pantilt_node, PanTilt)

}  // namespace saccade::drivers
