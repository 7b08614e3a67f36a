// Tests of the PTU ASCII protocol: command formatting, verbose and terse replies as the PTU-46
// command reference prints them, error replies naming the command and the unit's message, the
// server-side tokenizer and parser, counts <-> degrees at 185.1428 seconds of arc per position
// (hand-computed), and the client against a scripted unit on a loopback socket.
#include "ptu_protocol.hpp"

#include <doctest/doctest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

using namespace saccade::device;

namespace {

std::vector<std::string> all_tokens(PtuCommandSplitter& s) {
  std::vector<std::string> out;
  while (auto t = s.next_token()) out.push_back(*t);
  return out;
}

void feed_text(PtuCommandSplitter& s, const std::string& text) {
  s.feed(reinterpret_cast<const uint8_t*>(text.data()), text.size());
}

// A unit played from a script: each command token is answered by `answer` (a full reply line
// with CR LF, or "" for silence). Serves one connection on a loopback port.
class ScriptedUnit {
 public:
  explicit ScriptedUnit(std::function<std::string(const PtuCommand&)> answer)
      : answer_(std::move(answer)) {
    listen_fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    REQUIRE(listen_fd_ >= 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
    REQUIRE(::bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0);
    REQUIRE(::listen(listen_fd_, 1) == 0);
    socklen_t len = sizeof a;
    REQUIRE(::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len) == 0);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~ScriptedUnit() {
    ::shutdown(listen_fd_, SHUT_RDWR);
    if (client_fd_ >= 0) ::shutdown(client_fd_, SHUT_RDWR);
    thread_.join();
    ::close(listen_fd_);
    if (client_fd_ >= 0) ::close(client_fd_);
  }
  std::string address() const { return "tcp://127.0.0.1:" + std::to_string(port_); }
  std::vector<std::string> received() {
    std::lock_guard lock(mutex_);
    return received_;
  }

 private:
  void serve() {
    client_fd_ = ::accept(listen_fd_, nullptr, nullptr);
    if (client_fd_ < 0) return;
    const int fd = client_fd_;
    PtuCommandSplitter split;
    uint8_t buffer[256];
    while (true) {
      const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
      if (n <= 0) return;
      split.feed(buffer, size_t(n));
      while (auto token = split.next_token()) {
        {
          std::lock_guard lock(mutex_);
          received_.push_back(*token);
        }
        const auto command = parse_ptu_command(*token);
        const std::string reply = command ? answer_(*command) : "! Illegal Command\r\n";
        if (!reply.empty() && ::send(fd, reply.data(), reply.size(), MSG_NOSIGNAL) < 0)
          return;
      }
    }
  }

  std::function<std::string(const PtuCommand&)> answer_;
  int listen_fd_ = -1;
  std::atomic<int> client_fd_{-1};
  int port_ = 0;
  std::thread thread_;
  std::mutex mutex_;
  std::vector<std::string> received_;
};

// Verbose replies worded as in the PTU-46 command reference, for a unit at pan 1000, tilt -200.
std::string verbose_unit(const PtuCommand& c) {
  const std::string m = c.mnemonic;
  if (c.argument) {
    if (m == "PP" && *c.argument > 3090) return "! Maximum allowable Pan position is 3090\r\n";
    return "*\r\n";
  }
  if (m == "PR" || m == "TR") return "* 185.1428 seconds arc per position\r\n";
  if (m == "PN") return "* Minimum Pan position is -3090\r\n";
  if (m == "PX") return "* Maximum Pan position is 3090\r\n";
  if (m == "TN") return "* Minimum Tilt position is -907\r\n";
  if (m == "TX") return "* Maximum Tilt position is 604\r\n";
  if (m == "PP") return "* Current Pan position is 1000\r\n";
  if (m == "TP") return "* Current Tilt position is -200\r\n";
  if (m == "A") return "";  // a unit that never finishes its move
  return "*\r\n";
}

}  // namespace

TEST_CASE("ptu protocol: commands are a mnemonic, an optional integer and a space") {
  CHECK(format_ptu_command("PP", 1000) == "PP1000 ");
  CHECK(format_ptu_command("TP", -500) == "TP-500 ");
  CHECK(format_ptu_command("PP") == "PP ");
  CHECK(format_ptu_command("FT") == "FT ");
}

TEST_CASE("ptu protocol: verbose and terse replies, echoes and error replies") {
  auto r = parse_ptu_reply_line("* Current Pan position is 1000");
  REQUIRE(r);
  CHECK(r->ok);
  CHECK(ptu_reply_integer(r->text) == 1000);
  r = parse_ptu_reply_line("* -1000");  // terse
  REQUIRE(r);
  CHECK(ptu_reply_integer(r->text) == -1000);
  r = parse_ptu_reply_line("* 185.1428 seconds arc per position");
  REQUIRE(r);
  CHECK(*ptu_reply_number(r->text) == doctest::Approx(185.1428).epsilon(1e-12));
  CHECK_FALSE(ptu_reply_integer(r->text));  // a resolution is not an integer
  r = parse_ptu_reply_line("* Minimum Tilt position is -907");
  REQUIRE(r);
  CHECK(ptu_reply_integer(r->text) == -907);
  r = parse_ptu_reply_line("! Maximum allowable Pan position is 3090");
  REQUIRE(r);
  CHECK_FALSE(r->ok);
  CHECK(r->text == "Maximum allowable Pan position is 3090");
  r = parse_ptu_reply_line("PP1000 *");  // echo on: the command precedes the reply
  REQUIRE(r);
  CHECK(r->ok);
  CHECK(r->text.empty());
  r = parse_ptu_reply_line("x9* 12*  42");  // a reply cut short, then the next one
  REQUIRE(r);
  CHECK(ptu_reply_integer(r->text) == 42);
  CHECK_FALSE(parse_ptu_reply_line("PTU-46 v1.09.7, (C)1988-2000 Directed Perception, Inc."));
  CHECK_FALSE(ptu_reply_number("Current Pan position is"));
}

TEST_CASE("ptu protocol: lines end in LF, CR dropped, garbage without line ends is bounded") {
  PtuLineSplitter lines(32);
  const std::string text = "* 1000\r\n! Illegal Command\r\n* 5";
  lines.feed(reinterpret_cast<const uint8_t*>(text.data()), text.size());
  CHECK(lines.next_line() == "* 1000");
  CHECK(lines.next_line() == "! Illegal Command");
  CHECK_FALSE(lines.next_line());
  const std::string rest = "0\r\n";
  lines.feed(reinterpret_cast<const uint8_t*>(rest.data()), rest.size());
  CHECK(lines.next_line() == "* 50");
  const std::string noise(100, 'x');
  lines.feed(reinterpret_cast<const uint8_t*>(noise.data()), noise.size());
  CHECK(lines.overlong_lines() >= 1);
  const std::string reply = "\n* 7\r\n";
  lines.feed(reinterpret_cast<const uint8_t*>(reply.data()), reply.size());
  lines.next_line();  // what was left of the noise
  CHECK(lines.next_line() == "* 7");
}

TEST_CASE("ptu protocol: the unit's side splits at space, CR and LF and parses commands") {
  PtuCommandSplitter split(8);
  feed_text(split, "PP1000 tp-5\r\n  PS");
  CHECK(all_tokens(split) == std::vector<std::string>{"PP1000", "tp-5"});
  feed_text(split, "1200\rAAAAAAAAAAAAAAAAAAAAAAAAAAAA ");
  CHECK(all_tokens(split) == std::vector<std::string>{"PS1200", "AAAAAAAA"});

  auto c = parse_ptu_command("PP1000");
  REQUIRE(c);
  CHECK(c->mnemonic == "PP");
  CHECK(c->argument == 1000);
  c = parse_ptu_command("tp-5");
  REQUIRE(c);
  CHECK(c->mnemonic == "TP");
  CHECK(c->argument == -5);
  CHECK(c->token == "tp-5");
  c = parse_ptu_command("PP+7");
  REQUIRE(c);
  CHECK(c->argument == 7);
  c = parse_ptu_command("PR");
  REQUIRE(c);
  CHECK(c->mnemonic == "PR");
  CHECK_FALSE(c->argument);
  CHECK_FALSE(parse_ptu_command(""));
  CHECK_FALSE(parse_ptu_command("1000"));
  CHECK_FALSE(parse_ptu_command("PP12x"));
  CHECK_FALSE(parse_ptu_command("PP-"));
  CHECK_FALSE(parse_ptu_command("P!"));
}

TEST_CASE("ptu protocol: counts and degrees at 185.1428 seconds of arc per position") {
  // 1000 counts = 185142.8" = 51.428555...°; 30° = 108000" = 583.33 counts -> 583;
  // -47° = -913.89 -> -914; 159° = 3091.68 -> 3092; 60°/s = 1166.67 -> 1167 counts/s.
  CHECK(ptu_deg_from_counts(1000, kPtu46ArcsecPerCount) == doctest::Approx(51.4285556).epsilon(1e-9));
  CHECK(ptu_counts_from_deg(30.0, kPtu46ArcsecPerCount) == 583);
  CHECK(ptu_counts_from_deg(-47.0, kPtu46ArcsecPerCount) == -914);
  CHECK(ptu_counts_from_deg(159.0, kPtu46ArcsecPerCount) == 3092);
  CHECK(ptu_counts_from_deg(60.0, kPtu46ArcsecPerCount) == 1167);
  CHECK(ptu_counts_from_deg(0.0, kPtu46ArcsecPerCount) == 0);
  // A position sent and read back is the same count (no drift through degrees).
  for (int32_t n : {-3090, -1, 0, 1, 583, 3090})
    CHECK(ptu_counts_from_deg(ptu_deg_from_counts(n, kPtu46ArcsecPerCount), kPtu46ArcsecPerCount) == n);
  CHECK_THROWS_AS(ptu_counts_from_deg(1.0, 0.0), std::invalid_argument);
}

TEST_CASE("ptu client: initialize, move and read back against a scripted verbose unit") {
  ScriptedUnit unit(verbose_unit);
  ByteLink link(parse_link_address(unit.address(), 9600));
  link.open(std::chrono::milliseconds(1000));
  PtuClient ptu(link, std::chrono::milliseconds(300));
  ptu.initialize();
  CHECK(ptu.pan_resolution_arcsec() == doctest::Approx(185.1428));
  CHECK(ptu.tilt_resolution_deg() == doctest::Approx(185.1428 / 3600));
  CHECK(ptu.pan_min() == -3090);
  CHECK(ptu.pan_max() == 3090);
  CHECK(ptu.tilt_min() == -907);
  CHECK(ptu.tilt_max() == 604);
  ptu.set_speed_deg(60.0, 30.0);
  ptu.move_to_deg(30.0, -10.0);  // -10° = -194.44 counts -> -194
  CHECK(ptu.position_counts() == std::pair<int32_t, int32_t>(1000, -200));
  const auto sent = unit.received();
  const std::vector<std::string> expected = {"ED", "FT", "I", "PR", "TR", "PN", "PX", "TN", "TX",
                                             "PS1167", "TS583", "PP583", "TP-194", "PP", "TP"};
  CHECK(sent == expected);

  try {
    ptu.move_pan_counts(9000);
    FAIL("the unit's error reply was not an error");
  } catch (const PtuError& e) {
    CHECK(e.command == "PP9000");
    CHECK(e.reply == "Maximum allowable Pan position is 3090");
    CHECK(std::string(e.what()).find("'PP9000'") != std::string::npos);
    CHECK(std::string(e.what()).find(unit.address()) != std::string::npos);
  }
  // A unit that does not answer: a timeout naming the command; the next command still works.
  try {
    ptu.await(std::chrono::milliseconds(150));
    FAIL("no timeout");
  } catch (const PtuTimeout& e) {
    CHECK(std::string(e.what()).find("no reply to 'A' within 150 ms") != std::string::npos);
  }
  CHECK(ptu.query_integer("PP") == 1000);
}

TEST_CASE("ptu client: a query answered without a number is a bad reply, not a value") {
  ScriptedUnit unit([](const PtuCommand& c) -> std::string {
    if (c.mnemonic == "PP" && !c.argument) return "*\r\n";
    return verbose_unit(c);
  });
  ByteLink link(parse_link_address(unit.address(), 9600));
  link.open(std::chrono::milliseconds(1000));
  PtuClient ptu(link, std::chrono::milliseconds(300));
  CHECK_THROWS_AS(ptu.position_counts(), PtuBadReply);
}

TEST_CASE("ptu client: with retries, a lost reply and an error reply are counted and made good") {
  std::atomic<int> pan_queries{0};
  ScriptedUnit unit([&](const PtuCommand& c) -> std::string {
    if (c.mnemonic == "PP" && !c.argument) {
      const int n = ++pan_queries;
      if (n == 1) return "";                             // lost
      if (n == 2) return "! Illegal Command Argument\r\n";  // refused
    }
    return verbose_unit(c);
  });
  ByteLink link(parse_link_address(unit.address(), 9600));
  link.open(std::chrono::milliseconds(1000));
  PtuClient ptu(link, std::chrono::milliseconds(100), /*attempts=*/3);
  CHECK(ptu.query_integer("PP") == 1000);
  CHECK(pan_queries == 3);
  CHECK(ptu.timeouts() == 1);
  CHECK(ptu.error_replies() == 1);
  CHECK(ptu.bad_replies() == 0);
  // Out of attempts: the last failure is thrown.
  PtuClient once(link, std::chrono::milliseconds(100), /*attempts=*/1);
  CHECK_THROWS_AS(once.move_pan_counts(5000), PtuError);
  CHECK(once.error_replies() == 1);
}
