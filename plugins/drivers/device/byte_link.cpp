// ByteLink: TCP (getaddrinfo, non-blocking connect, poll) and serial (termios raw 8N1) byte
// streams with timeouts; every wait polls the device's descriptor together with an eventfd so
// that interrupt() from another thread ends it at once. Backoff: the reconnection delays.
#include "byte_link.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <memory>
#include <optional>
#include <utility>

namespace saccade::device {

namespace {

constexpr const char* kAcceptedForms =
    "accepted: tcp://HOST:PORT, serial:/dev/ttyUSB0?baud=38400, or a bare /dev/... path";

std::optional<int> parse_int(std::string_view text) {
  int value = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

[[noreturn]] void refuse_address(const std::string& text, const std::string& why) {
  throw std::invalid_argument("device address '" + text + "': " + why + " (" + kAcceptedForms +
                              ")");
}

struct BaudEntry {
  int baud;
  speed_t speed;
};
constexpr BaudEntry kBauds[] = {
    {9600, B9600},   {19200, B19200},   {38400, B38400}, {57600, B57600},
    {115200, B115200}, {230400, B230400},
#ifdef B500000
    {500000, B500000},
#endif
};

std::string supported_bauds() {
  std::string list;
  for (const BaudEntry& entry : kBauds) list += (list.empty() ? "" : ", ") + std::to_string(entry.baud);
  return list;
}

std::string errno_text(int error_number) { return std::strerror(error_number); }

int remaining_ms(std::chrono::steady_clock::time_point deadline) {
  auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      deadline - std::chrono::steady_clock::now());
  return static_cast<int>(std::clamp<std::chrono::milliseconds::rep>(left.count(), 0, 1 << 30));
}

}  // namespace

LinkAddress parse_link_address(const std::string& text, int default_baud) {
  LinkAddress address;
  address.text = text;
  if (text.rfind("tcp://", 0) == 0) {
    std::string rest = text.substr(6);
    size_t colon = rest.rfind(':');
    if (colon == std::string::npos || colon == 0)
      refuse_address(text, "a tcp address needs a host and a port");
    std::string host = rest.substr(0, colon);
    // "[::1]:2112": the brackets only separate an IPv6 address from the port.
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']')
      host = host.substr(1, host.size() - 2);
    auto port = parse_int(std::string_view(rest).substr(colon + 1));
    if (!port || *port < 1 || *port > 65535)
      refuse_address(text, "the port must be a number from 1 to 65535");
    address.kind = LinkAddress::Kind::tcp;
    address.host = host;
    address.port = *port;
    return address;
  }
  std::string path_and_query;
  if (text.rfind("serial:", 0) == 0)
    path_and_query = text.substr(7);
  else if (text.rfind("/dev/", 0) == 0)
    path_and_query = text;
  else
    refuse_address(text, "unknown form");
  size_t question = path_and_query.find('?');
  address.kind = LinkAddress::Kind::serial;
  address.path = path_and_query.substr(0, question);
  address.baud = default_baud;
  if (address.path.empty() || address.path.front() != '/')
    refuse_address(text, "a serial address needs an absolute device path");
  if (question != std::string::npos) {
    std::string query = path_and_query.substr(question + 1);
    if (query.rfind("baud=", 0) != 0) refuse_address(text, "the only serial option is baud=N");
    auto baud = parse_int(std::string_view(query).substr(5));
    if (!baud || *baud <= 0) refuse_address(text, "baud must be a positive number");
    address.baud = *baud;
  }
  try {
    baud_to_speed(address.baud);  // an unsupported baud is refused here, before any open
  } catch (const std::invalid_argument& e) {
    refuse_address(text, e.what());
  }
  return address;
}

unsigned baud_to_speed(int baud) {
  for (const BaudEntry& entry : kBauds)
    if (entry.baud == baud) return static_cast<unsigned>(entry.speed);
  throw std::invalid_argument("serial baud rate " + std::to_string(baud) +
                              " is not supported (supported: " + supported_bauds() + ")");
}

ByteLink::ByteLink(LinkAddress address) : address_(std::move(address)) {
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0)
    throw LinkError(address_.text + ": eventfd: " + errno_text(errno) +
                    " (too many open files? check ulimit -n)");
}

ByteLink::~ByteLink() {
  close();
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

bool ByteLink::is_open() const { return fd_ >= 0; }

void ByteLink::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void ByteLink::interrupt() {
  uint64_t one = 1;
  // The eventfd counter only saturates after 2^64 - 2 calls; a failed write leaves it readable.
  [[maybe_unused]] ssize_t written = ::write(wake_fd_, &one, sizeof one);
}

void ByteLink::clear_interrupt() {
  uint64_t count = 0;
  [[maybe_unused]] ssize_t got = ::read(wake_fd_, &count, sizeof count);
}

bool ByteLink::interrupted() const {
  pollfd wake{wake_fd_, POLLIN, 0};
  return ::poll(&wake, 1, 0) > 0 && (wake.revents & POLLIN);
}

void ByteLink::fail(const std::string& what, int error_number) {
  close();
  std::string hint = address_.kind == LinkAddress::Kind::tcp
                         ? "is the device powered and the port right?"
                         : "is the device plugged in and the path right? permissions: add the "
                           "user to group dialout, or a udev rule";
  throw LinkError(address_.text + ": " + what + ": " + errno_text(error_number) + " (" + hint +
                  ")");
}

bool ByteLink::wait_ready(short events, std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    pollfd fds[2] = {{fd_, events, 0}, {wake_fd_, POLLIN, 0}};
    int ready = ::poll(fds, 2, remaining_ms(deadline));
    if (ready < 0) {
      if (errno == EINTR) continue;
      fail("poll", errno);
    }
    if (fds[1].revents & POLLIN)
      throw LinkInterrupted(address_.text + ": interrupted (the node is stopping)");
    if (ready == 0) return false;
    // POLLHUP/POLLERR: the following read/write/getsockopt reports what happened.
    return true;
  }
}

void ByteLink::open(std::chrono::milliseconds timeout) {
  close();
  if (interrupted()) throw LinkInterrupted(address_.text + ": interrupted (the node is stopping)");
  if (address_.kind == LinkAddress::Kind::tcp)
    open_tcp(timeout);
  else
    open_serial();
}

void ByteLink::open_tcp(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* results = nullptr;
  const std::string port = std::to_string(address_.port);
  if (int rc = ::getaddrinfo(address_.host.c_str(), port.c_str(), &hints, &results); rc != 0)
    throw LinkError(address_.text + ": cannot resolve host '" + address_.host +
                    "': " + ::gai_strerror(rc) + " (is the host name or IP address right?)");
  std::unique_ptr<addrinfo, decltype(&::freeaddrinfo)> guard(results, ::freeaddrinfo);

  int last_error = ECONNREFUSED;
  bool timed_out = false;
  for (addrinfo* candidate = results; candidate; candidate = candidate->ai_next) {
    fd_ = ::socket(candidate->ai_family, candidate->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC,
                   candidate->ai_protocol);
    if (fd_ < 0) {
      last_error = errno;
      continue;
    }
    if (::connect(fd_, candidate->ai_addr, candidate->ai_addrlen) != 0) {
      if (errno != EINPROGRESS) {
        last_error = errno;
        close();
        continue;
      }
      if (!wait_ready(POLLOUT, deadline)) {
        timed_out = true;
        close();
        continue;
      }
      int error = 0;
      socklen_t length = sizeof error;
      if (::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &error, &length) != 0) error = errno;
      if (error != 0) {
        last_error = error;
        close();
        continue;
      }
    }
    // Telegrams are small and answered one by one: send them at once rather than batched.
    int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    return;
  }
  if (timed_out)
    throw LinkError(address_.text + ": connect: no answer within " +
                    std::to_string(timeout.count()) +
                    " ms (is the device powered, its address right and the network up?)");
  fail("connect", last_error);
}

void ByteLink::open_serial() {
  fd_ = ::open(address_.path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) fail("open", errno);
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) fail("tcgetattr (is it a serial port?)", errno);
  ::cfmakeraw(&tio);  // raw 8N1: no echo, no line editing, no CR/LF translation
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS | CSIZE);
  tio.c_cflag |= CS8 | CLOCAL | CREAD;
  tio.c_cc[VMIN] = 0;
  tio.c_cc[VTIME] = 0;
  const auto speed = static_cast<speed_t>(baud_to_speed(address_.baud));
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0)
    fail("cfsetspeed " + std::to_string(address_.baud), errno);
  if (::tcsetattr(fd_, TCSANOW, &tio) != 0) fail("tcsetattr", errno);
  ::tcflush(fd_, TCIOFLUSH);
}

void ByteLink::set_baud(int baud) {
  if (address_.kind != LinkAddress::Kind::serial) return;
  const auto speed = static_cast<speed_t>(baud_to_speed(baud));
  address_.baud = baud;
  if (fd_ < 0) return;  // applied at the next open
  termios tio{};
  if (::tcgetattr(fd_, &tio) != 0) fail("tcgetattr", errno);
  if (::cfsetispeed(&tio, speed) != 0 || ::cfsetospeed(&tio, speed) != 0)
    fail("cfsetspeed " + std::to_string(baud), errno);
  // TCSADRAIN: a command sent at the old speed goes out before the speed changes.
  if (::tcsetattr(fd_, TCSADRAIN, &tio) != 0) fail("tcsetattr baud " + std::to_string(baud), errno);
}

size_t ByteLink::read_some(uint8_t* data, size_t max, std::chrono::milliseconds timeout) {
  if (fd_ < 0) throw LinkError(address_.text + ": read on a closed link (open it first)");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (!wait_ready(POLLIN, deadline)) return 0;
    ssize_t got = ::read(fd_, data, max);
    if (got > 0) return static_cast<size_t>(got);
    if (got == 0) {
      close();
      throw LinkError(address_.text + ": connection closed by the device (powered off, cable "
                                      "pulled, or another client took it?)");
    }
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) continue;
    fail("read", errno);
  }
}

void ByteLink::write_all(const uint8_t* data, size_t size, std::chrono::milliseconds timeout) {
  if (fd_ < 0) throw LinkError(address_.text + ": write on a closed link (open it first)");
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  size_t sent = 0;
  while (sent < size) {
    ssize_t put = address_.kind == LinkAddress::Kind::tcp
                      ? ::send(fd_, data + sent, size - sent, MSG_NOSIGNAL)  // no SIGPIPE
                      : ::write(fd_, data + sent, size - sent);
    if (put > 0) {
      sent += static_cast<size_t>(put);
      continue;
    }
    if (put < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) fail("write", errno);
    if (!wait_ready(POLLOUT, deadline)) {
      close();
      throw LinkError(address_.text + ": write: " + std::to_string(size - sent) + " of " +
                      std::to_string(size) + " bytes not taken within " +
                      std::to_string(timeout.count()) +
                      " ms (is the device reading? flow control, cable)");
    }
  }
}

void ByteLink::discard_input() {
  if (fd_ < 0) return;
  if (address_.kind == LinkAddress::Kind::serial) {
    ::tcflush(fd_, TCIFLUSH);
    return;
  }
  uint8_t scratch[4096];
  while (::recv(fd_, scratch, sizeof scratch, MSG_DONTWAIT) > 0) {
  }
}

Backoff::Backoff(std::chrono::milliseconds initial, std::chrono::milliseconds max)
    : initial_(initial), max_(std::max(max, initial)), current_(initial) {}

std::chrono::milliseconds Backoff::next() {
  std::chrono::milliseconds delay = current_;
  current_ = std::min(current_ * 2, max_);
  return delay;
}

void Backoff::reset() { current_ = initial_; }

}  // namespace saccade::device
