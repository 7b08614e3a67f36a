// The FLIR / Directed Perception pan-tilt unit ASCII protocol (PTU-46, PTU-D46 and their
// successors): a client that drives a unit over a ByteLink (init, resolution and limit queries,
// absolute positions and speeds in integer counts, position feedback, "!" error replies as
// errors), and the server side's command tokenizer and parser that the emulators use.
//
// The wire format: a command is a short upper- or lower-case mnemonic, an optional signed
// integer argument, and a delimiter (space or CR): "PP1000 " sets the pan target, "PP " asks for
// the pan position. Every command is answered by one line ending in CR LF that starts with "*"
// (success, possibly followed by the value: "* Current Pan position is 1000" in verbose
// feedback, "* 1000" in terse) or "!" (an error: "! Maximum allowable Pan position is 3090").
// With echo on (EE) the unit echoes the command's characters before the reply.
#pragma once

#include "byte_link.hpp"

#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

namespace saccade::device {

// The PTU-46's resolution in seconds of arc per position (count), as "PR " reports it.
inline constexpr double kPtu46ArcsecPerCount = 185.1428;

// Counts <-> degrees at a resolution in seconds of arc per count. To counts rounds to the
// nearest count (lround), so a command lands on the closest position the unit can take.
int32_t ptu_counts_from_deg(double degrees, double arcsec_per_count);
double ptu_deg_from_counts(int64_t counts, double arcsec_per_count);

// The unit answered "!": the message names the command sent and the unit's own text,
// e.g. "PTU tcp://127.0.0.1:4000: command 'PP9000' refused: Maximum allowable Pan position is 3090".
struct PtuError : std::runtime_error {
  PtuError(const std::string& what, std::string command, std::string reply)
      : std::runtime_error(what), command(std::move(command)), reply(std::move(reply)) {}
  std::string command;  // as sent, without the delimiter
  std::string reply;    // the unit's text after "!"
};
// No reply line within the timeout (the message names the command, the address and the wait).
struct PtuTimeout : std::runtime_error {
  using runtime_error::runtime_error;
};
// A reply the client cannot read (a query answered without a number, a line cut short).
struct PtuBadReply : std::runtime_error {
  using runtime_error::runtime_error;
};

// --- wire format (both sides) ----------------------------------------------------------------

// "PP" + 1000 -> "PP1000 "; "PP" alone -> "PP ".
std::string format_ptu_command(std::string_view mnemonic, std::optional<int64_t> argument = {});

// One reply line, without CR LF: ok = it started with '*', text = what follows the marker,
// trimmed ("Current Pan position is 1000", "1000", "" for a bare "*").
struct PtuReply {
  bool ok = false;
  std::string text;
  size_t skipped = 0;  // bytes before the marker: an echo, or line noise once echo is off
};
// The reply in one line, skipping anything before the first '*' or '!' (an echo of the command);
// nullopt when the line holds neither marker (a banner, an echo alone).
std::optional<PtuReply> parse_ptu_reply_line(std::string_view line);

// The first number in a reply's text, terse ("1000", "185.1428") or verbose ("Current Pan
// position is -1000", "185.1428 seconds arc per position"); nullopt without one.
std::optional<double> ptu_reply_number(std::string_view text);
// The same, required to be an integer (positions, speeds, limits).
std::optional<int64_t> ptu_reply_integer(std::string_view text);

// Splits a byte stream into lines ending in LF (CR stripped). Bounded: a line longer than
// `max_line` is dropped as garbage and counted.
class PtuLineSplitter {
 public:
  explicit PtuLineSplitter(size_t max_line = 512) : max_line_(max_line) {}
  void feed(const uint8_t* data, size_t size);
  std::optional<std::string> next_line();
  void clear() {
    buffer_.clear();
    current_ = 0;
  }
  uint64_t overlong_lines() const { return overlong_; }

 private:
  std::string buffer_;
  size_t max_line_;
  size_t current_ = 0;  // length of the line being received
  uint64_t overlong_ = 0;
};

// --- server side (emulators) -----------------------------------------------------------------

// One command as a unit reads it: the mnemonic upper-cased ("PP", "TS", "FT", "A"), the argument
// if digits followed, and the token as received.
struct PtuCommand {
  std::string mnemonic;
  std::optional<int64_t> argument;
  std::string token;
};
// Parses one token (no delimiter): letters then an optional signed decimal integer. nullopt for
// an empty token or one not of that shape ("P!", "PP12x", a number alone); the emulator answers
// those "! Illegal Command". Whether the mnemonic is known is the caller's business.
std::optional<PtuCommand> parse_ptu_command(std::string_view token);

// Splits the bytes a unit receives into command tokens at spaces, CR and LF (several
// delimiters in a row give no empty tokens). Bounded like PtuLineSplitter.
class PtuCommandSplitter {
 public:
  explicit PtuCommandSplitter(size_t max_token = 64) : max_token_(max_token) {}
  void feed(const uint8_t* data, size_t size);
  std::optional<std::string> next_token();
  void clear() {
    buffer_.clear();
    current_ = 0;
  }

 private:
  std::string buffer_;
  size_t max_token_;
  size_t current_ = 0;  // length of the token being received
};

// --- client ----------------------------------------------------------------------------------

// A PTU on an open ByteLink. Not thread-safe (one thread talks to the unit; the link's
// interrupt() may be called from another to unblock it). Link errors (LinkError,
// LinkInterrupted) pass through. With `attempts` > 1 a command that times out, is refused or
// answered unreadably is sent again (every PTU command is idempotent: absolute targets,
// settings, queries) after the link fell quiet; each such event is counted, and the last
// failure is thrown. After an exception the caller should reconnect and initialize() again.
class PtuClient {
 public:
  explicit PtuClient(ByteLink& link,
                     std::chrono::milliseconds reply_timeout = std::chrono::milliseconds(1000),
                     int attempts = 1);

  // Echo off (ED), terse feedback (FT), immediate execution (I), then the resolutions (PR, TR)
  // and the position limits (PN, PX, TN, TX). Discards whatever was pending on the link first.
  void initialize();

  // Sends one command ("PP1000", "PR"; the delimiter is added) and returns the reply's text.
  // Throws PtuError on "!", PtuTimeout, PtuBadReply.
  std::string command(std::string_view text);
  std::string command(std::string_view mnemonic, std::optional<int64_t> argument);
  // A query whose reply carries an integer (PP, TP, PS, PN, …).
  int64_t query_integer(std::string_view mnemonic);
  // Reset (R): the unit recalibrates its axes; waits up to `timeout` for the reply.
  void reset(std::chrono::milliseconds timeout = std::chrono::milliseconds(30000));

  double pan_resolution_arcsec() const { return pan_arcsec_; }
  double tilt_resolution_arcsec() const { return tilt_arcsec_; }
  double pan_resolution_deg() const { return pan_arcsec_ / 3600.0; }
  double tilt_resolution_deg() const { return tilt_arcsec_ / 3600.0; }
  // The unit's position limits in counts (valid after initialize()).
  int32_t pan_min() const { return pan_min_; }
  int32_t pan_max() const { return pan_max_; }
  int32_t tilt_min() const { return tilt_min_; }
  int32_t tilt_max() const { return tilt_max_; }

  int32_t pan_counts(double degrees) const { return ptu_counts_from_deg(degrees, pan_arcsec_); }
  int32_t tilt_counts(double degrees) const { return ptu_counts_from_deg(degrees, tilt_arcsec_); }
  double pan_deg(int64_t counts) const { return ptu_deg_from_counts(counts, pan_arcsec_); }
  double tilt_deg(int64_t counts) const { return ptu_deg_from_counts(counts, tilt_arcsec_); }

  // Target speeds (PS, TS) in counts per second / degrees per second (at least 1 count/s).
  void set_speed_counts(int32_t pan_cps, int32_t tilt_cps);
  void set_speed_deg(double pan_dps, double tilt_dps);
  // Absolute targets (PP, TP); the unit refuses targets beyond its limits with "!" (PtuError):
  // the caller clamps first.
  void move_to_counts(int32_t pan, int32_t tilt);
  void move_to_deg(double pan, double tilt);
  void move_pan_counts(int32_t pan);
  void move_tilt_counts(int32_t tilt);
  // Current positions (PP, TP queries).
  std::pair<int32_t, int32_t> position_counts();
  // Waits for the last position command to finish (A).
  void await(std::chrono::milliseconds timeout = std::chrono::milliseconds(30000));

  // Reads and drops whatever arrives until the link has been quiet for `quiet` (at most four
  // times that in all): after a timeout, so that a late reply is not taken for the next one.
  void drain(std::chrono::milliseconds quiet);

  ByteLink& link() { return link_; }
  // Lines that held no reply, and replies with bytes before their marker while echo was off:
  // what line noise looks like from here.
  uint64_t discarded_lines() const { return discarded_lines_; }
  uint64_t noisy_replies() const { return noisy_replies_; }
  // Failed exchanges, including those a later attempt made good.
  uint64_t timeouts() const { return timeouts_; }
  uint64_t error_replies() const { return error_replies_; }
  uint64_t bad_replies() const { return bad_replies_; }

 private:
  std::string exchange(const std::string& sent, std::chrono::milliseconds timeout);
  // exchange() with the retries; `check` throws PtuBadReply for an unreadable reply.
  template <class Check>
  std::string exchange_checked(const std::string& sent, std::chrono::milliseconds timeout,
                               Check&& check);
  std::string where() const;

  ByteLink& link_;
  std::chrono::milliseconds reply_timeout_;
  int attempts_;
  PtuLineSplitter lines_;
  double pan_arcsec_ = kPtu46ArcsecPerCount, tilt_arcsec_ = kPtu46ArcsecPerCount;
  int32_t pan_min_ = 0, pan_max_ = 0, tilt_min_ = 0, tilt_max_ = 0;
  uint64_t discarded_lines_ = 0, noisy_replies_ = 0, timeouts_ = 0, error_replies_ = 0,
           bad_replies_ = 0;
  bool echo_off_ = false;  // ED answered: nothing may precede a reply's marker
};

}  // namespace saccade::device
