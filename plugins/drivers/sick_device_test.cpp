// End-to-end tests of saccade.drivers.sick3d's device backend against `saccade-emulate sick` on
// loopback, with the LMS 2xx binary protocol and with CoLa-A: the device scan of a static scene
// equals the sim backend's (noise off) within the protocol's quantization (LMS 2xx: 1 cm ranges,
// 1/255 reflectance; CoLa-A: 1 mm, 1/65535), points included; every injected
// fault (garbage, truncated and late telegrams, corrupted CRCs, error replies) is survived and
// shows in the node's counters; a dropped connection is recovered; a device that cannot be
// opened fails start with one clear line; stop returns while the device is silent.
#include "test_scene.hpp"

#include <saccade/saccade.h>

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <optional>
#include <sstream>
#include <thread>

#ifdef SACCADE_EMULATOR

// Named namespace: the driver tests are batched into unity files with sick3d_test.cpp.
namespace sick_device_test {

using namespace saccade::test;
using Clock = std::chrono::steady_clock;
const char* const kNode = "saccade.drivers.sick3d";
enum { kRangePort, kReflectancePort, kPointsPort, kTruthPort, kTruthObjectsPort };

// A static scene (no people): the device scan, taken slice by slice over real time, must equal
// the sim scan of a single instant.
std::string write_static_scene(const fs::path& dir) {
  const fs::path file = dir / "static.yaml";
  write_text(file, R"(name: sick_static
seed: 3
duration: 30
rooms:
  - label: office
    min: [0, -3]
    max: [8, 3]
furniture:
  - {id: crate, label: box, center: [3, 1.2], size: [0.6, 0.6, 0.8],
     material: {color: "#3060a0", reflectance: 0.8}}
  - {id: shelf, label: shelf, center: [5, -2.2], size: [1.2, 0.4, 1.8],
     material: {color: "#806040", reflectance: 0.35}}
robot:
  path:
    - {t: 0, at: [0.5, 0], yaw_deg: 0}
  mounts:
    sick3d: {position: [0, 0, 0.7]}
)");
  return file.string();
}

// `saccade-emulate sick …` as a child process: stdout is read for its "listening on" line,
// stdin held open (closing it stops the emulator, which then prints its fault summary).
class Emulator {
 public:
  explicit Emulator(const std::vector<std::string>& args) {
    int in[2], out[2];
    REQUIRE(pipe(in) == 0);
    REQUIRE(pipe(out) == 0);
    pid_ = fork();
    REQUIRE(pid_ >= 0);
    if (pid_ == 0) {
      dup2(in[0], 0);
      dup2(out[1], 1);
      close(in[1]);
      close(out[0]);
      std::vector<char*> argv;
      static std::string program = SACCADE_EMULATOR;
      argv.push_back(program.data());
      std::vector<std::string> copy = args;
      for (auto& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(program.c_str(), argv.data());
      _exit(127);
    }
    close(in[0]);
    close(out[1]);
    stdin_ = in[1];
    stdout_ = out[0];
    const std::string line = read_line(std::chrono::seconds(10));
    INFO("emulator said: " << line);
    std::istringstream words(line);
    std::string listening, on;
    words >> listening >> on >> address_;
    REQUIRE(listening == "listening");
    for (std::string w; words >> w;)
      if (w.rfind("tilt=", 0) == 0) tilt_ = w.substr(5);
    REQUIRE(!address_.empty());
    REQUIRE(!tilt_.empty());
  }
  ~Emulator() { finish(); }

  // Stops the emulator (end of stdin) and returns its summary line.
  std::string finish() {
    if (pid_ <= 0) return summary_;
    close(stdin_);
    summary_ = read_line(std::chrono::seconds(5));
    int status = 0;
    const auto deadline = Clock::now() + std::chrono::seconds(5);
    while (waitpid(pid_, &status, WNOHANG) == 0) {
      if (Clock::now() > deadline) {
        kill(pid_, SIGKILL);
        waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    close(stdout_);
    pid_ = -1;
    return summary_;
  }
  const std::string& address() const { return address_; }
  const std::string& tilt() const { return tilt_; }
  // Freezes / thaws the emulator (SIGSTOP / SIGCONT): a device that falls silent.
  void freeze(bool frozen) { kill(pid_, frozen ? SIGSTOP : SIGCONT); }

 private:
  std::string read_line(std::chrono::milliseconds timeout) {
    std::string line;
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      pollfd p{stdout_, POLLIN, 0};
      if (poll(&p, 1, 50) <= 0) continue;
      char c;
      if (read(stdout_, &c, 1) != 1) break;
      if (c == '\n') return line;
      line += c;
    }
    return line;
  }

  pid_t pid_ = -1;
  int stdin_ = -1, stdout_ = -1;
  std::string address_, tilt_, summary_;
};

std::vector<std::string> emulator_args(const std::string& scene,
                                       std::vector<std::string> faults = {},
                                       const std::string& protocol = "lms2xx") {
  std::vector<std::string> args{"sick",         "--scene",     scene,  "--no-noise",
                                "--points",     "181",         "--slices", "210",
                                "--slice-rate", "500",         "--tilt-speed", "1000",
                                "--seed",       "11",          "--protocol", protocol};
  args.insert(args.end(), faults.begin(), faults.end());
  return args;
}

std::map<std::string, std::string> device_params(const Emulator& e,
                                                 const std::string& protocol = "lms2xx") {
  return {{"backend", "device"}, {"address", e.address()}, {"tilt_address", e.tilt()},
          {"points", "181"},     {"slices", "210"},       {"tilt_speed", "1000"},
          {"reconnect_max", "0.4"}, {"protocol", protocol}, {"scan_frequency", "50"}};
}

// The protocol's quantization of ranges (m) and reflectance.
struct Quantization {
  double range, reflectance;
};
const Quantization kLms2xx{0.01, 1.0 / 255}, kCola{0.001, 1.0 / 65535};

// Polls a device node (TRY_AGAIN until a scan is ready) for its next scan.
std::vector<PacketRef> next_scan(NodeInstance& node, std::chrono::seconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    auto r = node.process({}, 0);
    if (r.status == SACCADE_OK) return r.outputs;
    REQUIRE(r.status == SACCADE_TRY_AGAIN);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  FAIL("no scan from the device within " << timeout.count() << " s");
  return {};
}

std::map<std::string, uint64_t> counters_of(const NodeInstance& node) {
  std::map<std::string, uint64_t> out;
  const saccade_node_t* raw = node.raw();
  REQUIRE(bool(raw->get_extension));
  const auto* ext = static_cast<const saccade_ext_counters_t*>(
      raw->get_extension(raw, SACCADE_EXT_COUNTERS));
  REQUIRE(ext);
  for (uint32_t i = 0, n = ext->count(raw); i < n; ++i) {
    saccade_counter_t c{};
    REQUIRE(ext->get(raw, i, &c));
    out[c.name] = c.value;
  }
  return out;
}

// The sim backend's scan of the same scene (noise off, the same scanner).
std::vector<PacketRef> sim_scan(Harness& h, const std::string& scene) {
  auto node = h.make(kNode, {{"scene", scene}, {"noise", "false"}, {"scan_time", "1"},
                             {"end", "1"}, {"points", "181"}, {"slices", "210"}});
  auto r = node->process({}, 0);
  REQUIRE(r.status == SACCADE_OK);
  return r.outputs;
}

struct Comparison {
  int readings = 0, mismatched = 0;
  double worst_range = 0, worst_reflectance = 0, worst_point = 0;
};

Comparison compare(const std::vector<PacketRef>& device, const std::vector<PacketRef>& sim) {
  Comparison out;
  const cv::Mat dr = mat_of(device[kRangePort]), sr = mat_of(sim[kRangePort]);
  const cv::Mat df = mat_of(device[kReflectancePort]), sf = mat_of(sim[kReflectancePort]);
  REQUIRE(dr.size() == sr.size());
  const saccade_points_t* dp = device[kPointsPort].points();
  const saccade_points_t* sp = sim[kPointsPort].points();
  REQUIRE(dp);
  REQUIRE(sp);
  for (int r = 0; r < dr.rows; ++r)
    for (int c = 0; c < dr.cols; ++c) {
      const float a = dr.at<float>(r, c), b = sr.at<float>(r, c);
      if ((a == 0) != (b == 0)) {
        ++out.mismatched;
        continue;
      }
      if (b == 0) continue;
      ++out.readings;
      out.worst_range = std::max(out.worst_range, double(std::abs(a - b)));
      out.worst_reflectance =
          std::max(out.worst_reflectance, double(std::abs(df.at<float>(r, c) - sf.at<float>(r, c))));
      float pa[3], pb[3];
      std::memcpy(pa, dp->data + (size_t(r) * dr.cols + c) * dp->point_stride, 12);
      std::memcpy(pb, sp->data + (size_t(r) * dr.cols + c) * sp->point_stride, 12);
      out.worst_point = std::max(out.worst_point,
                                 double(std::hypot(pa[0] - pb[0], pa[1] - pb[1], pa[2] - pb[2])));
    }
  return out;
}

void check_equivalent(const std::vector<PacketRef>& device, const std::vector<PacketRef>& sim,
                      const Quantization& q = kLms2xx) {
  const Comparison c = compare(device, sim);
  INFO("readings " << c.readings << ", mismatched " << c.mismatched << ", worst range "
                   << c.worst_range << ", reflectance " << c.worst_reflectance << ", point "
                   << c.worst_point);
  CHECK(c.readings > 5000);  // of 38010: the floor, the walls and the boxes
  // A reading on either side of max_range after rounding is the only way to differ.
  CHECK(c.mismatched <= 2);
  CHECK(c.worst_range <= q.range / 2 + 1e-4);
  CHECK(c.worst_reflectance <= q.reflectance + 1e-6);
  CHECK(c.worst_point <= q.range / 2 + 1e-4);
}

// The count of one fault in the emulator's summary ("faults injected: garbage 2, truncate 0, …").
long injected(const std::string& summary, const std::string& fault) {
  const size_t at = summary.find(fault + " ");
  if (at == std::string::npos) return -1;
  return std::strtol(summary.c_str() + at + fault.size() + 1, nullptr, 10);
}

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

size_t count_lines(const std::vector<std::string>& lines, const std::string& part) {
  size_t n = 0;
  for (const auto& l : lines) n += l.find(part) != std::string::npos;
  return n;
}

}  // namespace sick_device_test

namespace sdt = sick_device_test;

TEST_CASE("sick3d device: the emulated scanner on its tilt axis gives the sim backend's scan") {
  for (const std::string protocol : {"lms2xx", "cola"}) {
    CAPTURE(protocol);
    const sdt::Quantization& q = protocol == "cola" ? sdt::kCola : sdt::kLms2xx;
    const std::filesystem::path dir = saccade::test::scratch_dir("sick_device_equal_" + protocol);
    const std::string scene = sdt::write_static_scene(dir);
    saccade::test::Harness h;
    const auto sim = sdt::sim_scan(h, scene);
    sdt::Emulator emulator(sdt::emulator_args(scene, {}, protocol));
    const auto t0 = std::chrono::steady_clock::now().time_since_epoch();
    auto node = h.make(sdt::kNode, sdt::device_params(emulator, protocol));
    const auto first = sdt::next_scan(*node, std::chrono::seconds(10));
    sdt::check_equivalent(first, sim, q);
    // Timestamps: the host's steady clock at the reception of slice 0 (latency 0), so between
    // the node's start and now.
    const int64_t ts = first[sdt::kRangePort]->timestamp_ns;
    const auto now = std::chrono::steady_clock::now().time_since_epoch();
    CHECK(ts >= std::chrono::duration_cast<std::chrono::nanoseconds>(t0).count());
    CHECK(ts <= std::chrono::duration_cast<std::chrono::nanoseconds>(now).count());
    CHECK(first[sdt::kPointsPort]->timestamp_ns == ts);
    CHECK_FALSE(first[sdt::kTruthPort]);  // no truth from a device
    CHECK_FALSE(first[sdt::kTruthObjectsPort]);
    const auto second = sdt::next_scan(*node, std::chrono::seconds(10));
    CHECK(second[sdt::kRangePort]->timestamp_ns > ts);
    sdt::check_equivalent(second, sim, q);
    const auto counters = sdt::counters_of(*node);
    CHECK(counters.at("scans") >= 2);
    CHECK(counters.at("bad_crc") == 0);
    CHECK(counters.at("reconnects") == 0);
    CHECK(sdt::count_lines(h.logs, "sick3d: connected to " + emulator.address()) == 1);
    // Stop while the device is silent (the reader blocked waiting for a slice) returns promptly.
    emulator.freeze(true);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto before_stop = std::chrono::steady_clock::now();
    node->stop();
    const auto stop_took = std::chrono::steady_clock::now() - before_stop;
    emulator.freeze(false);
    CHECK(stop_took < std::chrono::milliseconds(300));
    CHECK(emulator.finish().find("faults injected") != std::string::npos);
  }
}

TEST_CASE("sick3d device: every injected fault is survived and counted") {
  const std::filesystem::path dir = saccade::test::scratch_dir("sick_device_faults");
  const std::string scene = sdt::write_static_scene(dir);
  saccade::test::Harness h;
  const auto sim = sdt::sim_scan(h, scene);
  struct Case {
    std::vector<std::string> flags;
    std::string fault;                  // as the emulator's summary names it
    std::vector<std::string> counters;  // at least one of them counts the fault
    std::string protocol = "lms2xx";
  };
  const Case cases[] = {
      {{"--garbage", "0.05"}, "garbage", {"garbage_bytes"}},
      {{"--truncate", "0.02"}, "truncate", {"truncated"}},
      {{"--corrupt-crc", "0.02"}, "corrupt_crc", {"bad_crc"}},
      {{"--error-reply", "0.02"}, "error_reply", {"status_errors", "nak"}},
      {{"--late", "0.003", "--late-ms", "700"}, "late", {"timeouts"}},
      {{"--wrong-layout", "0.02"}, "wrong_layout", {"malformed"}},
      {{"--garbage", "0.05"}, "garbage", {"garbage_bytes"}, "cola"},
      {{"--truncate", "0.02"}, "truncate", {"truncated"}, "cola"},
      {{"--error-reply", "0.02"}, "error_reply", {"status_errors"}, "cola"},
      {{"--late", "0.003", "--late-ms", "1200"}, "late", {"timeouts"}, "cola"},
      {{"--wrong-layout", "0.02"}, "wrong_layout", {"malformed"}, "cola"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.flags[0]);
    CAPTURE(c.protocol);
    sdt::Emulator emulator(sdt::emulator_args(scene, c.flags, c.protocol));
    auto node = h.make(sdt::kNode, sdt::device_params(emulator, c.protocol));
    // Faults hit the setup too; every scan that survives them equals the sim scan. Scans are
    // taken until the fault has been counted (the faults are random: at most 4 scans).
    uint64_t counted = 0;
    for (int scans = 0; scans < 4 && counted == 0; ++scans) {
      sdt::check_equivalent(sdt::next_scan(*node, std::chrono::seconds(15)), sim,
                            c.protocol == "cola" ? sdt::kCola : sdt::kLms2xx);
      const auto counters = sdt::counters_of(*node);
      counted = 0;
      for (const auto& name : c.counters) counted += counters.at(name);
    }
    node->stop();  // the reader thread logs: read the log lines once it is stopped
    INFO(sdt::joined(h.logs));
    CHECK(counted > 0);
    const std::string summary = emulator.finish();
    INFO(summary);
    CHECK(sdt::injected(summary, c.fault) > 0);
  }
}

TEST_CASE("sick3d device: a dropped connection is logged once, recovered, and counted") {
  const std::filesystem::path dir = saccade::test::scratch_dir("sick_device_disconnect");
  const std::string scene = sdt::write_static_scene(dir);
  saccade::test::Harness h;
  const auto sim = sdt::sim_scan(h, scene);
  // 800 telegrams (1.6 s at 500 slices/s, a scan takes about 1 s) per connection, then 300 ms
  // of refused connections.
  sdt::Emulator emulator(
      sdt::emulator_args(scene, {"--disconnect-after", "800", "--down-ms", "300"}));
  auto node = h.make(sdt::kNode, sdt::device_params(emulator));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  uint64_t reconnects = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    sdt::next_scan(*node, std::chrono::seconds(10));
    reconnects = sdt::counters_of(*node).at("reconnects");
    if (reconnects > 0) break;
  }
  REQUIRE(reconnects > 0);
  // A scan begun after the reconnection is complete and right: take (and drop) one finished
  // before the loss, if any is waiting, then the next.
  (void)node->process({}, 0);
  sdt::check_equivalent(sdt::next_scan(*node, std::chrono::seconds(10)), sim);
  node->stop();  // the reader thread logs: read the log lines once it is stopped
  const auto counters = sdt::counters_of(*node);
  INFO(sdt::joined(h.logs));
  // Once per state change: a loss, then its reconnection (the last loss may still be pending).
  const uint64_t reconnected = counters.at("reconnects");
  const size_t lost = sdt::count_lines(h.logs, "sick3d: lost " + emulator.address());
  CHECK((lost == reconnected || lost == reconnected + 1));
  CHECK(sdt::count_lines(h.logs, "reconnecting") == lost);
  CHECK(sdt::count_lines(h.logs, "sick3d: connected to") == 1 + reconnected);
  CHECK(counters.at("scans") >= 3);
  CHECK(sdt::injected(emulator.finish(), "disconnect") >= long(reconnected));
}

TEST_CASE("sick3d device: no device gives one clear line at start; bad params at create") {
  saccade::test::Harness h;
  // A port nothing listens on (bound and closed again to find a free one is racy: port 1).
  const std::string message = h.create_error(
      sdt::kNode, {{"backend", "device"}, {"address", "tcp://127.0.0.1:1"},
                   {"tilt_address", "tcp://127.0.0.1:1"}});
  INFO(message);
  CHECK(message.find("saccade.drivers.sick3d: backend device: the tilt unit (tilt_address): "
                     "tcp://127.0.0.1:1") != std::string::npos);
  CHECK(message.find("check the params address, tilt_address and baud") != std::string::npos);
  CHECK(message.find('\n') == std::string::npos);
  {
    // The tilt unit answers, the scanner does not: the line names the scanner.
    sdt::Emulator emulator(sdt::emulator_args(sdt::write_static_scene(
        saccade::test::scratch_dir("sick_device_no_scanner"))));
    const std::string no_scanner = h.create_error(
        sdt::kNode, {{"backend", "device"}, {"address", "tcp://127.0.0.1:1"},
                     {"tilt_address", emulator.tilt()}});
    CHECK(no_scanner.find("backend device: the LMS 2xx (address): tcp://127.0.0.1:1") !=
          std::string::npos);
  }
  CHECK(saccade::test::contains(h.create_error(sdt::kNode, {{"backend", "device"}}),
                                "needs params 'address'"));
  CHECK(saccade::test::contains(
      h.create_error(sdt::kNode, {{"backend", "device"}, {"address", "tcp://127.0.0.1:1"},
                                  {"tilt_address", "tcp://127.0.0.1:1"}, {"baud", "57600"}}),
      "57600"));
  CHECK(saccade::test::contains(
      h.create_error(sdt::kNode, {{"backend", "device"}, {"address", "ftp://x"},
                                  {"tilt_address", "tcp://127.0.0.1:1"}}),
      "ftp://x"));
}

TEST_CASE("sick3d device: a CoLa-A scanner that refuses the settings fails start with its answer") {
  saccade::test::Harness h;
  sdt::Emulator emulator(sdt::emulator_args(
      sdt::write_static_scene(saccade::test::scratch_dir("sick_device_cola_refused")), {},
      "cola"));
  // 30 Hz is not one of the emulated scanner's frequencies: mLMPsetscancfg answers status 1.
  auto params = sdt::device_params(emulator, "cola");
  params["scan_frequency"] = "30";
  const std::string message = h.create_error(sdt::kNode, params);
  INFO(message);
  CHECK(message.find("backend device: the LMS1xx/5xx (address): ") != std::string::npos);
  CHECK(message.find("mLMPsetscancfg") != std::string::npos);
  CHECK(message.find("30 Hz") != std::string::npos);
  CHECK(message.find("check the params address, tilt_address, protocol and scan_frequency") !=
        std::string::npos);
  CHECK(message.find('\n') == std::string::npos);
}

#endif  // SACCADE_EMULATOR
