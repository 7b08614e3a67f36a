// A byte stream to a device: a TCP connection (serial-to-Ethernet adapters, the protocol
// emulators) or a serial port (termios, raw 8N1), read and written with timeouts and
// interruptible from another thread so that a node's stop never waits on a silent device.
// Also the bounded exponential backoff the device backends use between reconnection attempts.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace saccade::device {

// Where a device is: "tcp://HOST:PORT" or "serial:/dev/ttyUSB0?baud=38400" (also a bare
// "/dev/..." path, with the caller's default baud).
struct LinkAddress {
  enum class Kind { tcp, serial } kind = Kind::tcp;
  std::string host;  // tcp
  int port = 0;      // tcp
  std::string path;  // serial
  int baud = 0;      // serial
  std::string text;  // as written, for messages
};

// Throws std::invalid_argument naming the text and the accepted forms.
LinkAddress parse_link_address(const std::string& text, int default_baud);

// The termios speed constant for a baud rate; throws std::invalid_argument naming the baud and
// the supported ones when the platform has none for it.
unsigned baud_to_speed(int baud);

// Open/read/write failure or end of stream; the message names the address and what to check.
struct LinkError : std::runtime_error {
  using runtime_error::runtime_error;
};
// interrupt() was called while (or before) waiting.
struct LinkInterrupted : std::runtime_error {
  using runtime_error::runtime_error;
};

// One connection to a device. Not thread-safe, except interrupt() and clear_interrupt(), which
// may be called from any thread.
class ByteLink {
 public:
  explicit ByteLink(LinkAddress address);
  ~ByteLink();
  ByteLink(const ByteLink&) = delete;
  ByteLink& operator=(const ByteLink&) = delete;

  // Connects (tcp) or opens and configures the port (serial). Throws LinkError, e.g.
  // "tcp://127.0.0.1:2112: connect: Connection refused (is the device powered and the port right?)",
  // or LinkInterrupted.
  void open(std::chrono::milliseconds timeout);
  bool is_open() const;
  void close();

  // Reads what is available, waiting at most `timeout`; returns 0 on timeout. Throws LinkError
  // on end of stream or error (the link is then closed), LinkInterrupted after interrupt().
  size_t read_some(uint8_t* data, size_t max, std::chrono::milliseconds timeout);
  // Writes everything or throws: LinkError (also when `timeout` passes first; the link is then
  // closed), LinkInterrupted.
  void write_all(const uint8_t* data, size_t size, std::chrono::milliseconds timeout);
  // Discards bytes received but not yet read (serial: tcflush; tcp: drains the socket).
  void discard_input();

  void set_baud(int baud);  // serial only (throws LinkError/invalid_argument); no-op on tcp

  void interrupt();        // [any-thread] wakes a blocked open/read/write, which then throws
  void clear_interrupt();  // [any-thread] later calls wait normally again
  bool interrupted() const;

  const LinkAddress& address() const { return address_; }

 private:
  // Waits until fd_ is ready for `events` (POLLIN/POLLOUT) or the deadline passes; false on
  // timeout. Throws LinkInterrupted.
  bool wait_ready(short events, std::chrono::steady_clock::time_point deadline);
  void open_tcp(std::chrono::milliseconds timeout);
  void open_serial();
  [[noreturn]] void fail(const std::string& what, int error_number);

  LinkAddress address_;
  int fd_ = -1;
  int wake_fd_ = -1;  // eventfd: interrupt() makes it readable
};

// Bounded exponential backoff for reconnection: initial, doubling, capped at max.
class Backoff {
 public:
  explicit Backoff(std::chrono::milliseconds initial = std::chrono::milliseconds(100),
                   std::chrono::milliseconds max = std::chrono::milliseconds(5000));
  std::chrono::milliseconds next();  // the delay before the next attempt
  void reset();                      // after a success

 private:
  std::chrono::milliseconds initial_, max_, current_;
};

}  // namespace saccade::device
