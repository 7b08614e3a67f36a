// `saccade-emulate ptu`: a FLIR / Directed Perception PTU-46 speaking its ASCII protocol on a
// loopback TCP port or a pseudo-terminal — two axes in integer counts at 185.1428 seconds of arc
// per count, moving at their target speeds, with position limits, error replies for
// out-of-range targets and unknown commands, echo and verbose/terse feedback — and the camera on
// it: the simulator's view at the unit's current pan and tilt, served as an MJPEG-over-HTTP
// stream (multipart/x-mixed-replace, as IP cameras serve it), which OpenCV's VideoCapture opens
// through FFmpeg like any IP camera. With --protocol visca the unit is a Sony EVI-D70 speaking
// VISCA instead (ViscaSession).
#include "emulators.hpp"
#include "serve.hpp"

#include <saccade/host/cli_checks.hpp>

#include "../device/ptu_protocol.hpp"
#include "../device/visca.hpp"

#include "saccade/sim/render.hpp"
#include "saccade/sim/scene.hpp"

#include <opencv2/imgcodecs.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>

namespace saccade::emulate {
namespace {

using Clock = std::chrono::steady_clock;

struct PtuEmulatorOptions {
  ServeOptions serve;
  std::string protocol = "ptu";  // or "visca"
  std::string camera_listen;
  std::string scene;
  int64_t seed = -1;
  std::string mount = "pantilt";
  bool no_noise = false;
  int width = 640, height = 480;
  double hfov = 60, fps = 30;
  int jpeg_quality = 95;
  int camera_drop_after = 0;
  double resolution = device::kPtu46ArcsecPerCount;
  double pan_min = -159, pan_max = 159, tilt_min = -47, tilt_max = 31;
  double speed = 60, max_speed = 300;
};

// One axis of the unit: position, target and speed in counts (counts per second).
struct Axis {
  const char* name;  // "Pan" / "Tilt", as the unit words its replies
  int32_t min = 0, max = 0;
  int32_t upper_speed = 0;
  int32_t speed = 0;
  int32_t acceleration = 2000;
  double position = 0;  // continuous between counts while moving; reported rounded
  int32_t target = 0;

  int32_t counts() const { return int32_t(std::lround(position)); }
  void advance(double seconds) {
    const double step = double(speed) * seconds;
    const double left = double(target) - position;
    if (std::abs(left) <= step)
      position = target;  // arrived: exactly on the target count
    else
      position += left > 0 ? step : -step;
  }
};

// The unit's mechanics, shared by the protocol session and the camera.
class Unit {
 public:
  explicit Unit(const PtuEmulatorOptions& o) : resolution_(o.resolution) {
    // Limits rounded inward, so the unit never goes beyond the angles it was given.
    const auto counts = [&](double deg) { return deg * 3600.0 / o.resolution; };
    pan_ = Axis{"Pan", int32_t(std::ceil(counts(o.pan_min) - 1e-9)),
                int32_t(std::floor(counts(o.pan_max) + 1e-9)), 0, 0};
    tilt_ = Axis{"Tilt", int32_t(std::ceil(counts(o.tilt_min) - 1e-9)),
                 int32_t(std::floor(counts(o.tilt_max) + 1e-9)), 0, 0};
    for (Axis* a : {&pan_, &tilt_}) {
      a->upper_speed = std::max(1, int32_t(std::lround(counts(o.max_speed))));
      a->speed = std::clamp(int32_t(std::lround(counts(o.speed))), 1, a->upper_speed);
    }
    last_ = Clock::now();
  }

  double resolution() const { return resolution_; }

  // Runs `f(pan, tilt)` on the axes brought up to now.
  template <class F>
  auto with_axes(F&& f) {
    std::lock_guard lock(mutex_);
    const auto now = Clock::now();
    const double dt = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    pan_.advance(dt);
    tilt_.advance(dt);
    return f(pan_, tilt_);
  }

  // Pan and tilt in degrees at the counts the unit reports.
  std::pair<double, double> angles_deg() {
    return with_axes([&](Axis& p, Axis& t) {
      return std::pair{device::ptu_deg_from_counts(p.counts(), resolution_),
                       device::ptu_deg_from_counts(t.counts(), resolution_)};
    });
  }

 private:
  std::mutex mutex_;
  double resolution_;
  Axis pan_, tilt_;
  Clock::time_point last_;
};

// --- the protocol session --------------------------------------------------------------------

class PtuSession {
 public:
  PtuSession(Unit& unit, Connection& connection) : unit_(unit), connection_(connection) {}

  void run() {
    device::PtuCommandSplitter split;
    uint8_t buffer[512];
    for (;;) {
      const size_t n = connection_.read_some(buffer, sizeof buffer, std::chrono::seconds(1));
      split.feed(buffer, n);
      while (auto token = split.next_token()) answer(*token);
    }
  }

 private:
  void answer(const std::string& token) {
    const bool echoing = echo_;  // the unit echoes as it receives, before it executes
    std::string reply;
    const auto command = device::parse_ptu_command(token);
    if (!command) {
      reply = "! Illegal Command";
    } else if (connection_.faults().roll(Fault::error_reply)) {
      reply = "! Illegal Command Argument";  // as a command garbled on the line would get
    } else {
      reply = execute(*command);
    }
    // With echo on, the unit sends back what it received before its reply.
    const std::string text = (echoing ? token + " " : std::string()) + reply + "\r\n";
    connection_.reply(text);
  }

  // Success with a value: "* Current Pan position is 1000" (verbose) or "* 1000" (terse).
  std::string value(const std::string& verbose_before, const std::string& number,
                    const std::string& verbose_after = "") const {
    return verbose_ ? "* " + verbose_before + number + verbose_after : "* " + number;
  }

  std::string execute(const device::PtuCommand& c) {
    const std::string& m = c.mnemonic;
    if (m.size() == 2 && (m[0] == 'P' || m[0] == 'T') && m != "PD" && m != "TD") {
      const bool pan = m[0] == 'P';
      const char op = m[1];
      return unit_.with_axes([&](Axis& p, Axis& t) { return axis_command(pan ? p : t, op, c); });
    }
    if (c.argument) return "! Illegal Command Argument";
    if (m == "ED" || m == "EE") {
      echo_ = m == "EE";
      return "*";
    }
    if (m == "FT" || m == "FV") {
      verbose_ = m == "FV";
      return "*";
    }
    if (m == "I" || m == "S") {
      slaved_ = m == "S";
      if (!slaved_) apply_pending();
      return "*";
    }
    if (m == "H") {
      unit_.with_axes([](Axis& p, Axis& t) {
        p.target = p.counts();
        t.target = t.counts();
        return 0;
      });
      return "*";
    }
    if (m == "R") {
      // A reset recalibrates: the axes end at their home, 0.
      unit_.with_axes([](Axis& p, Axis& t) {
        p.position = t.position = 0;
        p.target = t.target = 0;
        return 0;
      });
      pending_pan_.reset();
      pending_tilt_.reset();
      return "*";
    }
    if (m == "A") {
      apply_pending();
      // Await: answers once both axes stand on their targets.
      while (!unit_.with_axes([](Axis& p, Axis& t) {
        return p.counts() == p.target && t.counts() == t.target;
      }))
        connection_.sleep_for(std::chrono::milliseconds(5));
      return "*";
    }
    return "! Illegal Command";
  }

  std::string axis_command(Axis& a, char op, const device::PtuCommand& c) {
    const std::string name = a.name;
    const auto number = [](int64_t v) { return std::to_string(v); };
    switch (op) {
      case 'P':  // absolute position
      case 'O': {  // offset from the current position
        if (!c.argument) return value("Current " + name + " position is ", number(a.counts()));
        const int64_t goal = op == 'P' ? *c.argument : int64_t(a.counts()) + *c.argument;
        if (goal > a.max) return "! Maximum allowable " + name + " position is " + number(a.max);
        if (goal < a.min) return "! Minimum allowable " + name + " position is " + number(a.min);
        if (slaved_)
          (name == "Pan" ? pending_pan_ : pending_tilt_) = int32_t(goal);
        else
          a.target = int32_t(goal);
        return "*";
      }
      case 'S':  // target speed
        if (!c.argument)
          return value("Target " + name + " speed is ", number(a.speed), " positions/sec");
        if (*c.argument > a.upper_speed)
          return "! Maximum allowable " + name + " speed is " + number(a.upper_speed);
        if (*c.argument < 0) return "! Minimum allowable " + name + " speed is 0";
        a.speed = int32_t(*c.argument);
        return "*";
      case 'A':  // acceleration
        if (!c.argument)
          return value(name + " acceleration is ", number(a.acceleration), " positions/sec^2");
        if (*c.argument <= 0) return "! Illegal Command Argument";
        a.acceleration = int32_t(std::min<int64_t>(*c.argument, 1000000));
        return "*";
      case 'U':
        if (c.argument) return "! Illegal Command Argument";
        return value("Maximum " + name + " speed is ", number(a.upper_speed), " positions/sec");
      case 'L':
        if (c.argument) return "! Illegal Command Argument";
        return value("Minimum " + name + " speed is ", "0", " positions/sec");
      case 'R': {
        if (c.argument) return "! Illegal Command Argument";
        char text[32];
        std::snprintf(text, sizeof text, "%.4f", unit_.resolution());
        return value("", text, " seconds arc per position");
      }
      case 'N':
        if (c.argument) return "! Illegal Command Argument";
        return value("Minimum " + name + " position is ", number(a.min));
      case 'X':
        if (c.argument) return "! Illegal Command Argument";
        return value("Maximum " + name + " position is ", number(a.max));
      default:
        return "! Illegal Command";
    }
  }

  void apply_pending() {
    if (!pending_pan_ && !pending_tilt_) return;
    unit_.with_axes([&](Axis& p, Axis& t) {
      if (pending_pan_) p.target = *pending_pan_;
      if (pending_tilt_) t.target = *pending_tilt_;
      return 0;
    });
    pending_pan_.reset();
    pending_tilt_.reset();
  }

  Unit& unit_;
  Connection& connection_;
  // A unit's power-on settings, which every new connection meets again.
  bool echo_ = true, verbose_ = true, slaved_ = false;
  std::optional<int32_t> pending_pan_, pending_tilt_;  // slaved mode: applied by A or I
};

// --- the VISCA session -----------------------------------------------------------------------

// One controller's session with a VISCA camera at address 1, the unit's axes in the model's
// position units (pan negated: VISCA's pan is positive to the right). It answers AddressSet and
// IF_Clear (broadcasts), the pan-tilt drive to an absolute position (acknowledged on a socket,
// completed on arrival; a new one cancels the move under way, whose socket gets "canceled"),
// pan-tilt home and the position inquiry; a command of another shape gets a syntax error, a
// target beyond the model's range "command not executable". Faults: the generic ones, and
// --error-reply P (a command answered "command buffer full").
class ViscaSession {
 public:
  ViscaSession(Unit& unit, Connection& connection, const device::visca::Model& model)
      : unit_(unit), c_(connection), m_(model) {}

  void run() {
    uint8_t buffer[256];
    for (;;) {
      const auto wait = std::chrono::milliseconds(executing_ ? 2 : 200);
      const size_t n = c_.read_some(buffer, sizeof buffer, wait);
      splitter_.feed(buffer, n);
      while (auto packet = splitter_.next()) handle(*packet);
      complete_on_arrival();
    }
  }

 private:
  static constexpr int kCamera = 1;

  void send(const std::vector<uint8_t>& bytes) { c_.reply(bytes); }

  void handle(const std::vector<uint8_t>& packet) {
    namespace v = device::visca;
    const auto command = v::parse_command(packet);
    if (!command) return;
    const std::vector<uint8_t>& m = command->message;
    if (command->camera == v::kBroadcast) {
      if (m == std::vector<uint8_t>{0x30, 0x01}) return send({0x88, 0x30, 0x02, 0xFF});
      if (m == std::vector<uint8_t>{0x01, 0x00, 0x01}) {
        executing_ = 0;  // the buffers emptied: the move under way completes unannounced
        return send({0x88, 0x01, 0x00, 0x01, 0xFF});
      }
      return;
    }
    if (command->camera != kCamera) return;  // for another camera on the chain
    if (c_.faults().roll(Fault::error_reply))
      return send(v::encode_error(kCamera, 0, v::kErrorBufferFull));
    if (m.size() >= 3 && m[0] == 0x01 && m[1] == 0x06 && m[2] == 0x02) {
      if (m.size() != 13) return send(v::encode_error(kCamera, 0, v::kErrorMessageLength));
      const int pan_level = m[3], tilt_level = m[4];
      const auto pan = v::read_nibbles(&m[5]), tilt = v::read_nibbles(&m[9]);
      if (pan_level < 1 || pan_level > m_.pan_levels || tilt_level < 1 ||
          tilt_level > m_.tilt_levels || !pan || !tilt)
        return send(v::encode_error(kCamera, 0, v::kErrorSyntax));
      if (*pan < m_.pan_min || *pan > m_.pan_max || *tilt < m_.tilt_min || *tilt > m_.tilt_max)
        return send(v::encode_error(kCamera, 0, v::kErrorNotExecutable));
      pan_level_ = pan_level;
      tilt_level_ = tilt_level;
      return start_move(-*pan, *tilt);
    }
    if (m == std::vector<uint8_t>{0x01, 0x06, 0x04}) return start_move(0, 0);
    if (m == std::vector<uint8_t>{0x09, 0x06, 0x12}) {
      const auto [pan, tilt] =
          unit_.with_axes([](Axis& p, Axis& t) { return std::pair{p.counts(), t.counts()}; });
      return send(v::encode_position(kCamera, int16_t(-pan), int16_t(tilt)));
    }
    send(v::encode_error(kCamera, 0, v::kErrorSyntax));
  }

  // Speed levels as proportional to the model's top speeds, in counts per second.
  int32_t counts_per_second(int level, int levels, double max_speed) const {
    const double deg_per_s = max_speed * level / levels;
    return std::max(1, int32_t(std::lround(deg_per_s * 3600.0 / unit_.resolution())));
  }

  void start_move(int32_t pan, int32_t tilt) {
    namespace v = device::visca;
    int socket = 1;
    if (executing_) {
      send(v::encode_error(kCamera, executing_, v::kErrorCanceled));
      socket = 3 - executing_;
    }
    send(v::encode_ack(kCamera, socket));
    const int32_t pan_speed = counts_per_second(pan_level_, m_.pan_levels, m_.pan_max_speed);
    const int32_t tilt_speed = counts_per_second(tilt_level_, m_.tilt_levels, m_.tilt_max_speed);
    unit_.with_axes([&](Axis& p, Axis& t) {
      p.target = pan;
      t.target = tilt;
      p.speed = pan_speed;
      t.speed = tilt_speed;
      return 0;
    });
    executing_ = socket;
  }

  void complete_on_arrival() {
    if (!executing_) return;
    const bool arrived = unit_.with_axes(
        [](Axis& p, Axis& t) { return p.counts() == p.target && t.counts() == t.target; });
    if (!arrived) return;
    send(device::visca::encode_completion(kCamera, executing_));
    executing_ = 0;
  }

  Unit& unit_;
  Connection& c_;
  device::visca::Model m_;
  device::visca::PacketSplitter splitter_;
  int executing_ = 0;  // the socket of the move under way, 0 = none
  int pan_level_ = 1, tilt_level_ = 1;
};

// --- the camera ------------------------------------------------------------------------------

class Camera {
 public:
  Camera(const PtuEmulatorOptions& o, Unit& unit) : options_(o), unit_(unit) {
    scene_ = sim::load_scene(o.scene);
    if (o.seed >= 0) scene_.seed = uint64_t(o.seed);
    (void)sim::mount_pose(scene_, o.mount, 0.0);  // an unknown mount fails now, not per client
    const double f = 0.5 * o.width / std::tan(0.5 * o.hfov * std::numbers::pi / 180.0);
    camera_.width = o.width;
    camera_.height = o.height;
    camera_.fx = camera_.fy = f;
    camera_.cx = 0.5 * (o.width - 1);
    camera_.cy = 0.5 * (o.height - 1);
    frames_in_scene_ = std::max<uint64_t>(1, uint64_t(std::ceil(scene_.duration * o.fps - 1e-9)));
    start_ = Clock::now();
  }

  // One HTTP client: the request's head is read and ignored (any path serves the stream).
  void serve(Connection& connection) {
    read_request_head(connection);
    connection.send(
        "HTTP/1.0 200 OK\r\nServer: saccade-emulate\r\nCache-Control: no-cache\r\n"
        "Connection: close\r\nContent-Type: multipart/x-mixed-replace; boundary=saccadeframe\r\n\r\n");
    const auto period = std::chrono::duration<double>(1.0 / options_.fps);
    std::vector<uint8_t> jpeg;
    const auto due = [&](uint64_t k) {
      return start_ + std::chrono::duration_cast<Clock::duration>(period * double(k));
    };
    uint64_t last = UINT64_MAX;
    for (int sent = 0; options_.camera_drop_after <= 0 || sent < options_.camera_drop_after;) {
      // Frame k of the emulator's clock shows the scene at k / fps (looping), as the sim backend
      // renders frame k; each k is sent once.
      const uint64_t k = uint64_t(std::chrono::duration<double>(Clock::now() - start_) / period);
      if (k == last) {
        connection.sleep_for(
            std::chrono::ceil<std::chrono::milliseconds>(due(k + 1) - Clock::now()));
        continue;
      }
      last = k;
      render(k % frames_in_scene_, jpeg);
      const std::string head = "--saccadeframe\r\nContent-Type: image/jpeg\r\nContent-Length: " +
                               std::to_string(jpeg.size()) + "\r\n\r\n";
      connection.send(head);
      connection.send(jpeg.data(), jpeg.size());
      connection.send("\r\n");
      ++sent;
    }
    // --camera-drop-after: the stream ends as if the camera was unplugged; the next client
    // gets a fresh stream.
  }

 private:
  static void read_request_head(Connection& connection) {
    std::string head;
    uint8_t buffer[1024];
    const auto until = Clock::now() + std::chrono::seconds(2);
    while (head.find("\r\n\r\n") == std::string::npos && head.size() < 16384 &&
           Clock::now() < until) {
      const size_t n = connection.read_some(buffer, sizeof buffer, std::chrono::milliseconds(100));
      head.append(reinterpret_cast<const char*>(buffer), n);
    }
  }

  void render(uint64_t scene_index, std::vector<uint8_t>& jpeg) {
    const auto [pan, tilt] = unit_.angles_deg();
    const double t = double(scene_index) / options_.fps;
    // The pose as the sim backend composes it: mount ∘ Rz(pan) ∘ Ry(−tilt).
    sim::Iso3 head = sim::mount_pose(scene_, options_.mount, t);
    head.rotate(Eigen::AngleAxisd(pan * std::numbers::pi / 180.0, sim::Vec3::UnitZ()));
    head.rotate(Eigen::AngleAxisd(-tilt * std::numbers::pi / 180.0, sim::Vec3::UnitY()));
    camera_.world_T_camera = sim::optical_from_mount(head);
    const sim::World world = sim::world_at(scene_, t);
    sim::CameraNoise noise;
    noise.enabled = !options_.no_noise;
    sim::render_camera(world, camera_, noise,
                       sim::stream_seed(scene_.seed, "pantilt.color", scene_index), images_);
    cv::imencode(".jpg", images_.color, jpeg, {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality});
  }

  const PtuEmulatorOptions& options_;
  Unit& unit_;
  sim::Scene scene_;
  sim::PinholeCamera camera_;
  sim::CameraImages images_;
  uint64_t frames_in_scene_ = 1;
  Clock::time_point start_;
};

}  // namespace

void add_ptu_command(CLI::App& app) {
  auto o = std::make_shared<PtuEmulatorOptions>();
  CLI::App* command = app.add_subcommand(
      "ptu",
      "A FLIR/Directed Perception PTU-46 pan-tilt unit (ASCII protocol) and, with "
      "--camera-listen, the simulated camera on it as an MJPEG-over-HTTP stream");
  add_serve_options(*command, o->serve);
  add_fault_option(*command, o->serve, Fault::error_reply,
                   "Probability per command of an error reply ('! Illegal Command Argument'; "
                   "visca: 'command buffer full') instead of executing it");
  command->add_option("--protocol", o->protocol,
                      "The unit's protocol: ptu (PTU-46, ASCII) or visca (a Sony EVI-D70 at "
                      "address 1, whose units, ranges and speeds replace --resolution, the "
                      "limits and the speeds)")
      ->check(CLI::IsMember({"ptu", "visca"}))
      ->capture_default_str();
  command->add_option("--camera-listen", o->camera_listen,
                      "Serve the camera at the unit's pan/tilt as MJPEG over HTTP here "
                      "(tcp://127.0.0.1:0); needs --scene");
  command->add_option("--scene", o->scene, "The scene the camera sees (configs/scenes/*.yaml)")
      ->check(CLI::ExistingFile);
  // --seed is the fault dice's (serve.hpp); the scene's seed has its own flag.
  command->add_option("--scene-seed", o->seed, "Seed of the scene (camera noise); -1 = the scene's own")
      ->default_val(-1);
  command->add_option("--mount", o->mount, "The robot's mount the unit sits on")
      ->default_val("pantilt");
  command->add_flag("--no-noise", o->no_noise, "An ideal camera (no sensor noise)");
  command->add_option("--width", o->width, "Image width, px")->default_val(640)->check(CLI::Range(16, 4096));
  command->add_option("--height", o->height, "Image height, px")->default_val(480)->check(CLI::Range(16, 4096));
  command->add_option("--hfov", o->hfov, "Horizontal field of view, deg")->default_val(60)->check(CLI::Range(5.0, 150.0));
  command->add_option("--fps", o->fps, "Camera frame rate, Hz")->default_val(30)->check(CLI::Range(0.1, 120.0));
  command->add_option("--jpeg-quality", o->jpeg_quality, "JPEG quality of the stream's frames")
      ->default_val(95)->check(CLI::Range(10, 100));
  command->add_option("--camera-drop-after", o->camera_drop_after,
                      "End each camera stream after N frames (a camera unplugged); 0 = never")
      ->default_val(0);
  // The default kept as the member's value: CLI11's default_val would round it through text.
  command->add_option("--resolution", o->resolution, "Seconds of arc per position (both axes)")
      ->capture_default_str()->check(CLI::Range(1.0, 3600.0));
  command->add_option("--pan-min", o->pan_min, "Pan limit, deg")->default_val(-159);
  command->add_option("--pan-max", o->pan_max, "Pan limit, deg")->default_val(159);
  command->add_option("--tilt-min", o->tilt_min, "Tilt limit, deg")->default_val(-47);
  command->add_option("--tilt-max", o->tilt_max, "Tilt limit, deg")->default_val(31);
  command->add_option("--speed", o->speed, "Power-on target speed of both axes, deg/s")
      ->default_val(60)->check(cli_checks::number_above(0));
  command->add_option("--max-speed", o->max_speed, "Upper speed limit of both axes, deg/s")
      ->default_val(300)->check(cli_checks::number_above(0));
  command->callback([o, command] {
    const device::visca::Model& model = device::visca::evi_d70();
    if (o->protocol == "visca") {
      for (const char* flag : {"--resolution", "--pan-min", "--pan-max", "--tilt-min",
                               "--tilt-max", "--speed", "--max-speed"})
        if (command->count(flag))
          throw std::invalid_argument(std::string("ptu: ") + flag +
                                      " does not apply to --protocol visca (the EVI-D70's own)");
      o->resolution = model.pan_deg_per_unit * 3600.0;  // both axes of the EVI-D70
      // A quarter count beyond the model's range, so that the unit's inward rounding lands on
      // the model's own end counts whatever the float rounding.
      o->pan_min = (model.pan_min - 0.25) * model.pan_deg_per_unit;
      o->pan_max = (model.pan_max + 0.25) * model.pan_deg_per_unit;
      o->tilt_min = (model.tilt_min - 0.25) * model.tilt_deg_per_unit;
      o->tilt_max = (model.tilt_max + 0.25) * model.tilt_deg_per_unit;
      o->max_speed = model.pan_max_speed;
      o->speed = model.pan_max_speed / 2;
    }
    if (o->pan_min > o->pan_max || o->tilt_min > o->tilt_max)
      throw std::invalid_argument("ptu: --pan-min/--tilt-min must not exceed --pan-max/--tilt-max");
    if (!o->camera_listen.empty() && o->scene.empty())
      throw std::invalid_argument("ptu: --camera-listen needs --scene (what the camera sees)");
    Unit unit(*o);
    Faults faults(o->serve.faults);
    Faults camera_faults(FaultSettings{});  // the stream is not a reply path: no faults on it
    std::vector<Service> services;
    const bool visca = o->protocol == "visca";
    services.push_back(Service{o->serve.listen, "",
                               [&unit, &model, visca](Connection& c) {
                                 if (visca)
                                   ViscaSession(unit, c, model).run();
                                 else
                                   PtuSession(unit, c).run();
                               },
                               nullptr});
    std::unique_ptr<Camera> camera;
    if (!o->camera_listen.empty()) {
      camera = std::make_unique<Camera>(*o, unit);
      services.push_back(Service{o->camera_listen, "camera",
                                 [&camera](Connection& c) { camera->serve(c); }, &camera_faults});
    }
    serve(services, faults, o->serve);
  });
}

}  // namespace saccade::emulate
