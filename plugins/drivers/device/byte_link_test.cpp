// Tests of ByteLink against endpoints made in the test: a listening loopback socket (read,
// write, timeouts, end of stream, refused connection, interrupt from another thread, a write
// nobody takes) and a pseudo-terminal pair standing in for a serial port (raw 8N1 at the asked
// baud, read back from the terminal's own settings); the address syntax; the Backoff sequence.
#include "byte_link.hpp"

#include <doctest/doctest.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

using namespace saccade::device;
using namespace std::chrono_literals;

namespace {

// A listening socket on 127.0.0.1 with a port the system picked.
struct Listener {
  int fd = -1;
  int port = 0;
  Listener() {
    fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    sockaddr_in where{};
    where.sin_family = AF_INET;
    where.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&where), sizeof where) == 0);
    REQUIRE(::listen(fd, 4) == 0);
    socklen_t length = sizeof where;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&where), &length);
    port = ntohs(where.sin_port);
  }
  ~Listener() {
    if (fd >= 0) ::close(fd);
  }
  std::string address() const { return "tcp://127.0.0.1:" + std::to_string(port); }
  int accept_one() const { return ::accept4(fd, nullptr, nullptr, SOCK_CLOEXEC); }
};

std::string read_exactly(ByteLink& link, size_t count) {
  std::string text;
  uint8_t buffer[256];
  while (text.size() < count) {
    size_t got = link.read_some(buffer, std::min(sizeof buffer, count - text.size()), 1000ms);
    if (got == 0) break;
    text.append(reinterpret_cast<char*>(buffer), got);
  }
  return text;
}

void write_text(ByteLink& link, const std::string& text) {
  link.write_all(reinterpret_cast<const uint8_t*>(text.data()), text.size(), 1000ms);
}

std::string read_fd(int fd, size_t count) {
  std::string text;
  char buffer[256];
  while (text.size() < count) {
    pollfd ready{fd, POLLIN, 0};
    if (::poll(&ready, 1, 1000) <= 0) break;
    ssize_t got = ::read(fd, buffer, std::min(sizeof buffer, count - text.size()));
    if (got <= 0) break;
    text.append(buffer, static_cast<size_t>(got));
  }
  return text;
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

}  // namespace

TEST_CASE("byte_link: parse_link_address accepts tcp, serial and bare device paths") {
  LinkAddress tcp = parse_link_address("tcp://192.168.0.10:2112", 9600);
  CHECK(tcp.kind == LinkAddress::Kind::tcp);
  CHECK(tcp.host == "192.168.0.10");
  CHECK(tcp.port == 2112);
  CHECK(tcp.text == "tcp://192.168.0.10:2112");

  LinkAddress v6 = parse_link_address("tcp://[::1]:4001", 9600);
  CHECK(v6.host == "::1");
  CHECK(v6.port == 4001);

  LinkAddress serial = parse_link_address("serial:/dev/ttyUSB0?baud=38400", 9600);
  CHECK(serial.kind == LinkAddress::Kind::serial);
  CHECK(serial.path == "/dev/ttyUSB0");
  CHECK(serial.baud == 38400);

  LinkAddress bare = parse_link_address("/dev/ttyS1", 9600);
  CHECK(bare.kind == LinkAddress::Kind::serial);
  CHECK(bare.path == "/dev/ttyS1");
  CHECK(bare.baud == 9600);  // the caller's default

  CHECK(parse_link_address("serial:/dev/ttyUSB0", 500000).baud == 500000);  // SICK's fast rate
}

TEST_CASE("byte_link: parse_link_address refuses other forms, naming the text and the forms") {
  for (const char* text : {"ftp://host:21", "tcp://host", "tcp://:2112", "tcp://host:0",
                           "tcp://host:65536", "tcp://host:21x", "serial:ttyUSB0",
                           "serial:/dev/ttyUSB0?parity=even", "serial:/dev/ttyUSB0?baud=fast",
                           "ttyUSB0", ""}) {
    CAPTURE(text);
    try {
      parse_link_address(text, 9600);
      FAIL("accepted");
    } catch (const std::invalid_argument& e) {
      std::string message = e.what();
      CHECK(message.find("'" + std::string(text) + "'") != std::string::npos);
      CHECK(message.find("tcp://HOST:PORT") != std::string::npos);
    }
  }
  // 12345 baud has no termios constant: refused before any open, naming the rate.
  try {
    parse_link_address("serial:/dev/ttyUSB0?baud=12345", 9600);
    FAIL("accepted");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("12345") != std::string::npos);
    CHECK(std::string(e.what()).find("38400") != std::string::npos);
  }
}

TEST_CASE("byte_link: Backoff doubles from 100 ms to a 5 s cap and starts over after reset") {
  Backoff backoff;
  std::vector<long> delays;
  for (int i = 0; i < 9; ++i) delays.push_back(static_cast<long>(backoff.next().count()));
  CHECK(delays == std::vector<long>{100, 200, 400, 800, 1600, 3200, 5000, 5000, 5000});
  backoff.reset();
  CHECK(backoff.next() == 100ms);
  CHECK(backoff.next() == 200ms);

  Backoff custom(50ms, 120ms);
  CHECK(custom.next() == 50ms);
  CHECK(custom.next() == 100ms);
  CHECK(custom.next() == 120ms);
  CHECK(custom.next() == 120ms);
}

TEST_CASE("byte_link: tcp read, write, timeout and end of stream") {
  Listener listener;
  ByteLink link(parse_link_address(listener.address(), 0));
  CHECK_FALSE(link.is_open());
  link.open(1000ms);
  CHECK(link.is_open());
  int peer = listener.accept_one();
  REQUIRE(peer >= 0);

  const std::string telegram("\x02\x00\x02\x00\x20\x24", 6);  // NULs: sent as they are
  write_text(link, telegram);
  CHECK(read_fd(peer, 6) == telegram);

  const std::string reply = "reply bytes";
  REQUIRE(::write(peer, reply.data(), reply.size()) == static_cast<ssize_t>(reply.size()));
  CHECK(read_exactly(link, reply.size()) == reply);

  // Nothing sent: 0 after about the timeout.
  uint8_t buffer[16];
  auto start = std::chrono::steady_clock::now();
  CHECK(link.read_some(buffer, sizeof buffer, 150ms) == 0);
  double waited = ms_since(start);
  CHECK(waited >= 140);
  CHECK(waited < 5000);

  // The peer closes: end of stream is an error naming the address, and the link is closed.
  ::close(peer);
  try {
    link.read_some(buffer, sizeof buffer, 1000ms);
    FAIL("no error at end of stream");
  } catch (const LinkError& e) {
    CHECK(std::string(e.what()).find(listener.address()) != std::string::npos);
    CHECK(std::string(e.what()).find("closed") != std::string::npos);
  }
  CHECK_FALSE(link.is_open());
  CHECK_THROWS_AS(link.read_some(buffer, sizeof buffer, 10ms), LinkError);
}

TEST_CASE("byte_link: a refused connection says where and what to check") {
  int port = 0;
  {
    Listener gone;  // a port that was free a moment ago and has no listener now
    port = gone.port;
  }
  const std::string address = "tcp://127.0.0.1:" + std::to_string(port);
  ByteLink link(parse_link_address(address, 0));
  try {
    link.open(1000ms);
    FAIL("connected");
  } catch (const LinkError& e) {
    std::string message = e.what();
    CHECK(message.find(address) != std::string::npos);
    CHECK(message.find("Connection refused") != std::string::npos);
    CHECK(message.find("is the device powered and the port right?") != std::string::npos);
    CHECK(message.find('\n') == std::string::npos);
  }
  CHECK_FALSE(link.is_open());
}

TEST_CASE("byte_link: interrupt from another thread ends a blocked read at once") {
  Listener listener;
  ByteLink link(parse_link_address(listener.address(), 0));
  link.open(1000ms);
  int peer = listener.accept_one();
  REQUIRE(peer >= 0);

  std::chrono::steady_clock::time_point interrupted_at;
  std::thread stopper([&] {
    std::this_thread::sleep_for(100ms);
    interrupted_at = std::chrono::steady_clock::now();
    link.interrupt();
  });
  uint8_t buffer[16];
  auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_AS(link.read_some(buffer, sizeof buffer, 10s), LinkInterrupted);
  auto woke = std::chrono::steady_clock::now();
  stopper.join();
  double latency = std::chrono::duration<double, std::milli>(woke - interrupted_at).count();
  MESSAGE("read woke " << latency << " ms after interrupt()");
  CHECK(latency < 250);  // a poll wake-up (well under 1 ms unloaded), not the 10 s timeout
  CHECK(ms_since(start) < 5000);
  CHECK(link.interrupted());

  // Sticky until cleared: later waits throw at once, also open().
  CHECK_THROWS_AS(link.read_some(buffer, sizeof buffer, 10s), LinkInterrupted);
  link.clear_interrupt();
  CHECK_FALSE(link.interrupted());
  CHECK(link.read_some(buffer, sizeof buffer, 20ms) == 0);
  link.interrupt();
  CHECK_THROWS_AS(link.open(1000ms), LinkInterrupted);
  ::close(peer);
}

TEST_CASE("byte_link: a write the peer never takes fails after its timeout") {
  Listener listener;
  ByteLink link(parse_link_address(listener.address(), 0));
  link.open(1000ms);
  int peer = listener.accept_one();
  REQUIRE(peer >= 0);
  // More than loopback's socket buffers hold, with nobody reading.
  std::vector<uint8_t> flood(32u << 20, 0x55);
  auto start = std::chrono::steady_clock::now();
  try {
    link.write_all(flood.data(), flood.size(), 200ms);
    FAIL("a 32 MiB write nobody reads went through");
  } catch (const LinkError& e) {
    CHECK(std::string(e.what()).find("not taken within 200 ms") != std::string::npos);
  }
  CHECK(ms_since(start) >= 190);
  CHECK_FALSE(link.is_open());
  ::close(peer);
}

TEST_CASE("byte_link: a pseudo-terminal as a serial port, raw 8N1 at 38400 baud") {
  int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  REQUIRE(master >= 0);
  REQUIRE(::grantpt(master) == 0);
  REQUIRE(::unlockpt(master) == 0);
  const std::string slave = ::ptsname(master);

  ByteLink link(parse_link_address("serial:" + slave + "?baud=38400", 9600));
  link.open(1000ms);
  REQUIRE(link.is_open());

  // The terminal's own settings, read through a second descriptor of the same slave.
  int probe = ::open(slave.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
  REQUIRE(probe >= 0);
  termios tio{};
  REQUIRE(::tcgetattr(probe, &tio) == 0);
  CHECK(::cfgetospeed(&tio) == B38400);
  CHECK(::cfgetispeed(&tio) == B38400);
  CHECK((tio.c_cflag & CSIZE) == CS8);
  CHECK((tio.c_cflag & PARENB) == 0);
  CHECK((tio.c_cflag & CSTOPB) == 0);
  CHECK((tio.c_lflag & (ICANON | ECHO | ISIG)) == 0);

  // Raw: CR, LF, ^C and ^D arrive as bytes, in both directions, with no echo.
  const std::string from_device = "PP\r\n\x03\x04*";
  REQUIRE(::write(master, from_device.data(), from_device.size()) ==
          static_cast<ssize_t>(from_device.size()));
  CHECK(read_exactly(link, from_device.size()) == from_device);
  write_text(link, "TP-100 \n");
  CHECK(read_fd(master, 8) == "TP-100 \n");
  uint8_t buffer[16];
  CHECK(link.read_some(buffer, sizeof buffer, 50ms) == 0);  // nothing echoed back

  link.set_baud(115200);
  REQUIRE(::tcgetattr(probe, &tio) == 0);
  CHECK(::cfgetospeed(&tio) == B115200);
  CHECK(link.address().baud == 115200);
  CHECK_THROWS_AS(link.set_baud(1234), std::invalid_argument);

  ::close(probe);
  link.close();
  ::close(master);
}

TEST_CASE("byte_link: a serial port that cannot be opened names the path and the permissions") {
  ByteLink link(parse_link_address("serial:/dev/ttyUSB_absent_42?baud=9600", 9600));
  try {
    link.open(100ms);
    FAIL("opened");
  } catch (const LinkError& e) {
    std::string message = e.what();
    CHECK(message.find("/dev/ttyUSB_absent_42") != std::string::npos);
    CHECK(message.find("No such file or directory") != std::string::npos);
    CHECK(message.find("dialout") != std::string::npos);
  }
  // A file that is not a terminal is refused when configuring it.
  ByteLink not_a_tty(parse_link_address("/dev/null", 9600));
  CHECK_THROWS_AS(not_a_tty.open(100ms), LinkError);
}
