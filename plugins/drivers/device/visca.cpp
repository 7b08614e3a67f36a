// Sony VISCA: packets, replies, the camera models and the client's exchanges (see visca.hpp).
#include "visca.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

namespace saccade::device::visca {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// "81 09 06 12 FF", as the manuals write packets.
std::string hex(const std::vector<uint8_t>& bytes) {
  std::string s;
  for (uint8_t b : bytes) {
    char two[4];
    std::snprintf(two, sizeof two, "%02X", unsigned(b));
    if (!s.empty()) s += ' ';
    s += two;
  }
  return s;
}

void check_camera(int camera, const char* what) {
  if (camera < 1 || camera > 7)
    throw std::invalid_argument(std::string("VISCA ") + what + ": camera address " +
                                std::to_string(camera) + " is not 1..7");
}

void check_nibble(int value, const char* what, const char* field) {
  if (value < 0 || value > 0xF)
    throw std::invalid_argument(std::string("VISCA ") + what + ": " + field + " " +
                                std::to_string(value) + " is not 0..15");
}

uint8_t reply_header(int camera) { return uint8_t((camera + 8) << 4); }

// A terminator inside a packet means it is two packets (or none): not one to read.
bool one_packet(const std::vector<uint8_t>& packet) {
  return packet.size() >= 2 && packet.back() == kTerminator &&
         std::find(packet.begin(), packet.end() - 1, kTerminator) == packet.end() - 1;
}

milliseconds left_until(Clock::time_point deadline) {
  const auto left = deadline - Clock::now();
  if (left <= Clock::duration::zero()) return milliseconds(0);
  return std::chrono::ceil<milliseconds>(left);
}

// One command or inquiry and the wait for its answer, on the client's parts, which its members
// hand in (the header keeps them private; every exchange must treat late answers alike).
// VISCA answers carry no reference to what they answer, so an answer that comes late, or twice
// when both sends of a resent command are answered, would pass for the next exchange's: what is
// pending before a send, what comes in the pause before a resend and just after an answer to a
// resend is read and counted (completions, cancellations, late refusals, stray), never taken.
struct Exchange {
  ByteLink& link;
  PacketSplitter& splitter;
  std::function<bool(milliseconds)> pump;
  int camera;
  std::string where;
  milliseconds timeout;
  int attempts;
  uint64_t &timeouts, &error_replies, &completions, &cancellations, &stray;

  // Long enough for the tail of a late answer, short next to the timeout it follows.
  milliseconds quiet() const { return std::max(timeout / 4, milliseconds(10)); }

  static bool is_cancellation(const Reply& r) {
    return r.kind == Reply::Kind::error && r.error == kErrorCanceled && r.socket != 0;
  }

  // A packet that answers nothing being waited for.
  void background(const std::optional<Reply>& r) {
    const bool own = r && r->camera == camera;
    if (own && r->kind == Reply::Kind::completion)
      ++completions;
    else if (own && is_cancellation(*r))
      ++cancellations;
    else if (own && r->kind == Reply::Kind::error)
      ++error_replies;  // a late refusal of a command given up on: no one to throw to
    else
      ++stray;
  }

  // Reads until the link has been quiet for `wait` (at most 4× that), counting what came; with
  // no wait, what is pending now.
  void settle(milliseconds wait) {
    const auto until = Clock::now() + 4 * wait;
    for (int reads = 0;; ++reads) {
      while (auto p = splitter.next()) background(parse_reply(*p));
      const milliseconds left = left_until(until);
      // Bounded without a wait too: a device that never stops talking is not "pending".
      if (wait.count() == 0 ? reads >= 64 : left.count() == 0) return;
      if (!pump(std::min(wait, left))) return;
    }
  }

  [[noreturn]] void refused(const std::vector<uint8_t>& command, const std::vector<uint8_t>& packet,
                            const Reply& r) {
    ++error_replies;
    throw ViscaError(where + ": '" + hex(command) + "' refused: " + hex(packet) + " (" +
                         describe_error(r.error) + ")",
                     r.error);
  }

  // Sends `command` and hands each packet to `take` until it accepts one; what it does not take
  // is counted as background. On silence sends again, `attempts` sends in all.
  using Take = std::function<bool(const std::vector<uint8_t>&, const std::optional<Reply>&)>;
  void run(const std::vector<uint8_t>& command, const Take& take) {
    settle(milliseconds(0));  // answers still pending belong to an earlier exchange
    for (int attempt = 1; attempt <= attempts; ++attempt) {
      // A late answer to the last send, if it comes now, must not pass for this one's.
      if (attempt > 1) settle(quiet());
      link.write_all(command.data(), command.size(), timeout);
      const auto deadline = Clock::now() + timeout;
      for (;;) {
        while (auto p = splitter.next()) {
          const auto r = parse_reply(*p);
          if (!take(*p, r)) {
            background(r);
            continue;
          }
          // Two sends may both be answered: the other answer is not the next exchange's.
          if (attempt > 1) settle(quiet());
          return;
        }
        const milliseconds left = left_until(deadline);
        if (left.count() == 0) break;
        pump(left);
      }
      ++timeouts;
    }
    throw ViscaTimeout(where + ": no answer to '" + hex(command) + "' within " +
                       std::to_string(timeout.count()) + " ms, " + std::to_string(attempts) +
                       (attempts == 1 ? " try" : " tries") +
                       " (is the camera powered and wired, and the link at its baud rate?)");
  }
};

}  // namespace

std::string describe_error(uint8_t code) {
  switch (code) {
    case kErrorMessageLength: return "message length error";
    case kErrorSyntax: return "syntax error";
    case kErrorBufferFull: return "command buffer full";
    case kErrorCanceled: return "command canceled";
    case kErrorNoSocket: return "no socket";
    case kErrorNotExecutable: return "command not executable";
    default: {
      char s[16];
      std::snprintf(s, sizeof s, "error 0x%02X", unsigned(code));
      return s;
    }
  }
}

// --- models ------------------------------------------------------------------------------------

const Model& evi_d70() {
  static const Model m{"evi-d70", 0.075, 0.075, -2267, 2267, -400, 1200, 0x18, 0x17, 100, 90};
  return m;
}

const Model& evi_d31() {
  static const Model m{"evi-d31", 100.0 / 880, 25.0 / 300, -880, 880, -300, 300, 0x18, 0x14,
                       80, 50};
  return m;
}

std::optional<Model> model_named(std::string_view name) {
  for (const Model* m : {&evi_d70(), &evi_d31()})
    if (m->name == name) return *m;
  return std::nullopt;
}

int speed_level(double deg_per_s, int levels, double max_speed) {
  if (levels < 1 || !(max_speed > 0)) {
    char s[96];
    std::snprintf(s, sizeof s, "VISCA speed level: %d levels up to %g deg/s is no speed scale",
                  levels, max_speed);
    throw std::invalid_argument(s);
  }
  if (!(deg_per_s > 0)) return 1;
  const double exact = deg_per_s / max_speed * levels;
  if (exact >= levels) return levels;
  // A speed worked out from a level (L / levels · max) reads back a hair above L.
  return std::clamp(int(std::ceil(exact - 1e-9)), 1, levels);
}

// --- packets -----------------------------------------------------------------------------------

void put_nibbles(std::vector<uint8_t>& out, int16_t value) {
  const auto u = uint16_t(value);
  for (int shift : {12, 8, 4, 0}) out.push_back(uint8_t((u >> shift) & 0x0F));
}

std::optional<int16_t> read_nibbles(const uint8_t* four) {
  uint16_t u = 0;
  for (int k = 0; k < 4; ++k) {
    if (four[k] & 0xF0) return std::nullopt;
    u = uint16_t((u << 4) | four[k]);
  }
  return int16_t(u);
}

std::vector<uint8_t> address_set() { return {0x88, 0x30, 0x01, kTerminator}; }

std::vector<uint8_t> if_clear() { return {0x88, 0x01, 0x00, 0x01, kTerminator}; }

std::vector<uint8_t> pan_tilt_absolute(int camera, int pan_level, int tilt_level, int16_t pan,
                                       int16_t tilt) {
  check_camera(camera, "pan-tilt drive");
  for (const auto& [level, axis] : {std::pair{pan_level, "pan"}, std::pair{tilt_level, "tilt"}})
    if (level < 1 || level > 0x7F)
      throw std::invalid_argument(std::string("VISCA pan-tilt drive: ") + axis +
                                  " speed level " + std::to_string(level) + " is not 1..127");
  std::vector<uint8_t> out{uint8_t(0x80 | camera), 0x01, 0x06, 0x02, uint8_t(pan_level),
                           uint8_t(tilt_level)};
  put_nibbles(out, pan);
  put_nibbles(out, tilt);
  out.push_back(kTerminator);
  return out;
}

std::vector<uint8_t> pan_tilt_home(int camera) {
  check_camera(camera, "pan-tilt home");
  return {uint8_t(0x80 | camera), 0x01, 0x06, 0x04, kTerminator};
}

std::vector<uint8_t> position_inquiry(int camera) {
  check_camera(camera, "position inquiry");
  return {uint8_t(0x80 | camera), 0x09, 0x06, 0x12, kTerminator};
}

// --- splitting and parsing ---------------------------------------------------------------------

void PacketSplitter::feed(const uint8_t* data, size_t size) {
  if (taken_ > 0) {
    ready_.erase(ready_.begin(), ready_.begin() + std::ptrdiff_t(taken_));
    taken_ = 0;
  }
  for (size_t k = 0; k < size; ++k) {
    const uint8_t b = data[k];
    if (b == kTerminator) {
      if (overlong_) {
        overlong_ = false;  // the end of the dropped packet
      } else if (current_.empty()) {
        ++stats_.garbage_bytes;
      } else {
        current_.push_back(b);
        ready_.push_back(std::move(current_));
        current_.clear();
        ++stats_.packets;
      }
    } else if (overlong_) {
      continue;
    } else if (current_.size() + 1 >= kMaxPacket) {
      // This byte and the terminator still to come make it longer than any packet.
      ++stats_.overlong;
      overlong_ = true;
      current_.clear();
    } else {
      current_.push_back(b);
    }
  }
}

std::optional<std::vector<uint8_t>> PacketSplitter::next() {
  if (taken_ == ready_.size()) return std::nullopt;
  return std::move(ready_[taken_++]);
}

void PacketSplitter::clear() {
  current_.clear();
  overlong_ = false;
  ready_.clear();
  taken_ = 0;
}

std::optional<Reply> parse_reply(const std::vector<uint8_t>& packet) {
  if (!one_packet(packet)) return std::nullopt;
  const uint8_t header = packet[0];
  Reply r;
  const size_t n = packet.size();
  if (header == 0x88) {
    // Broadcast replies: AddressSet's 88 30 0w FF; IF_Clear's echo is `other`.
    r.camera = kBroadcast;
    if (n >= 3 && packet[1] == 0x30) {
      r.kind = Reply::Kind::address;
      r.data.assign(packet.begin() + 2, packet.end() - 1);
    }
    return r;
  }
  // The low nibble (the receiver, 0 for the controller) is not checked: a reply is a reply.
  if (!(header & 0x80) || (header >> 4) < 9) return std::nullopt;
  r.camera = (header >> 4) - 8;
  if (n < 3) return r;
  const uint8_t type = packet[1] & 0xF0;
  const int socket = packet[1] & 0x0F;
  if (packet[1] == 0x50) {
    // Also 90 50 FF: some cameras answer commands so; an inquiry answer with no data, not the
    // completion of a socket 0 that does not exist.
    r.kind = Reply::Kind::inquiry;
    r.data.assign(packet.begin() + 2, packet.end() - 1);
  } else if (n == 3 && (type == 0x40 || type == 0x50) && (socket == 1 || socket == 2)) {
    r.kind = type == 0x40 ? Reply::Kind::ack : Reply::Kind::completion;
    r.socket = socket;
  } else if (n == 4 && type == 0x60) {
    r.kind = Reply::Kind::error;
    r.socket = socket;
    r.error = packet[2];
  }
  return r;
}

std::optional<std::pair<int16_t, int16_t>> parse_position(const Reply& reply) {
  if (reply.kind != Reply::Kind::inquiry || reply.data.size() != 8) return std::nullopt;
  const auto pan = read_nibbles(reply.data.data());
  const auto tilt = read_nibbles(reply.data.data() + 4);
  if (!pan || !tilt) return std::nullopt;
  return std::pair{*pan, *tilt};
}

// --- server side -------------------------------------------------------------------------------

std::optional<Command> parse_command(const std::vector<uint8_t>& packet) {
  if (packet.size() < 3 || !one_packet(packet)) return std::nullopt;
  if (packet[0] < 0x81 || packet[0] > 0x88) return std::nullopt;
  return Command{packet[0] & 0x0F, std::vector<uint8_t>(packet.begin() + 1, packet.end() - 1)};
}

std::vector<uint8_t> encode_ack(int camera, int socket) {
  check_camera(camera, "acknowledge");
  check_nibble(socket, "acknowledge", "socket");
  return {reply_header(camera), uint8_t(0x40 | socket), kTerminator};
}

std::vector<uint8_t> encode_completion(int camera, int socket) {
  check_camera(camera, "completion");
  check_nibble(socket, "completion", "socket");
  return {reply_header(camera), uint8_t(0x50 | socket), kTerminator};
}

std::vector<uint8_t> encode_error(int camera, int socket, uint8_t code) {
  check_camera(camera, "error reply");
  check_nibble(socket, "error reply", "socket");
  if (code == kTerminator)
    throw std::invalid_argument("VISCA error reply: code 0xFF would end the packet");
  return {reply_header(camera), uint8_t(0x60 | socket), code, kTerminator};
}

std::vector<uint8_t> encode_inquiry_answer(int camera, const std::vector<uint8_t>& data) {
  check_camera(camera, "inquiry answer");
  if (data.size() + 3 > kMaxPacket)
    throw std::invalid_argument("VISCA inquiry answer: " + std::to_string(data.size()) +
                                " data bytes (at most " + std::to_string(kMaxPacket - 3) + ")");
  if (std::find(data.begin(), data.end(), kTerminator) != data.end())
    throw std::invalid_argument("VISCA inquiry answer: data '" + hex(data) +
                                "' holds the terminator FF");
  std::vector<uint8_t> out;
  out.reserve(data.size() + 3);
  out.push_back(reply_header(camera));
  out.push_back(0x50);
  out.insert(out.end(), data.begin(), data.end());
  out.push_back(kTerminator);
  return out;
}

std::vector<uint8_t> encode_position(int camera, int16_t pan, int16_t tilt) {
  std::vector<uint8_t> data;
  put_nibbles(data, pan);
  put_nibbles(data, tilt);
  return encode_inquiry_answer(camera, data);
}

// --- client ------------------------------------------------------------------------------------

ViscaClient::ViscaClient(ByteLink& link, int camera, std::chrono::milliseconds reply_timeout,
                         int attempts)
    : link_(link),
      camera_(camera),
      reply_timeout_(reply_timeout),
      attempts_(std::max(1, attempts)) {
  check_camera(camera, "client");
}

std::string ViscaClient::where() const {
  return "VISCA camera " + std::to_string(camera_) + " at " + link_.address().text;
}

bool ViscaClient::pump(std::chrono::milliseconds timeout) {
  uint8_t buffer[256];
  const size_t n = link_.read_some(buffer, sizeof buffer, timeout);
  if (n == 0) return false;
  splitter_.feed(buffer, n);
  return true;
}

void ViscaClient::initialize() {
  link_.discard_input();
  splitter_.clear();
  Exchange x{link_, splitter_, [this](milliseconds t) { return pump(t); }, camera_, where(),
             reply_timeout_, attempts_, timeouts_, error_replies_, completions_, cancellations_,
             stray_};
  const std::vector<uint8_t> set = address_set();
  int cameras = 0;
  std::vector<uint8_t> answer;
  x.run(set, [&](const std::vector<uint8_t>& packet, const std::optional<Reply>& r) {
    // 88 30 0w FF: the last camera numbered itself w − 1.
    if (!r || r->kind != Reply::Kind::address || r->data.size() != 1 || r->data[0] < 1 ||
        r->data[0] > 8)
      return false;
    cameras = r->data[0] - 1;
    answer = packet;
    return true;
  });
  // Not a ViscaError: nothing was refused, the client's address is wrong for this chain.
  if (cameras < camera_)
    throw std::runtime_error(where() + ": the chain has " + std::to_string(cameras) +
                             (cameras == 1 ? " camera" : " cameras") + ", none at address " +
                             std::to_string(camera_) + " (AddressSet '" + hex(set) +
                             "' answered '" + hex(answer) + "')");
  const std::vector<uint8_t> clear = if_clear();
  x.run(clear, [&](const std::vector<uint8_t>& packet, const std::optional<Reply>&) {
    return packet == clear;  // each camera passes it on; the one that reaches us is the answer
  });
}

int ViscaClient::move_to(int pan_level, int tilt_level, int16_t pan, int16_t tilt) {
  const std::vector<uint8_t> command = pan_tilt_absolute(camera_, pan_level, tilt_level, pan, tilt);
  Exchange x{link_, splitter_, [this](milliseconds t) { return pump(t); }, camera_, where(),
             reply_timeout_, attempts_, timeouts_, error_replies_, completions_, cancellations_,
             stray_};
  int socket = 0;
  x.run(command, [&](const std::vector<uint8_t>& packet, const std::optional<Reply>& r) {
    if (!r || r->camera != camera_) return false;
    if (r->kind == Reply::Kind::ack) {
      socket = r->socket;
      return true;
    }
    // A cancellation is of the earlier move this one replaces, not a refusal of this one.
    if (r->kind == Reply::Kind::error && !Exchange::is_cancellation(*r))
      x.refused(command, packet, *r);
    return false;
  });
  return socket;
}

std::pair<int16_t, int16_t> ViscaClient::position() {
  const std::vector<uint8_t> command = position_inquiry(camera_);
  Exchange x{link_, splitter_, [this](milliseconds t) { return pump(t); }, camera_, where(),
             reply_timeout_, attempts_, timeouts_, error_replies_, completions_, cancellations_,
             stray_};
  std::pair<int16_t, int16_t> at{};
  x.run(command, [&](const std::vector<uint8_t>& packet, const std::optional<Reply>& r) {
    if (!r || r->camera != camera_) return false;
    if (r->kind == Reply::Kind::error && !Exchange::is_cancellation(*r))
      x.refused(command, packet, *r);
    const auto position = parse_position(*r);
    if (!position) return false;  // another inquiry's answer, or unreadable nibbles: stray
    at = *position;
    return true;
  });
  return at;
}

void ViscaClient::drain(std::chrono::milliseconds quiet) {
  const auto until = Clock::now() + 4 * quiet;
  while (pump(std::min(quiet, left_until(until))) && left_until(until).count() > 0) {
  }
  splitter_.clear();
}

}  // namespace saccade::device::visca
