// End-to-end tests of saccade.drivers.pantilt's device backend against `saccade-emulate ptu`
// on loopback: the PTU ASCII protocol and the camera's MJPEG stream. Commanded positions are
// reached in integer counts where the sim backend reaches them (within one count), the image is
// the sim render at the same pan/tilt up to JPEG error, every injected fault (garbage, cut and
// late replies, error replies, a dropped connection, a camera stream ending) is survived and
// counted, the node returns TRY_AGAIN while the devices are silent and stops promptly while
// blocked on them, and a unit or camera that cannot be opened gives one clear line. The same
// against the emulator's VISCA camera (an EVI-D70): targets in its 0.075° units, the image, the
// faults.
#include "test_scene.hpp"

#include "device/ptu_protocol.hpp"

#include <opencv2/core.hpp>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <map>
#include <sstream>
#include <thread>

extern char** environ;

using namespace saccade::test;

namespace pantilt_device_test {

const char* kNode = "saccade.drivers.pantilt";
enum { kImagePort, kStatePort };

// A static scene (nothing moves), so that the emulator's frame and a sim render at the same
// pan/tilt show the same thing whatever their scene times.
std::string write_static_scene(const fs::path& dir) {
  const fs::path file = dir / "static.yaml";
  write_text(file, R"(name: pantilt_device_test
seed: 5
duration: 10
rooms:
  - label: office
    min: [0, -3]
    max: [8, 3]
    floor: {color: "#8a6a4a", texture: {kind: wood, color2: "#5a3a20", scale: 0.1}}
    walls: {color: [0.7, 0.7, 0.65], texture: {kind: noise, color2: [0.1, 0.1, 0.1], scale: 0.1, contrast: 0.9}}
furniture:
  - {id: crate, label: box, center: [3, 1.2], size: [0.6, 0.6, 0.8],
     material: {color: "#3060a0", texture: checker, reflectance: 0.8}}
  - {id: cabinet, label: cabinet, center: [4, -1.5], size: [0.5, 0.8, 1.8],
     material: {color: "#a04030", texture: checker}}
people:
  - id: stander
    height: 1.75
    shirt: "#2e8b57"
    path:
      - {t: 0, at: [4, 0.3], yaw_deg: 180}
robot:
  path:
    - {t: 0, at: [0.5, 0], yaw_deg: 0}
  mounts:
    pantilt: {position: [0, 0, 1.4]}
)");
  return file.string();
}

// `saccade-emulate ptu ARGS…` with its stdout read for the "listening on" line; stopped by
// closing its stdin, which makes it print its fault summary and exit.
class Emulator {
 public:
  explicit Emulator(std::vector<std::string> args) {
    args.insert(args.begin(), {SACCADE_EMULATOR, "ptu"});
    int to_child[2], from_child[2];
    REQUIRE(::pipe2(to_child, O_CLOEXEC) == 0);
    REQUIRE(::pipe2(from_child, O_CLOEXEC) == 0);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, to_child[0], 0);
    posix_spawn_file_actions_adddup2(&actions, from_child[1], 1);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    REQUIRE(::posix_spawn(&pid_, SACCADE_EMULATOR, &actions, nullptr, argv.data(), environ) == 0);
    posix_spawn_file_actions_destroy(&actions);
    ::close(to_child[0]);
    ::close(from_child[1]);
    stdin_ = to_child[1];
    stdout_ = from_child[0];
    const std::string line = read_line(std::chrono::seconds(10));
    INFO("emulator said: " << line);
    REQUIRE(line.rfind("listening on ", 0) == 0);
    std::istringstream words(line.substr(13));
    words >> address_;
    for (std::string w; words >> w;)
      if (w.rfind("camera=", 0) == 0) camera_ = w.substr(7);
  }
  ~Emulator() {
    if (pid_ > 0) stop();
  }

  const std::string& address() const { return address_; }
  // Freezes and thaws the emulator: a device that falls silent without closing anything.
  void freeze() { ::kill(pid_, SIGSTOP); }
  void thaw() { ::kill(pid_, SIGCONT); }
  // The camera as a URL VideoCapture opens: http://127.0.0.1:PORT/stream.mjpg.
  std::string camera_url() const {
    REQUIRE(camera_.rfind("tcp://", 0) == 0);
    return "http://" + camera_.substr(6) + "/stream.mjpg";
  }

  // Closes stdin and returns the summary line ("faults injected: …"); waits for the exit.
  std::string stop() {
    thaw();  // a test that failed while the emulator was frozen must not hang here
    ::close(stdin_);
    std::string summary;
    for (std::string line; !(line = read_line(std::chrono::seconds(10))).empty();)
      if (line.find("faults injected") != std::string::npos) summary = line;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    ::close(stdout_);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    return summary;
  }

  // The count of one fault in a summary line, e.g. fault_count(s, "garbage").
  static uint64_t fault_count(const std::string& summary, const std::string& fault) {
    const size_t at = summary.find(fault + " ");
    if (at == std::string::npos) return 0;
    return std::stoull(summary.substr(at + fault.size() + 1));
  }

 private:
  std::string read_line(std::chrono::milliseconds timeout) {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (true) {
      const size_t nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          until - std::chrono::steady_clock::now());
      if (left.count() <= 0) return {};
      pollfd p{stdout_, POLLIN, 0};
      if (::poll(&p, 1, int(left.count())) <= 0) return {};
      char chunk[512];
      const ssize_t n = ::read(stdout_, chunk, sizeof chunk);
      if (n <= 0) return std::exchange(buffer_, {});
      buffer_.append(chunk, size_t(n));
    }
  }

  pid_t pid_ = -1;
  int stdin_ = -1, stdout_ = -1;
  std::string buffer_, address_, camera_;
};

struct Sample {
  float pan = 0, tilt = 0, pan_speed = 0, tilt_speed = 0, moving = 0;
  int64_t timestamp_ns = 0;
  cv::Mat image;
};

PacketRef make_command(Harness& h, float pan, float tilt) {
  PacketRef p = h.packets->vector(h.next_pool++, 2, false);
  p.vector()->data[0] = pan;
  p.vector()->data[1] = tilt;
  return p;
}

// Calls process until a frame with a state comes (TRY_AGAIN in between), at most `wait`.
std::optional<Sample> next_sample(NodeInstance& node, std::vector<std::vector<PacketRef>> inputs,
                                  std::chrono::milliseconds wait = std::chrono::milliseconds(3000)) {
  const auto until = std::chrono::steady_clock::now() + wait;
  while (std::chrono::steady_clock::now() < until) {
    auto r = node.process(inputs, 0);
    inputs = {{}};
    if (r.status == SACCADE_TRY_AGAIN) continue;
    REQUIRE(r.status == SACCADE_OK);
    if (!r.outputs[kStatePort]) continue;
    const float* d = r.outputs[kStatePort].vector()->data;
    Sample s{d[0], d[1], d[2], d[3], d[4], r.outputs[kStatePort]->timestamp_ns, {}};
    REQUIRE(r.outputs[kImagePort].image());
    s.image = mat_of(r.outputs[kImagePort]).clone();
    CHECK(r.outputs[kImagePort]->timestamp_ns == s.timestamp_ns);
    return s;
  }
  return std::nullopt;
}

// Runs the node until the state says it stands still at (pan, tilt) within one count.
std::optional<Sample> run_until_at(NodeInstance& node, double pan, double tilt,
                                   std::vector<Sample>* seen = nullptr,
                                   std::chrono::milliseconds wait = std::chrono::milliseconds(6000),
                                   double count = saccade::device::kPtu46ArcsecPerCount / 3600.0) {
  const auto until = std::chrono::steady_clock::now() + wait;
  while (std::chrono::steady_clock::now() < until) {
    auto s = next_sample(node, {{}}, std::chrono::milliseconds(1000));
    if (!s) continue;
    if (seen) seen->push_back(*s);
    if (s->moving == 0 && std::abs(s->pan - pan) <= count && std::abs(s->tilt - tilt) <= count)
      return s;
  }
  return std::nullopt;
}

std::map<std::string, uint64_t> counters_of(const NodeInstance& node) {
  std::map<std::string, uint64_t> out;
  for (const auto& c : node.counters()) out[c.name] = c.value;
  return out;
}

double mean_abs_diff(const cv::Mat& a, const cv::Mat& b) {
  REQUIRE(a.size() == b.size());
  REQUIRE(a.type() == b.type());
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d);
  return (m[0] + m[1] + m[2]) / 3.0;
}

// Once at rest, the frame after next is the sim render at the same pose up to JPEG error, and
// not any image: the one at the start pose differs from the render by much more.
void check_still_image(NodeInstance& node, const cv::Mat& start_image, const cv::Mat& sim_image) {
  auto still = next_sample(node, {{}});
  still = next_sample(node, {{}});
  REQUIRE(still);
  const double diff = mean_abs_diff(still->image, sim_image);
  INFO("mean absolute difference to the sim render: " << diff);
  CHECK(diff < 3.0);
  CHECK(mean_abs_diff(start_image, sim_image) > 3.0);
}

int64_t pantilt_steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace pantilt_device_test

using namespace pantilt_device_test;

TEST_CASE("pantilt device: targets reached in counts as the sim backend reaches them, the image "
          "is the sim render, clamped commands, host-clock timestamps") {
  const fs::path dir = scratch_dir("pantilt_device_motion");
  const std::string scene = write_static_scene(dir);
  Emulator emulator({"--camera-listen", "tcp://127.0.0.1:0", "--scene", scene, "--no-noise",
                     "--width", "160", "--height", "120", "--fps", "20"});
  const std::map<std::string, std::string> common = {
      {"width", "160"}, {"height", "120"}, {"pan_speed", "60"}, {"tilt_speed", "60"},
      {"fps", "20"}};
  auto with = [&](std::map<std::string, std::string> extra) {
    for (const auto& [k, v] : common) extra.emplace(k, v);
    return extra;
  };

  // The sim backend's reached state and image for the same command.
  Harness sim_harness;
  auto sim = sim_harness.make(kNode, with({{"scene", scene}, {"noise", "false"}, {"end", "2"}}));
  std::vector<std::vector<PacketRef>> first(1);
  first[0].push_back(make_command(sim_harness, 30.0f, -10.0f));
  auto r = sim->process(first, 0);
  for (int k = 0; k < 20; ++k) r = sim->process({{}}, 0);
  const float* sim_state = r.outputs[kStatePort].vector()->data;
  REQUIRE(sim_state[0] == doctest::Approx(30.0));
  REQUIRE(sim_state[1] == doctest::Approx(-10.0));
  REQUIRE(sim_state[4] == 0.0f);
  const cv::Mat sim_image = mat_of(r.outputs[kImagePort]).clone();

  Harness h;
  const double latency = 0.05;
  auto node = h.make(kNode, with({{"backend", "device"}, {"address", emulator.address()},
                                  {"camera", emulator.camera_url()},
                                  {"latency", std::to_string(latency)}}));
  // At start the unit is at initial_pan/initial_tilt (0, 0) and still.
  auto s = next_sample(*node, {{}});
  REQUIRE(s);
  CHECK(s->pan == 0.0f);
  CHECK(s->tilt == 0.0f);
  CHECK(s->image.cols == 160);
  CHECK(s->image.rows == 120);
  // Timestamps: the host's steady clock at reception minus the latency.
  const int64_t now = pantilt_steady_ns();
  CHECK(s->timestamp_ns <= now - int64_t(latency * 1e9));
  CHECK(s->timestamp_ns > now - int64_t(2e9));

  std::vector<std::vector<PacketRef>> go(1);
  go[0].push_back(make_command(h, 30.0f, -10.0f));
  REQUIRE(next_sample(*node, go));
  std::vector<Sample> seen;
  auto at = run_until_at(*node, 30.0, -10.0, &seen);
  REQUIRE(at);
  // Reached in counts: 30° -> 583, -10° -> -194 at 185.1428"/count (hand-computed).
  const double res = saccade::device::kPtu46ArcsecPerCount;
  CHECK(std::lround(at->pan * 3600.0 / res) == 583);
  CHECK(std::lround(at->tilt * 3600.0 / res) == -194);
  CHECK(std::abs(at->pan - sim_state[0]) <= res / 3600.0);
  CHECK(std::abs(at->tilt - sim_state[1]) <= res / 3600.0);
  // On the way: moving, between the start and the target, at about the commanded speed.
  bool midway = false;
  for (const Sample& m : seen)
    if (m.moving == 1.0f && m.pan > 1.0f && m.pan < 29.0f) {
      midway = true;
      CHECK(m.pan_speed > 0.0f);
    }
  CHECK(midway);
  // Timestamps increase.
  for (size_t k = 1; k < seen.size(); ++k) CHECK(seen[k].timestamp_ns > seen[k - 1].timestamp_ns);

  check_still_image(*node, s->image, sim_image);

  // A command beyond the limits: clamped (warning), the unit stops at its limit count.
  std::vector<std::vector<PacketRef>> far(1);
  far[0].push_back(make_command(h, 200.0f, 0.0f));
  REQUIRE(next_sample(*node, far));
  bool warned = false;
  for (const auto& line : h.logs) warned = warned || contains(line, "clamped to 159");
  CHECK(warned);
  auto limit = run_until_at(*node, 3091 * res / 3600.0, 0.0);  // 159° rounded inward
  CHECK(limit);

  const auto counters = counters_of(*node);
  CHECK(counters.at("frames") > 10);
  CHECK(counters.at("ptu_errors") == 0);  // no target the unit refused: the clamping held
  CHECK(counters.at("reconnects") == 0);
  CHECK(counters.at("camera_failures") == 0);
  const auto t0 = std::chrono::steady_clock::now();
  node->stop();
  CHECK(std::chrono::steady_clock::now() - t0 < std::chrono::seconds(3));
  const std::string summary = emulator.stop();
  CHECK(contains(summary, "faults injected"));
}

TEST_CASE("pantilt device: every injected fault is survived and counted; a dropped unit and an "
          "ended camera stream are recovered") {
  const fs::path dir = scratch_dir("pantilt_device_faults");
  const std::string scene = write_static_scene(dir);
  Emulator emulator({"--camera-listen", "tcp://127.0.0.1:0", "--scene", scene, "--no-noise",
                     "--width", "64", "--height", "48", "--fps", "25", "--garbage", "0.03",
                     "--truncate", "0.02", "--late", "0.02", "--late-ms", "300", "--error-reply",
                     "0.03", "--disconnect-after", "80", "--down-ms", "400", "--seed", "11",
                     "--camera-drop-after", "40"});
  Harness h;
  auto node = h.make(kNode, {{"backend", "device"}, {"address", emulator.address()},
                             {"camera", emulator.camera_url()}, {"width", "64"}, {"height", "48"},
                             {"pan_speed", "120"}, {"tilt_speed", "120"}, {"timeout", "0.15"}});
  REQUIRE(next_sample(*node, {{}}));
  // Back and forth for a while, every target reached despite the faults.
  const float targets[][2] = {{20, 5}, {-20, -5}, {10, 10}, {-10, 0}, {25, -8}, {0, 0}};
  const double res = saccade::device::kPtu46ArcsecPerCount / 3600.0;
  for (const auto& t : targets) {
    CAPTURE(t[0]);
    std::vector<std::vector<PacketRef>> go(1);
    go[0].push_back(make_command(h, t[0], t[1]));
    REQUIRE(next_sample(*node, go));
    const auto at = run_until_at(*node, std::lround(t[0] / res) * res, std::lround(t[1] / res) * res);
    CHECK(at);
  }
  // Let the faults keep coming until each kind has been met at least once (bounded).
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(8);
  std::map<std::string, uint64_t> c = counters_of(*node);
  const auto logged = [&](const std::string& part) {
    for (const auto& line : h.logs)
      if (contains(line, part)) return true;
    return false;
  };
  while (std::chrono::steady_clock::now() < until &&
         (c["ptu_errors"] == 0 || c["ptu_timeouts"] == 0 || c["ptu_garbled"] == 0 ||
          c["reconnects"] < 2 || c["camera_failures"] == 0 ||
          !logged("PTU '" + emulator.address() + "' is back") ||
          !logged("camera '" + emulator.camera_url() + "' is back"))) {
    next_sample(*node, {{}}, std::chrono::milliseconds(200));
    c = counters_of(*node);
  }
  // Still working after all of it.
  std::vector<std::vector<PacketRef>> last(1);
  last[0].push_back(make_command(h, 15.0f, 0.0f));
  REQUIRE(next_sample(*node, last));
  CHECK(run_until_at(*node, std::lround(15.0 / res) * res, 0.0));
  c = counters_of(*node);
  node->stop();
  const std::string summary = emulator.stop();
  INFO("emulator: " << summary);
  INFO("node: ptu_errors " << c["ptu_errors"] << ", ptu_timeouts " << c["ptu_timeouts"]
                           << ", ptu_garbled " << c["ptu_garbled"] << ", reconnects "
                           << c["reconnects"] << ", camera_failures " << c["camera_failures"]
                           << ", frames " << c["frames"]);
  for (const char* fault : {"garbage", "truncate", "late", "disconnect", "error_reply"})
    CHECK(Emulator::fault_count(summary, fault) > 0);
  CHECK(c["ptu_errors"] > 0);       // error replies
  CHECK(c["ptu_timeouts"] > 0);     // cut and late replies
  CHECK(c["ptu_garbled"] > 0);      // garbage
  CHECK(c["reconnects"] >= 2);      // the unit dropped, the camera stream ended
  CHECK(c["camera_failures"] > 0);
  // The unit's loss and return are logged once per change, not once per attempt.
  int lost = 0, back = 0;
  for (const auto& line : h.logs) {
    lost += contains(line, "PTU '" + emulator.address() + "' lost") ? 1 : 0;
    back += contains(line, "PTU '" + emulator.address() + "' is back") ? 1 : 0;
  }
  CHECK(lost >= 1);
  CHECK(back >= 1);
  CHECK(uint64_t(lost) <= Emulator::fault_count(summary, "disconnect") + c["ptu_timeouts"]);
}

TEST_CASE("pantilt device: a unit or camera that cannot be opened gives one clear line") {
  Harness h;
  CHECK(contains(h.create_error(kNode, {{"backend", "device"}}),
                 "backend 'device' needs params 'address'"));
  const std::string refused =
      h.create_error(kNode, {{"backend", "device"}, {"address", "tcp://127.0.0.1:1"},
                             {"camera", "/dev/video99"}});
  INFO(refused);
  CHECK(contains(refused, "cannot use the PTU at 'tcp://127.0.0.1:1'"));
  CHECK(contains(refused, "dialout"));
  CHECK(refused.find('\n') == std::string::npos);
  CHECK(contains(h.create_error(kNode, {{"backend", "device"}, {"address", "ftp://x"},
                                        {"camera", "0"}}),
                 "ftp://x"));

  Emulator emulator({});
  const std::string no_camera =
      h.create_error(kNode, {{"backend", "device"}, {"address", emulator.address()},
                             {"camera", "/dev/video99"}});
  INFO(no_camera);
  CHECK(contains(no_camera, "cannot open the camera '/dev/video99'"));
  CHECK(contains(no_camera, "group video"));
  CHECK(no_camera.find('\n') == std::string::npos);
}

TEST_CASE("ptu emulator: power-on echo and verbose replies as the command reference words them, "
          "limits and unknown commands refused, motion in counts over a pseudo-terminal") {
  using namespace saccade::device;
  Emulator emulator({"--listen", "pty"});
  REQUIRE(emulator.address().rfind("serial:/dev/", 0) == 0);
  ByteLink link(parse_link_address(emulator.address(), 9600));
  link.open(std::chrono::milliseconds(2000));
  // Raw exchanges first: what a terminal on the unit would show.
  auto raw = [&](const std::string& sent) {
    link.write_all(reinterpret_cast<const uint8_t*>(sent.data()), sent.size(),
                   std::chrono::milliseconds(1000));
    std::string got;
    uint8_t buffer[256];
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (got.find("\r\n") == std::string::npos && std::chrono::steady_clock::now() < until)
      got.append(reinterpret_cast<const char*>(buffer),
                 link.read_some(buffer, sizeof buffer, std::chrono::milliseconds(100)));
    return got;
  };
  CHECK(raw("PR ") == "PR * 185.1428 seconds arc per position\r\n");
  CHECK(raw("PX ") == "PX * Maximum Pan position is 3091\r\n");  // 159° rounded inward
  CHECK(raw("TN ") == "TN * Minimum Tilt position is -913\r\n");  // -47° = -913.9 counts
  CHECK(raw("PP9999 ") == "PP9999 ! Maximum allowable Pan position is 3091\r\n");
  CHECK(raw("QQ ") == "QQ ! Illegal Command\r\n");
  CHECK(raw("FT ") == "FT *\r\n");
  CHECK(raw("ED ") == "ED *\r\n");
  CHECK(raw("PP ") == "* 0\r\n");  // terse, no echo

  PtuClient ptu(link, std::chrono::milliseconds(500));
  ptu.initialize();
  CHECK(ptu.pan_max() == 3091);
  CHECK(ptu.tilt_max() == 602);  // 31° = 602.8 counts
  ptu.set_speed_counts(3000, 3000);
  ptu.move_to_counts(-1234, 321);
  ptu.await(std::chrono::milliseconds(3000));
  CHECK(ptu.position_counts() == std::pair<int32_t, int32_t>(-1234, 321));
  link.close();
  emulator.stop();
}

TEST_CASE("pantilt device: while the devices are silent the node returns TRY_AGAIN, resumes "
          "when they answer, and stops promptly while blocked on them") {
  const fs::path dir = scratch_dir("pantilt_device_silent");
  const std::string scene = write_static_scene(dir);
  Emulator emulator({"--camera-listen", "tcp://127.0.0.1:0", "--scene", scene, "--no-noise",
                     "--width", "64", "--height", "48", "--fps", "25"});
  Harness h;
  auto node = h.make(kNode, {{"backend", "device"}, {"address", emulator.address()},
                             {"camera", emulator.camera_url()}, {"width", "64"}, {"height", "48"},
                             {"timeout", "0.2"}});
  REQUIRE(next_sample(*node, {{}}));
  emulator.freeze();
  // Drain what was already received, then nothing comes: TRY_AGAIN, never an error.
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(1500);
  int ok = 0, again = 0;
  while (std::chrono::steady_clock::now() < until) {
    const auto r = node->process({{}}, 0);
    REQUIRE((r.status == SACCADE_OK || r.status == SACCADE_TRY_AGAIN));
    (r.status == SACCADE_OK ? ok : again)++;
  }
  CHECK(again > 10);
  CHECK(ok < 10);
  emulator.thaw();
  CHECK(next_sample(*node, {{}}, std::chrono::milliseconds(8000)));
  // Frozen again: stop() must not wait for the devices.
  emulator.freeze();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const auto t0 = std::chrono::steady_clock::now();
  node->stop();
  const double stop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO("stop took " << stop_s << " s");
  CHECK(stop_s < 3.0);  // bounded by the camera's 1 s read timeout, not by the device
  emulator.thaw();
  emulator.stop();
}

TEST_CASE("pantilt device: a VISCA camera (emulated EVI-D70) reaches its targets in its own units "
          "and survives the faults") {
  const fs::path dir = scratch_dir("pantilt_device_visca");
  const std::string scene = write_static_scene(dir);
  const double unit = 0.075;  // deg per EVI-D70 position unit
  const auto steady = std::chrono::milliseconds(6000);

  // The sim backend's image at the pose the camera reaches.
  Harness sim_harness;
  auto sim = sim_harness.make(kNode, {{"scene", scene}, {"noise", "false"}, {"end", "2"},
                                      {"width", "160"}, {"height", "120"}, {"fps", "20"},
                                      {"pan_speed", "60"}, {"tilt_speed", "60"}});
  std::vector<std::vector<PacketRef>> first(1);
  // -133 units = -9.975°, where the camera ends for -10° (the nearest unit).
  first[0].push_back(make_command(sim_harness, 30.0f, float(-133 * unit)));
  auto r = sim->process(first, 0);
  for (int k = 0; k < 20; ++k) r = sim->process({{}}, 0);
  const cv::Mat sim_image = mat_of(r.outputs[kImagePort]).clone();

  {
    Emulator emulator({"--protocol", "visca", "--camera-listen", "tcp://127.0.0.1:0", "--scene",
                       scene, "--no-noise", "--width", "160", "--height", "120", "--fps", "20"});
    Harness h;
    auto node = h.make(kNode, {{"backend", "device"}, {"protocol", "visca"},
                               {"address", emulator.address()}, {"camera", emulator.camera_url()},
                               {"width", "160"}, {"height", "120"}, {"fps", "20"},
                               {"pan_speed", "60"}, {"tilt_speed", "60"}});
    auto s = next_sample(*node, {{}});
    REQUIRE(s);
    CHECK(s->pan == 0.0f);
    CHECK(s->tilt == 0.0f);
    // The EVI-D70 tilts −30°..+90°: tighter than the default tilt_min −47°, said once.
    int tighter = 0;
    for (const auto& line : h.logs) tighter += contains(line, "VISCA camera's own limits") ? 1 : 0;
    CHECK(tighter == 1);

    std::vector<std::vector<PacketRef>> go(1);
    go[0].push_back(make_command(h, 30.0f, -10.0f));
    REQUIRE(next_sample(*node, go));
    std::vector<Sample> seen;
    auto at = run_until_at(*node, 30.0, -10.0, &seen, steady, unit);
    REQUIRE(at);
    // In the camera's units (hand-computed): 30° = 400, −10° → −133 (−9.975°).
    CHECK(std::lround(at->pan / unit) == 400);
    CHECK(std::lround(at->tilt / unit) == -133);
    bool midway = false;
    for (const Sample& m : seen)
      midway = midway || (m.moving == 1.0f && m.pan > 1.0f && m.pan < 29.0f);
    CHECK(midway);
    check_still_image(*node, s->image, sim_image);
    // A new target while the camera moves: the move under way is canceled, the new one reached.
    std::vector<std::vector<PacketRef>> there(1), back(1);
    there[0].push_back(make_command(h, -30.0f, 0.0f));
    back[0].push_back(make_command(h, 10.0f, 5.0f));
    REQUIRE(next_sample(*node, there));
    REQUIRE(next_sample(*node, back));
    CHECK(run_until_at(*node, 10.0, std::lround(5.0 / unit) * unit, nullptr, steady, unit));
    const auto c = counters_of(*node);
    CHECK(c.at("ptu_errors") == 0);
    CHECK(c.at("reconnects") == 0);
    node->stop();
    CHECK(contains(emulator.stop(), "faults injected"));
  }
  {
    Emulator emulator({"--protocol", "visca", "--camera-listen", "tcp://127.0.0.1:0", "--scene",
                       scene, "--no-noise", "--width", "64", "--height", "48", "--fps", "25",
                       "--garbage", "0.03", "--late", "0.02", "--late-ms", "300",
                       "--error-reply", "0.03", "--seed", "12"});
    Harness h;
    auto node = h.make(kNode, {{"backend", "device"}, {"protocol", "visca"},
                               {"address", emulator.address()}, {"camera", emulator.camera_url()},
                               {"width", "64"}, {"height", "48"}, {"pan_speed", "90"},
                               {"tilt_speed", "90"}, {"timeout", "0.15"}});
    REQUIRE(next_sample(*node, {{}}));
    const float targets[][2] = {{20, 5}, {-20, -5}, {10, 10}, {0, 0}};
    std::map<std::string, uint64_t> c;
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    for (int round = 0; std::chrono::steady_clock::now() < until; ++round) {
      const auto& t = targets[round % 4];
      CAPTURE(t[0]);
      std::vector<std::vector<PacketRef>> go(1);
      go[0].push_back(make_command(h, t[0], t[1]));
      REQUIRE(next_sample(*node, go));
      CHECK(run_until_at(*node, std::lround(t[0] / unit) * unit, std::lround(t[1] / unit) * unit,
                         nullptr, steady, unit));
      c = counters_of(*node);
      if (round >= 3 && c["ptu_errors"] > 0 && c["ptu_timeouts"] > 0 && c["ptu_garbled"] > 0) break;
    }
    node->stop();
    const std::string summary = emulator.stop();
    INFO("emulator: " << summary);
    INFO("node: ptu_errors " << c["ptu_errors"] << ", ptu_timeouts " << c["ptu_timeouts"]
                             << ", ptu_garbled " << c["ptu_garbled"]);
    for (const char* fault : {"garbage", "late", "error_reply"})
      CHECK(Emulator::fault_count(summary, fault) > 0);
    CHECK(c["ptu_errors"] > 0);    // "command buffer full"
    CHECK(c["ptu_timeouts"] > 0);  // late answers
    CHECK(c["ptu_garbled"] > 0);   // garbage, stray late answers
  }
}
