// The SICK LMS 2xx binary telegram protocol (LMS 200/211/221/291, RS-232/RS-422 or a
// serial-to-Ethernet adapter): framing with SICK's CRC-16, a streaming decoder that
// resynchronises on garbage, the request builders a host needs (operating mode incl. the setup
// password and the baud rates, continuous output of ranges or of ranges + reflectance, the
// variant = angular field and resolution, status), the reply and measured-value parsers, the
// reply encoders an emulator needs, and a small client that exchanges requests on a ByteLink.
//
// A telegram, as the "LMS2xx telegram listing" defines it:
//   STX 0x02 | ADR | LEN (2 bytes, little endian) | CMD | DATA … | [STATUS] | CRC (2 bytes, LE)
// ADR is the scanner's address (0x00, also the broadcast address) in a request and 0x80 + that
// address in a reply; LEN counts CMD, DATA and, in replies, the STATUS byte; the CRC runs over
// every byte from STX to the last byte before it. A reply's command is the request's | 0x80
// (0x20 → 0xA0, 0x3B → 0xBB, 0x31 → 0xB1). The scanner acknowledges a request it could read
// with one byte ACK 0x06 before the reply and refuses a damaged one with NAK 0x15.
// Measured values (command 0xB0 from mode 0x24, 0xC4 from mode 0x50) come in the 8 m / 80 m
// measuring mode as 13-bit values per reading (bits 13..15: field flags), in the unit that the
// telegram's count word says (bits 14, 15: 00 cm, 01 mm, 10 dm); values from 0x1FF7 up are
// error codes (no echo, dazzle, …) and read as "no reading". Units are left at the scanner's
// default, cm (range 0 to 81.90 m, 1 cm steps): the parsers honour the unit bits, so a scanner
// configured for mm (configuration 0x77, setup mode) is read correctly too.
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

namespace saccade::device::lms2xx {

inline constexpr uint8_t kStx = 0x02;
inline constexpr uint8_t kAck = 0x06;
inline constexpr uint8_t kNak = 0x15;
inline constexpr uint8_t kScannerAddress = 0x00;  // the default address, also broadcast
inline constexpr uint8_t kReplyBit = 0x80;         // ADR and CMD of replies
// The longest payload accepted (CMD + DATA + STATUS). A real LMS 2xx sends at most 812 bytes;
// the range + reflectance telegram of 721 readings (an emulator's 0.25° over 180°) takes 2173.
inline constexpr size_t kMaxPayload = 4096;
inline constexpr const char* kSetupPassword = "SICK_LMS";

// Request commands and their replies.
inline constexpr uint8_t kCmdChangeMode = 0x20;      // reply 0xA0
inline constexpr uint8_t kCmdRequestValues = 0x30;   // reply 0xB0
inline constexpr uint8_t kCmdRequestStatus = 0x31;   // reply 0xB1
inline constexpr uint8_t kCmdSetVariant = 0x3B;      // reply 0xBB
inline constexpr uint8_t kReplyChangeMode = 0xA0;
inline constexpr uint8_t kReplyValues = 0xB0;             // measured values (modes 0x24, 0x25)
inline constexpr uint8_t kReplyStatus = 0xB1;
inline constexpr uint8_t kReplyVariant = 0xBB;
inline constexpr uint8_t kReplyRangeReflectance = 0xC4;   // ranges + reflectance (mode 0x50)
inline constexpr uint8_t kReplyNotAcknowledged = 0x92;    // the scanner could not run a command

// Operating modes (the byte after command 0x20).
inline constexpr uint8_t kModeInstallation = 0x00;        // + the 8-byte setup password
inline constexpr uint8_t kModeStreamRanges = 0x24;        // continuous output of all ranges
inline constexpr uint8_t kModeRequestOnly = 0x25;         // values only on request: "stop"
inline constexpr uint8_t kModeStreamRangeReflectance = 0x50;  // + first, last index (LMS 211/221/291)
inline constexpr uint8_t kModeBaud38400 = 0x40;
inline constexpr uint8_t kModeBaud19200 = 0x41;
inline constexpr uint8_t kModeBaud9600 = 0x42;
inline constexpr uint8_t kModeBaud500000 = 0x48;

// Status byte of every reply: bits 0..2 the error class, bit 6 implausible measured values,
// bit 7 pollution (front screen dirty).
inline constexpr uint8_t kStatusClassMask = 0x07;
inline constexpr uint8_t kStatusOk = 0x00;
inline constexpr uint8_t kStatusInfo = 0x01;
inline constexpr uint8_t kStatusWarning = 0x02;
inline constexpr uint8_t kStatusError = 0x03;
inline constexpr uint8_t kStatusFatal = 0x04;
inline constexpr uint8_t kStatusImplausible = 0x40;
inline constexpr uint8_t kStatusPollution = 0x80;
// A status the node must not use the values of: class error or fatal, or implausible values.
bool status_is_error(uint8_t status);
// "ok", "warning", "error, implausible measured values", … for messages.
std::string describe_status(uint8_t status);

// Measured values from 0x1FF7 (8183) up are error codes in the 8 m / 80 m mode.
inline constexpr uint16_t kFirstErrorCode = 0x1FF7;
inline constexpr uint16_t kNoEcho = 0x1FFF;  // what an emulator sends for "no reading"

// SICK's CRC-16 of the telegram listing: generator 0x8005, each step shifting the CRC left by
// one bit and XORing in the 16-bit word (current byte | previous byte << 8). Not one of the
// table-driven CRC-16 variants, hence written here.
uint16_t crc16(const uint8_t* data, size_t size);

// One telegram without STX, LEN and CRC. `data` is everything after the command byte, so in a
// reply it ends with the status byte.
struct Telegram {
  uint8_t address = kScannerAddress;
  uint8_t command = 0;
  std::vector<uint8_t> data;
  bool is_reply() const { return (address & kReplyBit) != 0; }
  // The status byte of a reply (its last byte); nullopt without data.
  std::optional<uint8_t> status() const;
};

// STX ADR LEN CMD DATA CRC; throws std::invalid_argument when the payload exceeds kMaxPayload.
std::vector<uint8_t> encode(const Telegram& telegram);

// --- streaming decoder -----------------------------------------------------------------------

// What the byte stream held: a telegram with a good CRC, or a lone ACK / NAK byte between
// telegrams.
struct DecodedItem {
  enum class Kind { telegram, ack, nak } kind = Kind::telegram;
  Telegram telegram;
  std::chrono::steady_clock::time_point first_byte;  // reception of its first byte (telegrams)
};

// Splits a byte stream into telegrams. Never throws on bad bytes: bytes before an STX are
// skipped as garbage; a frame with a wrong CRC is dropped and counted (bad_crc), unless a
// complete, valid telegram starts inside it, in which case the first one was cut short and is
// counted as truncated; a started frame that gets no more bytes for `expire`'s timeout is
// dropped as truncated. A length of 0 or above kMaxPayload makes the STX garbage.
class TelegramDecoder {
 public:
  using Clock = std::chrono::steady_clock;
  struct Stats {
    uint64_t telegrams = 0, bad_crc = 0, truncated = 0, garbage_bytes = 0, acks = 0, naks = 0;
  };

  void feed(const uint8_t* data, size_t size, Clock::time_point now = Clock::now());
  std::optional<DecodedItem> next();
  // Drops a started frame that has waited `timeout` since its last byte (counted truncated).
  void expire(Clock::time_point now, std::chrono::milliseconds timeout);
  // Whether bytes of an incomplete frame are buffered.
  bool mid_frame() const { return !buffer_.empty(); }
  // Forgets buffered bytes and decoded items without counting them (after a reconnect).
  void clear();
  const Stats& stats() const { return stats_; }

 private:
  void decode();

  std::deque<uint8_t> buffer_;
  std::deque<Clock::time_point> arrival_;  // per buffered byte
  std::deque<DecodedItem> ready_;
  Clock::time_point last_byte_{};
  Stats stats_;
};

// --- requests (host → scanner), as encoded telegrams -----------------------------------------

std::vector<uint8_t> build_request(uint8_t command, const std::vector<uint8_t>& data,
                                   uint8_t address = kScannerAddress);
// 0x20 0x00 + the 8-character password (setup / installation mode); throws
// std::invalid_argument unless the password has 8 characters.
std::vector<uint8_t> build_installation_mode(std::string_view password = kSetupPassword);
// 0x20 0x24: continuous output of every range (0xB0 telegrams).
std::vector<uint8_t> build_stream_ranges();
// 0x20 0x25: values only on request, i.e. continuous output off.
std::vector<uint8_t> build_stop_stream();
// 0x20 0x50 first last (1-based reading indices, 16-bit LE): continuous output of ranges and
// reflectance (0xC4 telegrams; LMS 211/221/291 with that firmware).
std::vector<uint8_t> build_stream_range_reflectance(uint16_t first, uint16_t last);
// 0x20 0x40/0x41/0x42/0x48 for 38400/19200/9600/500000 Bd; throws std::invalid_argument naming
// the baud and the supported ones.
std::vector<uint8_t> build_baud(int baud);
uint8_t baud_mode(int baud);
// 0x3B angle resolution (16-bit LE: degrees, hundredths of a degree): 180 or 100 degrees at
// 100, 50 or 25 (1°, 0.5°, 0.25°); throws std::invalid_argument for other values.
std::vector<uint8_t> build_variant(int angle_deg, int resolution_centideg);
// 0x31: status request.
std::vector<uint8_t> build_status_request();

// Readings per scan for a variant: angle / resolution + 1 (180° at 1° → 181).
int readings_for(int angle_deg, int resolution_centideg);
// The variant's resolution in hundredths of a degree for 181/361/721 readings over 180°.
int resolution_for_readings(int readings);

// --- replies (scanner → host) ----------------------------------------------------------------

// The reply to a mode change (0xA0): result 0x00 success, 0x01 refused (wrong password),
// 0x02 refused (scanner fault).
struct ModeReply {
  uint8_t result = 0;
  uint8_t status = 0;
  bool accepted() const { return result == 0x00; }
};
// The reply to a variant change (0xBB): accepted, the angle and resolution in force.
struct VariantReply {
  bool accepted = false;
  int angle_deg = 0;
  int resolution_centideg = 0;
  uint8_t status = 0;
};
// One scan from 0xB0 or 0xC4: ranges in metres (0 = no reading), reflectance in [0, 1] (the
// LMS's 8-bit value / 255; empty for 0xB0), the status byte, the unit in metres per count.
struct MeasuredValues {
  std::vector<float> range_m;
  std::vector<float> reflectance;
  uint16_t first_index = 1;  // 0xC4: the reflectance subrange's first reading (1-based)
  double unit_m = 0.01;
  int partial_scan = 0;      // bits 11, 12 of the count word (interlaced 0.25°/0.5° scans)
  uint8_t status = 0;
};

// Parsers: nullopt when the telegram is not that reply or its length does not match its counts
// (the message, if wanted, goes to `why`).
std::optional<ModeReply> parse_mode_reply(const Telegram& t, std::string* why = nullptr);
std::optional<VariantReply> parse_variant_reply(const Telegram& t, std::string* why = nullptr);
std::optional<MeasuredValues> parse_measured_values(const Telegram& t, std::string* why = nullptr);

// One 16-bit reading of the 8 m / 80 m mode to metres (0 for error codes).
float reading_to_m(uint16_t word, double unit_m);

// --- reply encoders (emulators) --------------------------------------------------------------

std::vector<uint8_t> encode_reply(uint8_t reply_command, const std::vector<uint8_t>& data,
                                  uint8_t status, uint8_t scanner_address = kScannerAddress);
std::vector<uint8_t> encode_mode_reply(uint8_t result, uint8_t status);
std::vector<uint8_t> encode_variant_reply(bool accepted, int angle_deg, int resolution_centideg,
                                          uint8_t status);
// Ranges in metres (0 or beyond 81.90 m → kNoEcho), cm; `reflectance` empty → 0xB0, else 0xC4
// with the reflectance of every reading (round(r · 255)).
std::vector<uint8_t> encode_measured_values(const std::vector<float>& range_m,
                                            const std::vector<float>& reflectance,
                                            uint8_t status);
// The words of ranges in cm: round(m · 100), kNoEcho for 0 / out of range.
uint16_t range_to_word_cm(float range_m);

// --- client ----------------------------------------------------------------------------------

// The scanner refused or failed a request (NAK every try, a refusal in the reply); the message
// names the request, the address and the reply.
struct LmsError : std::runtime_error {
  using runtime_error::runtime_error;
};
// No reply within the timeout, every try.
struct LmsTimeout : std::runtime_error {
  using runtime_error::runtime_error;
};

// Requests and replies on an open ByteLink: send, wait for ACK (retry after NAK), wait for the
// reply telegram with the expected command; measured-value telegrams arriving meanwhile are
// kept for read_scan. Not thread-safe (the link's interrupt() unblocks it from another thread).
// Link errors (LinkError, LinkInterrupted) pass through.
class LmsClient {
 public:
  using Clock = std::chrono::steady_clock;
  explicit LmsClient(ByteLink& link, std::chrono::milliseconds reply_timeout =
                                         std::chrono::milliseconds(500), int tries = 3);

  // Sends `request` and returns the reply whose command is `reply_command`. Throws LmsTimeout
  // (no reply after `tries`) or LmsError (NAK on every try).
  Telegram request(const std::vector<uint8_t>& request, uint8_t reply_command,
                   std::string_view what);
  // Mode change with its checks: throws LmsError naming `what` when refused.
  void change_mode(const std::vector<uint8_t>& request, std::string_view what);
  // Variant: returns the reply (accepted or not; the caller decides).
  VariantReply set_variant(int angle_deg, int resolution_centideg);

  // The next measured-value telegram (0xB0 / 0xC4) within `timeout`, with the reception time
  // of its first byte; nullopt on timeout. Telegrams that do not parse are counted in
  // bad_values and skipped.
  struct Scan {
    MeasuredValues values;
    Clock::time_point received;
  };
  std::optional<Scan> read_scan(std::chrono::milliseconds timeout);
  // Reads and discards everything pending on the link now, including a telegram whose first
  // bytes are here: read_scan then returns only telegrams that began after the call.
  void drain();
  // Forgets the decoder's state (after reconnecting).
  void reset();

  const TelegramDecoder::Stats& stats() const { return decoder_.stats(); }
  uint64_t timeouts() const { return timeouts_; }
  uint64_t naks() const { return naks_; }
  uint64_t bad_values() const { return bad_values_; }
  ByteLink& link() { return link_; }

 private:
  // Reads once (up to `timeout`) and feeds the decoder; false on timeout.
  bool pump(std::chrono::milliseconds timeout);
  std::string where() const;

  ByteLink& link_;
  std::chrono::milliseconds reply_timeout_;
  int tries_;
  TelegramDecoder decoder_;
  ScanQueue<Scan> scans_;
  uint64_t timeouts_ = 0, naks_ = 0, bad_values_ = 0;
};

}  // namespace saccade::device::lms2xx
