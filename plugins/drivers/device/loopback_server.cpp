// LoopbackServer: a TCP listener or a pseudo-terminal, polled together with an eventfd that
// stop() makes readable, so that a blocked accept, read, write or delay ends at once; and the
// generic faults applied on the reply path.
#include "loopback_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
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
#include <cstdio>
#include <cstring>
#include <iostream>
#include <thread>

namespace saccade::device {

namespace {

constexpr std::chrono::milliseconds kSendTimeout{2000};

std::string errno_text(int error_number) { return std::strerror(error_number); }

// Polls `fd` (none when -1) for `events` and `stop_fd` for a stop; -1 when stopping, 0 on
// timeout, 1 when `fd` is ready.
int poll_with_stop(int fd, short events, int stop_fd, int timeout_ms) {
  for (;;) {
    pollfd fds[2] = {{stop_fd, POLLIN, 0}, {fd, events, 0}};
    int ready = ::poll(fds, fd >= 0 ? 2 : 1, timeout_ms);
    if (ready < 0) {
      if (errno == EINTR) continue;
      return -1;
    }
    if (fds[0].revents & POLLIN) return -1;
    return ready == 0 ? 0 : 1;
  }
}

}  // namespace

const char* fault_name(Fault fault) {
  switch (fault) {
    case Fault::garbage: return "garbage";
    case Fault::truncate: return "truncate";
    case Fault::late: return "late";
    case Fault::disconnect: return "disconnect";
    case Fault::corrupt_crc: return "corrupt_crc";
    case Fault::error_reply: return "error_reply";
    case Fault::wrong_layout: return "wrong_layout";
  }
  return "unknown";
}

Faults::Faults(FaultSettings settings) : settings_(settings), generator_(settings.seed) {}

bool Faults::roll(Fault fault) {
  double probability = 0;
  switch (fault) {
    case Fault::garbage: probability = settings_.garbage; break;
    case Fault::truncate: probability = settings_.truncate; break;
    case Fault::late: probability = settings_.late; break;
    case Fault::corrupt_crc: probability = settings_.corrupt_crc; break;
    case Fault::error_reply: probability = settings_.error_reply; break;
    case Fault::wrong_layout: probability = settings_.wrong_layout; break;
    case Fault::disconnect: return false;
  }
  if (probability <= 0) return false;  // no draw: a fault that is off leaves the others' dice alone
  std::lock_guard lock(mutex_);
  bool hit = std::uniform_real_distribution<double>(0.0, 1.0)(generator_) < probability;
  if (hit) ++counts_[static_cast<size_t>(fault)];
  return hit;
}

void Faults::count(Fault fault) {
  std::lock_guard lock(mutex_);
  ++counts_[static_cast<size_t>(fault)];
}

uint64_t Faults::injected(Fault fault) const {
  std::lock_guard lock(mutex_);
  return counts_[static_cast<size_t>(fault)];
}

void Faults::count_reply() {
  std::lock_guard lock(mutex_);
  ++replies_;
}

uint64_t Faults::replies() const {
  std::lock_guard lock(mutex_);
  return replies_;
}

uint64_t Faults::random_below(uint64_t bound) {
  if (bound == 0) return 0;
  std::lock_guard lock(mutex_);
  return std::uniform_int_distribution<uint64_t>(0, bound - 1)(generator_);
}

std::vector<uint8_t> Faults::random_bytes(size_t count) {
  std::lock_guard lock(mutex_);
  std::vector<uint8_t> bytes(count);
  std::uniform_int_distribution<int> byte(0, 255);
  for (uint8_t& b : bytes) b = static_cast<uint8_t>(byte(generator_));
  return bytes;
}

std::string Faults::summary() const {
  std::lock_guard lock(mutex_);
  std::string text = "faults injected:";
  for (size_t i = 0; i < kFaultKinds; ++i)
    text += std::string(i ? ", " : " ") + fault_name(static_cast<Fault>(i)) + " " +
            std::to_string(counts_[i]);
  return text;
}

size_t Connection::read_some(uint8_t* data, size_t max, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    int ready = poll_with_stop(fd_, POLLIN, stop_fd_, static_cast<int>(std::max<int64_t>(0, left.count())));
    if (ready < 0) throw ClientGone("the emulator is stopping");
    if (ready == 0) return 0;
    ssize_t got = ::read(fd_, data, max);
    if (got > 0) return static_cast<size_t>(got);
    if (got < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
    // A pty master reads EIO once no process holds the slave; the server holds one, so this
    // is a real end.
    throw ClientGone(got == 0 ? "the client closed the connection"
                              : "read: " + errno_text(errno));
  }
}

void Connection::send(const uint8_t* data, size_t size) {
  size_t sent = 0;
  while (sent < size) {
    ssize_t put = is_pty_ ? ::write(fd_, data + sent, size - sent)
                          : ::send(fd_, data + sent, size - sent, MSG_NOSIGNAL);
    if (put > 0) {
      sent += static_cast<size_t>(put);
      continue;
    }
    if (put < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)
      throw ClientGone("write: " + errno_text(errno));
    int ready = poll_with_stop(fd_, POLLOUT, stop_fd_, static_cast<int>(kSendTimeout.count()));
    if (ready < 0) throw ClientGone("the emulator is stopping");
    if (ready == 0) throw ClientGone("the client took nothing for 2 s");
  }
}

void Connection::sleep_for(std::chrono::milliseconds duration) {
  if (poll_with_stop(-1, 0, stop_fd_, static_cast<int>(duration.count())) < 0)
    throw ClientGone("the emulator is stopping");
}

void Connection::reply(const uint8_t* data, size_t size) {
  if (faults_.roll(Fault::late)) sleep_for(std::chrono::milliseconds(faults_.settings().late_ms));
  if (faults_.roll(Fault::garbage)) {
    std::vector<uint8_t> garbage = faults_.random_bytes(1 + faults_.random_below(8));
    send(garbage.data(), garbage.size());
  }
  size_t length = size;
  // A prefix of at least one byte and at least one byte short; a 1-byte reply cannot be cut.
  if (size >= 2 && faults_.roll(Fault::truncate)) length = 1 + faults_.random_below(size - 1);
  // Counted before sending, so that a client that has the reply also sees it counted.
  ++replies_;
  faults_.count_reply();
  const int limit = faults_.settings().disconnect_after;
  const bool drop = limit > 0 && replies_ >= static_cast<uint64_t>(limit);
  if (drop) faults_.count(Fault::disconnect);
  send(data, length);
  if (drop) {
    dropped_ = true;
    throw ClientGone("dropped after " + std::to_string(replies_) + " replies (--disconnect-after)");
  }
}

LoopbackServer::LoopbackServer(const std::string& listen, Faults& faults) : faults_(faults) {
  stop_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (stop_fd_ < 0) throw std::runtime_error("emulator: eventfd: " + errno_text(errno));
  try {
    open(listen);
  } catch (...) {
    for (int fd : {listen_fd_, pty_master_, pty_slave_, stop_fd_})
      if (fd >= 0) ::close(fd);  // the destructor does not run for a failed constructor
    throw;
  }
}

void LoopbackServer::open(const std::string& listen) {
  if (listen == "pty") {
    is_pty_ = true;
    pty_master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (pty_master_ < 0 || ::grantpt(pty_master_) != 0 || ::unlockpt(pty_master_) != 0)
      throw std::runtime_error("emulator: cannot create a pseudo-terminal: " + errno_text(errno) +
                               " (is /dev/pts mounted?)");
    const char* slave_name = ::ptsname(pty_master_);
    if (!slave_name) throw std::runtime_error("emulator: ptsname: " + errno_text(errno));
    std::string slave = slave_name;
    pty_slave_ = ::open(slave.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC);
    if (pty_slave_ < 0)
      throw std::runtime_error("emulator: cannot open " + slave + ": " + errno_text(errno));
    // Raw on both sides: no echo of what the client sends, no CR/LF translation of replies.
    termios tio{};
    for (int fd : {pty_slave_, pty_master_}) {
      if (::tcgetattr(fd, &tio) == 0) {
        ::cfmakeraw(&tio);
        ::tcsetattr(fd, TCSANOW, &tio);
      }
    }
    ::fcntl(pty_master_, F_SETFL, ::fcntl(pty_master_, F_GETFL) | O_NONBLOCK);
    address_ = "serial:" + slave;
    return;
  }
  if (listen.rfind("tcp://", 0) != 0)
    throw std::invalid_argument("emulator: listen address '" + listen +
                                "' is not tcp://HOST:PORT or pty");
  std::string rest = listen.substr(6);
  size_t colon = rest.rfind(':');
  int port = -1;
  if (colon != std::string::npos) {
    std::string_view digits = std::string_view(rest).substr(colon + 1);
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), port);
    if (ec != std::errc() || end != digits.data() + digits.size()) port = -1;
  }
  if (port < 0 || port > 65535)
    throw std::invalid_argument("emulator: listen address '" + listen +
                                "' needs a port from 0 (any free one) to 65535");
  host_ = rest.substr(0, colon);
  if (host_ == "localhost") host_ = "127.0.0.1";
  port_ = port;
  open_listener();
}

LoopbackServer::~LoopbackServer() {
  for (int fd : {listen_fd_, pty_master_, pty_slave_, stop_fd_})
    if (fd >= 0) ::close(fd);
}

void LoopbackServer::open_listener() {
  sockaddr_in where{};
  where.sin_family = AF_INET;
  where.sin_port = htons(static_cast<uint16_t>(port_));
  if (::inet_pton(AF_INET, host_.c_str(), &where.sin_addr) != 1)
    throw std::invalid_argument("emulator: listen host '" + host_ +
                                "' is not an IPv4 address (e.g. 127.0.0.1)");
  const std::string text = "tcp://" + host_ + ":" + std::to_string(port_);
  listen_fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::runtime_error("emulator: socket: " + errno_text(errno));
  int one = 1;
  // Re-listening on the same port right after a drop must not wait for TIME_WAIT to pass.
  ::setsockopt(listen_fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (::bind(listen_fd_, reinterpret_cast<sockaddr*>(&where), sizeof where) != 0 ||
      ::listen(listen_fd_, 4) != 0) {
    int error = errno;
    ::close(listen_fd_);
    listen_fd_ = -1;
    throw std::runtime_error("emulator: cannot listen on " + text + ": " + errno_text(error) +
                             (error == EADDRINUSE ? " (another emulator on it? use port 0)" : ""));
  }
  socklen_t length = sizeof where;
  ::getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&where), &length);
  port_ = ntohs(where.sin_port);  // the port the system picked for port 0, kept across drops
  address_ = "tcp://" + host_ + ":" + std::to_string(port_);
}

bool LoopbackServer::stopping() const {
  pollfd stop{stop_fd_, POLLIN, 0};
  return ::poll(&stop, 1, 0) > 0 && (stop.revents & POLLIN);
}

void LoopbackServer::stop() {
  uint64_t one = 1;
  [[maybe_unused]] ssize_t written = ::write(stop_fd_, &one, sizeof one);
}

bool LoopbackServer::pause(std::chrono::milliseconds duration) {
  return poll_with_stop(-1, 0, stop_fd_, static_cast<int>(duration.count())) == 0;
}

void LoopbackServer::run(const Session& session) {
  if (is_pty_)
    serve_pty(session);
  else
    serve_tcp(session);
}

namespace {

// Runs one session; true when it ended by a drop on purpose (disconnect_after).
bool run_session(const LoopbackServer::Session& session, Connection& connection,
                 const std::string& address, const bool& dropped) {
  try {
    session(connection);
  } catch (const ClientGone&) {
  } catch (const std::exception& e) {
    std::cerr << "saccade-emulate: " << address << ": session ended: " << e.what() << "\n";
  }
  return dropped;
}

}  // namespace

void LoopbackServer::serve_tcp(const Session& session) {
  while (!stopping()) {
    int ready = poll_with_stop(listen_fd_, POLLIN, stop_fd_, -1);
    if (ready < 0) return;
    int client = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (client < 0) continue;  // the client gave up between poll and accept
    int one = 1;
    ::setsockopt(client, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    ++connections_;
    Connection connection(client, stop_fd_, false, faults_);
    bool dropped = run_session(session, connection, address_, connection.dropped_);
    if (!dropped) {
      ::close(client);
      continue;
    }
    // The device is away: nothing listens, so connecting is refused, until down_ms passes. The
    // listener goes first: a client reconnecting at the drop must not land in its backlog.
    ::close(listen_fd_);
    listen_fd_ = -1;
    ::close(client);
    if (!pause(std::chrono::milliseconds(faults_.settings().down_ms))) return;
    while (listen_fd_ < 0) {
      try {
        open_listener();
      } catch (const std::exception&) {
        if (!pause(std::chrono::milliseconds(50))) return;  // port briefly taken: retry
      }
    }
  }
}

void LoopbackServer::serve_pty(const Session& session) {
  while (!stopping()) {
    ++connections_;
    Connection connection(pty_master_, stop_fd_, true, faults_);
    bool dropped = run_session(session, connection, address_, connection.dropped_);
    if (!dropped) {
      // A session that ended on its own (or the client's error): start afresh, not in a spin.
      if (!pause(std::chrono::milliseconds(10))) return;
      continue;
    }
    // A pty cannot refuse: the device is silent and deaf for down_ms, then starts afresh.
    const auto until =
        std::chrono::steady_clock::now() + std::chrono::milliseconds(faults_.settings().down_ms);
    uint8_t scratch[4096];
    while (std::chrono::steady_clock::now() < until) {
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          until - std::chrono::steady_clock::now());
      int ready = poll_with_stop(pty_master_, POLLIN, stop_fd_, static_cast<int>(left.count()) + 1);
      if (ready < 0) return;
      if (ready > 0 && ::read(pty_master_, scratch, sizeof scratch) <= 0) pause(std::chrono::milliseconds(10));
    }
  }
}

}  // namespace saccade::device
