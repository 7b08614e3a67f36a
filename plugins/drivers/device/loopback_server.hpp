// The serving side of the protocol emulators: listens on a loopback TCP port or a
// pseudo-terminal, runs a protocol session per client (one client at a time) and injects the
// generic faults of a misbehaving device on the reply path — garbage before a reply, a reply
// cut short, a late reply, a dropped connection with a spell of refused connections — drawn
// from a seeded generator so that a test run is reproducible. Protocol-specific faults (a bad
// CRC, an error reply) are rolled by the protocol code through the same Faults object.
#pragma once

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace saccade::device {

enum class Fault { garbage, truncate, late, disconnect, corrupt_crc, error_reply, wrong_layout };
inline constexpr size_t kFaultKinds = 7;
// "garbage", "truncate", "late", "disconnect", "corrupt_crc", "error_reply", "wrong_layout".
const char* fault_name(Fault fault);

struct FaultSettings {
  double garbage = 0;        // probability per reply of 1-8 random bytes sent before it
  double truncate = 0;       // probability per reply of sending only a prefix of it
  double late = 0;           // probability per reply of a delay of late_ms before it
  int late_ms = 200;
  int disconnect_after = 0;  // replies per connection before it is dropped; 0: never
  int down_ms = 1000;        // after a drop, connections are refused (tcp) or input ignored (pty)
  double corrupt_crc = 0;    // protocol-specific, rolled by the protocol code
  double error_reply = 0;    // protocol-specific, rolled by the protocol code
  double wrong_layout = 0;   // protocol-specific: a well-formed reply that does not fit the request
  uint64_t seed = 1;
};

// The fault dice and the tally of what was injected. Thread-safe: an emulator serving two ports
// may share one.
class Faults {
 public:
  explicit Faults(FaultSettings settings = {});
  // True, and counted, with the fault's probability (disconnect is not random: count() it).
  bool roll(Fault fault);
  void count(Fault fault);
  uint64_t injected(Fault fault) const;
  // Uniform in [0, bound) and random bytes, from the same seeded generator.
  uint64_t random_below(uint64_t bound);
  std::vector<uint8_t> random_bytes(size_t count);
  const FaultSettings& settings() const { return settings_; }
  void count_reply();  // every reply sent through Connection::reply
  uint64_t replies() const;
  // "faults injected: garbage 2, truncate 0, late 1, disconnect 1, corrupt_crc 0, error_reply 0,
  // wrong_layout 0"
  std::string summary() const;

 private:
  FaultSettings settings_;
  mutable std::mutex mutex_;
  std::mt19937_64 generator_;
  std::array<uint64_t, kFaultKinds> counts_{};
  uint64_t replies_ = 0;
};

// Thrown by Connection when the client went away, the server is stopping, or the connection is
// dropped on purpose (disconnect_after): the session should let it propagate.
struct ClientGone : std::runtime_error {
  using runtime_error::runtime_error;
};

// One client's connection, handed to the session callback.
class Connection {
 public:
  // What is available, waiting at most `timeout`; 0 on timeout. Throws ClientGone.
  size_t read_some(uint8_t* data, size_t max, std::chrono::milliseconds timeout);
  // Sends a reply through the generic faults (late, garbage, truncate, then disconnect_after).
  // Throws ClientGone.
  void reply(const uint8_t* data, size_t size);
  void reply(const std::vector<uint8_t>& bytes) { reply(bytes.data(), bytes.size()); }
  void reply(std::string_view text) {
    reply(reinterpret_cast<const uint8_t*>(text.data()), text.size());
  }
  // Sends as is, without faults and not counted as a reply (e.g. a video stream). Throws
  // ClientGone, also when the client takes nothing for 2 s.
  void send(const uint8_t* data, size_t size);
  void send(std::string_view text) {
    send(reinterpret_cast<const uint8_t*>(text.data()), text.size());
  }
  // Waits, waking early (ClientGone) when the server stops.
  void sleep_for(std::chrono::milliseconds duration);
  Faults& faults() { return faults_; }
  uint64_t replies() const { return replies_; }
  bool is_pty() const { return is_pty_; }

 private:
  friend class LoopbackServer;
  Connection(int fd, int stop_fd, bool is_pty, Faults& faults)
      : fd_(fd), stop_fd_(stop_fd), is_pty_(is_pty), faults_(faults) {}
  int fd_;
  int stop_fd_;
  bool is_pty_;
  Faults& faults_;
  uint64_t replies_ = 0;
  bool dropped_ = false;  // set when disconnect_after ended the connection
};

class LoopbackServer {
 public:
  using Session = std::function<void(Connection&)>;
  // `listen`: "tcp://HOST:PORT" (HOST an IPv4 address or localhost, PORT 0: the system picks
  // one) or "pty" (a pseudo-terminal pair; clients open its slave side as a serial port).
  // Binds or opens now; throws std::runtime_error naming the address and the errno text.
  LoopbackServer(const std::string& listen, Faults& faults);
  ~LoopbackServer();
  LoopbackServer(const LoopbackServer&) = delete;
  LoopbackServer& operator=(const LoopbackServer&) = delete;

  // Where clients connect: "tcp://127.0.0.1:40123" or "serial:/dev/pts/5".
  const std::string& address() const { return address_; }
  // Serves until stop(): one client at a time, a fresh session per client (per spell, on a pty);
  // a session ending with an exception other than ClientGone is reported on stderr and the
  // client dropped.
  void run(const Session& session);
  void stop();  // [any-thread]
  uint64_t connections() const { return connections_; }

 private:
  void open(const std::string& listen);  // the pty or the first listener
  void open_listener();
  void serve_pty(const Session& session);
  void serve_tcp(const Session& session);
  // Waits `duration` unless stopping; false when stopping.
  bool pause(std::chrono::milliseconds duration);
  bool stopping() const;

  Faults& faults_;
  std::string host_;
  int port_ = 0;
  bool is_pty_ = false;
  int listen_fd_ = -1;
  int pty_master_ = -1;
  int pty_slave_ = -1;  // held open so that the pty survives clients closing it
  int stop_fd_ = -1;
  std::string address_;
  std::atomic<uint64_t> connections_{0};
};

}  // namespace saccade::device
