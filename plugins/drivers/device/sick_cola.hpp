// The SICK CoLa-A protocol ("command language", ASCII) of the LMS1xx, LMS5xx and TiM scanners
// over TCP (port 2111): framing, tokens and numbers, the requests a host needs to set a scanner
// up for a nodding mount (login, scan configuration, output range, data content, start of
// measurement, continuous output), the LMDscandata telegram's parser and encoder (the encoder
// for the emulator), and a small client on a ByteLink.
//
// A telegram, as SICK's telegram listings define it: STX 0x02, ASCII tokens separated by one
// space, ETX 0x03. The first token is the command type: sRN (read by name), sWN (write by
// name), sMN (method), sEN (event subscription) from the host; sRA, sWA, sAN, sEA (their
// answers), sSN (an event's data, e.g. each scan while LMDscandata is subscribed) and sFA (an
// error, with one hexadecimal error code) from the scanner. The second token is the variable or
// method name, the rest its arguments. Numbers the scanner sends are hexadecimal without prefix
// (upper case; a signed value is the two's complement of its width: FFF92230 = −450000);
// numbers a host sends may also be decimal with an explicit sign (+2500, -450000).
// Angles are in 1/10000 degree, 90° looking straight ahead, counting counterclockwise seen from
// above: a scan's first reading is its rightmost.
#pragma once

#include "byte_link.hpp"
#include "scan_queue.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace saccade::device::cola {

inline constexpr uint8_t kStx = 0x02;
inline constexpr uint8_t kEtx = 0x03;
inline constexpr int kDefaultPort = 2111;
// The longest telegram body accepted: an LMS5xx scan of 1141 readings with 16-bit RSSI and
// every optional block stays under 16 kB.
inline constexpr size_t kMaxBody = 65536;
// Access level 3 ("authorized client") and the hash of its factory password, as SICK documents.
inline constexpr int kAuthorizedClient = 3;
inline constexpr const char* kAuthorizedClientHash = "F4724744";

// The half circle in front, 0° (the scanner's right) to 180°, in 1/10000 degree.
inline constexpr int32_t kFrontStart = 0, kFrontStop = 1800000;
// The angular step, in 1/10000 degree, of `readings` readings over the half circle in front
// (181 → 10000, 361 → 5000, 721 → 2500).
inline uint32_t resolution_for_readings(int readings) {
  return uint32_t((kFrontStop - kFrontStart) / (readings - 1));
}

// --- framing -----------------------------------------------------------------------------------

// STX body ETX. Throws std::invalid_argument when the body holds STX or ETX or exceeds kMaxBody.
std::vector<uint8_t> frame(std::string_view body);

// One telegram's body (between STX and ETX) and the reception time of its STX.
struct Frame {
  std::string body;
  std::chrono::steady_clock::time_point first_byte;
};

// Splits a byte stream into telegram bodies. Never throws on bad bytes: bytes outside STX…ETX
// are counted as garbage and skipped; an STX inside a telegram starts a new one (the first is
// counted truncated); a body longer than kMaxBody is dropped (counted overlong) up to its ETX
// or the next STX.
class FrameSplitter {
 public:
  using Clock = std::chrono::steady_clock;
  struct Stats {
    uint64_t frames = 0, garbage_bytes = 0, truncated = 0, overlong = 0;
  };
  void feed(const uint8_t* data, size_t size, Clock::time_point now = Clock::now());
  std::optional<Frame> next();
  bool mid_frame() const { return in_frame_; }
  // Forgets buffered bytes and frames without counting them (after a reconnect).
  void clear();
  const Stats& stats() const { return stats_; }

 private:
  std::string current_;
  bool in_frame_ = false, overlong_ = false;
  Clock::time_point started_{};
  std::deque<Frame> ready_;
  Stats stats_;
};

// --- tokens and numbers ------------------------------------------------------------------------

// The body split at spaces (runs of spaces give no empty tokens).
std::vector<std::string_view> split_tokens(std::string_view body);

// A number as the scanner sends it: 1–8 hexadecimal digits (either case), or decimal with a
// leading '+' or '-' as hosts may send it. `bits` (8, 16 or 32) is the field's width: a hex
// value of a signed field is read as two's complement of that width ("FFF92230", 32 → −450000);
// a value that does not fit the width (signed or not) is nullopt, as is any other text.
std::optional<int64_t> parse_number(std::string_view token, int bits, bool is_signed);
// Upper-case hexadecimal without prefix, as the scanner writes numbers; a negative value is
// written as the two's complement of `bits` (−450000, 32 → "FFF92230"). Throws
// std::invalid_argument for a value that does not fit `bits`.
std::string to_hex(int64_t value, int bits = 32);
// Decimal with an explicit sign, as SICK's listings write a host's arguments ("+2500").
std::string to_signed_decimal(int64_t value);
// A 32-bit IEEE float written as its 8 hex digits (scale factors: 3F800000 = 1.0); fewer digits
// are read as the low bits (an offset sent as "0").
std::optional<float> parse_float_hex(std::string_view token);
std::string float_to_hex(float value);

// The text of an sFA error code ("access denied", "unknown method", …), or "error code N".
std::string describe_error(uint32_t code);

// --- scan data (LMDscandata) -------------------------------------------------------------------

// One output channel of a scan: DIST1…DIST5 (distances), RSSI1…RSSI5 (remission), ANGL1.
// A reading's value is raw · scale + offset in the channel's unit (mm for DIST, digits for RSSI).
struct Channel {
  std::string name;
  float scale = 1.0f;
  float offset = 0.0f;
  int32_t start_angle = 0;  // 1/10000 degree, of the first reading
  uint16_t step = 0;        // 1/10000 degree between readings
  std::vector<uint32_t> raw;
};

// An LMDscandata telegram (sRA or sSN) as the LMS1xx/LMS5xx/TiM telegram listings order it.
// The optional blocks after the channels (position, device name, comment, time, event) are
// read when present (only the time is kept) and written as absent.
struct ScanData {
  uint16_t version = 1;
  uint16_t device_number = 1;
  uint32_t serial_number = 0;
  uint8_t device_status = 0;  // 0 ok, 1 error, 2 pollution warning, 4 pollution error
  uint16_t telegram_counter = 0;
  uint16_t scan_counter = 0;
  uint32_t time_since_start_us = 0;
  uint32_t time_of_transmission_us = 0;
  uint32_t scan_frequency = 0;         // 1/100 Hz (2500 = 25 Hz)
  uint32_t measurement_frequency = 0;  // 100 Hz (the time between two readings, inverted)
  std::vector<Channel> channels16;     // 16-bit output channels
  std::vector<Channel> channels8;      // 8-bit output channels
  bool has_time = false;               // the optional time block
  uint16_t year = 0;
  uint8_t month = 0, day = 0, hour = 0, minute = 0, second = 0;
  uint32_t microsecond = 0;

  // The first channel of either width whose name is `name` ("DIST1", "RSSI1"); nullptr if none.
  const Channel* channel(std::string_view name) const;
  // Whether a channel is 8-bit (its raw values then lie in 0..255).
  bool is_8bit(const Channel* c) const;
};

// Parses a body "sRA LMDscandata …" or "sSN LMDscandata …"; nullopt, with the reason in `why`
// (the field by name and the token), for any other body, a missing or unreadable field, counts
// that do not match the tokens, or tokens left over.
std::optional<ScanData> parse_scan_data(std::string_view body, std::string* why = nullptr);
// The body of a scan telegram, `type` sSN (streamed) or sRA (polled).
std::string encode_scan_data(const ScanData& scan, std::string_view type = "sSN");

// Ranges in metres (0 = no reading) from a distance channel in mm: raw · scale + offset, 0 for
// raw 0 (the scanner's "no echo").
std::vector<float> distances_m(const Channel& distance);
// Remission in [0, 1]: raw / 255 for an 8-bit channel, raw / 65535 for a 16-bit one.
std::vector<float> remission_unit(const Channel& remission, bool eight_bit);

// --- client ------------------------------------------------------------------------------------

// The scanner answered sFA, or refused a setting (a method's status not 0); the message names
// the request, the address and the scanner's answer.
struct ColaError : std::runtime_error {
  ColaError(const std::string& what, uint32_t code) : std::runtime_error(what), code(code) {}
  uint32_t code;  // the sFA code, or the method's non-zero status
};
// No answer within the timeout, every try.
struct ColaTimeout : std::runtime_error {
  using runtime_error::runtime_error;
};
// An answer that does not read (a wrong count of arguments, a number that is not one).
struct ColaBadReply : std::runtime_error {
  using runtime_error::runtime_error;
};

// Requests and answers on an open ByteLink: send a request, wait for the answer of the
// expected type and name (sFA counts as the answer); scan telegrams (sSN LMDscandata)
// arriving meanwhile are kept for read_scan, other telegrams are dropped and counted. Not
// thread-safe (the link's interrupt() unblocks it from another thread). Link errors
// (LinkError, LinkInterrupted) pass through. A request that times out is sent again up to
// `tries` times in all (every request here is idempotent).
class ColaClient {
 public:
  using Clock = std::chrono::steady_clock;
  explicit ColaClient(ByteLink& link,
                      std::chrono::milliseconds reply_timeout = std::chrono::milliseconds(1000),
                      int tries = 3);

  // Sends `body` ("sRN SCdevicestate") and returns the tokens of the answer whose type is
  // `answer_type` ("sRA") and whose name is the request's second token. Throws ColaError (sFA),
  // ColaTimeout.
  std::vector<std::string> request(std::string_view body, std::string_view answer_type);

  // sMN SetAccessMode 03 F4724744 → sAN SetAccessMode 1; throws ColaError if the answer is 0.
  void login(int level = kAuthorizedClient, std::string_view hash = kAuthorizedClientHash);
  // sRN LMPscancfg → sRA LMPscancfg freq sectors res start stop: the first sector's settings.
  struct ScanConfig {
    uint32_t frequency = 0;   // 1/100 Hz
    uint32_t resolution = 0;  // 1/10000 degree
    int32_t start = 0, stop = 0;
  };
  ScanConfig scan_config();
  // sMN mLMPsetscancfg +freq +1 +res start stop → sAN mLMPsetscancfg status …; throws
  // ColaError naming the status (1 frequency, 2 resolution, 3 both, 4 scan area, 5 other) if
  // not 0. Frequency in 1/100 Hz, angles in 1/10000 degree.
  void set_scan_config(uint32_t frequency, uint32_t resolution, int32_t start, int32_t stop);
  // sWN LMPoutputRange 1 res start stop → sWA LMPoutputRange: the readings sent.
  void set_output_range(uint32_t resolution, int32_t start, int32_t stop);
  // sWN LMDscandatacfg 01 00 <remission> 1 0 00 00 0 0 0 0 +1 → sWA: distances of echo 1, the
  // remission (16-bit) if asked, every scan.
  void set_data_content(bool remission);
  // sMN LMCstartmeas → sAN LMCstartmeas 0 (the motor spins up, the laser turns on).
  void start_measurement();
  // sMN Run → sAN Run 1 (leave the access level, apply the settings).
  void run();
  // sRN SCdevicestate → sRA SCdevicestate S: 0 busy, 1 ready, 2 error.
  int device_state();
  // sEN LMDscandata 1 / 0 → sEA LMDscandata 1 / 0: continuous output on or off.
  void set_streaming(bool on);

  // The next scan telegram (sSN or sRA LMDscandata) within `timeout`, with the reception time
  // of its STX; nullopt on timeout. Scan telegrams that do not parse are counted in bad_scans
  // and skipped.
  struct Scan {
    ScanData data;
    Clock::time_point received;
  };
  std::optional<Scan> read_scan(std::chrono::milliseconds timeout);
  // Reads and discards everything pending on the link now, including a telegram whose first
  // bytes are here: read_scan then returns only telegrams that began after the call.
  void drain();
  // Forgets the splitter's state and the kept scans (after reconnecting).
  void reset();

  const FrameSplitter::Stats& stats() const { return splitter_.stats(); }
  uint64_t timeouts() const { return timeouts_; }
  uint64_t errors() const { return errors_; }          // sFA answers
  uint64_t bad_scans() const { return bad_scans_; }
  uint64_t stray_telegrams() const { return stray_; }  // neither the awaited answer nor a scan
  ByteLink& link() { return link_; }

 private:
  bool pump(std::chrono::milliseconds timeout);  // reads once and feeds the splitter
  std::string where() const;

  ByteLink& link_;
  std::chrono::milliseconds reply_timeout_;
  int tries_;
  FrameSplitter splitter_;
  ScanQueue<Scan> scans_;
  uint64_t timeouts_ = 0, errors_ = 0, bad_scans_ = 0, stray_ = 0;
};

}  // namespace saccade::device::cola
