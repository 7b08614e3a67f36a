// Tests of the SICK CoLa-A protocol: numbers and floats against values worked by hand from the
// telegram listings' conventions, framing and the splitter's counting (fed whole and byte by
// byte), an LMS1xx scan telegram written by hand and its malformed variants, the encoder
// against a hand-written telegram, and the client against a scripted scanner on loopback (the
// exact request bodies, refusals, sFA, scans and strays during a request, timeouts, drain).
#include "sick_cola.hpp"

#include "scripted_device.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace saccade::device::cola;
using namespace std::chrono_literals;
using Bytes = std::vector<uint8_t>;

Bytes bytes_of(std::string_view text) { return Bytes(text.begin(), text.end()); }

Bytes stx_etx(std::string_view body) {
  Bytes out(body.size() + 2);
  out.front() = kStx;
  std::copy(body.begin(), body.end(), out.begin() + 1);
  out.back() = kEtx;
  return out;
}

std::vector<std::string> bodies(FrameSplitter& splitter) {
  std::vector<std::string> out;
  while (auto f = splitter.next()) out.push_back(f->body);
  return out;
}

// The LMS1xx-style telegram of the brief: 5 readings from −45° in 0.5° steps, DIST1 in mm
// (0, 1000, 2000, 4000, 500) and 8-bit RSSI1 (0, 255, 128, 16, 200), all five flags 0.
const std::string kLms1xxScan =
    "sSN LMDscandata 1 1 89A5B8 0 0 2F 30 5A2B1C 5A3E88 0 0 0 0 0 9C4 168 0 "
    "1 DIST1 3F800000 00000000 FFF92230 1388 5 0 3E8 7D0 FA0 1F4 "
    "1 RSSI1 3F800000 00000000 FFF92230 1388 5 0 FF 80 10 C8 0 0 0 0 0";

// The same scan up to the channels, for variants of what follows them.
const std::string kUpToChannels =
    "sSN LMDscandata 1 1 89A5B8 0 0 2F 30 5A2B1C 5A3E88 0 0 0 0 0 9C4 168 0 "
    "1 DIST1 3F800000 00000000 FFF92230 1388 5 0 3E8 7D0 FA0 1F4 "
    "1 RSSI1 3F800000 00000000 FFF92230 1388 5 0 FF 80 10 C8";

std::string why_not(const std::string& body) {
  std::string why;
  CHECK_FALSE(parse_scan_data(body, &why));
  return why;
}

}  // namespace

TEST_CASE("cola numbers: hex, two's complement of the width, decimal with a sign, ranges") {
  // Hex as the scanner writes it, either case.
  CHECK(parse_number("9C4", 32, false) == 2500);
  CHECK(parse_number("89A5B8", 32, false) == 9020856);
  CHECK(parse_number("1388", 16, false) == 5000);
  CHECK(parse_number("225510", 32, true) == 2250000);
  CHECK(parse_number("0", 8, false) == 0);
  CHECK(parse_number("FFF92230", 32, true) == -450000);
  CHECK(parse_number("fff92230", 32, true) == -450000);
  CHECK(parse_number("FFF92230", 32, false) == 4294517296);
  CHECK(parse_number("FFFFFFFF", 32, true) == -1);
  CHECK(parse_number("FFFFFFFF", 32, false) == 4294967295);
  CHECK(parse_number("FFFF", 16, true) == -1);
  CHECK(parse_number("FFFF", 16, false) == 65535);
  CHECK(parse_number("8000", 16, true) == -32768);
  CHECK(parse_number("7FFF", 16, true) == 32767);
  CHECK(parse_number("80", 8, true) == -128);
  CHECK(parse_number("FF", 8, false) == 255);
  CHECK(parse_number("000000FF", 8, false) == 255);  // leading zeros do not widen the value
  // Out of the width.
  CHECK_FALSE(parse_number("1FF", 8, false));
  CHECK_FALSE(parse_number("100", 8, true));
  CHECK_FALSE(parse_number("10000", 16, false));
  // Decimal with an explicit sign, as hosts send it.
  CHECK(parse_number("+2500", 32, false) == 2500);
  CHECK(parse_number("-450000", 32, true) == -450000);
  CHECK(parse_number("+2250000", 32, true) == 2250000);
  CHECK(parse_number("+0012", 16, false) == 12);
  CHECK(parse_number("-0", 8, false) == 0);
  CHECK(parse_number("-32768", 16, true) == -32768);
  CHECK(parse_number("+255", 8, false) == 255);
  CHECK(parse_number("-2147483648", 32, true) == -2147483648LL);
  CHECK_FALSE(parse_number("-1", 8, false));
  CHECK_FALSE(parse_number("-32769", 16, true));
  CHECK_FALSE(parse_number("+32768", 16, true));
  CHECK_FALSE(parse_number("+256", 8, false));
  CHECK_FALSE(parse_number("+4294967296", 32, false));
  CHECK_FALSE(parse_number("+99999999999999999999999", 32, false));
  // Not numbers.
  for (const char* text : {"", "+", "-", "+-1", "++1", "123456789", "000000001", "1G", "G",
                           " 1", "1 ", "0x10", "+1A", "1.5", "-FF"}) {
    CAPTURE(text);
    CHECK_FALSE(parse_number(text, 32, true));
    CHECK_FALSE(parse_number(text, 32, false));
  }
  // And back.
  CHECK(to_hex(2500) == "9C4");
  CHECK(to_hex(0) == "0");
  CHECK(to_hex(9020856) == "89A5B8");
  CHECK(to_hex(-450000) == "FFF92230");
  CHECK(to_hex(2250000) == "225510");
  CHECK(to_hex(-1, 16) == "FFFF");
  CHECK(to_hex(-128, 8) == "80");
  CHECK(to_hex(4294967295) == "FFFFFFFF");
  CHECK_THROWS_AS(to_hex(70000, 16), std::invalid_argument);
  CHECK_THROWS_AS(to_hex(-129, 8), std::invalid_argument);
  CHECK_THROWS_AS(to_hex(int64_t(1) << 32), std::invalid_argument);
  CHECK(to_signed_decimal(2500) == "+2500");
  CHECK(to_signed_decimal(-450000) == "-450000");
  CHECK(to_signed_decimal(0) == "+0");
}

TEST_CASE("cola floats in hex and the sFA error texts") {
  CHECK(parse_float_hex("3F800000") == 1.0f);
  CHECK(parse_float_hex("40000000") == 2.0f);
  CHECK(parse_float_hex("00000000") == 0.0f);
  CHECK(parse_float_hex("0") == 0.0f);
  CHECK(parse_float_hex("3F000000") == 0.5f);
  CHECK(parse_float_hex("BF800000") == -1.0f);
  CHECK(parse_float_hex("41200000") == 10.0f);  // exponent 3, mantissa 1.25
  CHECK(parse_float_hex("3dcccccd") == 0.1f);
  CHECK_FALSE(parse_float_hex(""));
  CHECK_FALSE(parse_float_hex("3F8000000"));
  CHECK_FALSE(parse_float_hex("1.0"));
  CHECK(float_to_hex(1.0f) == "3F800000");
  CHECK(float_to_hex(0.0f) == "00000000");
  CHECK(float_to_hex(0.1f) == "3DCCCCCD");
  CHECK(float_to_hex(-2.5f) == "C0200000");  // sign, exponent 128, mantissa 1.25

  CHECK(describe_error(1) == "access denied (method: wrong user level)");
  CHECK(describe_error(4) == "local condition failed (a value out of its range)");
  CHECK(describe_error(8) == "buffer underflow (more data expected)");
  CHECK(describe_error(0xA) == "access denied (variable: write not allowed at this user level)");
  CHECK(describe_error(0xC) == "unknown CoLa command");
  CHECK(describe_error(0x11) == "CoLa-A invalid character");
  CHECK(describe_error(0) == "error code 0");
  CHECK(describe_error(42) == "error code 42");
}

TEST_CASE("cola framing and tokens") {
  const Bytes expected{0x02, 's', 'R', 'N', ' ', 'S', 'C', 'd', 'e', 'v', 'i', 'c', 'e', 's',
                       't',  'a', 't', 'e', 0x03};
  CHECK(frame("sRN SCdevicestate") == expected);
  CHECK(frame("") == Bytes{0x02, 0x03});
  CHECK(frame(std::string(kMaxBody, 'x')).size() == kMaxBody + 2);
  CHECK_THROWS_AS(frame(std::string(kMaxBody + 1, 'x')), std::invalid_argument);
  CHECK_THROWS_AS(frame("sRN \x02"), std::invalid_argument);
  CHECK_THROWS_AS(frame("sRN \x03 x"), std::invalid_argument);

  using Tokens = std::vector<std::string_view>;
  CHECK(split_tokens("sAN SetAccessMode 1") == Tokens{"sAN", "SetAccessMode", "1"});
  CHECK(split_tokens("  sRN   SCdevicestate ") == Tokens{"sRN", "SCdevicestate"});
  CHECK(split_tokens("").empty());
  CHECK(split_tokens("   ").empty());
}

TEST_CASE("cola splitter: garbage, a telegram cut by the next STX, an overlong body") {
  // x y: garbage; "sAN Run 1"; z: garbage; "sEA LMD…" cut short by the next STX; a lone ETX
  // outside any frame: garbage; an overlong body ended by its ETX; q: garbage; a last telegram.
  Bytes stream = bytes_of("xy");
  const auto add = [&](const Bytes& b) { stream.insert(stream.end(), b.begin(), b.end()); };
  add(stx_etx("sAN Run 1"));
  add(bytes_of("z"));
  add(Bytes{kStx});
  add(bytes_of("sEA LMD"));
  add(stx_etx("sRA SCdevicestate 1"));
  add(Bytes{kEtx});
  add(stx_etx(std::string(kMaxBody + 1, 'a')));
  add(bytes_of("q"));
  add(stx_etx(std::string(kMaxBody, 'b')));  // exactly the limit: kept
  add(stx_etx("sWA LMPoutputRange"));
  SUBCASE("the counts, fed whole and byte by byte") {
    for (bool one_by_one : {false, true}) {
      CAPTURE(one_by_one);
      FrameSplitter splitter;
      if (one_by_one)
        for (uint8_t b : stream) splitter.feed(&b, 1);
      else
        splitter.feed(stream.data(), stream.size());
      const auto got = bodies(splitter);
      REQUIRE(got.size() == 4);
      CHECK(got[0] == "sAN Run 1");
      CHECK(got[1] == "sRA SCdevicestate 1");
      CHECK(got[2] == std::string(kMaxBody, 'b'));
      CHECK(got[3] == "sWA LMPoutputRange");
      CHECK(splitter.stats().frames == 4);
      CHECK(splitter.stats().garbage_bytes == 5);  // x y z ETX q
      CHECK(splitter.stats().truncated == 1);
      CHECK(splitter.stats().overlong == 1);
      CHECK_FALSE(splitter.mid_frame());
    }
  }
  SUBCASE("an overlong body without ETX is dropped up to the next STX") {
    FrameSplitter splitter;
    const Bytes flood(kMaxBody + 100, 'g');
    splitter.feed(Bytes{kStx}.data(), 1);
    splitter.feed(flood.data(), flood.size());
    CHECK(splitter.stats().overlong == 1);
    CHECK(splitter.mid_frame());
    const Bytes next = stx_etx("sAN Run 1");
    splitter.feed(next.data(), next.size());
    CHECK(bodies(splitter) == std::vector<std::string>{"sAN Run 1"});
    CHECK(splitter.stats().truncated == 0);
    CHECK(splitter.stats().garbage_bytes == 0);
  }
  SUBCASE("the time of a frame is that of the chunk holding its STX; clear forgets") {
    using Clock = FrameSplitter::Clock;
    const Clock::time_point t0 = Clock::now(), t1 = t0 + 5ms, t2 = t0 + 9ms;
    const Bytes a = stx_etx("sSN LMDscandata 1"), b = stx_etx("sAN Run 1");
    FrameSplitter splitter;
    splitter.feed(a.data(), 4, t0);
    CHECK(splitter.mid_frame());
    CHECK_FALSE(splitter.next());
    Bytes rest(a.begin() + 4, a.end());
    rest.push_back(kStx);  // b's STX in the same chunk as a's end
    splitter.feed(rest.data(), rest.size(), t1);
    splitter.feed(b.data() + 1, b.size() - 1, t2);
    auto first = splitter.next();
    auto second = splitter.next();
    REQUIRE(first);
    REQUIRE(second);
    CHECK(first->body == "sSN LMDscandata 1");
    CHECK(first->first_byte == t0);
    CHECK(second->body == "sAN Run 1");
    CHECK(second->first_byte == t1);
    splitter.feed(a.data(), 4, t2);
    splitter.clear();
    CHECK_FALSE(splitter.mid_frame());
    splitter.feed(a.data() + 4, a.size() - 4, t2);  // the rest of a cleared frame: garbage
    CHECK_FALSE(splitter.next());
    CHECK(splitter.stats().garbage_bytes == a.size() - 4);
  }
}

TEST_CASE("cola scan: an LMS1xx telegram written by hand") {
  std::string why;
  const auto scan = parse_scan_data(kLms1xxScan, &why);
  REQUIRE_MESSAGE(scan, why);
  CHECK(scan->version == 1);
  CHECK(scan->device_number == 1);
  CHECK(scan->serial_number == 9020856);
  CHECK(scan->device_status == 0);
  CHECK(scan->telegram_counter == 47);
  CHECK(scan->scan_counter == 48);
  CHECK(scan->time_since_start_us == 5909276);
  CHECK(scan->time_of_transmission_us == 5914248);
  CHECK(scan->scan_frequency == 2500);
  CHECK(scan->measurement_frequency == 360);
  CHECK_FALSE(scan->has_time);
  REQUIRE(scan->channels16.size() == 1);
  REQUIRE(scan->channels8.size() == 1);
  const Channel* dist = scan->channel("DIST1");
  const Channel* rssi = scan->channel("RSSI1");
  REQUIRE(dist);
  REQUIRE(rssi);
  CHECK(scan->channel("DIST2") == nullptr);
  CHECK_FALSE(scan->is_8bit(dist));
  CHECK(scan->is_8bit(rssi));
  CHECK_FALSE(scan->is_8bit(nullptr));
  CHECK(dist->scale == 1.0f);
  CHECK(dist->offset == 0.0f);
  CHECK(dist->start_angle == -450000);
  CHECK(dist->step == 5000);
  CHECK(dist->raw == std::vector<uint32_t>{0, 1000, 2000, 4000, 500});
  CHECK(distances_m(*dist) == std::vector<float>{0.0f, 1.0f, 2.0f, 4.0f, 0.5f});
  CHECK(rssi->start_angle == -450000);
  CHECK(rssi->raw == std::vector<uint32_t>{0, 255, 128, 16, 200});
  const auto remission = remission_unit(*rssi, scan->is_8bit(rssi));
  REQUIRE(remission.size() == 5);
  CHECK(remission[0] == 0.0f);
  CHECK(remission[1] == 1.0f);
  CHECK(remission[2] == doctest::Approx(128.0 / 255));
  CHECK(remission[3] == doctest::Approx(16.0 / 255));
  CHECK(remission[4] == doctest::Approx(200.0 / 255));
  // The same raw values on a 16-bit scale, and values beyond full scale clamped.
  Channel wide;
  wide.raw = {0, 65535, 32768, 70000};
  const auto wide_unit = remission_unit(wide, false);
  CHECK(wide_unit[1] == 1.0f);
  CHECK(wide_unit[2] == doctest::Approx(32768.0 / 65535));
  CHECK(wide_unit[3] == 1.0f);
  // A polled scan (sRA) reads the same.
  const auto polled = parse_scan_data("sRA" + kLms1xxScan.substr(3));
  REQUIRE(polled);
  CHECK(polled->channel("DIST1")->raw == dist->raw);
}

TEST_CASE("cola scan: a scale factor and offset, an encoder, every optional block, short ends") {
  // DIST1 at scale 2.0 with offset 10 mm: raw 500 → 1010 mm; raw 0 stays "no echo".
  // One encoder (position 1F4, speed FFFF = −1); position block, device name, comment,
  // time 2024-03-31 14:45:59.123456 (7E8 3 1F E 2D 3B 1E240) and an event block.
  const std::string body =
      "sSN LMDscandata 1 1 89A5B8 0 1 2F 30 5A2B1C 5A3E88 0 0 0 0 0 9C4 168 1 1F4 FFFF "
      "1 DIST1 40000000 41200000 FFF92230 1388 3 1F4 0 3E8 0 "
      "1 3F800000 0 0 0 0 0 0 0 1 LMS511 1 nodding 1 7E8 3 1F E 2D 3B 1E240 "
      "1 FSTP 3E8 5A3E88 FFF92230";
  std::string why;
  const auto scan = parse_scan_data(body, &why);
  REQUIRE_MESSAGE(scan, why);
  CHECK(scan->device_status == 1);
  CHECK(scan->channels8.empty());
  const Channel* dist = scan->channel("DIST1");
  REQUIRE(dist);
  CHECK(dist->scale == 2.0f);
  CHECK(dist->offset == 10.0f);
  CHECK(dist->raw == std::vector<uint32_t>{500, 0, 1000});
  const auto m = distances_m(*dist);
  REQUIRE(m.size() == 3);
  CHECK(m[0] == doctest::Approx(1.010));
  CHECK(m[1] == 0.0f);
  CHECK(m[2] == doctest::Approx(2.010));
  REQUIRE(scan->has_time);
  CHECK(scan->year == 2024);
  CHECK(scan->month == 3);
  CHECK(scan->day == 31);
  CHECK(scan->hour == 14);
  CHECK(scan->minute == 45);
  CHECK(scan->second == 59);
  CHECK(scan->microsecond == 123456);

  // Ends right after the channels, after the time block, after the event flag: all valid.
  const auto bare = parse_scan_data(kUpToChannels, &why);
  REQUIRE_MESSAGE(bare, why);
  CHECK_FALSE(bare->has_time);
  CHECK(bare->channel("RSSI1")->raw.size() == 5);
  const auto timed = parse_scan_data(kUpToChannels + " 0 0 0 1 7E8 1 2 3 4 5 6", &why);
  REQUIRE_MESSAGE(timed, why);
  CHECK(timed->has_time);
  CHECK(timed->microsecond == 6);
  CHECK(parse_scan_data(kUpToChannels + " 0 0", &why));
}

TEST_CASE("cola scan: malformed telegrams are refused with the reason") {
  // 9 readings announced where 5 follow (the telegram ends after DIST1).
  const std::string short_dist =
      "sSN LMDscandata 1 1 89A5B8 0 0 2F 30 5A2B1C 5A3E88 0 0 0 0 0 9C4 168 0 "
      "1 DIST1 3F800000 00000000 FFF92230 1388 9 0 3E8 7D0 FA0 1F4";
  CHECK(why_not(short_dist) == "DIST1: 9 readings announced, 5 tokens follow");
  // A count one too many swallows the next field: then the 8-bit channel count does not read.
  std::string one_more = kLms1xxScan;
  one_more.replace(one_more.find("1388 5"), 6, "1388 6");
  CHECK(why_not(one_more).find("number of 8-bit channels: 'RSSI1'") != std::string::npos);
  // A number that is not one, named by field and token.
  std::string bad_frequency = kLms1xxScan;
  bad_frequency.replace(bad_frequency.find("9C4"), 3, "9G4");
  CHECK(why_not(bad_frequency) ==
        "scanning frequency: '9G4' is not an unsigned 32-bit number (token 17)");
  // An 8-bit reading of 256.
  std::string wide_rssi = kLms1xxScan;
  wide_rssi.replace(wide_rssi.find(" FF 80"), 6, " 100 80");
  CHECK(why_not(wide_rssi).find("RSSI1 reading 2: '100'") != std::string::npos);
  // A start angle of 9 hex digits.
  std::string long_angle = kLms1xxScan;
  long_angle.replace(long_angle.find("FFF92230"), 8, "1FFF92230");
  CHECK(why_not(long_angle).find("DIST1 start angle") != std::string::npos);
  // Tokens left over after the event flag.
  CHECK(why_not(kLms1xxScan + " 7 8") == "2 tokens left over after the event flag: '7 8'");
  // A flag that is neither 0 nor 1, a time block cut short.
  CHECK(why_not(kUpToChannels + " 0 0 0 2").find("time flag: 2 is neither 0 nor 1") !=
        std::string::npos);
  CHECK(why_not(kUpToChannels + " 0 0 0 1 7E8 3").find("ends before the day") !=
        std::string::npos);
  // Not a scan telegram, or not one at all.
  CHECK(why_not("sAN LMDscandata 1 1") ==
        "'sAN LMDscandata' is not a scan telegram (sRA or sSN LMDscandata)");
  CHECK(why_not("sRA SCdevicestate 1").find("'sRA SCdevicestate'") != std::string::npos);
  CHECK(why_not("").find("not a scan telegram") != std::string::npos);
  CHECK(why_not("sSN LMDscandata").find("ends before the version") != std::string::npos);
  CHECK_FALSE(parse_scan_data("sSN LMDscandata 1"));  // without `why`
}

TEST_CASE("cola scan: the encoder writes the listing's order; round trip with the time block") {
  ScanData s;
  s.serial_number = 0x89A5B8;
  s.telegram_counter = 47;
  s.scan_counter = 48;
  s.time_since_start_us = 5909276;
  s.time_of_transmission_us = 5914248;
  s.scan_frequency = 2500;
  s.measurement_frequency = 360;
  s.channels16.push_back({"DIST1", 1.0f, 0.0f, -450000, 5000, {0, 1000, 2000, 4000, 500}});
  s.channels8.push_back({"RSSI1", 1.0f, 0.0f, -450000, 5000, {0, 255, 128, 16, 200}});
  CHECK(encode_scan_data(s) == kLms1xxScan);

  s.device_status = 2;
  s.has_time = true;
  s.year = 2024;
  s.month = 3;
  s.day = 31;
  s.hour = 14;
  s.minute = 45;
  s.second = 59;
  s.microsecond = 123456;
  s.channels16[0].scale = 2.0f;
  s.channels16.push_back({"DIST2", 1.0f, 0.5f, -450000, 5000, {65535, 1, 0, 7, 9}});
  const std::string polled = encode_scan_data(s, "sRA");
  CHECK(polled ==
        "sRA LMDscandata 1 1 89A5B8 0 2 2F 30 5A2B1C 5A3E88 0 0 0 0 0 9C4 168 0 "
        "2 DIST1 40000000 00000000 FFF92230 1388 5 0 3E8 7D0 FA0 1F4 "
        "DIST2 3F800000 3F000000 FFF92230 1388 5 FFFF 1 0 7 9 "
        "1 RSSI1 3F800000 00000000 FFF92230 1388 5 0 FF 80 10 C8 "
        "0 0 0 1 7E8 3 1F E 2D 3B 1E240 0");
  std::string why;
  const auto back = parse_scan_data(polled, &why);
  REQUIRE_MESSAGE(back, why);
  CHECK(back->serial_number == s.serial_number);
  CHECK(back->device_status == 2);
  CHECK(back->telegram_counter == 47);
  CHECK(back->time_of_transmission_us == 5914248);
  CHECK(back->has_time);
  CHECK(back->year == 2024);
  CHECK(back->second == 59);
  CHECK(back->microsecond == 123456);
  REQUIRE(back->channels16.size() == 2);
  for (size_t k = 0; k < 2; ++k) {
    const Channel &a = s.channels16[k], &b = back->channels16[k];
    CHECK(a.name == b.name);
    CHECK(a.scale == b.scale);
    CHECK(a.offset == b.offset);
    CHECK(a.start_angle == b.start_angle);
    CHECK(a.step == b.step);
    CHECK(a.raw == b.raw);
  }
  CHECK(back->channels8[0].raw == s.channels8[0].raw);

  ScanData bad = s;
  bad.channels8[0].raw[1] = 256;
  CHECK_THROWS_WITH_AS(encode_scan_data(bad), doctest::Contains("RSSI1 reading 2 is 256"),
                       std::invalid_argument);
  bad = s;
  bad.channels16[0].name = "DIST 1";
  CHECK_THROWS_AS(encode_scan_data(bad), std::invalid_argument);
}

namespace {

// A scanner played from a script: `answer` gets each request body (and its index).
struct ScriptedScanner : saccade::device::ScriptedDevice<FrameSplitter, std::string> {
  explicit ScriptedScanner(Answer answer)
      : ScriptedDevice(std::move(answer), [](const Frame& f) { return f.body; }) {}
};

void answer(saccade::device::Connection& c, std::string_view body) { c.reply(frame(body)); }

// The ColaError a call throws (and that it throws one).
template <class Call>
std::optional<ColaError> cola_error(Call&& call) {
  try {
    call();
  } catch (const ColaError& e) {
    return e;
  }
  return std::nullopt;
}

saccade::device::LinkAddress address_of(ScriptedScanner& scanner) {
  return saccade::device::parse_link_address(scanner.server.address(), 0);
}

}  // namespace

TEST_CASE("cola client: a setup sequence sends the listing's request bodies") {
  // Each request is answered only if its body is exactly the one written here.
  const std::vector<std::pair<std::string, std::string>> script = {
      {"sMN SetAccessMode 03 F4724744", "sAN SetAccessMode 1"},
      {"sRN LMPscancfg", "sRA LMPscancfg 9C4 1 1388 FFF92230 225510"},
      {"sMN mLMPsetscancfg +2500 +1 +5000 -450000 +2250000",
       "sAN mLMPsetscancfg 0 9C4 1 1388 FFF92230 225510"},
      {"sWN LMPoutputRange 1 1388 FFF92230 225510", "sWA LMPoutputRange"},
      {"sWN LMDscandatacfg 01 00 1 1 0 00 00 0 0 0 0 +1", "sWA LMDscandatacfg"},
      {"sWN LMDscandatacfg 01 00 0 1 0 00 00 0 0 0 0 +1", "sWA LMDscandatacfg"},
      {"sMN LMCstartmeas", "sAN LMCstartmeas 0"},
      {"sMN Run", "sAN Run 1"},
      {"sRN SCdevicestate", "sRA SCdevicestate 1"},
      {"sEN LMDscandata 1", "sEA LMDscandata 1"},
      {"sEN LMDscandata 0", "sEA LMDscandata 0"},
  };
  ScriptedScanner scanner([&](saccade::device::Connection& c, const std::string& body, int) {
    for (const auto& [request, reply] : script)
      if (body == request) answer(c, reply);
  });
  saccade::device::ByteLink link(address_of(scanner));
  link.open(1000ms);
  ColaClient client(link, 300ms, 1);
  client.login();
  const ColaClient::ScanConfig field = client.scan_config();
  CHECK(field.frequency == 2500);
  CHECK(field.resolution == 5000);
  CHECK(field.start == -450000);
  CHECK(field.stop == 2250000);
  client.set_scan_config(2500, 5000, -450000, 2250000);
  client.set_output_range(5000, -450000, 2250000);
  client.set_data_content(true);
  client.set_data_content(false);
  client.start_measurement();
  client.run();
  CHECK(client.device_state() == 1);
  client.set_streaming(true);
  client.set_streaming(false);
  const auto answer_tokens = client.request("sRN SCdevicestate", "sRA");
  CHECK(answer_tokens == std::vector<std::string>{"sRA", "SCdevicestate", "1"});
  std::vector<std::string> sent;
  for (const auto& step : script) sent.push_back(step.first);
  sent.push_back("sRN SCdevicestate");
  CHECK(scanner.received() == sent);
  CHECK(client.timeouts() == 0);
  CHECK(client.errors() == 0);
  CHECK(client.stray_telegrams() == 0);
  CHECK(client.stats().frames == sent.size());
}

TEST_CASE("cola client: refusals, sFA and unreadable answers name request, address, answer") {
  ScriptedScanner scanner([&](saccade::device::Connection& c, const std::string& body, int) {
    if (body == "sMN SetAccessMode 03 F4724744") answer(c, "sAN SetAccessMode 1");
    if (body == "sMN SetAccessMode 03 12345678") answer(c, "sAN SetAccessMode 0");
    if (body == "sRN SCdevicestate") answer(c, "sFA 3");
    if (body == "sRN LMPoutputRange") answer(c, "sFA 0A");
    if (body == "sMN LMCstartmeas") answer(c, "sAN LMCstartmeas 1");
    if (body == "sMN Run") answer(c, "sAN Run");
    if (body == "sEN LMDscandata 1") answer(c, "sEA LMDscandata X");
    if (body == "sRN LMPscancfg") answer(c, "sRA LMPscancfg 9C4 0");
  });
  saccade::device::ByteLink link(address_of(scanner));
  link.open(1000ms);
  ColaClient client(link, 300ms, 2);
  const std::string address = scanner.server.address();
  client.login();

  const auto refused = cola_error([&] { client.login(3, "12345678"); });
  REQUIRE(refused);
  CHECK(refused->code == 0);
  CHECK(std::string(refused->what()) ==
        "SICK CoLa-A scanner at " + address +
            ": 'sMN SetAccessMode 03 12345678' answered 'sAN SetAccessMode 0': access level 3 "
            "refused (is the password hash right?)");

  const auto unknown = cola_error([&] { client.device_state(); });
  REQUIRE(unknown);
  CHECK(unknown->code == 3);
  CHECK(std::string(unknown->what()) ==
        "SICK CoLa-A scanner at " + address +
            ": 'sRN SCdevicestate' answered 'sFA 3': unknown variable");
  const auto hex_code = cola_error([&] { client.request("sRN LMPoutputRange", "sRA"); });
  REQUIRE(hex_code);
  CHECK(hex_code->code == 10);
  CHECK(std::string(hex_code->what()).find("answered 'sFA 0A': access denied (variable: write "
                                           "not allowed at this user level)") != std::string::npos);
  CHECK(client.errors() == 2);

  const auto not_started = cola_error([&] { client.start_measurement(); });
  REQUIRE(not_started);
  CHECK(not_started->code == 1);
  CHECK(std::string(not_started->what()).find("'sAN LMCstartmeas 1': measurement not started") !=
        std::string::npos);

  CHECK_THROWS_WITH_AS(client.run(),
                       doctest::Contains("'sMN Run' answered 'sAN Run': no result (argument 1)"),
                       ColaBadReply);
  CHECK_THROWS_WITH_AS(client.set_streaming(true),
                       doctest::Contains("the subscription state 'X' is not"), ColaBadReply);
  CHECK_THROWS_WITH_AS(client.scan_config(),
                       doctest::Contains("answered 'sRA LMPscancfg 9C4 0': no sector"),
                       ColaBadReply);
  CHECK(client.timeouts() == 0);
  CHECK(scanner.received().size() == 8);  // each answered at the first try
}

TEST_CASE("cola client: a scan before the answer is kept, a stray counted, silence times out") {
  const std::string stray = "sRA LMPoutputRange 1 1388 FFF92230 225510";
  ScriptedScanner scanner([&](saccade::device::Connection& c, const std::string& body, int k) {
    if (body != "sRN SCdevicestate" || k > 0) return;  // later requests: silence
    const Bytes scan = frame(kLms1xxScan);
    c.send(scan.data(), scan.size());
    answer(c, stray);
    answer(c, "sSN LMDscandata 1 1");  // a scan that does not parse
    answer(c, "sRA SCdevicestate 1");
  });
  saccade::device::ByteLink link(address_of(scanner));
  link.open(1000ms);
  ColaClient client(link, 200ms, 3);
  CHECK(client.device_state() == 1);
  CHECK(client.stray_telegrams() == 1);
  CHECK(client.bad_scans() == 1);
  const auto kept = client.read_scan(100ms);
  REQUIRE(kept);
  CHECK(kept->data.telegram_counter == 47);
  CHECK(kept->data.channel("DIST1")->raw == std::vector<uint32_t>{0, 1000, 2000, 4000, 500});
  CHECK(kept->received <= ColaClient::Clock::now());
  CHECK_FALSE(client.read_scan(50ms));

  const std::string expected = "SICK CoLa-A scanner at " + scanner.server.address() +
                               ": no reply to 'sRN SCdevicestate' within 200 ms, 3 tries";
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH_AS(client.device_state(), doctest::Contains(expected.c_str()), ColaTimeout);
  CHECK(std::chrono::steady_clock::now() - start >= 600ms);
  CHECK(client.timeouts() == 3);
  CHECK(scanner.received().size() == 4);
}

TEST_CASE("cola client: set_scan_config's status is named; drain drops pending scans") {
  ScanData scan;
  scan.channels16.push_back({"DIST1", 1.0f, 0.0f, -450000, 5000, {1500}});
  const auto scan_bytes = [&](uint16_t counter, std::string_view type) {
    scan.telegram_counter = counter;
    return frame(encode_scan_data(scan, type));
  };
  const auto send = [](saccade::device::Connection& c, const Bytes& b) {
    c.send(b.data(), b.size());
  };
  const Bytes third = scan_bytes(3, "sSN");
  ScriptedScanner scanner([&](saccade::device::Connection& c, const std::string& body, int) {
    if (body == "sMN mLMPsetscancfg +5000 +1 +2500 -450000 +2250000")
      answer(c, "sAN mLMPsetscancfg 3 9C4 1 1388 FFF92230 225510");
    if (body == "sMN mLMPsetscancfg +2500 +1 +5000 -1800000 +2250000")
      answer(c, "sAN mLMPsetscancfg 4 9C4 1 1388 FFF92230 225510");
    if (body == "sEN LMDscandata 1") {
      answer(c, "sEA LMDscandata 1");
      send(c, scan_bytes(1, "sSN"));
      send(c, scan_bytes(2, "sSN"));
      send(c, Bytes(third.begin(), third.begin() + 20));  // the start of scan 3
    }
    if (body == "sRN LMDscandata") {
      send(c, Bytes(third.begin() + 20, third.end()));
      send(c, scan_bytes(4, "sRA"));
    }
  });
  saccade::device::ByteLink link(address_of(scanner));
  link.open(1000ms);
  ColaClient client(link, 300ms, 1);

  const auto both = cola_error([&] { client.set_scan_config(5000, 2500, -450000, 2250000); });
  REQUIRE(both);
  CHECK(both->code == 3);
  CHECK(std::string(both->what()) ==
        "SICK CoLa-A scanner at " + scanner.server.address() +
            ": 'sMN mLMPsetscancfg +5000 +1 +2500 -450000 +2250000' answered 'sAN "
            "mLMPsetscancfg 3 9C4 1 1388 FFF92230 225510': the scanner refused 50 Hz at 0.25°: "
            "frequency and resolution error (status 3)");
  const auto area = cola_error([&] { client.set_scan_config(2500, 5000, -1800000, 2250000); });
  REQUIRE(area);
  CHECK(area->code == 4);
  CHECK(std::string(area->what()).find("25 Hz at 0.5°: scan area error (status 4)") !=
        std::string::npos);

  client.set_streaming(true);
  std::this_thread::sleep_for(100ms);  // scans 1, 2 and the start of 3 are on the link now
  client.drain();
  CHECK_FALSE(client.read_scan(50ms));
  const Bytes poll = frame("sRN LMDscandata");
  link.write_all(poll.data(), poll.size(), 300ms);
  const auto fresh = client.read_scan(300ms);
  REQUIRE(fresh);
  CHECK(fresh->data.telegram_counter == 4);  // 3 began before the drain
  CHECK(fresh->data.channel("DIST1")->raw == std::vector<uint32_t>{1500});
  CHECK_FALSE(client.read_scan(50ms));
  CHECK(client.stats().truncated == 0);
  CHECK(client.bad_scans() == 0);
  CHECK(client.stray_telegrams() == 0);
}
