// The SICK LMS 2xx telegram protocol: CRC-16, framing, the streaming decoder, request builders,
// reply parsers and encoders, and the request/reply client (see sick_lms2xx.hpp).
#include "sick_lms2xx.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace saccade::device::lms2xx {

namespace {

uint16_t le16(const std::vector<uint8_t>& d, size_t at) {
  return uint16_t(d[at] | (uint16_t(d[at + 1]) << 8));
}
void put16(std::vector<uint8_t>& d, uint16_t v) {
  d.push_back(uint8_t(v & 0xFF));
  d.push_back(uint8_t(v >> 8));
}
std::string hex(uint8_t b) {
  char s[8];
  std::snprintf(s, sizeof s, "0x%02X", b);
  return s;
}
bool fail(std::string* why, const std::string& text) {
  if (why) *why = text;
  return false;
}

}  // namespace

bool status_is_error(uint8_t status) {
  const uint8_t cls = status & kStatusClassMask;
  return cls == kStatusError || cls == kStatusFatal || (status & kStatusImplausible) != 0;
}

std::string describe_status(uint8_t status) {
  static const char* classes[] = {"ok", "info", "warning", "error", "fatal error",
                                  "class 5", "class 6", "class 7"};
  std::string s = classes[status & kStatusClassMask];
  if (status & kStatusImplausible) s += ", implausible measured values";
  if (status & kStatusPollution) s += ", front screen polluted";
  return s + " (status " + hex(status) + ")";
}

uint16_t crc16(const uint8_t* data, size_t size) {
  uint16_t crc = 0;
  uint8_t previous = 0;
  for (size_t k = 0; k < size; ++k) {
    const uint8_t current = data[k];
    if (crc & 0x8000)
      crc = uint16_t(((crc & 0x7FFF) << 1) ^ 0x8005);
    else
      crc = uint16_t(crc << 1);
    crc ^= uint16_t(current | (uint16_t(previous) << 8));
    previous = current;
  }
  return crc;
}

std::optional<uint8_t> Telegram::status() const {
  if (data.empty()) return std::nullopt;
  return data.back();
}

std::vector<uint8_t> encode(const Telegram& t) {
  const size_t payload = 1 + t.data.size();
  if (payload > kMaxPayload)
    throw std::invalid_argument("LMS 2xx telegram: payload of " + std::to_string(payload) +
                                " bytes (at most " + std::to_string(kMaxPayload) + ")");
  std::vector<uint8_t> out;
  out.reserve(payload + 6);
  out.push_back(kStx);
  out.push_back(t.address);
  put16(out, uint16_t(payload));
  out.push_back(t.command);
  out.insert(out.end(), t.data.begin(), t.data.end());
  put16(out, crc16(out.data(), out.size()));
  return out;
}

// --- decoder ---------------------------------------------------------------------------------

void TelegramDecoder::feed(const uint8_t* data, size_t size, Clock::time_point now) {
  if (size == 0) return;
  buffer_.insert(buffer_.end(), data, data + size);
  arrival_.insert(arrival_.end(), size, now);
  last_byte_ = now;
  decode();
}

std::optional<DecodedItem> TelegramDecoder::next() {
  if (ready_.empty()) return std::nullopt;
  DecodedItem item = std::move(ready_.front());
  ready_.pop_front();
  return item;
}

void TelegramDecoder::expire(Clock::time_point now, std::chrono::milliseconds timeout) {
  if (buffer_.empty() || now - last_byte_ < timeout) return;
  // A frame that started and stopped: drop its STX and decode what follows it again.
  ++stats_.truncated;
  buffer_.pop_front();
  arrival_.pop_front();
  decode();
  // Whatever is left cannot complete either (no more bytes came): garbage.
  stats_.garbage_bytes += buffer_.size();
  buffer_.clear();
  arrival_.clear();
}

void TelegramDecoder::clear() {
  buffer_.clear();
  arrival_.clear();
  ready_.clear();
}

void TelegramDecoder::decode() {
  auto drop = [&](size_t n) {
    buffer_.erase(buffer_.begin(), buffer_.begin() + std::ptrdiff_t(n));
    arrival_.erase(arrival_.begin(), arrival_.begin() + std::ptrdiff_t(n));
  };
  // Frame length at `at` (STX there): 0 = not a plausible header, SIZE_MAX = header incomplete.
  auto frame_size = [&](size_t at) -> size_t {
    if (buffer_.size() < at + 4) return SIZE_MAX;
    const size_t length = size_t(buffer_[at + 2]) | (size_t(buffer_[at + 3]) << 8);
    if (length == 0 || length > kMaxPayload) return 0;
    return length + 6;
  };
  auto crc_ok = [&](size_t at, size_t size) {
    std::vector<uint8_t> frame(buffer_.begin() + std::ptrdiff_t(at),
                               buffer_.begin() + std::ptrdiff_t(at + size));
    const uint16_t wire = uint16_t(frame[size - 2] | (uint16_t(frame[size - 1]) << 8));
    return crc16(frame.data(), size - 2) == wire;
  };
  while (!buffer_.empty()) {
    const uint8_t first = buffer_.front();
    if (first != kStx) {
      if (first == kAck || first == kNak) {
        DecodedItem item;
        item.kind = first == kAck ? DecodedItem::Kind::ack : DecodedItem::Kind::nak;
        item.first_byte = arrival_.front();
        (first == kAck ? stats_.acks : stats_.naks)++;
        ready_.push_back(std::move(item));
      } else {
        ++stats_.garbage_bytes;
      }
      drop(1);
      continue;
    }
    const size_t size = frame_size(0);
    if (size == SIZE_MAX) return;  // wait for the header
    if (size == 0) {               // not a frame: the STX was garbage
      ++stats_.garbage_bytes;
      drop(1);
      continue;
    }
    if (buffer_.size() < size) return;  // wait for the rest
    if (crc_ok(0, size)) {
      DecodedItem item;
      item.first_byte = arrival_.front();
      item.telegram.address = buffer_[1];
      item.telegram.command = buffer_[4];
      item.telegram.data.assign(buffer_.begin() + 5, buffer_.begin() + std::ptrdiff_t(size - 2));
      ++stats_.telegrams;
      ready_.push_back(std::move(item));
      drop(size);
      continue;
    }
    // A wrong CRC: either this frame is damaged, or it was cut short and a later telegram
    // started inside it. Look for a valid telegram starting inside the window.
    size_t restart = 0;
    for (size_t at = 1; at < size; ++at) {
      if (buffer_[at] != kStx) continue;
      const size_t inner = frame_size(at);
      if (inner == 0) continue;
      if (inner == SIZE_MAX || buffer_.size() < at + inner) return;  // cannot decide yet
      if (crc_ok(at, inner)) {
        restart = at;
        break;
      }
    }
    if (restart > 0) {
      ++stats_.truncated;
      drop(restart);
    } else {
      ++stats_.bad_crc;
      drop(size);
    }
  }
}

// --- requests --------------------------------------------------------------------------------

std::vector<uint8_t> build_request(uint8_t command, const std::vector<uint8_t>& data,
                                   uint8_t address) {
  return encode(Telegram{address, command, data});
}

std::vector<uint8_t> build_installation_mode(std::string_view password) {
  if (password.size() != 8)
    throw std::invalid_argument("LMS 2xx setup password '" + std::string(password) +
                                "': it has 8 characters (the factory default is SICK_LMS)");
  std::vector<uint8_t> data(1 + password.size(), kModeInstallation);
  std::copy(password.begin(), password.end(), data.begin() + 1);
  return build_request(kCmdChangeMode, data);
}

std::vector<uint8_t> build_stream_ranges() {
  return build_request(kCmdChangeMode, {kModeStreamRanges});
}

std::vector<uint8_t> build_stop_stream() {
  return build_request(kCmdChangeMode, {kModeRequestOnly});
}

std::vector<uint8_t> build_stream_range_reflectance(uint16_t first, uint16_t last) {
  std::vector<uint8_t> data{kModeStreamRangeReflectance};
  put16(data, first);
  put16(data, last);
  return build_request(kCmdChangeMode, data);
}

uint8_t baud_mode(int baud) {
  switch (baud) {
    case 9600: return kModeBaud9600;
    case 19200: return kModeBaud19200;
    case 38400: return kModeBaud38400;
    case 500000: return kModeBaud500000;
    default:
      throw std::invalid_argument("LMS 2xx: baud " + std::to_string(baud) +
                                  " is not one the scanner has (9600, 19200, 38400, 500000)");
  }
}

std::vector<uint8_t> build_baud(int baud) {
  return build_request(kCmdChangeMode, {baud_mode(baud)});
}

std::vector<uint8_t> build_variant(int angle_deg, int resolution_centideg) {
  if (angle_deg != 180 && angle_deg != 100)
    throw std::invalid_argument("LMS 2xx variant: angle " + std::to_string(angle_deg) +
                                "° (the scanner has 100° and 180°)");
  if (resolution_centideg != 100 && resolution_centideg != 50 && resolution_centideg != 25)
    throw std::invalid_argument("LMS 2xx variant: resolution " +
                                std::to_string(resolution_centideg) +
                                " hundredths of a degree (the scanner has 100, 50 and 25)");
  std::vector<uint8_t> data;
  put16(data, uint16_t(angle_deg));
  put16(data, uint16_t(resolution_centideg));
  return build_request(kCmdSetVariant, data);
}

std::vector<uint8_t> build_status_request() { return build_request(kCmdRequestStatus, {}); }

int readings_for(int angle_deg, int resolution_centideg) {
  return angle_deg * 100 / resolution_centideg + 1;
}

int resolution_for_readings(int readings) {
  switch (readings) {
    case 181: return 100;
    case 361: return 50;
    case 721: return 25;
    default:
      throw std::invalid_argument("LMS 2xx: " + std::to_string(readings) +
                                  " readings over 180° (181, 361 or 721)");
  }
}

// --- replies ---------------------------------------------------------------------------------

float reading_to_m(uint16_t word, double unit_m) {
  const uint16_t value = word & 0x1FFF;
  if (value >= kFirstErrorCode) return 0.0f;
  return float(value * unit_m);
}

std::optional<ModeReply> parse_mode_reply(const Telegram& t, std::string* why) {
  if (t.command != kReplyChangeMode) {
    fail(why, "command " + hex(t.command) + " is not the mode reply 0xA0");
    return std::nullopt;
  }
  if (t.data.size() != 2) {
    fail(why, "mode reply with " + std::to_string(t.data.size()) + " data bytes (expected 2)");
    return std::nullopt;
  }
  return ModeReply{t.data[0], t.data[1]};
}

std::optional<VariantReply> parse_variant_reply(const Telegram& t, std::string* why) {
  if (t.command != kReplyVariant) {
    fail(why, "command " + hex(t.command) + " is not the variant reply 0xBB");
    return std::nullopt;
  }
  if (t.data.size() != 6) {
    fail(why, "variant reply with " + std::to_string(t.data.size()) + " data bytes (expected 6)");
    return std::nullopt;
  }
  return VariantReply{t.data[0] == 0x01, le16(t.data, 1), le16(t.data, 3), t.data[5]};
}

std::optional<MeasuredValues> parse_measured_values(const Telegram& t, std::string* why) {
  if (t.command != kReplyValues && t.command != kReplyRangeReflectance) {
    fail(why, "command " + hex(t.command) + " is not measured values (0xB0 or 0xC4)");
    return std::nullopt;
  }
  const std::vector<uint8_t>& d = t.data;
  if (d.size() < 3) {
    fail(why, "measured values of " + std::to_string(d.size()) + " bytes");
    return std::nullopt;
  }
  MeasuredValues v;
  const uint16_t count_word = le16(d, 0);
  const size_t count = count_word & 0x03FF;
  v.partial_scan = (count_word >> 11) & 0x03;
  switch (count_word >> 14) {
    case 0: v.unit_m = 0.01; break;
    case 1: v.unit_m = 0.001; break;
    case 2: v.unit_m = 0.1; break;
    default:
      fail(why, "measured values in unit code 3 (only cm, mm and dm are defined)");
      return std::nullopt;
  }
  size_t at = 2;
  const size_t after_ranges = at + 2 * count;
  const size_t expected = t.command == kReplyValues ? after_ranges + 1 : after_ranges + 6;
  if (d.size() < expected) {
    fail(why, std::to_string(count) + " readings announced, " + std::to_string(d.size()) +
                  " bytes of data");
    return std::nullopt;
  }
  v.range_m.resize(count);
  for (size_t k = 0; k < count; ++k, at += 2) v.range_m[k] = reading_to_m(le16(d, at), v.unit_m);
  if (t.command == kReplyRangeReflectance) {
    const size_t reflect_count = le16(d, at) & 0x03FF;
    v.first_index = le16(d, at + 2);
    const uint16_t last = le16(d, at + 4);
    at += 6;
    if (d.size() != at + reflect_count + 1) {
      fail(why, std::to_string(reflect_count) + " reflectance values announced in " +
                    std::to_string(d.size()) + " bytes of data");
      return std::nullopt;
    }
    if (reflect_count != size_t(last - v.first_index + 1) || v.first_index < 1 ||
        v.first_index - 1 + reflect_count > count) {
      fail(why, "reflectance subrange " + std::to_string(v.first_index) + ".." +
                    std::to_string(last) + " does not fit " + std::to_string(reflect_count) +
                    " values of " + std::to_string(count) + " readings");
      return std::nullopt;
    }
    v.reflectance.assign(count, 0.0f);
    for (size_t k = 0; k < reflect_count; ++k)
      v.reflectance[v.first_index - 1 + k] = float(d[at + k]) / 255.0f;
    at += reflect_count;
  } else if (d.size() != at + 1) {
    fail(why, std::to_string(count) + " readings announced in " + std::to_string(d.size()) +
                  " bytes of data");
    return std::nullopt;
  }
  v.status = d[at];
  return v;
}

// --- reply encoders --------------------------------------------------------------------------

std::vector<uint8_t> encode_reply(uint8_t reply_command, const std::vector<uint8_t>& data,
                                  uint8_t status, uint8_t scanner_address) {
  Telegram t{uint8_t(scanner_address | kReplyBit), reply_command, data};
  t.data.push_back(status);
  return encode(t);
}

std::vector<uint8_t> encode_mode_reply(uint8_t result, uint8_t status) {
  return encode_reply(kReplyChangeMode, {result}, status);
}

std::vector<uint8_t> encode_variant_reply(bool accepted, int angle_deg, int resolution_centideg,
                                          uint8_t status) {
  std::vector<uint8_t> data{uint8_t(accepted ? 0x01 : 0x00)};
  put16(data, uint16_t(angle_deg));
  put16(data, uint16_t(resolution_centideg));
  return encode_reply(kReplyVariant, data, status);
}

uint16_t range_to_word_cm(float range_m) {
  if (!(range_m > 0.0f)) return kNoEcho;
  const long cm = std::lround(double(range_m) * 100.0);
  if (cm <= 0 || cm >= kFirstErrorCode) return kNoEcho;
  return uint16_t(cm);
}

std::vector<uint8_t> encode_measured_values(const std::vector<float>& range_m,
                                            const std::vector<float>& reflectance,
                                            uint8_t status) {
  if (range_m.size() > 0x03FF)
    throw std::invalid_argument("LMS 2xx measured values: " + std::to_string(range_m.size()) +
                                " readings (at most 1023 fit the count word)");
  std::vector<uint8_t> data;
  const uint16_t count = uint16_t(range_m.size());  // unit bits 00: cm
  put16(data, count);
  for (float r : range_m) put16(data, range_to_word_cm(r));
  if (reflectance.empty()) return encode_reply(kReplyValues, data, status);
  if (reflectance.size() != range_m.size())
    throw std::invalid_argument("LMS 2xx measured values: " + std::to_string(reflectance.size()) +
                                " reflectance values for " + std::to_string(range_m.size()) +
                                " readings");
  put16(data, count);
  put16(data, 1);
  put16(data, count);
  for (float r : reflectance)
    data.push_back(uint8_t(std::clamp(std::lround(double(r) * 255.0), 0L, 255L)));
  return encode_reply(kReplyRangeReflectance, data, status);
}

// --- client ----------------------------------------------------------------------------------

LmsClient::LmsClient(ByteLink& link, std::chrono::milliseconds reply_timeout, int tries)
    : link_(link), reply_timeout_(reply_timeout), tries_(std::max(1, tries)) {}

std::string LmsClient::where() const { return "SICK LMS 2xx at " + link_.address().text; }

bool LmsClient::pump(std::chrono::milliseconds timeout) {
  uint8_t buffer[4096];
  const size_t n = link_.read_some(buffer, sizeof buffer, timeout);
  const auto now = Clock::now();
  if (n == 0) {
    // A frame whose bytes stopped coming is dead (even at 9600 Bd bytes come every ~1 ms).
    decoder_.expire(now, std::chrono::milliseconds(100));
    return false;
  }
  decoder_.feed(buffer, n, now);
  return true;
}

Telegram LmsClient::request(const std::vector<uint8_t>& bytes, uint8_t reply_command,
                            std::string_view what) {
  bool nak = false;
  for (int attempt = 0; attempt < tries_; ++attempt) {
    link_.write_all(bytes.data(), bytes.size(), reply_timeout_);
    const auto deadline = Clock::now() + reply_timeout_;
    nak = false;
    while (!nak) {
      while (auto item = decoder_.next()) {
        if (item->kind == DecodedItem::Kind::nak) {
          ++naks_;
          nak = true;
          break;
        }
        if (item->kind != DecodedItem::Kind::telegram) continue;
        Telegram& t = item->telegram;
        if (t.command == reply_command) return std::move(t);
        if (t.command == kReplyNotAcknowledged)
          throw LmsError(where() + ": " + std::string(what) + " not acknowledged (reply 0x92)");
        if (t.command == kReplyValues || t.command == kReplyRangeReflectance) {
          if (auto v = parse_measured_values(t))
            scans_.push({std::move(*v), item->first_byte});
          else
            ++bad_values_;
        }
      }
      if (nak) break;
      const auto now = Clock::now();
      if (now >= deadline) break;
      pump(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now) +
           std::chrono::milliseconds(1));
    }
    if (!nak) ++timeouts_;
  }
  if (nak)
    throw LmsError(where() + ": " + std::string(what) + " refused with NAK " +
                   std::to_string(tries_) + " times (a damaged request each time: check the "
                   "baud rate and the cable)");
  throw LmsTimeout(where() + ": no reply to " + std::string(what) + " within " +
                   std::to_string(reply_timeout_.count()) + " ms, " + std::to_string(tries_) +
                   " tries (is the scanner powered, the baud rate and the address right?)");
}

void LmsClient::change_mode(const std::vector<uint8_t>& bytes, std::string_view what) {
  const Telegram t = request(bytes, kReplyChangeMode, what);
  std::string why;
  const auto reply = parse_mode_reply(t, &why);
  if (!reply) throw LmsError(where() + ": " + std::string(what) + ": " + why);
  if (!reply->accepted())
    throw LmsError(where() + ": " + std::string(what) + " refused (" +
                   (reply->result == 0x01 ? "wrong password" : "scanner fault") + ", " +
                   describe_status(reply->status) + ")");
}

VariantReply LmsClient::set_variant(int angle_deg, int resolution_centideg) {
  const std::string what = "variant " + std::to_string(angle_deg) + "° / " +
                           std::to_string(resolution_centideg / 100.0).substr(0, 4) + "°";
  const Telegram t = request(build_variant(angle_deg, resolution_centideg), kReplyVariant, what);
  std::string why;
  const auto reply = parse_variant_reply(t, &why);
  if (!reply) throw LmsError(where() + ": " + what + ": " + why);
  return *reply;
}

std::optional<LmsClient::Scan> LmsClient::read_scan(std::chrono::milliseconds timeout) {
  auto collect = [&] {
    while (auto item = decoder_.next()) {
      if (item->kind != DecodedItem::Kind::telegram) continue;
      const Telegram& t = item->telegram;
      if (t.command != kReplyValues && t.command != kReplyRangeReflectance) continue;
      if (scans_.stale(item->first_byte)) continue;  // began before the last drain()
      if (auto v = parse_measured_values(t))
        scans_.push({std::move(*v), item->first_byte});
      else
        ++bad_values_;
    }
  };
  return scans_.wait(timeout, collect, [&](std::chrono::milliseconds t) { pump(t); });
}

void LmsClient::drain() {
  while (pump(std::chrono::milliseconds(0))) {
  }
  while (decoder_.next()) {
  }
  scans_.drained();
}

void LmsClient::reset() {
  decoder_.clear();
  scans_.clear();
}

}  // namespace saccade::device::lms2xx
