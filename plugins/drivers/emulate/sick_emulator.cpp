// `saccade-emulate sick`: a SICK LMS 2xx on a nodding mount (or, with --protocol cola, an
// LMS1xx/5xx speaking CoLa-A: see ColaScannerSession). The scanner speaks the LMS 2xx
// binary telegram protocol on one port (ACK before every reply, NAK for a damaged request; mode
// changes with the setup password and the baud rates, the variant = angular resolution, status,
// measured values on request, continuous output of ranges (0xB0) or of ranges + reflectance
// (0xC4)); the mount's tilt axis speaks the pan-tilt unit's ASCII protocol on a second port
// (--tilt-listen: TP, TR, TN, TX, TS, A, ED/EE, FT/FV, I, R and the pan commands of a unit whose
// pan stays at 0). Each slice is rendered by the simulator at the tilt the axis had when its
// sweep began (right after the previous slice was sent: the LMS sends a slice when its sweep
// ends), so a host that steps the tilt and takes a slice swept after each arrival gets the
// `sim` backend's scan. Scene time is the time since the emulator started (looping over the scene's
// duration), or fixed by --scene-time (a still scene, to compare with a sim scan); slices stream at
// --slice-rate. Faults: the generic ones of serve.hpp on the scanner
// port, and --corrupt-crc P (a telegram's CRC damaged), --error-reply P (a request answered with
// NAK, a streamed telegram sent with status "error, implausible measured values"),
// --wrong-layout P (a streamed slice with one reading fewer, its telegram well-formed).
#include "emulators.hpp"
#include "serve.hpp"

#include <saccade/host/cli_checks.hpp>

#include "../device/ptu_protocol.hpp"
#include "../device/sick_cola.hpp"
#include "../device/sick_lms2xx.hpp"

#include "saccade/sim/render.hpp"
#include "saccade/sim/scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <iterator>
#include <mutex>
#include <numbers>
#include <string>
#include <thread>

namespace saccade::emulate {
namespace {

namespace lms = device::lms2xx;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct SickEmulatorOptions {
  ServeOptions serve;
  std::string protocol = "lms2xx";  // or "cola"
  std::string tilt_listen = "tcp://127.0.0.1:0";
  std::string scene;
  int64_t seed = -1;
  std::string mount = "sick3d";
  bool no_noise = false;
  double scene_time = -1;  // s; < 0: the time since start
  int points = 181;
  int slices = 0;  // 0: the PTU-46's resolution; else one whose counts hit every slice's tilt
  double slice_rate = 75;
  double tilt_resolution = device::kPtu46ArcsecPerCount;
  double tilt_min = -62, tilt_max = 62;  // deg: the nodding mount covers ±60°
  double tilt_speed = 60;                // deg/s at power-on
};

// The tilt axis of the nodding mount, in integer counts, moving at its target speed.
class TiltAxis {
 public:
  TiltAxis(double arcsec_per_count, int32_t min, int32_t max, int32_t speed)
      : arcsec_(arcsec_per_count), min_(min), max_(max), speed_(speed) {}

  double arcsec() const { return arcsec_; }
  int32_t min() const { return min_; }
  int32_t max() const { return max_; }

  int32_t position() {
    std::lock_guard lock(mutex_);
    return position_at(Clock::now());
  }
  double degrees() { return position() * arcsec_ / 3600.0; }
  int32_t target() {
    std::lock_guard lock(mutex_);
    return target_;
  }
  void move_to(int32_t target) {
    std::lock_guard lock(mutex_);
    const auto now = Clock::now();
    from_ = position_at(now);
    start_ = now;
    target_ = target;
  }
  int32_t speed() {
    std::lock_guard lock(mutex_);
    return speed_;
  }
  void set_speed(int32_t counts_per_second) {
    std::lock_guard lock(mutex_);
    const auto now = Clock::now();
    from_ = position_at(now);  // the rest of a move goes at the new speed
    start_ = now;
    speed_ = counts_per_second;
  }
  void reset() {
    std::lock_guard lock(mutex_);
    from_ = target_ = 0;
    start_ = Clock::now();
  }

 private:
  // Constant speed, no acceleration ramp: enough for a host that waits for arrival in counts.
  int32_t position_at(Clock::time_point now) const {
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const int64_t travelled = int64_t(std::floor(seconds * speed_));
    const int64_t distance = std::abs(int64_t(target_) - from_);
    if (travelled >= distance) return target_;
    return int32_t(from_ + (target_ > from_ ? travelled : -travelled));
  }

  std::mutex mutex_;
  double arcsec_;
  int32_t min_, max_;
  int32_t speed_;
  int32_t from_ = 0, target_ = 0;
  Clock::time_point start_ = Clock::now();
};

// The tilt axis's ASCII protocol session (a pan-tilt unit whose pan axis stays at 0).
void serve_tilt(Connection& connection, TiltAxis& axis) {
  device::PtuCommandSplitter splitter;
  bool echo = false, terse = false;
  uint8_t buffer[512];
  auto answer = [&](const std::string& token, const std::string& line) {
    connection.reply((echo ? token + " " : std::string()) + line + "\r\n");
  };
  for (;;) {
    const size_t n = connection.read_some(buffer, sizeof buffer, milliseconds(200));
    splitter.feed(buffer, n);
    while (auto token = splitter.next_token()) {
      const auto command = device::parse_ptu_command(*token);
      if (!command) {
        answer(*token, "! Illegal Command");
        continue;
      }
      const std::string& m = command->mnemonic;
      const auto& arg = command->argument;
      auto value = [&](const char* verbose_text, int64_t v) {
        answer(*token, terse ? "* " + std::to_string(v)
                             : std::string("* ") + verbose_text + " " + std::to_string(v));
      };
      if (m == "ED" || m == "EE") {
        echo = m == "EE";
        answer(*token, "*");
      } else if (m == "FT" || m == "FV") {
        terse = m == "FT";
        answer(*token, "*");
      } else if (m == "I" || m == "S" || m == "H") {
        answer(*token, "*");
      } else if (m == "TR" || m == "PR") {
        char text[64];
        std::snprintf(text, sizeof text, "%.10g", axis.arcsec());
        answer(*token, terse ? std::string("* ") + text
                             : std::string("* ") + text + " seconds arc per position");
      } else if (m == "TN") {
        value("Minimum Tilt position is", axis.min());
      } else if (m == "TX") {
        value("Maximum Tilt position is", axis.max());
      } else if (m == "PN" || m == "PX") {
        value(m == "PN" ? "Minimum Pan position is" : "Maximum Pan position is", 0);
      } else if (m == "TP" && arg) {
        if (*arg > axis.max())
          answer(*token, "! Maximum allowable Tilt position is " + std::to_string(axis.max()));
        else if (*arg < axis.min())
          answer(*token, "! Minimum allowable Tilt position is " + std::to_string(axis.min()));
        else {
          axis.move_to(int32_t(*arg));
          answer(*token, "*");
        }
      } else if (m == "TP") {
        value("Current Tilt position is", axis.position());
      } else if (m == "PP" && arg) {
        if (*arg != 0)
          answer(*token, "! Maximum allowable Pan position is 0");
        else
          answer(*token, "*");
      } else if (m == "PP") {
        value("Current Pan position is", 0);
      } else if (m == "TS" && arg) {
        if (*arg < 1 || *arg > 100000)
          answer(*token, "! Maximum allowable Tilt speed is 100000");
        else {
          axis.set_speed(int32_t(*arg));
          answer(*token, "*");
        }
      } else if (m == "TS") {
        value("Target Tilt speed is", axis.speed());
      } else if (m == "PS") {
        if (arg)
          answer(*token, "*");
        else
          value("Target Pan speed is", 1000);
      } else if (m == "A") {
        while (axis.position() != axis.target()) connection.sleep_for(milliseconds(1));
        answer(*token, "*");
      } else if (m == "R") {
        axis.reset();
        answer(*token, "*");
      } else {
        answer(*token, "! Illegal Command");
      }
    }
  }
}

// Renders one slice of the scanner at tilt `tilt_rad` and scene time `t`: a two-row scan whose
// rows are at ±tilt (fov_v = 2·|tilt|, scan_time 0), keeping the row at the wanted sign, so that
// the slice is the simulator's own laser model at any tilt.
class SliceRenderer {
 public:
  SliceRenderer(sim::Scene scene, std::string mount, bool noise, double scene_time)
      : scene_(std::move(scene)), mount_(std::move(mount)), noise_(noise), scene_time_(scene_time) {
    (void)sim::mount_pose(scene_, mount_, 0.0);  // a missing mount fails before serving
  }

  void render(double tilt_rad, int points, uint64_t index, std::vector<float>& range,
              std::vector<float>& reflectance) {
    std::lock_guard lock(mutex_);
    sim::LaserScanner scanner;
    scanner.points = points;
    scanner.slices = 2;
    scanner.fov_v = 2 * std::abs(tilt_rad);
    scanner.scan_time = 0;
    scanner.max_range = 81.9;  // the LMS 2xx's 8 m / 80 m mode in cm
    scanner.noise = noise_;
    const double duration = scene_.duration > 0 ? scene_.duration : 1.0;
    const double t =
        scene_time_ >= 0
            ? scene_time_
            : std::fmod(std::chrono::duration<double>(Clock::now() - epoch_).count(), duration);
    sim::scan_laser(scene_, mount_, t, scanner,
                    sim::stream_seed(scene_.seed, "sick3d.scan", index), scan_);
    // The LMS counts its readings from its right (−90°) to its left; the simulator's columns
    // run from the left: reading k is column points − 1 − k.
    const int row = tilt_rad >= 0 ? 0 : 1;
    const float* r = scan_.range.ptr<float>(row);
    const float* f = scan_.reflectance.ptr<float>(row);
    range.assign(std::make_reverse_iterator(r + points), std::make_reverse_iterator(r));
    reflectance.assign(std::make_reverse_iterator(f + points), std::make_reverse_iterator(f));
  }

 private:
  std::mutex mutex_;
  sim::Scene scene_;
  std::string mount_;
  bool noise_;
  double scene_time_;
  sim::LaserScan scan_;
  Clock::time_point epoch_ = Clock::now();
};

// One host's session with the scanner.
class ScannerSession {
 public:
  ScannerSession(Connection& connection, TiltAxis& axis, SliceRenderer& renderer,
                 const SickEmulatorOptions& options)
      : c_(connection), axis_(axis), renderer_(renderer), points_(options.points),
        period_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(1.0 / options.slice_rate))) {}

  void run() {
    uint8_t buffer[2048];
    auto next_slice = Clock::now() + period_;
    for (;;) {
      const auto now = Clock::now();
      const auto wait = streaming_ == Stream::off
                            ? milliseconds(200)
                            : std::max(milliseconds(0),
                                       std::chrono::ceil<milliseconds>(next_slice - now));
      const size_t n = c_.read_some(buffer, sizeof buffer, wait);
      if (n) {
        const uint64_t bad_before = decoder_.stats().bad_crc + decoder_.stats().truncated;
        decoder_.feed(buffer, n);
        // A request the scanner could not read (bad CRC, cut short) is refused with NAK.
        if (decoder_.stats().bad_crc + decoder_.stats().truncated > bad_before) send_nak();
        while (auto item = decoder_.next())
          if (item->kind == device::lms2xx::DecodedItem::Kind::telegram) handle(item->telegram);
      } else {
        decoder_.expire(Clock::now(), milliseconds(100));
      }
      if (streaming_ != Stream::off && Clock::now() >= next_slice) {
        send_slice();
        next_slice += period_;
        if (next_slice < Clock::now()) next_slice = Clock::now() + period_;  // fell behind
      }
    }
  }

 private:
  enum class Stream { off, ranges, range_reflectance };

  void send(std::vector<uint8_t> bytes, bool acknowledge) {
    if (c_.faults().roll(Fault::corrupt_crc)) bytes.back() ^= 0x5A;
    if (acknowledge) bytes.insert(bytes.begin(), lms::kAck);
    c_.reply(bytes);
  }
  void send_nak() {
    const uint8_t nak = lms::kNak;
    c_.reply(&nak, 1);
  }

  void handle(const lms::Telegram& t) {
    if (t.is_reply()) return;  // not addressed to a scanner
    if (c_.faults().roll(Fault::error_reply)) {
      send_nak();
      return;
    }
    const uint8_t status = lms::kStatusOk;
    switch (t.command) {
      case lms::kCmdChangeMode: return change_mode(t);
      case lms::kCmdSetVariant: {
        if (t.data.size() != 4) return send(lms::encode_reply(lms::kReplyNotAcknowledged, {}, status), true);
        const int angle = t.data[0] | t.data[1] << 8;
        const int resolution = t.data[2] | t.data[3] << 8;
        // The simulated scanner covers 180°: the 100° field is refused.
        const bool ok = angle == 180 && (resolution == 100 || resolution == 50 || resolution == 25);
        if (ok) points_ = lms::readings_for(angle, resolution);
        return send(lms::encode_variant_reply(ok, ok ? angle : 180,
                                              ok ? resolution : lms::resolution_for_readings(points_),
                                              status),
                    true);
      }
      case lms::kCmdRequestStatus: {
        const std::string version = "LMS291 emul";
        return send(lms::encode_reply(lms::kReplyStatus,
                                      std::vector<uint8_t>(version.begin(), version.end()), status),
                    true);
      }
      case lms::kCmdRequestValues: {
        std::vector<float> range, reflectance;
        render(axis_.degrees(), range, reflectance);
        return send(lms::encode_measured_values(range, {}, status), true);
      }
      default:
        return send(lms::encode_reply(lms::kReplyNotAcknowledged, {t.command}, status), true);
    }
  }

  void change_mode(const lms::Telegram& t) {
    if (t.data.empty()) return send(lms::encode_mode_reply(0x02, lms::kStatusOk), true);
    const uint8_t mode = t.data[0];
    uint8_t result = 0x00;
    if (mode == lms::kModeInstallation) {
      const std::string password(t.data.begin() + 1, t.data.end());
      result = password == lms::kSetupPassword ? 0x00 : 0x01;
    } else if (mode == lms::kModeStreamRanges) {
      streaming_ = Stream::ranges;
      sweep_start_tilt_ = axis_.degrees();
    } else if (mode == lms::kModeRequestOnly) {
      streaming_ = Stream::off;
    } else if (mode == lms::kModeStreamRangeReflectance) {
      const bool shaped = t.data.size() == 5;
      first_ = shaped ? uint16_t(t.data[1] | t.data[2] << 8) : 0;
      last_ = shaped ? uint16_t(t.data[3] | t.data[4] << 8) : 0;
      if (shaped && first_ >= 1 && first_ <= last_ && last_ <= points_) {
        streaming_ = Stream::range_reflectance;
        sweep_start_tilt_ = axis_.degrees();
      } else
        result = 0x02;
    } else if (mode == lms::kModeBaud9600 || mode == lms::kModeBaud19200 ||
               mode == lms::kModeBaud38400 || mode == lms::kModeBaud500000) {
      // A pseudo-terminal or socket has no line speed: accepted as is.
    } else {
      result = 0x02;
    }
    send(lms::encode_mode_reply(result, lms::kStatusOk), true);
  }

  void render(double tilt_deg, std::vector<float>& range, std::vector<float>& reflectance) {
    renderer_.render(tilt_deg * std::numbers::pi / 180.0, points_, slice_index_++, range,
                     reflectance);
  }

  // Like the LMS, which sends a slice when its sweep has ended, the slice sent now was swept
  // since the previous one was sent (a late send delays the next sweep too): it is rendered at
  // the tilt the axis had right after that send.
  void send_slice() {
    std::vector<float> range, reflectance;
    render(sweep_start_tilt_, range, reflectance);
    uint8_t status = lms::kStatusOk;
    if (c_.faults().roll(Fault::error_reply)) status = lms::kStatusError | lms::kStatusImplausible;
    const bool wrong_layout = c_.faults().roll(Fault::wrong_layout);
    if (wrong_layout) range.pop_back();
    std::vector<uint8_t> bytes;
    if (streaming_ == Stream::ranges) {
      bytes = lms::encode_measured_values(range, {}, status);
    } else if (first_ == 1 && last_ == points_) {
      if (wrong_layout) reflectance.pop_back();
      bytes = lms::encode_measured_values(range, reflectance, status);
    } else {
      // Only the requested subrange carries reflectance; ranges are sent for every reading.
      std::vector<float> sub(reflectance.begin() + (first_ - 1), reflectance.begin() + last_);
      bytes = subrange_telegram(range, sub, status);
    }
    send(std::move(bytes), false);
    sweep_start_tilt_ = axis_.degrees();
  }

  std::vector<uint8_t> subrange_telegram(const std::vector<float>& range,
                                         const std::vector<float>& sub, uint8_t status) const {
    std::vector<uint8_t> data;
    auto put16 = [&](uint16_t v) {
      data.push_back(uint8_t(v & 0xFF));
      data.push_back(uint8_t(v >> 8));
    };
    put16(uint16_t(range.size()));
    for (float r : range) put16(lms::range_to_word_cm(r));
    put16(uint16_t(sub.size()));
    put16(first_);
    put16(last_);
    for (float r : sub) data.push_back(uint8_t(std::clamp(std::lround(r * 255.0), 0L, 255L)));
    return lms::encode_reply(lms::kReplyRangeReflectance, data, status);
  }

  Connection& c_;
  TiltAxis& axis_;
  SliceRenderer& renderer_;
  int points_;
  Clock::duration period_;
  lms::TelegramDecoder decoder_;
  Stream streaming_ = Stream::off;
  uint16_t first_ = 1, last_ = 181;
  uint64_t slice_index_ = 0;
  double sweep_start_tilt_ = 0;  // deg, where the axis was when the current sweep began
};

// One host's CoLa-A session with an LMS1xx/5xx-like scanner whose field is −45° to 225° (the
// LMS1xx's) but which sees, like the simulator's scanner, only 0° to 180°: the output range
// must be that half circle. What it answers: SetAccessMode (level 3, SICK's factory hash),
// LMPscancfg / mLMPsetscancfg (25, 50, 75, 100 Hz; 0.25°, 0.5°, 1°), LMPoutputRange,
// LMDscandatacfg (remission on or off, 8 or 16 bits), LMCstartmeas / LMCstopmeas, Run,
// SCdevicestate, LMDscandata (polled with sRN, streamed with sEN). Settings need the login
// (sFA 1 for a method, sFA A for a variable otherwise), an unknown name gets sFA 2 or 3, an
// unknown command type sFA C, unreadable arguments sFA 5. Streamed scans go out at
// --slice-rate whatever scan frequency is set (a test should not wait for a real 25 Hz), each
// rendered at the tilt the axis had when the previous one was sent, like the LMS 2xx session.
// Faults: the generic ones, --error-reply P (a streamed scan sent with device status 1, error)
// and --wrong-layout P (a streamed scan whose channels start one step right of 0°); CoLa-A has
// no checksum.
class ColaScannerSession {
 public:
  ColaScannerSession(Connection& connection, TiltAxis& axis, SliceRenderer& renderer,
                     const SickEmulatorOptions& options)
      : c_(connection), axis_(axis), renderer_(renderer),
        resolution_(device::cola::resolution_for_readings(options.points)),
        period_(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(1.0 / options.slice_rate))) {}

  void run() {
    uint8_t buffer[2048];
    auto next_scan = Clock::now() + period_;
    for (;;) {
      const auto wait = streaming_ ? std::max(milliseconds(0), std::chrono::ceil<milliseconds>(
                                                                   next_scan - Clock::now()))
                                   : milliseconds(200);
      const size_t n = c_.read_some(buffer, sizeof buffer, wait);
      splitter_.feed(buffer, n);
      while (auto f = splitter_.next()) handle(f->body);
      if (streaming_ && Clock::now() >= next_scan) {
        send_scan("sSN", sweep_start_tilt_);
        sweep_start_tilt_ = axis_.degrees();
        next_scan += period_;
        if (next_scan < Clock::now()) next_scan = Clock::now() + period_;  // fell behind
      }
    }
  }

 private:
  static constexpr int32_t kFieldStart = -450000, kFieldStop = 2250000;  // the LMS1xx's field;
  // what it renders is the half circle in front, cola::kFrontStart..kFrontStop

  void answer(const std::string& body) { c_.reply(device::cola::frame(body)); }
  void error(int code) { answer("sFA " + device::cola::to_hex(code)); }

  void handle(std::string_view body) {
    namespace cola = device::cola;
    const auto t = cola::split_tokens(body);
    if (t.size() < 2) return error(0xC);
    const std::string type(t[0]), name(t[1]);
    auto number = [&](size_t i, int bits, bool is_signed) -> std::optional<int64_t> {
      return i < t.size() ? cola::parse_number(t[i], bits, is_signed) : std::nullopt;
    };
    if (type == "sMN") {
      if (name == "SetAccessMode") {
        const auto level = number(2, 8, false);
        logged_in_ = t.size() == 4 && level == cola::kAuthorizedClient &&
                     t[3] == cola::kAuthorizedClientHash;
        return answer(std::string("sAN SetAccessMode ") + (logged_in_ ? "1" : "0"));
      }
      if (name == "Run") {
        logged_in_ = false;
        return answer("sAN Run 1");
      }
      if (name == "LMCstartmeas" || name == "LMCstopmeas") return answer("sAN " + name + " 0");
      if (name == "mLMPsetscancfg") {
        if (!logged_in_) return error(1);
        const auto f = number(2, 32, false), sectors = number(3, 16, false),
                   r = number(4, 32, false), a = number(5, 32, true), b = number(6, 32, true);
        if (t.size() != 7 || !f || !sectors || !r || !a || !b) return error(5);
        const bool f_ok = *f == 2500 || *f == 5000 || *f == 7500 || *f == 10000;
        const bool r_ok = *r == 2500 || *r == 5000 || *r == 10000;
        const bool area_ok = *sectors == 1 && *a == kFieldStart && *b == kFieldStop;
        const int status = !f_ok && !r_ok ? 3 : !f_ok ? 1 : !r_ok ? 2 : !area_ok ? 4 : 0;
        if (status == 0) {
          frequency_ = uint32_t(*f);
          resolution_ = uint32_t(*r);
        }
        return answer("sAN mLMPsetscancfg " + std::to_string(status) + " " + scan_config());
      }
      return error(2);
    }
    if (type == "sRN") {
      if (name == "LMPscancfg") return answer("sRA LMPscancfg " + scan_config());
      if (name == "SCdevicestate") return answer("sRA SCdevicestate 1");
      if (name == "LMDscandata") return send_scan("sRA", axis_.degrees());
      return error(3);
    }
    if (type == "sWN") {
      if (name != "LMPoutputRange" && name != "LMDscandatacfg") return error(3);
      if (!logged_in_) return error(0xA);
      if (name == "LMPoutputRange") {
        const auto sectors = number(2, 16, false), r = number(3, 32, false),
                   a = number(4, 32, true), b = number(5, 32, true);
        if (t.size() != 6 || !sectors || !r || !a || !b) return error(5);
        // The simulated scanner sees the half circle in front, at the scan's resolution.
        if (*sectors != 1 || *r != resolution_ || *a != cola::kFrontStart || *b != cola::kFrontStop)
          return error(4);
        return answer("sWA LMPoutputRange");
      }
      // channel (2 tokens), remission, resolution, unit, encoder (2), position, name, comment,
      // time, output interval.
      const auto remission = number(4, 8, false), bits16 = number(5, 8, false);
      if (t.size() != 14 || !remission || *remission > 1 || !bits16 || *bits16 > 1)
        return error(5);
      remission_ = *remission == 1;
      remission_16bit_ = *bits16 == 1;
      return answer("sWA LMDscandatacfg");
    }
    if (type == "sEN") {
      if (name != "LMDscandata") return error(0xF);
      const auto on = number(2, 8, false);
      if (t.size() != 3 || !on || *on > 1) return error(5);
      streaming_ = *on == 1;
      sweep_start_tilt_ = axis_.degrees();
      return answer(std::string("sEA LMDscandata ") + (streaming_ ? "1" : "0"));
    }
    error(0xC);
  }

  std::string scan_config() const {
    namespace cola = device::cola;
    return cola::to_hex(frequency_) + " 1 " + cola::to_hex(resolution_) + " " +
           cola::to_hex(kFieldStart) + " " + cola::to_hex(kFieldStop);
  }

  void send_scan(const char* type, double tilt_deg) {
    namespace cola = device::cola;
    const int points = int((cola::kFrontStop - cola::kFrontStart) / resolution_) + 1;
    std::vector<float> range, reflectance;
    renderer_.render(tilt_deg * std::numbers::pi / 180.0, points, scan_counter_, range,
                     reflectance);
    cola::ScanData scan;
    scan.serial_number = 0x5ACCADE;
    scan.telegram_counter = telegram_counter_++;
    scan.scan_counter = scan_counter_++;
    const auto since_start = std::chrono::duration_cast<std::chrono::microseconds>(
        Clock::now() - epoch_).count();
    scan.time_since_start_us = uint32_t(since_start);
    scan.time_of_transmission_us = uint32_t(since_start);
    scan.scan_frequency = frequency_;
    // Readings per second over a full turn, in 100 Hz: 25 Hz at 0.25° → 360 (36 kHz).
    scan.measurement_frequency = uint32_t(frequency_ / 100.0 * (3600000.0 / resolution_) / 100.0);
    if (type == std::string_view("sSN") && c_.faults().roll(Fault::error_reply))
      scan.device_status = 1;
    // A wrong layout: the same readings said to start one step later, as from a scanner whose
    // output range was set by another host.
    const int32_t start = type == std::string_view("sSN") && c_.faults().roll(Fault::wrong_layout)
                              ? cola::kFrontStart + int32_t(resolution_)
                              : cola::kFrontStart;
    cola::Channel dist{"DIST1", 1.0f, 0.0f, start, uint16_t(resolution_), {}};
    dist.raw.reserve(range.size());
    // mm at scale 1; 0 = no echo, as beyond the 16 bits' 65.535 m.
    for (float r : range) {
      const long mm = std::lround(double(r) * 1000.0);
      dist.raw.push_back(r > 0 && mm <= 0xFFFF ? uint32_t(mm) : 0u);
    }
    scan.channels16.push_back(std::move(dist));
    if (remission_) {
      cola::Channel rssi{"RSSI1", 1.0f, 0.0f, start, uint16_t(resolution_), {}};
      const double full = remission_16bit_ ? 65535.0 : 255.0;
      for (float f : reflectance)
        rssi.raw.push_back(uint32_t(std::clamp(std::lround(double(f) * full), 0L, long(full))));
      (remission_16bit_ ? scan.channels16 : scan.channels8).push_back(std::move(rssi));
    }
    answer(cola::encode_scan_data(scan, type));
  }

  Connection& c_;
  TiltAxis& axis_;
  SliceRenderer& renderer_;
  device::cola::FrameSplitter splitter_;
  bool logged_in_ = false, streaming_ = false, remission_ = true, remission_16bit_ = false;
  uint32_t frequency_ = 5000;  // 1/100 Hz
  uint32_t resolution_;        // 1/10000 degree
  Clock::duration period_;
  uint16_t telegram_counter_ = 0;
  uint64_t scan_counter_ = 0;
  double sweep_start_tilt_ = 0;  // deg
  Clock::time_point epoch_ = Clock::now();
};

// The tilt resolution for which slice r of an N-slice scan (tilt 60° − r·120°/(N−1)) is a whole
// number of counts: an even number of counts per slice step (60° is (N−1)/2 steps), the one
// nearest the PTU-46's resolution.
double resolution_for_slices(int slices) {
  const double step_arcsec = 120.0 * 3600.0 / (slices - 1);
  const double per_step = std::max(2.0, 2 * std::round(step_arcsec / device::kPtu46ArcsecPerCount / 2));
  return step_arcsec / per_step;
}

}  // namespace

void add_sick_command(CLI::App& app) {
  auto o = std::make_shared<SickEmulatorOptions>();
  CLI::App* command = app.add_subcommand(
      "sick", "A SICK LMS 2xx (binary telegrams; --protocol cola: an LMS1xx/5xx speaking "
              "CoLa-A) on a nodding tilt axis (pan-tilt ASCII protocol on --tilt-listen), its "
              "slices rendered from a scene by the simulator");
  add_serve_options(*command, o->serve);
  add_fault_option(*command, o->serve, Fault::corrupt_crc,
                   "Probability per telegram of a damaged CRC");
  add_fault_option(*command, o->serve, Fault::error_reply,
                   "Probability per request of a NAK, per streamed telegram of an error status "
                   "(cola: per streamed scan of device status 1, error)");
  add_fault_option(*command, o->serve, Fault::wrong_layout,
                   "Probability per streamed slice of a well-formed telegram that does not fit "
                   "the settings: one reading fewer (cola: channels starting one step right of "
                   "0°)");
  command->add_option("--protocol", o->protocol,
                      "The scanner's protocol: lms2xx (binary telegrams) or cola (CoLa-A, "
                      "LMS1xx/5xx)")
      ->check(CLI::IsMember({"lms2xx", "cola"}))
      ->capture_default_str();
  command->add_option("--tilt-listen", o->tilt_listen,
                      "Where the tilt axis serves its pan-tilt protocol: tcp://127.0.0.1:PORT or pty")
      ->capture_default_str();
  command->add_option("--scene", o->scene, "The scene the scanner sees (configs/scenes/*.yaml)")
      ->required();
  command->add_option("--scene-seed", o->seed, "Seed of the scene (range noise); -1 = the scene's own")
      ->capture_default_str();
  command->add_option("--mount", o->mount, "The robot's mount the nodding scanner sits on")
      ->capture_default_str();
  command->add_flag("--no-noise", o->no_noise, "An ideal scanner (no range noise)");
  command->add_option("--scene-time", o->scene_time,
                      "Render every slice at this scene time, s (a still scene); default: the "
                      "time since the emulator started, looping over the scene")
      ->check(cli_checks::number_above(0, true));
  command->add_option("--points", o->points, "Readings per slice over 180° at power-on (the host's "
                                             "variant command changes it)")
      ->check(CLI::IsMember({181, 361, 721}))
      ->capture_default_str();
  command->add_option("--slices", o->slices,
                      "Gear the tilt axis for scans of this many slices: a resolution at which "
                      "every slice's tilt is a whole number of counts (default: the PTU-46's "
                      "185.1428 arc seconds per count)")
      ->check(CLI::IsMember({210, 420}));
  command->add_option("--slice-rate", o->slice_rate, "Slices per second while streaming (the "
                                                     "LMS 2xx: 75 at 1°)")
      ->check(CLI::Range(1.0, 2000.0))
      ->capture_default_str();
  command->add_option("--tilt-min", o->tilt_min, "Tilt limit, deg")->capture_default_str();
  command->add_option("--tilt-max", o->tilt_max, "Tilt limit, deg")->capture_default_str();
  command->add_option("--tilt-speed", o->tilt_speed, "Tilt speed at power-on, deg/s")
      ->check(CLI::Range(0.1, 5000.0))
      ->capture_default_str();
  command->callback([o] {
    if (o->protocol == "cola" && o->serve.faults.corrupt_crc > 0)
      throw std::runtime_error("sick: --corrupt-crc does not apply to --protocol cola (CoLa-A "
                               "telegrams have no checksum)");
    sim::Scene scene;
    try {
      scene = sim::load_scene(o->scene);
    } catch (const std::exception& e) {
      throw std::runtime_error("sick: scene '" + o->scene + "': " + e.what());
    }
    if (o->seed >= 0) scene.seed = uint64_t(o->seed);
    SliceRenderer renderer(std::move(scene), o->mount, !o->no_noise, o->scene_time);
    const double resolution = o->slices ? resolution_for_slices(o->slices) : o->tilt_resolution;
    TiltAxis axis(resolution, device::ptu_counts_from_deg(o->tilt_min, resolution),
                  device::ptu_counts_from_deg(o->tilt_max, resolution),
                  std::max(1, device::ptu_counts_from_deg(o->tilt_speed, resolution)));
    Faults faults(o->serve.faults);
    Faults tilt_faults(FaultSettings{});  // the faults go to the scanner's port only
    const SickEmulatorOptions& options = *o;
    std::vector<Service> services;
    services.push_back(Service{o->serve.listen, "",
                               [&](Connection& c) {
                                 if (options.protocol == "cola") {
                                   ColaScannerSession session(c, axis, renderer, options);
                                   session.run();
                                 } else {
                                   ScannerSession session(c, axis, renderer, options);
                                   session.run();
                                 }
                               }});
    services.push_back(Service{o->tilt_listen, "tilt",
                               [&](Connection& c) { serve_tilt(c, axis); }, &tilt_faults});
    serve(services, faults, o->serve);
  });
}

}  // namespace saccade::emulate
