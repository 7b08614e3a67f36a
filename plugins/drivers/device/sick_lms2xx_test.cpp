// Tests of the SICK LMS 2xx telegram protocol: the CRC-16 and every request builder against
// telegrams quoted from the LMS 2xx telegram listing and public drivers, replies from the
// listing, measured values built by hand, encode/decode round trips, and the streaming
// decoder's resynchronisation (garbage, bad CRC, a telegram cut short, one that stops), and the
// client against a scripted scanner on loopback (NAK then retry, silence then timeout, the scans
// streamed during a request kept, drain).
#include "sick_lms2xx.hpp"

#include "loopback_server.hpp"

#include <doctest/doctest.h>

#include <atomic>
#include <sstream>
#include <thread>
#include <string>
#include <vector>

namespace {

using namespace saccade::device::lms2xx;
using Bytes = std::vector<uint8_t>;

Bytes hex_bytes(const std::string& text) {
  std::istringstream in(text);
  Bytes out;
  for (std::string b; in >> b;) out.push_back(uint8_t(std::stoul(b, nullptr, 16)));
  return out;
}

std::vector<DecodedItem> decode_all(TelegramDecoder& decoder, const Bytes& bytes,
                                    bool one_by_one = false) {
  if (one_by_one)
    for (uint8_t b : bytes) decoder.feed(&b, 1);
  else
    decoder.feed(bytes.data(), bytes.size());
  std::vector<DecodedItem> items;
  while (auto item = decoder.next()) items.push_back(std::move(*item));
  return items;
}

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

}  // namespace

TEST_CASE("lms2xx: request builders give the telegrams of the listing, CRC included") {
  // Quoted in the telegram listing and in public LMS 2xx drivers (the 9600 Bd telegram is the
  // well-known "02 00 02 00 20 42 52 08"; 180°/1° is "… 3B B4 00 64 00 97 49").
  CHECK(build_baud(9600) == hex_bytes("02 00 02 00 20 42 52 08"));
  CHECK(build_baud(19200) == hex_bytes("02 00 02 00 20 41 51 08"));
  CHECK(build_baud(38400) == hex_bytes("02 00 02 00 20 40 50 08"));
  CHECK(build_baud(500000) == hex_bytes("02 00 02 00 20 48 58 08"));
  CHECK(build_stream_ranges() == hex_bytes("02 00 02 00 20 24 34 08"));
  CHECK(build_stop_stream() == hex_bytes("02 00 02 00 20 25 35 08"));
  CHECK(build_status_request() == hex_bytes("02 00 01 00 31 15 12"));
  CHECK(build_variant(180, 100) == hex_bytes("02 00 05 00 3B B4 00 64 00 97 49"));
  CHECK(build_variant(180, 50) == hex_bytes("02 00 05 00 3B B4 00 32 00 3B 1F"));
  CHECK(build_variant(100, 25) == hex_bytes("02 00 05 00 3B 64 00 19 00 E7 72"));
  // Setup mode: 0x20 0x00 and the password "SICK_LMS" in ASCII.
  CHECK(build_installation_mode() ==
        hex_bytes("02 00 0A 00 20 00 53 49 43 4B 5F 4C 4D 53 BE C5"));
  // Range + reflectance for readings 1..181: 0x20 0x50, 01 00, B5 00. Its CRC, worked by hand
  // from the listing's routine on a telegram of this shape, agrees with crc16.
  const Bytes rr = build_stream_range_reflectance(1, 181);
  CHECK(Bytes(rr.begin(), rr.end() - 2) == hex_bytes("02 00 06 00 20 50 01 00 B5 00"));
  CHECK(crc16(rr.data(), rr.size() - 2) == uint16_t(rr[rr.size() - 2] | rr.back() << 8));

  CHECK_THROWS_WITH_AS(build_baud(57600), doctest::Contains("9600, 19200, 38400, 500000"),
                       std::invalid_argument);
  CHECK_THROWS_AS(build_variant(90, 100), std::invalid_argument);
  CHECK_THROWS_AS(build_variant(180, 10), std::invalid_argument);
  CHECK_THROWS_AS(build_installation_mode("SICK"), std::invalid_argument);
  CHECK(readings_for(180, 100) == 181);
  CHECK(readings_for(180, 50) == 361);
  CHECK(readings_for(100, 25) == 401);
  CHECK(resolution_for_readings(721) == 25);
}

TEST_CASE("lms2xx: CRC-16 of replies in the listing; the mode reply parsed") {
  // The listing's reply to a mode change from a scanner at address 0 and at address 1.
  for (const char* text : {"02 80 03 00 A0 00 10 16 0A", "02 81 03 00 A0 00 10 36 1A"}) {
    const Bytes frame = hex_bytes(text);
    CHECK(crc16(frame.data(), frame.size() - 2) == uint16_t(frame[frame.size() - 2] | frame.back() << 8));
  }
  CHECK(encode_mode_reply(0x00, 0x10) == hex_bytes("02 80 03 00 A0 00 10 16 0A"));
  TelegramDecoder decoder;
  const auto items = decode_all(decoder, hex_bytes("06 02 80 03 00 A0 00 10 16 0A"));
  REQUIRE(items.size() == 2);
  CHECK(items[0].kind == DecodedItem::Kind::ack);
  REQUIRE(items[1].kind == DecodedItem::Kind::telegram);
  const Telegram& t = items[1].telegram;
  CHECK(t.address == 0x80);
  CHECK(t.is_reply());
  CHECK(t.command == kReplyChangeMode);
  const auto reply = parse_mode_reply(t);
  REQUIRE(reply);
  CHECK(reply->accepted());
  CHECK(reply->status == 0x10);
  CHECK(decoder.stats().acks == 1);
  CHECK(decoder.stats().garbage_bytes == 0);
  std::string why;
  CHECK_FALSE(parse_variant_reply(t, &why));
  CHECK(why.find("0xBB") != std::string::npos);
}

TEST_CASE("lms2xx: variant reply and measured values written by hand") {
  const Bytes variant = encode_variant_reply(true, 180, 50, 0x00);
  // BB, accepted 01, B4 00 (180), 32 00 (0.5°), status 00.
  CHECK(Bytes(variant.begin(), variant.end() - 2) == hex_bytes("02 80 07 00 BB 01 B4 00 32 00 00"));
  TelegramDecoder decoder;
  auto items = decode_all(decoder, variant);
  REQUIRE(items.size() == 1);
  const auto v = parse_variant_reply(items[0].telegram);
  REQUIRE(v);
  CHECK(v->accepted);
  CHECK(v->angle_deg == 180);
  CHECK(v->resolution_centideg == 50);

  // 0xB0 in mm (unit bits 01 in the count word: 0x4003): 1234 mm; no echo (0x1FFF); 500 mm with
  // the field A flag (bit 13) set; status 0x02 (warning).
  Telegram b0{0x80, kReplyValues, hex_bytes("03 40 D2 04 FF 1F F4 21 02")};
  const auto values = parse_measured_values(b0);
  REQUIRE(values);
  CHECK(values->unit_m == doctest::Approx(0.001));
  REQUIRE(values->range_m.size() == 3);
  CHECK(values->range_m[0] == doctest::Approx(1.234));
  CHECK(values->range_m[1] == 0.0f);
  CHECK(values->range_m[2] == doctest::Approx(0.5));
  CHECK(values->reflectance.empty());
  CHECK(values->status == 0x02);
  CHECK_FALSE(status_is_error(values->status));
  CHECK(status_is_error(kStatusError));
  CHECK(status_is_error(kStatusImplausible));
  CHECK(describe_status(0x43) == "error, implausible measured values (status 0x43)");

  // 0xC4 in cm: 2 readings 250 cm and 1000 cm, reflectance of readings 1..2: 255 and 51.
  Telegram c4{0x80, kReplyRangeReflectance,
              hex_bytes("02 00 FA 00 E8 03 02 00 01 00 02 00 FF 33 00")};
  const auto rr = parse_measured_values(c4);
  REQUIRE(rr);
  CHECK(rr->range_m[0] == doctest::Approx(2.5));
  CHECK(rr->range_m[1] == doctest::Approx(10.0));
  REQUIRE(rr->reflectance.size() == 2);
  CHECK(rr->reflectance[0] == 1.0f);
  CHECK(rr->reflectance[1] == doctest::Approx(0.2));

  // Counts that do not match the length are refused with a reason.
  std::string why;
  Telegram short_b0{0x80, kReplyValues, hex_bytes("05 00 D2 04 00")};
  CHECK_FALSE(parse_measured_values(short_b0, &why));
  CHECK(why.find("5 readings announced") != std::string::npos);
  Telegram bad_subrange{0x80, kReplyRangeReflectance,
                        hex_bytes("02 00 FA 00 E8 03 02 00 02 00 03 00 FF 33 00")};
  CHECK_FALSE(parse_measured_values(bad_subrange, &why));
  CHECK(why.find("subrange") != std::string::npos);
}

TEST_CASE("lms2xx: measured values round trip within the cm quantization and 1/255") {
  std::vector<float> range, reflectance;
  for (int k = 0; k < 361; ++k) {
    range.push_back(k % 17 == 0 ? 0.0f : 0.3f + 0.0791f * float(k));
    reflectance.push_back(k % 17 == 0 ? 0.0f : float(k % 50) / 49.0f);
  }
  range[5] = 95.0f;  // beyond 81.90 m: no reading
  for (bool with_reflectance : {false, true}) {
    CAPTURE(with_reflectance);
    const Bytes bytes = encode_measured_values(range, with_reflectance ? reflectance
                                                                       : std::vector<float>{},
                                               kStatusOk);
    CHECK(bytes.size() == (with_reflectance ? 1 + 2 + 722 + 6 + 361 + 1 + 6u : 1 + 2 + 722 + 1 + 6u));
    TelegramDecoder decoder;
    const auto items = decode_all(decoder, bytes);
    REQUIRE(items.size() == 1);
    const auto v = parse_measured_values(items[0].telegram);
    REQUIRE(v);
    REQUIRE(v->range_m.size() == range.size());
    for (size_t k = 0; k < range.size(); ++k) {
      const float expected = k == 5 ? 0.0f : range[k];
      CHECK(std::abs(v->range_m[k] - expected) <= 0.005f + 1e-6f);
      if (with_reflectance) CHECK(std::abs(v->reflectance[k] - reflectance[k]) <= 0.5f / 255 + 1e-6f);
    }
    CHECK(v->reflectance.size() == (with_reflectance ? range.size() : 0u));
  }
}

TEST_CASE("lms2xx decoder: resynchronises after garbage, counts bad CRC and truncated frames") {
  const Bytes a = encode_mode_reply(0x00, 0x10);
  const Bytes b = encode_variant_reply(true, 180, 100, 0x00);
  for (bool one_by_one : {false, true}) {
    CAPTURE(one_by_one);
    SUBCASE("garbage, a stray STX with an impossible length, garbage between telegrams") {
      TelegramDecoder decoder;
      // 11 22 33: garbage; 02 00 00: an STX with length 0 (the STX and both length bytes are
      // garbage; 00 is not an STX); 44 55 between the telegrams.
      const auto items = decode_all(
          decoder, concat({hex_bytes("11 22 33 02 00 00 00"), a, hex_bytes("44 55"), b}),
          one_by_one);
      REQUIRE(items.size() == 2);
      CHECK(items[0].telegram.command == kReplyChangeMode);
      CHECK(items[1].telegram.command == kReplyVariant);
      CHECK(decoder.stats().garbage_bytes == 3 + 4 + 2);
      CHECK(decoder.stats().bad_crc == 0);
      CHECK(decoder.stats().telegrams == 2);
    }
    SUBCASE("a flipped data byte: bad CRC, the next telegram is read") {
      Bytes damaged = a;
      damaged[5] ^= 0x01;
      TelegramDecoder decoder;
      const auto items = decode_all(decoder, concat({damaged, b}), one_by_one);
      REQUIRE(items.size() == 1);
      CHECK(items[0].telegram.command == kReplyVariant);
      CHECK(decoder.stats().bad_crc == 1);
      CHECK(decoder.stats().truncated == 0);
    }
    SUBCASE("a telegram cut short by the next one: truncated, the next one is read") {
      // A long telegram (measured values) cut after 100 bytes, then a complete one.
      const Bytes values = encode_measured_values(std::vector<float>(181, 2.0f), {}, kStatusOk);
      TelegramDecoder decoder;
      const auto items =
          decode_all(decoder, concat({Bytes(values.begin(), values.begin() + 100), b, values}),
                     one_by_one);
      REQUIRE(items.size() == 2);
      CHECK(items[0].telegram.command == kReplyVariant);
      CHECK(items[1].telegram.command == kReplyValues);
      CHECK(decoder.stats().truncated == 1);
      CHECK(decoder.stats().bad_crc == 0);
    }
  }
  SUBCASE("a frame that stops: truncated once the timeout passes, not before") {
    TelegramDecoder decoder;
    const auto t0 = TelegramDecoder::Clock::now();
    decoder.feed(b.data(), 6, t0);
    CHECK(decoder.mid_frame());
    decoder.expire(t0 + std::chrono::milliseconds(50), std::chrono::milliseconds(100));
    CHECK(decoder.stats().truncated == 0);
    decoder.expire(t0 + std::chrono::milliseconds(150), std::chrono::milliseconds(100));
    CHECK(decoder.stats().truncated == 1);
    CHECK_FALSE(decoder.mid_frame());
    decoder.feed(a.data(), a.size(), t0 + std::chrono::milliseconds(160));
    const auto item = decoder.next();
    REQUIRE(item);
    CHECK(item->telegram.command == kReplyChangeMode);
  }
  SUBCASE("NAK bytes between telegrams are reported") {
    TelegramDecoder decoder;
    const auto items = decode_all(decoder, concat({hex_bytes("15"), a}));
    REQUIRE(items.size() == 2);
    CHECK(items[0].kind == DecodedItem::Kind::nak);
    CHECK(decoder.stats().naks == 1);
  }
}

namespace {

// A scripted scanner on a loopback port: the session gets each request telegram and answers.
struct ScriptedScanner {
  saccade::device::Faults faults{saccade::device::FaultSettings{}};
  saccade::device::LoopbackServer server{"tcp://127.0.0.1:0", faults};
  std::thread thread;
  std::atomic<int> requests{0};
  explicit ScriptedScanner(
      std::function<void(saccade::device::Connection&, const Telegram&, int)> answer) {
    thread = std::thread([this, answer] {
      server.run([this, answer](saccade::device::Connection& c) {
        TelegramDecoder decoder;
        uint8_t buffer[512];
        for (;;) {
          decoder.feed(buffer, c.read_some(buffer, sizeof buffer, std::chrono::milliseconds(100)));
          while (auto item = decoder.next())
            if (item->kind == DecodedItem::Kind::telegram) answer(c, item->telegram, requests++);
        }
      });
    });
  }
  ~ScriptedScanner() {
    server.stop();
    thread.join();
  }
};

}  // namespace

TEST_CASE("lms2xx client: NAK is retried, silence times out, streamed scans are kept") {
  using namespace std::chrono_literals;
  const Bytes scan = encode_measured_values({1.0f, 2.0f, 3.0f}, {0.2f, 0.4f, 0.6f}, kStatusOk);
  // First request: NAK. Second: a streamed scan, then ACK and the mode reply.
  ScriptedScanner scanner([&](saccade::device::Connection& c, const Telegram& t, int k) {
    if (t.command != kCmdChangeMode) return;
    if (k == 0) {
      c.reply(Bytes{kNak});
      return;
    }
    if (k == 1) c.send(scan.data(), scan.size());
    if (k <= 1) c.reply(concat({Bytes{kAck}, encode_mode_reply(0x00, 0x10)}));
    // Later requests: no answer.
  });
  saccade::device::ByteLink link(saccade::device::parse_link_address(scanner.server.address(), 9600));
  link.open(1000ms);
  LmsClient client(link, 200ms, 3);
  client.change_mode(build_stream_range_reflectance(1, 3), "range + reflectance");
  CHECK(client.naks() == 1);
  CHECK(scanner.requests == 2);
  // The scan that came before the reply is kept for read_scan.
  const auto kept = client.read_scan(100ms);
  REQUIRE(kept);
  CHECK(kept->values.range_m == std::vector<float>{1.0f, 2.0f, 3.0f});
  CHECK(kept->values.reflectance[1] == doctest::Approx(0.4).epsilon(0.005));
  CHECK_FALSE(client.read_scan(50ms));

  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH_AS(client.change_mode(build_stop_stream(), "continuous output off"),
                       doctest::Contains("no reply to continuous output off within 200 ms, 3 tries"),
                       LmsTimeout);
  CHECK(std::chrono::steady_clock::now() - start >= 600ms);
  CHECK(client.timeouts() == 3);
  CHECK(scanner.requests == 5);
}

TEST_CASE("lms2xx client: a refused mode change names the reason; drain drops pending scans") {
  using namespace std::chrono_literals;
  const Bytes scan = encode_measured_values({1.5f}, {}, kStatusOk);
  ScriptedScanner scanner([&](saccade::device::Connection& c, const Telegram& t, int) {
    if (t.command == kCmdChangeMode && t.data[0] == kModeInstallation) {
      c.reply(concat({Bytes{kAck}, encode_mode_reply(0x01, 0x00)}));  // wrong password
    } else if (t.command == kCmdRequestValues) {
      c.reply(concat({Bytes{kAck}, scan, scan}));
    }
  });
  saccade::device::ByteLink link(saccade::device::parse_link_address(scanner.server.address(), 9600));
  link.open(1000ms);
  LmsClient client(link, 300ms, 2);
  CHECK_THROWS_WITH_AS(client.change_mode(build_installation_mode("WRONG_PW"), "setup mode"),
                       doctest::Contains("setup mode refused (wrong password"), LmsError);
  const Bytes ask = build_request(kCmdRequestValues, {0x01});
  link.write_all(ask.data(), ask.size(), 300ms);
  std::this_thread::sleep_for(100ms);  // both scans are on the link now
  client.drain();
  CHECK_FALSE(client.read_scan(100ms));
  link.write_all(ask.data(), ask.size(), 300ms);
  const auto fresh = client.read_scan(500ms);
  REQUIRE(fresh);
  CHECK(fresh->values.range_m[0] == doctest::Approx(1.5));
}
