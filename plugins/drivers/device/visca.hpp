// Sony VISCA, the serial protocol of the EVI pan-tilt-zoom cameras (EVI-D30/D31, EVI-D70,
// EVI-D100) and of many PTZ cameras since, on RS-232 or a serial-to-Ethernet adapter: packets,
// the pan-tilt commands and the position inquiry a gaze controller needs, the camera's replies
// (acknowledge, completion, errors, inquiry answers), a client on a ByteLink, and the parsing and
// reply encoders an emulator needs.
//
// A packet is a header byte, 1 to 14 message bytes and the terminator 0xFF. From the controller
// the header is 0x80 | the camera's address (1–7; 0x88 broadcasts); from camera n it is
// 0x80 | (n + 8) << 4 (0x90 for camera 1; 0x88 for broadcast replies). A command is
// acknowledged — z0 4s FF, s the socket (1 or 2) that runs it — and later completed, z0 5s FF,
// or refused, z0 6s EE FF with EE 01 message length error, 02 syntax error, 03 command buffer
// full, 04 command canceled, 05 no socket, 41 command not executable. An inquiry is answered at
// once, z0 50 … FF. Positions are signed 16-bit values sent as four nibbles, 0p 0p 0p 0p, most
// significant first; their unit is the model's (see Model).
#pragma once

#include "byte_link.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace saccade::device::visca {

inline constexpr uint8_t kTerminator = 0xFF;
inline constexpr size_t kMaxPacket = 16;  // header + 14 message bytes + terminator, with margin
inline constexpr int kBroadcast = 8;

// Error codes of a refusal (z0 6s EE FF).
inline constexpr uint8_t kErrorMessageLength = 0x01;
inline constexpr uint8_t kErrorSyntax = 0x02;
inline constexpr uint8_t kErrorBufferFull = 0x03;
inline constexpr uint8_t kErrorCanceled = 0x04;
inline constexpr uint8_t kErrorNoSocket = 0x05;
inline constexpr uint8_t kErrorNotExecutable = 0x41;
// "syntax error", "command buffer full", …; "error 0xNN" for others.
std::string describe_error(uint8_t code);

// A camera model's pan-tilt mechanics as its technical manual gives them: the angle of one
// position unit, the position range in units, and the speed levels (VISCA speeds are levels
// 1..max, not degrees per second) with the speed of the top level. VISCA's pan is positive to
// the right (seen from behind the camera), its tilt positive up.
struct Model {
  std::string name;
  double pan_deg_per_unit = 0, tilt_deg_per_unit = 0;
  int pan_min = 0, pan_max = 0, tilt_min = 0, tilt_max = 0;  // units
  int pan_levels = 0, tilt_levels = 0;                      // highest speed level
  double pan_max_speed = 0, tilt_max_speed = 0;             // deg/s at the highest level
};
// EVI-D70: pan ±170° in units of 0.075° (±2267, F725..08DB), tilt −30°..+90° (FE70..04B0),
// pan speed levels 1..0x18 up to 100°/s, tilt 1..0x17 up to 90°/s.
const Model& evi_d70();
// EVI-D30/D31: pan ±100° (±880 units, FC90..0370), tilt ±25° (±300 units, FED4..012C), pan
// levels 1..0x18 up to 80°/s, tilt 1..0x14 up to 50°/s.
const Model& evi_d31();
// By name, "evi-d70" or "evi-d31"; nullopt for another.
std::optional<Model> model_named(std::string_view name);

// The speed level for `deg_per_s` on an axis whose highest level `levels` moves at `max_speed`:
// the smallest level not slower than asked, taking speed as proportional to the level, clamped
// to 1..levels. Exact for the D30/D31, whose table is linear (3.3°/s per pan level, 2.5°/s per
// tilt level, as Sony's D30/D31-mode tables list it); an assumption for the D70, whose own
// table we have not seen (the D100's is geometric, 2 to 300°/s), so a D70 may move slower than
// asked at low levels.
int speed_level(double deg_per_s, int levels, double max_speed);

// --- packets (controller → camera) -------------------------------------------------------------

// Four nibbles 0p 0p 0p 0p of a signed 16-bit value, most significant first, and back. Reading
// nullopt when a byte has its high nibble set.
void put_nibbles(std::vector<uint8_t>& out, int16_t value);
std::optional<int16_t> read_nibbles(const uint8_t* four);

// Broadcast AddressSet: 88 30 01 FF (the cameras on the chain number themselves from 1).
std::vector<uint8_t> address_set();
// Broadcast IF_Clear: 88 01 00 01 FF (empties the command buffers).
std::vector<uint8_t> if_clear();
// Pan-tilt drive, absolute position: 8x 01 06 02 VV WW 0Y 0Y 0Y 0Y 0Z 0Z 0Z 0Z FF, VV the pan
// speed level, WW the tilt speed level, Y the pan and Z the tilt position. Throws
// std::invalid_argument for a camera outside 1..7 or a level outside 1..0x7F.
std::vector<uint8_t> pan_tilt_absolute(int camera, int pan_level, int tilt_level, int16_t pan,
                                       int16_t tilt);
// Pan-tilt home: 8x 01 06 04 FF.
std::vector<uint8_t> pan_tilt_home(int camera);
// Pan-tilt position inquiry: 8x 09 06 12 FF, answered y0 50 0p 0p 0p 0p 0t 0t 0t 0t FF.
std::vector<uint8_t> position_inquiry(int camera);

// --- splitting and parsing ---------------------------------------------------------------------

// Splits a byte stream into packets at 0xFF. Never throws on bad bytes: a packet longer than
// kMaxPacket is dropped up to its terminator (counted overlong); an empty packet (FF FF) is
// skipped and counted as garbage.
class PacketSplitter {
 public:
  struct Stats {
    uint64_t packets = 0, overlong = 0, garbage_bytes = 0;
  };
  void feed(const uint8_t* data, size_t size);
  // The next packet, terminator included.
  std::optional<std::vector<uint8_t>> next();
  void clear();
  const Stats& stats() const { return stats_; }

 private:
  std::vector<uint8_t> current_;
  bool overlong_ = false;
  std::vector<std::vector<uint8_t>> ready_;  // in order
  size_t taken_ = 0;
  Stats stats_;
};

// A packet from a camera.
struct Reply {
  enum class Kind { ack, completion, error, inquiry, address, other } kind = Kind::other;
  int camera = 0;       // 1..7 from the header (header >> 4) − 8; 8 for 88 broadcast replies
  int socket = 0;       // ack, completion, error: the low nibble of the second byte
  uint8_t error = 0;    // error: the code
  std::vector<uint8_t> data;  // inquiry: the bytes after 50, before FF; address: after 30
};
// nullopt for a packet that is not from a camera (no 0x80 bit, a header below 0x90 other than
// the 0x88 of broadcast replies) or has no terminator; `other` for one of unknown shape.
std::optional<Reply> parse_reply(const std::vector<uint8_t>& packet);
// The pan and tilt of a position inquiry's answer; nullopt for another answer.
std::optional<std::pair<int16_t, int16_t>> parse_position(const Reply& reply);

// --- server side (emulators) -------------------------------------------------------------------

// A packet to a camera: the receiver (1..7, or kBroadcast) and the message bytes between the
// header and the terminator. nullopt when the header is not 0x8n with n in 1..8, or for a
// packet without a terminator or message.
struct Command {
  int camera = 0;
  std::vector<uint8_t> message;
};
std::optional<Command> parse_command(const std::vector<uint8_t>& packet);
// Replies of camera `camera` (1..7): z0 4s FF, z0 5s FF, z0 6s EE FF, z0 50 <data> FF.
std::vector<uint8_t> encode_ack(int camera, int socket);
std::vector<uint8_t> encode_completion(int camera, int socket);
std::vector<uint8_t> encode_error(int camera, int socket, uint8_t code);
std::vector<uint8_t> encode_inquiry_answer(int camera, const std::vector<uint8_t>& data);
// The answer to the position inquiry: z0 50 + the nibbles of pan and tilt + FF.
std::vector<uint8_t> encode_position(int camera, int16_t pan, int16_t tilt);

// --- client ------------------------------------------------------------------------------------

// The camera refused a command (z0 6s EE FF); the message names the command, the address and
// the error.
struct ViscaError : std::runtime_error {
  ViscaError(const std::string& what, uint8_t code) : std::runtime_error(what), code(code) {}
  uint8_t code;
};
// No answer within the timeout, every attempt.
struct ViscaTimeout : std::runtime_error {
  using runtime_error::runtime_error;
};

// One camera on an open ByteLink. Not thread-safe (the link's interrupt() unblocks it from
// another thread). Link errors (LinkError, LinkInterrupted) pass through. A command or inquiry
// that gets no answer in time is sent again, up to `attempts` in all (all of them are absolute
// and so idempotent). Completions and the cancellation of an earlier move (a new absolute
// target replaces the one under way) may arrive at any time and are counted, not answers.
class ViscaClient {
 public:
  explicit ViscaClient(ByteLink& link, int camera = 1,
                       std::chrono::milliseconds reply_timeout = std::chrono::milliseconds(500),
                       int attempts = 3);

  // AddressSet and IF_Clear (broadcasts, each answered by the chain); checks that the chain
  // has a camera at the client's address (AddressSet's answer 88 30 0w FF: w − 1 cameras).
  // Discards what was pending on the link first.
  void initialize();
  // Pan-tilt drive to an absolute position; returns once the camera acknowledged it (the
  // socket), not when it arrives. Throws ViscaError on a refusal, ViscaTimeout.
  int move_to(int pan_level, int tilt_level, int16_t pan, int16_t tilt);
  // The current pan and tilt in the model's units.
  std::pair<int16_t, int16_t> position();
  // Reads and drops whatever arrives until the link has been quiet for `quiet`.
  void drain(std::chrono::milliseconds quiet);

  int camera() const { return camera_; }
  ByteLink& link() { return link_; }
  const PacketSplitter::Stats& stats() const { return splitter_.stats(); }
  uint64_t timeouts() const { return timeouts_; }
  uint64_t error_replies() const { return error_replies_; }  // refusals other than canceled
  uint64_t completions() const { return completions_; }
  uint64_t cancellations() const { return cancellations_; }
  uint64_t stray_replies() const { return stray_; }  // packets that answered nothing asked

 private:
  std::string where() const;
  bool pump(std::chrono::milliseconds timeout);

  ByteLink& link_;
  int camera_;
  std::chrono::milliseconds reply_timeout_;
  int attempts_;
  PacketSplitter splitter_;
  uint64_t timeouts_ = 0, error_replies_ = 0, completions_ = 0, cancellations_ = 0, stray_ = 0;
};

}  // namespace saccade::device::visca
