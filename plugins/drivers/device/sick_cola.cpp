// The SICK CoLa-A protocol: framing, numbers, the LMDscandata parser and encoder, and the
// request/answer client (see sick_cola.hpp).
#include "sick_cola.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdio>
#include <utility>

namespace saccade::device::cola {

namespace {

std::string join(const std::vector<std::string>& tokens) {
  std::string s;
  for (const std::string& t : tokens) {
    if (!s.empty()) s += ' ';
    s += t;
  }
  return s;
}

// The first two tokens (type and name), without splitting a whole scan.
std::pair<std::string_view, std::string_view> head(std::string_view body) {
  std::string_view parts[2];
  size_t at = 0;
  for (std::string_view& part : parts) {
    at = body.find_first_not_of(' ', at);
    if (at == std::string_view::npos) break;
    const size_t end = std::min(body.find(' ', at), body.size());
    part = body.substr(at, end - at);
    at = end;
  }
  return {parts[0], parts[1]};
}

bool is_scan(std::string_view body) {
  const auto [type, name] = head(body);
  return (type == "sSN" || type == "sRA") && name == "LMDscandata";
}

// A field of a scan telegram that is missing or does not read; caught by parse_scan_data.
struct Unreadable {
  std::string why;
};

// Reads the fields of a telegram in order, naming the field and the token when one fails.
class FieldReader {
 public:
  explicit FieldReader(std::string_view body) : tokens_(split_tokens(body)) {}
  bool at_end() const { return next_ == tokens_.size(); }
  size_t left() const { return tokens_.size() - next_; }
  size_t position() const { return next_ + 1; }  // 1-based, as one counts tokens by eye

  std::string_view token(std::string_view field) {
    if (at_end())
      throw Unreadable{"the telegram ends before the " + std::string(field) + " (token " +
                       std::to_string(position()) + ")"};
    return tokens_[next_++];
  }
  int64_t number(std::string_view field, int bits, bool is_signed = false) {
    const size_t at = position();
    const std::string_view t = token(field);
    if (const auto v = parse_number(t, bits, is_signed)) return *v;
    throw Unreadable{std::string(field) + ": '" + std::string(t) + "' is not " +
                     (is_signed ? "a signed " : "an unsigned ") + std::to_string(bits) +
                     "-bit number (token " + std::to_string(at) + ")"};
  }
  float real(std::string_view field) {
    const size_t at = position();
    const std::string_view t = token(field);
    if (const auto v = parse_float_hex(t)) return *v;
    throw Unreadable{std::string(field) + ": '" + std::string(t) +
                     "' is not a float in hex (token " + std::to_string(at) + ")"};
  }
  bool flag(std::string_view field) {
    const size_t at = position();
    const int64_t v = number(field, 8);
    if (v > 1)
      throw Unreadable{std::string(field) + ": " + std::to_string(v) +
                       " is neither 0 nor 1 (token " + std::to_string(at) + ")"};
    return v == 1;
  }
  std::string rest() const {
    std::string s;
    for (size_t k = next_; k < tokens_.size() && s.size() < 60; ++k)
      s += (s.empty() ? "" : " ") + std::string(tokens_[k]);
    return s;
  }

 private:
  std::vector<std::string_view> tokens_;
  size_t next_ = 0;
};

Channel read_channel(FieldReader& in, int value_bits, const std::string& label) {
  Channel c;
  c.name = std::string(in.token(label + " name"));
  const std::string& n = c.name;
  c.scale = in.real(n + " scale factor");
  c.offset = in.real(n + " scale offset");
  c.start_angle = int32_t(in.number(n + " start angle", 32, true));
  c.step = uint16_t(in.number(n + " angular step", 16));
  const size_t count = size_t(in.number(n + " number of data", 16));
  if (count > in.left())
    throw Unreadable{n + ": " + std::to_string(count) + " readings announced, " +
                     std::to_string(in.left()) + " tokens follow"};
  c.raw.reserve(count);
  for (size_t k = 0; k < count; ++k) {
    const size_t at = in.position();
    const std::string_view t = in.token(n);
    const auto v = parse_number(t, value_bits, false);
    if (!v)
      throw Unreadable{n + " reading " + std::to_string(k + 1) + ": '" + std::string(t) +
                       "' is not an unsigned " + std::to_string(value_bits) +
                       "-bit number (token " + std::to_string(at) + ")"};
    c.raw.push_back(uint32_t(*v));
  }
  return c;
}

void write_channel(std::string& out, const Channel& c, int value_bits) {
  if (c.name.empty() || c.name.find_first_of(" \x02\x03") != std::string::npos)
    throw std::invalid_argument("LMDscandata: channel name '" + c.name +
                                "' is not one token (DIST1, RSSI1, …)");
  if (c.raw.size() > 0xFFFF)
    throw std::invalid_argument("LMDscandata: channel " + c.name + " has " +
                                std::to_string(c.raw.size()) + " readings (at most 65535)");
  out += ' ' + c.name + ' ' + float_to_hex(c.scale) + ' ' + float_to_hex(c.offset) + ' ' +
         to_hex(c.start_angle) + ' ' + to_hex(c.step) + ' ' + to_hex(int64_t(c.raw.size()));
  const uint32_t limit = value_bits == 8 ? 0xFF : 0xFFFF;
  for (size_t k = 0; k < c.raw.size(); ++k) {
    if (c.raw[k] > limit)
      throw std::invalid_argument("LMDscandata: channel " + c.name + " reading " +
                                  std::to_string(k + 1) + " is " + std::to_string(c.raw[k]) +
                                  ", more than " + std::to_string(value_bits) + " bits");
    out += ' ' + to_hex(c.raw[k]);
  }
}

const char* scan_config_status(int64_t status) {
  switch (status) {
    case 1: return "frequency error";
    case 2: return "resolution error";
    case 3: return "frequency and resolution error";
    case 4: return "scan area error";
    case 5: return "other error";
    default: return "unknown status";
  }
}

std::string decimal(double value) {
  char s[32];
  std::snprintf(s, sizeof s, "%g", value);
  return s;
}

// One request and its answer, for reading the answer's arguments and for the messages.
struct Exchange {
  std::string where, request;
  std::vector<std::string> answer;

  std::string context() const {
    return where + ": '" + request + "' answered '" + join(answer) + "'";
  }
  // The answer's token `index` as a number; throws ColaBadReply.
  int64_t number(size_t index, int bits, std::string_view what, bool is_signed = false) const {
    if (index >= answer.size())
      throw ColaBadReply(context() + ": no " + std::string(what) + " (argument " +
                         std::to_string(index - 1) + ")");
    const auto v = parse_number(answer[index], bits, is_signed);
    if (!v)
      throw ColaBadReply(context() + ": the " + std::string(what) + " '" + answer[index] +
                         "' is not " + (is_signed ? "a signed " : "an unsigned ") +
                         std::to_string(bits) + "-bit number");
    return *v;
  }
  [[noreturn]] void refuse(const std::string& why, int64_t code) const {
    throw ColaError(context() + ": " + why, uint32_t(code));
  }
};

}  // namespace

// --- framing -----------------------------------------------------------------------------------

std::vector<uint8_t> frame(std::string_view body) {
  if (body.size() > kMaxBody)
    throw std::invalid_argument("CoLa-A telegram of " + std::to_string(body.size()) +
                                " bytes (at most " + std::to_string(kMaxBody) + ")");
  if (body.find_first_of("\x02\x03") != std::string_view::npos)
    throw std::invalid_argument("CoLa-A telegram '" + std::string(body.substr(0, 40)) +
                                "' holds STX or ETX in its body");
  std::vector<uint8_t> out;
  out.reserve(body.size() + 2);
  out.push_back(kStx);
  out.insert(out.end(), body.begin(), body.end());
  out.push_back(kEtx);
  return out;
}

void FrameSplitter::feed(const uint8_t* data, size_t size, Clock::time_point now) {
  const auto start_frame = [&] {
    in_frame_ = true;
    overlong_ = false;
    current_.clear();
    started_ = now;
  };
  const uint8_t* const end = data + size;
  for (const uint8_t* p = data; p < end;) {
    if (!in_frame_) {
      const uint8_t* stx = std::find(p, end, kStx);
      stats_.garbage_bytes += uint64_t(stx - p);
      if (stx == end) return;
      start_frame();
      p = stx + 1;
      continue;
    }
    const uint8_t* mark = std::find_if(p, end, [](uint8_t b) { return b == kStx || b == kEtx; });
    if (!overlong_) {
      const size_t run = size_t(mark - p);
      if (run > kMaxBody - current_.size()) {
        ++stats_.overlong;
        overlong_ = true;
        current_.clear();
      } else {
        current_.append(reinterpret_cast<const char*>(p), run);
      }
    }
    if (mark == end) return;
    if (*mark == kStx) {
      if (!overlong_) ++stats_.truncated;
      start_frame();
    } else {
      if (!overlong_) {
        ready_.push_back(Frame{std::move(current_), started_});
        ++stats_.frames;
      }
      current_.clear();
      in_frame_ = false;
      overlong_ = false;
    }
    p = mark + 1;
  }
}

std::optional<Frame> FrameSplitter::next() {
  if (ready_.empty()) return std::nullopt;
  Frame f = std::move(ready_.front());
  ready_.pop_front();
  return f;
}

void FrameSplitter::clear() {
  current_.clear();
  in_frame_ = false;
  overlong_ = false;
  ready_.clear();
}

// --- tokens and numbers ------------------------------------------------------------------------

std::vector<std::string_view> split_tokens(std::string_view body) {
  std::vector<std::string_view> tokens;
  size_t at = 0;
  while ((at = body.find_first_not_of(' ', at)) != std::string_view::npos) {
    const size_t end = std::min(body.find(' ', at), body.size());
    tokens.push_back(body.substr(at, end - at));
    at = end;
  }
  return tokens;
}

std::optional<int64_t> parse_number(std::string_view token, int bits, bool is_signed) {
  if (bits < 1 || bits > 32 || token.empty()) return std::nullopt;
  const int64_t span = int64_t(1) << bits;
  if (token[0] == '+' || token[0] == '-') {
    // from_chars of an unsigned type takes no sign, so "+-1" and "++1" fail here.
    const std::string_view digits = token.substr(1);
    uint64_t magnitude = 0;
    const auto [end, ec] =
        std::from_chars(digits.data(), digits.data() + digits.size(), magnitude, 10);
    if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size() ||
        magnitude > uint64_t(span))
      return std::nullopt;
    const int64_t value = token[0] == '-' ? -int64_t(magnitude) : int64_t(magnitude);
    const int64_t lowest = is_signed ? -span / 2 : 0;
    const int64_t highest = is_signed ? span / 2 - 1 : span - 1;
    if (value < lowest || value > highest) return std::nullopt;
    return value;
  }
  if (token.size() > 8) return std::nullopt;
  uint64_t value = 0;
  const auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), value, 16);
  if (ec != std::errc() || end != token.data() + token.size() || value >= uint64_t(span))
    return std::nullopt;
  if (is_signed && value >= uint64_t(span / 2)) return int64_t(value) - span;
  return int64_t(value);
}

std::string to_hex(int64_t value, int bits) {
  if (bits < 1 || bits > 32)
    throw std::invalid_argument("CoLa-A number of " + std::to_string(bits) +
                                " bits (1 to 32)");
  const int64_t span = int64_t(1) << bits;
  // Out of the width, the two's complement would silently write another number.
  if (value < -span / 2 || value >= span)
    throw std::invalid_argument("CoLa-A: " + std::to_string(value) + " does not fit " +
                                std::to_string(bits) + " bits");
  char s[24];
  std::snprintf(s, sizeof s, "%llX",
                static_cast<unsigned long long>(value < 0 ? value + span : value));
  return s;
}

std::string to_signed_decimal(int64_t value) {
  char s[24];
  std::snprintf(s, sizeof s, "%+lld", static_cast<long long>(value));
  return s;
}

std::optional<float> parse_float_hex(std::string_view token) {
  // Leading zeros may be left out, as in every other number (offset "0").
  const auto bits = parse_number(token, 32, false);
  if (!bits) return std::nullopt;
  return std::bit_cast<float>(uint32_t(*bits));
}

std::string float_to_hex(float value) {
  char s[16];
  std::snprintf(s, sizeof s, "%08X", static_cast<unsigned>(std::bit_cast<uint32_t>(value)));
  return s;
}

std::string describe_error(uint32_t code) {
  // SICK's SOPAS error codes, as the telegram listings number them.
  switch (code) {
    case 0x1: return "access denied (method: wrong user level)";
    case 0x2: return "unknown method";
    case 0x3: return "unknown variable";
    case 0x4: return "local condition failed (a value out of its range)";
    case 0x5: return "invalid data";
    case 0x6: return "unknown error";
    case 0x7: return "buffer overflow";
    case 0x8: return "buffer underflow (more data expected)";
    case 0x9: return "unknown type";
    case 0xA: return "access denied (variable: write not allowed at this user level)";
    case 0xB: return "unknown command for the name server";
    case 0xC: return "unknown CoLa command";
    case 0xD: return "server busy";
    case 0xE: return "flex array out of bounds";
    case 0xF: return "unknown event";
    case 0x10: return "CoLa-A value overflow";
    case 0x11: return "CoLa-A invalid character";
    default: return "error code " + std::to_string(code);
  }
}

// --- scan data ---------------------------------------------------------------------------------

const Channel* ScanData::channel(std::string_view name) const {
  for (const auto* list : {&channels16, &channels8})
    for (const Channel& c : *list)
      if (c.name == name) return &c;
  return nullptr;
}

bool ScanData::is_8bit(const Channel* c) const {
  return std::any_of(channels8.begin(), channels8.end(),
                     [c](const Channel& own) { return &own == c; });
}

std::optional<ScanData> parse_scan_data(std::string_view body, std::string* why) {
  if (!is_scan(body)) {
    const auto [type, name] = head(body);
    if (why)
      *why = "'" + std::string(type) + " " + std::string(name) +
             "' is not a scan telegram (sRA or sSN LMDscandata)";
    return std::nullopt;
  }
  FieldReader in(body);
  in.token("command type");
  in.token("command name");
  ScanData s;
  try {
    s.version = uint16_t(in.number("version", 16));
    s.device_number = uint16_t(in.number("device number", 16));
    s.serial_number = uint32_t(in.number("serial number", 32));
    in.number("device status (first byte)", 8);
    s.device_status = uint8_t(in.number("device status", 8));
    s.telegram_counter = uint16_t(in.number("telegram counter", 16));
    s.scan_counter = uint16_t(in.number("scan counter", 16));
    s.time_since_start_us = uint32_t(in.number("time since start-up", 32));
    s.time_of_transmission_us = uint32_t(in.number("time of transmission", 32));
    in.number("input status (first byte)", 8);
    in.number("input status (second byte)", 8);
    in.number("output status (first byte)", 8);
    in.number("output status (second byte)", 8);
    in.number("reserved byte A", 16);  // the layer angle on multi-layer scanners
    s.scan_frequency = uint32_t(in.number("scanning frequency", 32));
    s.measurement_frequency = uint32_t(in.number("measurement frequency", 32));
    const int64_t encoders = in.number("number of encoders", 16);
    for (int64_t k = 0; k < encoders; ++k) {
      in.number("encoder position", 32);
      in.number("encoder speed", 16, true);
    }
    for (int width : {16, 8}) {
      const std::string label = std::to_string(width) + "-bit channel";
      const int64_t count = in.number("number of " + label + "s", 16);
      auto& channels = width == 16 ? s.channels16 : s.channels8;
      for (int64_t k = 0; k < count; ++k)
        channels.push_back(read_channel(in, width, label + " " + std::to_string(k + 1)));
    }
    // Scanners and firmware differ in how many of the trailing flags they send; each block
    // left out is absent.
    if (in.at_end()) return s;
    if (in.flag("position flag")) {
      for (const char* field : {"X position", "Y position", "Z position", "X rotation",
                                "Y rotation", "Z rotation"})
        in.real(field);
      in.number("rotation type", 8);
      in.number("transmit device name flag", 8);
    }
    if (in.at_end()) return s;
    if (in.flag("device name flag")) in.token("device name");
    if (in.at_end()) return s;
    if (in.flag("comment flag")) in.token("comment");
    if (in.at_end()) return s;
    if (in.flag("time flag")) {
      s.year = uint16_t(in.number("year", 16));
      s.month = uint8_t(in.number("month", 8));
      s.day = uint8_t(in.number("day", 8));
      s.hour = uint8_t(in.number("hour", 8));
      s.minute = uint8_t(in.number("minute", 8));
      s.second = uint8_t(in.number("second", 8));
      s.microsecond = uint32_t(in.number("microsecond", 32));
      s.has_time = true;
    }
    if (in.at_end()) return s;
    if (in.flag("event flag")) {
      in.token("event type");
      in.number("event encoder position", 32);
      in.number("event time", 32);
      in.number("event angle", 32, true);
    }
    if (!in.at_end())
      throw Unreadable{std::to_string(in.left()) + " tokens left over after the event flag: '" +
                       in.rest() + "'"};
  } catch (const Unreadable& e) {
    if (why) *why = e.why;
    return std::nullopt;
  }
  return s;
}

std::string encode_scan_data(const ScanData& s, std::string_view type) {
  std::string out = std::string(type) + " LMDscandata";
  for (int64_t v : {int64_t(s.version), int64_t(s.device_number), int64_t(s.serial_number),
                    int64_t(0), int64_t(s.device_status), int64_t(s.telegram_counter),
                    int64_t(s.scan_counter), int64_t(s.time_since_start_us),
                    int64_t(s.time_of_transmission_us)})
    out += ' ' + to_hex(v);
  out += " 0 0 0 0 0";  // input and output status, reserved byte A
  out += ' ' + to_hex(s.scan_frequency) + ' ' + to_hex(s.measurement_frequency);
  out += " 0";  // no encoders
  out += ' ' + to_hex(int64_t(s.channels16.size()));
  for (const Channel& c : s.channels16) write_channel(out, c, 16);
  out += ' ' + to_hex(int64_t(s.channels8.size()));
  for (const Channel& c : s.channels8) write_channel(out, c, 8);
  out += " 0 0 0";  // no position, device name, comment
  if (s.has_time) {
    out += " 1";
    for (int64_t v : {int64_t(s.year), int64_t(s.month), int64_t(s.day), int64_t(s.hour),
                      int64_t(s.minute), int64_t(s.second), int64_t(s.microsecond)})
      out += ' ' + to_hex(v);
  } else {
    out += " 0";
  }
  out += " 0";  // no event
  return out;
}

std::vector<float> distances_m(const Channel& distance) {
  std::vector<float> out;
  out.reserve(distance.raw.size());
  for (uint32_t raw : distance.raw)
    out.push_back(raw == 0 ? 0.0f
                           : float((double(raw) * distance.scale + distance.offset) / 1000.0));
  return out;
}

std::vector<float> remission_unit(const Channel& remission, bool eight_bit) {
  const double full = eight_bit ? 255.0 : 65535.0;
  std::vector<float> out;
  out.reserve(remission.raw.size());
  for (uint32_t raw : remission.raw) out.push_back(float(std::min(1.0, double(raw) / full)));
  return out;
}

// --- client ------------------------------------------------------------------------------------

ColaClient::ColaClient(ByteLink& link, std::chrono::milliseconds reply_timeout, int tries)
    : link_(link), reply_timeout_(reply_timeout), tries_(std::max(1, tries)) {}

std::string ColaClient::where() const { return "SICK CoLa-A scanner at " + link_.address().text; }

bool ColaClient::pump(std::chrono::milliseconds timeout) {
  uint8_t buffer[16384];
  const size_t n = link_.read_some(buffer, sizeof buffer, timeout);
  if (n == 0) return false;
  splitter_.feed(buffer, n, Clock::now());
  return true;
}

std::vector<std::string> ColaClient::request(std::string_view body, std::string_view answer_type) {
  const auto [type, name] = head(body);
  if (name.empty())
    throw std::invalid_argument("CoLa-A request '" + std::string(body) +
                                "' has no variable or method name");
  const std::vector<uint8_t> bytes = frame(body);
  for (int attempt = 0; attempt < tries_; ++attempt) {
    link_.write_all(bytes.data(), bytes.size(), reply_timeout_);
    const auto deadline = Clock::now() + reply_timeout_;
    for (;;) {
      while (auto f = splitter_.next()) {
        const auto [got_type, got_name] = head(f->body);
        if (got_type == answer_type && got_name == name) {
          std::vector<std::string> answer;
          for (std::string_view t : split_tokens(f->body)) answer.emplace_back(t);
          return answer;
        }
        if (got_type == "sFA") {
          ++errors_;
          const auto code = parse_number(got_name, 32, false);
          const std::string context =
              where() + ": '" + std::string(body) + "' answered '" + f->body + "'";
          if (!code) throw ColaBadReply(context + ": an error without a readable code");
          throw ColaError(context + ": " + describe_error(uint32_t(*code)), uint32_t(*code));
        }
        if (is_scan(f->body)) {
          if (auto scan = parse_scan_data(f->body))
            scans_.push({std::move(*scan), f->first_byte});
          else
            ++bad_scans_;
          continue;
        }
        ++stray_;
      }
      const auto now = Clock::now();
      if (now >= deadline) break;
      pump(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now) +
           std::chrono::milliseconds(1));
    }
    ++timeouts_;
  }
  throw ColaTimeout(where() + ": no reply to '" + std::string(body) + "' within " +
                    std::to_string(reply_timeout_.count()) + " ms, " + std::to_string(tries_) +
                    " tries (is the scanner powered, and does this port speak CoLa-A, not the "
                    "binary CoLa-B?)");
}

void ColaClient::login(int level, std::string_view hash) {
  char level_text[16];
  std::snprintf(level_text, sizeof level_text, "%02d", level);
  const std::string body = "sMN SetAccessMode " + std::string(level_text) + " " + std::string(hash);
  const Exchange x{where(), body, request(body, "sAN")};
  const int64_t granted = x.number(2, 8, "result");
  if (granted != 1)
    x.refuse("access level " + std::to_string(level) + " refused (is the password hash right?)",
             granted);
}

ColaClient::ScanConfig ColaClient::scan_config() {
  const std::string body = "sRN LMPscancfg";
  const Exchange x{where(), body, request(body, "sRA")};
  ScanConfig c;
  c.frequency = uint32_t(x.number(2, 32, "scanning frequency"));
  // Scanners with several sectors list each one's resolution, start and stop; the first is
  // the one a single-sector setup uses.
  if (x.number(3, 16, "number of sectors") < 1) throw ColaBadReply(x.context() + ": no sector");
  c.resolution = uint32_t(x.number(4, 32, "angular resolution"));
  c.start = int32_t(x.number(5, 32, "start angle", true));
  c.stop = int32_t(x.number(6, 32, "stop angle", true));
  return c;
}

void ColaClient::set_scan_config(uint32_t frequency, uint32_t resolution, int32_t start,
                                 int32_t stop) {
  const std::string body = "sMN mLMPsetscancfg " + to_signed_decimal(frequency) + " +1 " +
                           to_signed_decimal(resolution) + " " + to_signed_decimal(start) + " " +
                           to_signed_decimal(stop);
  const Exchange x{where(), body, request(body, "sAN")};
  const int64_t status = x.number(2, 32, "status");
  if (status != 0)
    x.refuse("the scanner refused " + decimal(frequency / 100.0) + " Hz at " +
                 decimal(resolution / 10000.0) + "°: " + scan_config_status(status) +
                 " (status " + std::to_string(status) + ")",
             status);
}

void ColaClient::set_output_range(uint32_t resolution, int32_t start, int32_t stop) {
  request("sWN LMPoutputRange 1 " + to_hex(resolution) + " " + to_hex(start) + " " + to_hex(stop),
          "sWA");
}

void ColaClient::set_data_content(bool remission) {
  request(std::string("sWN LMDscandatacfg 01 00 ") + (remission ? "1" : "0") +
              " 1 0 00 00 0 0 0 0 +1",
          "sWA");
}

void ColaClient::start_measurement() {
  const std::string body = "sMN LMCstartmeas";
  const Exchange x{where(), body, request(body, "sAN")};
  const int64_t status = x.number(2, 8, "status");
  if (status != 0)
    x.refuse("measurement not started (status " + std::to_string(status) + ")", status);
}

void ColaClient::run() {
  const std::string body = "sMN Run";
  const Exchange x{where(), body, request(body, "sAN")};
  const int64_t applied = x.number(2, 8, "result");
  if (applied != 1) x.refuse("the settings were not applied", applied);
}

int ColaClient::device_state() {
  const std::string body = "sRN SCdevicestate";
  const Exchange x{where(), body, request(body, "sRA")};
  return int(x.number(2, 8, "state"));
}

void ColaClient::set_streaming(bool on) {
  const std::string body = std::string("sEN LMDscandata ") + (on ? "1" : "0");
  const Exchange x{where(), body, request(body, "sEA")};
  const int64_t state = x.number(2, 8, "subscription state");
  if (state != (on ? 1 : 0))
    x.refuse(std::string("continuous output not switched ") + (on ? "on" : "off"), state);
}

std::optional<ColaClient::Scan> ColaClient::read_scan(std::chrono::milliseconds timeout) {
  auto collect = [&] {
    while (auto f = splitter_.next()) {
      if (!is_scan(f->body)) {
        ++stray_;
        continue;
      }
      if (scans_.stale(f->first_byte)) continue;  // began before the last drain()
      if (auto scan = parse_scan_data(f->body))
        scans_.push({std::move(*scan), f->first_byte});
      else
        ++bad_scans_;
    }
  };
  return scans_.wait(timeout, collect, [&](std::chrono::milliseconds t) { pump(t); });
}

void ColaClient::drain() {
  while (pump(std::chrono::milliseconds(0))) {
  }
  while (splitter_.next()) {
  }
  scans_.drained();
}

void ColaClient::reset() {
  splitter_.clear();
  scans_.clear();
}

}  // namespace saccade::device::cola
