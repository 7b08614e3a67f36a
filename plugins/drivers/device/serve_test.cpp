// Tests of the emulators' serving framework, observed from a ByteLink client as a device
// backend would: a line-echo session on a loopback TCP port and on a pseudo-terminal, each
// generic fault (garbage, truncate, late, disconnect with refused connections, then recovery)
// with fixed seeds, stop() ending a blocked server, and `saccade emulate echo` end to end (its
// "listening on" line, the summary line at the end of stdin and on SIGTERM, exit 0).
#include "byte_link.hpp"
#include "loopback_server.hpp"

#include <doctest/doctest.h>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

using namespace saccade::device;
using namespace std::chrono_literals;

namespace {

// Replies every line received (up to and with its '\n').
void echo_lines(Connection& connection) {
  std::string pending;
  uint8_t buffer[512];
  for (;;) {
    size_t got = connection.read_some(buffer, sizeof buffer, 1s);
    pending.append(reinterpret_cast<char*>(buffer), got);
    for (size_t end; (end = pending.find('\n')) != std::string::npos;) {
      connection.reply(pending.substr(0, end + 1));
      pending.erase(0, end + 1);
    }
  }
}

struct RunningServer {
  Faults faults;
  LoopbackServer server;
  std::thread thread;
  explicit RunningServer(FaultSettings settings, const std::string& listen = "tcp://127.0.0.1:0")
      : faults(settings), server(listen, faults) {
    thread = std::thread([this] { server.run(echo_lines); });
  }
  ~RunningServer() {
    server.stop();
    thread.join();
  }
};

void send_text(ByteLink& link, const std::string& text) {
  link.write_all(reinterpret_cast<const uint8_t*>(text.data()), text.size(), 1000ms);
}

// What arrives until `quiet` passes with nothing more (or `total` in all).
std::string read_until_quiet(ByteLink& link, std::chrono::milliseconds quiet,
                             std::chrono::milliseconds total = 3000ms) {
  std::string text;
  uint8_t buffer[512];
  const auto deadline = std::chrono::steady_clock::now() + total;
  while (std::chrono::steady_clock::now() < deadline) {
    size_t got = link.read_some(buffer, sizeof buffer, quiet);
    if (got == 0) break;
    text.append(reinterpret_cast<char*>(buffer), got);
  }
  return text;
}

// Reads until `suffix` has arrived (or 3 s pass).
std::string read_until(ByteLink& link, const std::string& suffix) {
  std::string text;
  uint8_t buffer[512];
  const auto deadline = std::chrono::steady_clock::now() + 3000ms;
  while (std::chrono::steady_clock::now() < deadline &&
         (text.size() < suffix.size() || text.compare(text.size() - suffix.size(), suffix.size(),
                                                      suffix) != 0)) {
    size_t got = link.read_some(buffer, sizeof buffer, 200ms);
    text.append(reinterpret_cast<char*>(buffer), got);
  }
  return text;
}

std::string garbage_then_hello(uint64_t seed) {
  FaultSettings settings;
  settings.garbage = 1;
  settings.seed = seed;
  RunningServer running(settings);
  ByteLink link(parse_link_address(running.server.address(), 0));
  link.open(1000ms);
  send_text(link, "hello\n");
  std::string got = read_until(link, "hello\n");
  CHECK(running.faults.injected(Fault::garbage) == 1);
  return got;
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

TEST_CASE("serve: a line echo over tcp without faults") {
  RunningServer running(FaultSettings{});
  CHECK(running.server.address().rfind("tcp://127.0.0.1:", 0) == 0);
  CHECK(running.server.address() != "tcp://127.0.0.1:0");  // the port the system picked
  ByteLink link(parse_link_address(running.server.address(), 0));
  link.open(1000ms);
  send_text(link, "first\nsecond\n");
  CHECK(read_until(link, "second\n") == "first\nsecond\n");
  CHECK(running.faults.replies() == 2);
  CHECK(running.faults.summary() ==
        "faults injected: garbage 0, truncate 0, late 0, disconnect 0, corrupt_crc 0, "
        "error_reply 0, wrong_layout 0");
}

TEST_CASE("serve: garbage comes before the reply, 1-8 bytes, the same for the same seed") {
  std::string first = garbage_then_hello(7);
  const std::string reply = "hello\n";
  REQUIRE(first.size() > reply.size());
  CHECK(first.size() <= reply.size() + 8);
  CHECK(first.substr(first.size() - reply.size()) == reply);
  CHECK(garbage_then_hello(7) == first);   // reproducible
  CHECK(garbage_then_hello(8) != first);   // and a different seed draws other bytes
}

TEST_CASE("serve: a truncated reply is a strict prefix, and nothing follows it") {
  FaultSettings settings;
  settings.truncate = 1;
  settings.seed = 3;
  RunningServer running(settings);
  ByteLink link(parse_link_address(running.server.address(), 0));
  link.open(1000ms);
  const std::string line = "0123456789\n";
  send_text(link, line);
  std::string got = read_until_quiet(link, 300ms);
  CHECK_FALSE(got.empty());
  CHECK(got.size() < line.size());
  CHECK(line.compare(0, got.size(), got) == 0);
  CHECK(running.faults.injected(Fault::truncate) == 1);
}

TEST_CASE("serve: a late reply arrives after --late-ms") {
  FaultSettings settings;
  settings.late = 1;
  settings.late_ms = 300;
  RunningServer running(settings);
  ByteLink link(parse_link_address(running.server.address(), 0));
  link.open(1000ms);
  auto start = std::chrono::steady_clock::now();
  send_text(link, "ping\n");
  CHECK(read_until(link, "ping\n") == "ping\n");
  double waited = ms_since(start);
  CHECK(waited >= 295);
  CHECK(waited < 5000);
  CHECK(running.faults.injected(Fault::late) == 1);
}

TEST_CASE("serve: a fault's probability holds over many replies (seeded)") {
  FaultSettings settings;
  settings.late = 0.5;
  settings.late_ms = 0;
  settings.seed = 11;
  RunningServer running(settings);
  ByteLink link(parse_link_address(running.server.address(), 0));
  link.open(1000ms);
  std::string lines;
  for (int i = 0; i < 200; ++i) lines += "x\n";
  send_text(link, lines);
  CHECK(read_until(link, lines) == lines);
  CHECK(running.faults.replies() == 200);
  // Binomial(200, 0.5): mean 100, standard deviation 7.1; 60-140 is over 5 deviations.
  uint64_t late = running.faults.injected(Fault::late);
  MESSAGE("late " << late << " of 200");
  CHECK(late >= 60);
  CHECK(late <= 140);
}

TEST_CASE("serve: a dropped connection is refused for --down-ms, then accepted again") {
  FaultSettings settings;
  settings.disconnect_after = 2;
  settings.down_ms = 400;
  RunningServer running(settings);
  const std::string address = running.server.address();
  ByteLink link(parse_link_address(address, 0));
  link.open(1000ms);
  send_text(link, "one\ntwo\n");
  CHECK(read_until(link, "two\n") == "one\ntwo\n");
  uint8_t buffer[16];
  CHECK_THROWS_AS(link.read_some(buffer, sizeof buffer, 1000ms), LinkError);  // dropped
  auto dropped_at = std::chrono::steady_clock::now();
  CHECK_FALSE(link.is_open());
  try {
    link.open(1000ms);
    FAIL("connected while the device is away");
  } catch (const LinkError& e) {
    CHECK(std::string(e.what()).find("Connection refused") != std::string::npos);
  }
  // What a device backend does: retry with backoff until the device is back.
  Backoff backoff(50ms, 200ms);
  int attempts = 1;
  for (; attempts < 100; ++attempts) {
    try {
      link.open(1000ms);
      break;
    } catch (const LinkError&) {
      std::this_thread::sleep_for(backoff.next());
    }
  }
  REQUIRE(link.is_open());
  double away = ms_since(dropped_at);
  MESSAGE("back after " << away << " ms, " << attempts << " attempts");
  CHECK(away >= 350);
  CHECK(away < 5000);
  CHECK(attempts >= 2);
  send_text(link, "three\n");
  CHECK(read_until(link, "three\n") == "three\n");
  CHECK(running.faults.injected(Fault::disconnect) == 1);
  CHECK(running.server.connections() == 2);
}

TEST_CASE("serve: a pseudo-terminal serves raw bytes and goes deaf after a drop") {
  FaultSettings settings;
  settings.disconnect_after = 1;
  settings.down_ms = 400;
  RunningServer running(settings, "pty");
  const std::string address = running.server.address();
  REQUIRE(address.rfind("serial:/dev/pts/", 0) == 0);
  ByteLink link(parse_link_address(address + "?baud=38400", 9600));
  link.open(1000ms);
  const std::string raw = "a\r\x03\x04\x1a b\n";  // CR, ^C, ^D, ^Z: bytes, not line discipline
  send_text(link, raw);
  CHECK(read_until(link, raw) == raw);
  // Dropped after that reply: for down_ms, input is ignored and nothing comes back.
  send_text(link, "lost\n");
  CHECK(read_until_quiet(link, 200ms) == "");
  std::this_thread::sleep_for(400ms);
  send_text(link, "back\n");
  CHECK(read_until(link, "back\n") == "back\n");
  CHECK(running.faults.injected(Fault::disconnect) == 2);  // the second reply ended a spell too
}

TEST_CASE("serve: stop() ends a server waiting for a client") {
  Faults faults;
  LoopbackServer server("tcp://127.0.0.1:0", faults);
  std::thread thread([&] { server.run(echo_lines); });
  std::this_thread::sleep_for(50ms);
  auto start = std::chrono::steady_clock::now();
  server.stop();
  thread.join();
  CHECK(ms_since(start) < 2000);
}

TEST_CASE("serve: listen addresses that cannot be served are refused with the reason") {
  Faults faults;
  CHECK_THROWS_WITH_AS(LoopbackServer("udp://127.0.0.1:1", faults),
                       doctest::Contains("is not tcp://HOST:PORT or pty"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(LoopbackServer("tcp://127.0.0.1:http", faults),
                       doctest::Contains("needs a port"), std::invalid_argument);
  LoopbackServer first("tcp://127.0.0.1:0", faults);
  CHECK_THROWS_WITH_AS(LoopbackServer(first.address(), faults),
                       doctest::Contains("Address already in use"), std::runtime_error);
}

#if defined(SACCADE_CLI) && defined(SACCADE_EMULATOR)
namespace {

// `saccade ARGS...` with stdin and stdout on pipes.
struct Child {
  pid_t pid = -1;
  int to_stdin = -1;
  int from_stdout = -1;
  std::string buffered;

  // `quiet`: stderr to /dev/null (an expected usage error need not reach the test's log).
  explicit Child(std::vector<std::string> arguments, bool quiet = false) {
    int in[2], out[2];
    REQUIRE(::pipe(in) == 0);
    REQUIRE(::pipe(out) == 0);
    pid = ::fork();
    REQUIRE(pid >= 0);
    if (pid == 0) {
      ::dup2(in[0], STDIN_FILENO);
      ::dup2(out[1], STDOUT_FILENO);
      if (int null = ::open("/dev/null", O_WRONLY); quiet && null >= 0) ::dup2(null, STDERR_FILENO);
      ::close(in[1]);
      ::close(out[0]);
      arguments.insert(arguments.begin(), SACCADE_CLI);
      std::vector<char*> argv;
      for (auto& a : arguments) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(SACCADE_CLI, argv.data());
      ::_exit(127);
    }
    ::close(in[0]);
    ::close(out[1]);
    to_stdin = in[1];
    from_stdout = out[0];
  }
  ~Child() {
    if (to_stdin >= 0) ::close(to_stdin);
    if (from_stdout >= 0) ::close(from_stdout);
    if (pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  }
  // The next line of stdout (without '\n'), or nullopt after 10 s or at its end.
  std::optional<std::string> line() {
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    for (;;) {
      if (size_t end = buffered.find('\n'); end != std::string::npos) {
        std::string text = buffered.substr(0, end);
        buffered.erase(0, end + 1);
        return text;
      }
      pollfd ready{from_stdout, POLLIN, 0};
      int left = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                      deadline - std::chrono::steady_clock::now())
                                      .count());
      if (left <= 0 || ::poll(&ready, 1, left) <= 0) return std::nullopt;
      char chunk[512];
      ssize_t got = ::read(from_stdout, chunk, sizeof chunk);
      if (got <= 0) return std::nullopt;
      buffered.append(chunk, static_cast<size_t>(got));
    }
  }
  int wait() {
    int status = 0;
    ::waitpid(pid, &status, 0);
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
};

}  // namespace

TEST_CASE("serve: saccade emulate echo prints where it listens and, at the end of stdin, what it injected") {
  Child emulator({"emulate", "echo", "--listen", "tcp://127.0.0.1:0", "--late", "1", "--late-ms",
                  "10", "--seed", "3"});
  std::optional<std::string> ready = emulator.line();
  REQUIRE(ready);
  REQUIRE(ready->rfind("listening on tcp://127.0.0.1:", 0) == 0);
  {
    ByteLink link(parse_link_address(ready->substr(13), 0));
    link.open(1000ms);
    send_text(link, "ping\n");
    CHECK(read_until(link, "ping\n") == "ping\n");
  }
  ::close(emulator.to_stdin);
  emulator.to_stdin = -1;
  std::optional<std::string> summary = emulator.line();
  REQUIRE(summary);
  CHECK(*summary ==
        "faults injected: garbage 0, truncate 0, late 1, disconnect 0, corrupt_crc 0, "
        "error_reply 0, wrong_layout 0 (replies 1, connections 1)");
  CHECK(emulator.wait() == 0);
}

TEST_CASE("serve: saccade emulate echo on a pty stops on SIGTERM with its summary") {
  Child emulator({"emulate", "echo", "--listen", "pty"});
  std::optional<std::string> ready = emulator.line();
  REQUIRE(ready);
  REQUIRE(ready->rfind("listening on serial:/dev/pts/", 0) == 0);
  ::kill(emulator.pid, SIGTERM);
  std::optional<std::string> summary = emulator.line();
  REQUIRE(summary);
  CHECK(summary->rfind("faults injected: garbage 0,", 0) == 0);
  CHECK(emulator.wait() == 0);
}

TEST_CASE("serve: saccade emulate --help lists the emulators; a bad flag is a usage error") {
  Child help({"emulate", "--help"});
  std::string text;
  while (std::optional<std::string> line = help.line()) text += *line + "\n";
  CHECK(help.wait() == 0);
  CHECK(text.find("saccade-emulate") != std::string::npos);
  CHECK(text.find("echo") != std::string::npos);

  Child bad({"emulate", "echo", "--garbage", "2"}, /*quiet=*/true);
  while (bad.line()) {
  }
  CHECK(bad.wait() != 0);
}
#endif
