// Tests of Sony VISCA: nibbles and every packet against bytes written by hand from the EVI-D30/D31
// and EVI-D70 manuals, the models and speed levels, the splitter's counting (whole and byte by
// byte), replies and commands as a camera and a controller send them and their malformed
// variants, and the client against a scripted camera on loopback (AddressSet and IF_Clear, a
// move answered after a completion and a cancellation, refusals, the position inquiry, silence,
// a late answer after a resend, drain).
#include "visca.hpp"

#include "scripted_device.hpp"

#include <doctest/doctest.h>

#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace saccade::device::visca;
using namespace std::chrono_literals;
using Bytes = std::vector<uint8_t>;
using saccade::device::Connection;

// "90 41 FF", for CAPTURE.
std::string hex_of(const Bytes& bytes) {
  std::string s;
  for (uint8_t b : bytes) {
    static const char digits[] = "0123456789ABCDEF";
    if (!s.empty()) s += ' ';
    s += digits[b >> 4];
    s += digits[b & 0x0F];
  }
  return s;
}

Bytes nibbles(int16_t value) {
  Bytes out;
  put_nibbles(out, value);
  return out;
}

std::vector<Bytes> packets(PacketSplitter& splitter) {
  std::vector<Bytes> out;
  while (auto p = splitter.next()) out.push_back(*p);
  return out;
}

Reply reply_of(const Bytes& packet) {
  const auto r = parse_reply(packet);
  REQUIRE(r);
  return *r;
}

// A camera played from a script: `answer` gets each packet the controller sent (and its index).
struct ScriptedCamera : saccade::device::ScriptedDevice<PacketSplitter, Bytes> {
  explicit ScriptedCamera(Answer answer)
      : ScriptedDevice(std::move(answer), [](const Bytes& packet) { return packet; }) {}
};

// A chain of `cameras` answering AddressSet and IF_Clear as the manuals show.
bool answer_setup(Connection& c, const Bytes& packet, int cameras) {
  if (packet == Bytes{0x88, 0x30, 0x01, 0xFF}) {
    c.reply(Bytes{0x88, 0x30, uint8_t(cameras + 1), 0xFF});
    return true;
  }
  if (packet == Bytes{0x88, 0x01, 0x00, 0x01, 0xFF}) {
    c.reply(Bytes{0x88, 0x01, 0x00, 0x01, 0xFF});
    return true;
  }
  return false;
}

saccade::device::LinkAddress address_of(ScriptedCamera& camera) {
  return saccade::device::parse_link_address(camera.server.address(), 0);
}

template <class Call>
std::optional<ViscaError> visca_error(Call&& call) {
  try {
    call();
  } catch (const ViscaError& e) {
    return e;
  }
  return std::nullopt;
}

const Bytes kPositionInquiry{0x81, 0x09, 0x06, 0x12, 0xFF};

}  // namespace

TEST_CASE("visca nibbles: signed 16-bit positions, most significant nibble first") {
  CHECK(nibbles(-2267) == Bytes{0x0F, 0x07, 0x02, 0x05});  // F725
  CHECK(nibbles(2267) == Bytes{0x00, 0x08, 0x0D, 0x0B});   // 08DB
  CHECK(nibbles(-400) == Bytes{0x0F, 0x0E, 0x07, 0x00});   // FE70
  CHECK(nibbles(1200) == Bytes{0x00, 0x04, 0x0B, 0x00});   // 04B0
  CHECK(nibbles(0) == Bytes{0x00, 0x00, 0x00, 0x00});
  CHECK(nibbles(-1) == Bytes{0x0F, 0x0F, 0x0F, 0x0F});     // FFFF
  CHECK(nibbles(-880) == Bytes{0x0F, 0x0C, 0x09, 0x00});   // FC90
  CHECK(nibbles(300) == Bytes{0x00, 0x01, 0x02, 0x0C});    // 012C
  CHECK(nibbles(INT16_MIN) == Bytes{0x08, 0x00, 0x00, 0x00});
  CHECK(nibbles(INT16_MAX) == Bytes{0x07, 0x0F, 0x0F, 0x0F});
  Bytes appended{0x81};
  put_nibbles(appended, 1);
  CHECK(appended == Bytes{0x81, 0x00, 0x00, 0x00, 0x01});

  const auto read = [](Bytes four) { return read_nibbles(four.data()); };
  CHECK(read({0x0F, 0x07, 0x02, 0x05}) == -2267);
  CHECK(read({0x00, 0x08, 0x0D, 0x0B}) == 2267);
  CHECK(read({0x0F, 0x0E, 0x07, 0x00}) == -400);
  CHECK(read({0x00, 0x04, 0x0B, 0x00}) == 1200);
  CHECK(read({0x00, 0x00, 0x00, 0x00}) == 0);
  CHECK(read({0x0F, 0x0F, 0x0F, 0x0F}) == -1);
  CHECK(read({0x08, 0x00, 0x00, 0x00}) == INT16_MIN);
  // A byte with its high nibble set is not a nibble, wherever it is.
  CHECK_FALSE(read({0x10, 0x00, 0x00, 0x00}));
  CHECK_FALSE(read({0x00, 0x00, 0xF0, 0x00}));
  CHECK_FALSE(read({0x00, 0x00, 0x00, 0xFF}));
  CHECK_FALSE(read({0x0F, 0x07, 0x82, 0x05}));
}

TEST_CASE("visca packets: the manuals' bytes for each command; bad addresses and levels") {
  CHECK(address_set() == Bytes{0x88, 0x30, 0x01, 0xFF});
  CHECK(if_clear() == Bytes{0x88, 0x01, 0x00, 0x01, 0xFF});
  CHECK(pan_tilt_absolute(1, 0x18, 0x17, -2267, 1200) ==
        Bytes{0x81, 0x01, 0x06, 0x02, 0x18, 0x17, 0x0F, 0x07, 0x02, 0x05, 0x00, 0x04, 0x0B, 0x00,
              0xFF});
  CHECK(pan_tilt_absolute(1, 0x18, 0x17, -1, 0) ==
        Bytes{0x81, 0x01, 0x06, 0x02, 0x18, 0x17, 0x0F, 0x0F, 0x0F, 0x0F, 0x00, 0x00, 0x00, 0x00,
              0xFF});
  CHECK(pan_tilt_absolute(7, 1, 0x7F, 2267, -400) ==
        Bytes{0x87, 0x01, 0x06, 0x02, 0x01, 0x7F, 0x00, 0x08, 0x0D, 0x0B, 0x0F, 0x0E, 0x07, 0x00,
              0xFF});
  CHECK(pan_tilt_absolute(1, 1, 1, 0, 0).size() == 15);
  CHECK(pan_tilt_home(1) == Bytes{0x81, 0x01, 0x06, 0x04, 0xFF});
  CHECK(pan_tilt_home(3) == Bytes{0x83, 0x01, 0x06, 0x04, 0xFF});
  CHECK(position_inquiry(1) == Bytes{0x81, 0x09, 0x06, 0x12, 0xFF});
  CHECK(position_inquiry(2) == Bytes{0x82, 0x09, 0x06, 0x12, 0xFF});

  for (int camera : {0, 8, -1, 9}) {
    CAPTURE(camera);
    CHECK_THROWS_AS(pan_tilt_absolute(camera, 1, 1, 0, 0), std::invalid_argument);
    CHECK_THROWS_AS(pan_tilt_home(camera), std::invalid_argument);
    CHECK_THROWS_AS(position_inquiry(camera), std::invalid_argument);
  }
  CHECK_THROWS_WITH_AS(pan_tilt_absolute(8, 1, 1, 0, 0),
                       "VISCA pan-tilt drive: camera address 8 is not 1..7",
                       std::invalid_argument);
  for (int level : {0, 0x80, -1, 0xFF}) {
    CAPTURE(level);
    CHECK_THROWS_AS(pan_tilt_absolute(1, level, 1, 0, 0), std::invalid_argument);
    CHECK_THROWS_AS(pan_tilt_absolute(1, 1, level, 0, 0), std::invalid_argument);
  }
  CHECK_THROWS_WITH_AS(pan_tilt_absolute(1, 1, 0, 0, 0),
                       "VISCA pan-tilt drive: tilt speed level 0 is not 1..127",
                       std::invalid_argument);
}

TEST_CASE("visca models and speed levels") {
  const Model& d70 = evi_d70();
  CHECK(d70.name == "evi-d70");
  CHECK(d70.pan_deg_per_unit == 0.075);
  CHECK(d70.tilt_deg_per_unit == 0.075);
  CHECK(d70.pan_min == -2267);
  CHECK(d70.pan_max == 2267);
  CHECK(d70.tilt_min == -400);
  CHECK(d70.tilt_max == 1200);
  CHECK(d70.pan_levels == 0x18);
  CHECK(d70.tilt_levels == 0x17);
  CHECK(d70.pan_max_speed == 100);
  CHECK(d70.tilt_max_speed == 90);
  // ±170° pan, −30°..+90° tilt, as the manual gives them.
  CHECK(d70.pan_max * d70.pan_deg_per_unit == doctest::Approx(170).epsilon(0.001));
  CHECK(d70.tilt_min * d70.tilt_deg_per_unit == doctest::Approx(-30));
  CHECK(d70.tilt_max * d70.tilt_deg_per_unit == doctest::Approx(90));

  const Model& d31 = evi_d31();
  CHECK(d31.name == "evi-d31");
  CHECK(d31.pan_deg_per_unit == doctest::Approx(100.0 / 880));
  CHECK(d31.tilt_deg_per_unit == doctest::Approx(25.0 / 300));
  CHECK(d31.pan_min == -880);
  CHECK(d31.pan_max == 880);
  CHECK(d31.tilt_min == -300);
  CHECK(d31.tilt_max == 300);
  CHECK(d31.pan_levels == 0x18);
  CHECK(d31.tilt_levels == 0x14);
  CHECK(d31.pan_max_speed == 80);
  CHECK(d31.tilt_max_speed == 50);
  CHECK(d31.pan_max * d31.pan_deg_per_unit == doctest::Approx(100));
  CHECK(d31.tilt_min * d31.tilt_deg_per_unit == doctest::Approx(-25));

  REQUIRE(model_named("evi-d70"));
  CHECK(model_named("evi-d70")->tilt_max == 1200);
  REQUIRE(model_named("evi-d31"));
  CHECK(model_named("evi-d31")->pan_max == 880);
  for (const char* name : {"", "EVI-D70", "evi-d30", "evi-d100", "evi-d70 ", "evi"}) {
    CAPTURE(name);
    CHECK_FALSE(model_named(name));
  }

  // EVI-D70 pan: 24 levels up to 100°/s, a level every 4.1667°/s.
  CHECK(speed_level(0, 24, 100) == 1);
  CHECK(speed_level(-5, 24, 100) == 1);
  CHECK(speed_level(0.001, 24, 100) == 1);
  CHECK(speed_level(4.0, 24, 100) == 1);
  CHECK(speed_level(4.2, 24, 100) == 2);
  CHECK(speed_level(12.5, 24, 100) == 3);  // exactly level 3
  CHECK(speed_level(50, 24, 100) == 12);   // exactly level 12
  CHECK(speed_level(50.1, 24, 100) == 13);
  CHECK(speed_level(100.0 / 24 * 5, 24, 100) == 5);  // level 5's speed, rounding and all
  CHECK(speed_level(100.0 / 24 * 7, 24, 100) == 7);
  CHECK(speed_level(99.9, 24, 100) == 24);
  CHECK(speed_level(100, 24, 100) == 24);
  CHECK(speed_level(150, 24, 100) == 24);
  CHECK(speed_level(1e300, 24, 100) == 24);
  // EVI-D31 tilt: 20 levels up to 50°/s, 2.5°/s a level.
  CHECK(speed_level(2.5, 20, 50) == 1);
  CHECK(speed_level(2.6, 20, 50) == 2);
  CHECK(speed_level(25, 20, 50) == 10);
  CHECK(speed_level(49, 20, 50) == 20);
  CHECK_THROWS_AS(speed_level(10, 0, 100), std::invalid_argument);
  CHECK_THROWS_AS(speed_level(10, 24, 0), std::invalid_argument);
}

TEST_CASE("visca splitter: packets whole and byte by byte, overlong, empty packets") {
  // An ACK and a completion in one chunk, FF FF (two empty packets: 2 garbage bytes), a packet
  // of 17 bytes (dropped), one of exactly 16 (kept), an inquiry answer.
  const Bytes ack{0x90, 0x41, 0xFF}, done{0x90, 0x51, 0xFF};
  const Bytes overlong{0x90, 0x50, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06, 0x07,
                       0x08, 0x09, 0x0A, 0x0B, 0x0C, 0x0D, 0x0E, 0xFF};
  const Bytes longest{0x90, 0x50, 0x01, 0x02, 0x03, 0x04, 0x05, 0x06,
                      0x07, 0x08, 0x09, 0x0A, 0x0B, 0x0C, 0x0D, 0xFF};
  const Bytes answer{0x90, 0x50, 0x0F, 0x07, 0x02, 0x05, 0x00, 0x04, 0x0B, 0x00, 0xFF};
  REQUIRE(overlong.size() == kMaxPacket + 1);
  REQUIRE(longest.size() == kMaxPacket);
  Bytes stream;
  for (const Bytes& b : {ack, done, Bytes{0xFF, 0xFF}, overlong, longest, answer})
    stream.insert(stream.end(), b.begin(), b.end());
  for (bool one_by_one : {false, true}) {
    CAPTURE(one_by_one);
    PacketSplitter splitter;
    if (one_by_one)
      for (uint8_t b : stream) splitter.feed(&b, 1);
    else
      splitter.feed(stream.data(), stream.size());
    CHECK(packets(splitter) == std::vector<Bytes>{ack, done, longest, answer});
    CHECK(splitter.stats().packets == 4);
    CHECK(splitter.stats().overlong == 1);
    CHECK(splitter.stats().garbage_bytes == 2);
  }

  SUBCASE("a long run without a terminator is dropped up to it; the next packet is intact") {
    PacketSplitter splitter;
    const Bytes flood(100, 0x33);
    splitter.feed(flood.data(), flood.size());
    splitter.feed(flood.data(), flood.size());
    CHECK_FALSE(splitter.next());
    CHECK(splitter.stats().overlong == 1);
    const Bytes rest{0xFF, 0x90, 0x42, 0xFF};  // the flood's end, then an ACK
    splitter.feed(rest.data(), rest.size());
    CHECK(packets(splitter) == std::vector<Bytes>{{0x90, 0x42, 0xFF}});
    CHECK(splitter.stats().garbage_bytes == 0);
    CHECK(splitter.stats().packets == 1);
  }
  SUBCASE("a packet across chunks; packets taken between feeds stay in order; clear forgets") {
    PacketSplitter splitter;
    splitter.feed(ack.data(), 2);
    CHECK_FALSE(splitter.next());
    const Bytes more{0xFF, 0x90, 0x51, 0xFF, 0x90};
    splitter.feed(more.data(), more.size());
    CHECK(splitter.next() == ack);
    const Bytes tail{0x52, 0xFF};
    splitter.feed(tail.data(), tail.size());
    CHECK(splitter.next() == done);
    CHECK(splitter.next() == Bytes{0x90, 0x52, 0xFF});
    CHECK_FALSE(splitter.next());
    splitter.feed(answer.data(), 5);
    splitter.clear();
    splitter.feed(answer.data() + 5, answer.size() - 5);  // the cleared packet's rest
    CHECK(packets(splitter) == std::vector<Bytes>{Bytes(answer.begin() + 5, answer.end())});
    CHECK(splitter.stats().packets == 4);
  }
}

TEST_CASE("visca replies: acknowledge, completion, errors, inquiry answers, broadcasts") {
  using Kind = Reply::Kind;
  Reply r = reply_of({0x90, 0x41, 0xFF});
  CHECK(r.kind == Kind::ack);
  CHECK(r.camera == 1);
  CHECK(r.socket == 1);
  r = reply_of({0xA0, 0x42, 0xFF});
  CHECK(r.kind == Kind::ack);
  CHECK(r.camera == 2);
  CHECK(r.socket == 2);
  r = reply_of({0xF0, 0x52, 0xFF});
  CHECK(r.kind == Kind::completion);
  CHECK(r.camera == 7);
  CHECK(r.socket == 2);
  r = reply_of({0x90, 0x51, 0xFF});
  CHECK(r.kind == Kind::completion);
  CHECK(r.socket == 1);

  r = reply_of({0x90, 0x60, 0x02, 0xFF});
  CHECK(r.kind == Kind::error);
  CHECK(r.socket == 0);
  CHECK(r.error == kErrorSyntax);
  r = reply_of({0x90, 0x60, 0x03, 0xFF});
  CHECK(r.error == kErrorBufferFull);
  r = reply_of({0x90, 0x60, 0x01, 0xFF});
  CHECK(r.error == kErrorMessageLength);
  r = reply_of({0x90, 0x61, 0x04, 0xFF});
  CHECK(r.kind == Kind::error);
  CHECK(r.socket == 1);
  CHECK(r.error == kErrorCanceled);
  r = reply_of({0xB0, 0x62, 0x41, 0xFF});
  CHECK(r.kind == Kind::error);
  CHECK(r.camera == 3);
  CHECK(r.socket == 2);
  CHECK(r.error == kErrorNotExecutable);
  r = reply_of({0x90, 0x62, 0x05, 0xFF});
  CHECK(r.error == kErrorNoSocket);

  r = reply_of({0x90, 0x50, 0x0F, 0x07, 0x02, 0x05, 0x00, 0x04, 0x0B, 0x00, 0xFF});
  CHECK(r.kind == Kind::inquiry);
  CHECK(r.camera == 1);
  CHECK(r.data == Bytes{0x0F, 0x07, 0x02, 0x05, 0x00, 0x04, 0x0B, 0x00});
  CHECK(parse_position(r) == std::pair<int16_t, int16_t>{-2267, 1200});
  r = reply_of({0x90, 0x50, 0x02, 0xFF});  // e.g. power inquiry: on
  CHECK(r.kind == Kind::inquiry);
  CHECK(r.data == Bytes{0x02});
  CHECK_FALSE(parse_position(r));
  r = reply_of({0x90, 0x50, 0xFF});  // an empty answer, not a completion of socket 0
  CHECK(r.kind == Kind::inquiry);
  CHECK(r.data.empty());
  CHECK_FALSE(parse_position(r));
  // Eight data bytes, one of them not a nibble.
  CHECK_FALSE(parse_position(
      reply_of({0x90, 0x50, 0x0F, 0x07, 0x12, 0x05, 0x00, 0x04, 0x0B, 0x00, 0xFF})));
  CHECK_FALSE(parse_position(reply_of({0x90, 0x41, 0xFF})));

  // AddressSet's answer from a chain of one camera, and IF_Clear's echo.
  r = reply_of({0x88, 0x30, 0x02, 0xFF});
  CHECK(r.kind == Kind::address);
  CHECK(r.camera == kBroadcast);
  CHECK(r.data == Bytes{0x02});
  r = reply_of({0x88, 0x01, 0x00, 0x01, 0xFF});
  CHECK(r.kind == Kind::other);
  CHECK(r.camera == kBroadcast);

  // Unknown shapes from a camera: other.
  for (const Bytes& odd : {Bytes{0x90, 0x38, 0xFF},         // network change
                           Bytes{0x90, 0x53, 0xFF},         // socket 3
                           Bytes{0x90, 0x40, 0xFF},         // ACK of socket 0
                           Bytes{0x90, 0x41, 0x00, 0xFF},   // ACK with data
                           Bytes{0x90, 0x61, 0xFF},         // error without its code
                           Bytes{0x90, 0x61, 0x41, 0x00, 0xFF}, Bytes{0x90, 0xFF}}) {
    CAPTURE(hex_of(odd));
    r = reply_of(odd);
    CHECK(r.kind == Kind::other);
    CHECK(r.camera == 1);
  }
  // Not from a camera, or not one packet.
  for (const Bytes& bad : {Bytes{0x10, 0x41, 0xFF},                // no 0x80 bit
                           Bytes{0x81, 0x09, 0x06, 0x12, 0xFF},    // a controller's command
                           Bytes{0x80, 0x41, 0xFF}, Bytes{0x8F, 0x41, 0xFF},
                           Bytes{0x90, 0x41},                      // no terminator
                           Bytes{0x90, 0x41, 0xFF, 0x90, 0x51, 0xFF},  // two packets
                           Bytes{0xFF}, Bytes{}}) {
    CAPTURE(hex_of(bad));
    CHECK_FALSE(parse_reply(bad));
  }
}

TEST_CASE("visca server side: commands parsed, replies encoded as the manuals write them") {
  auto c = parse_command({0x81, 0x01, 0x06, 0x02, 0x18, 0x17, 0x0F, 0x07, 0x02, 0x05, 0x00, 0x04,
                          0x0B, 0x00, 0xFF});
  REQUIRE(c);
  CHECK(c->camera == 1);
  CHECK(c->message ==
        Bytes{0x01, 0x06, 0x02, 0x18, 0x17, 0x0F, 0x07, 0x02, 0x05, 0x00, 0x04, 0x0B, 0x00});
  c = parse_command({0x87, 0x09, 0x06, 0x12, 0xFF});
  REQUIRE(c);
  CHECK(c->camera == 7);
  CHECK(c->message == Bytes{0x09, 0x06, 0x12});
  c = parse_command({0x88, 0x30, 0x01, 0xFF});
  REQUIRE(c);
  CHECK(c->camera == kBroadcast);
  CHECK(c->message == Bytes{0x30, 0x01});
  for (const Bytes& bad : {Bytes{0x80, 0x09, 0x06, 0x12, 0xFF},  // address 0: the controller
                           Bytes{0x89, 0x09, 0x06, 0x12, 0xFF}, Bytes{0x90, 0x41, 0xFF},
                           Bytes{0x01, 0x09, 0xFF}, Bytes{0x81, 0xFF},  // no message
                           Bytes{0x81, 0x09, 0x06, 0x12},               // no terminator
                           Bytes{0x81, 0x09, 0xFF, 0x12, 0xFF}, Bytes{}}) {
    CAPTURE(hex_of(bad));
    CHECK_FALSE(parse_command(bad));
  }

  CHECK(encode_ack(1, 1) == Bytes{0x90, 0x41, 0xFF});
  CHECK(encode_ack(2, 2) == Bytes{0xA0, 0x42, 0xFF});
  CHECK(encode_completion(1, 2) == Bytes{0x90, 0x52, 0xFF});
  CHECK(encode_completion(7, 1) == Bytes{0xF0, 0x51, 0xFF});
  CHECK(encode_error(1, 0, kErrorSyntax) == Bytes{0x90, 0x60, 0x02, 0xFF});
  CHECK(encode_error(1, 1, kErrorNotExecutable) == Bytes{0x90, 0x61, 0x41, 0xFF});
  CHECK(encode_error(2, 1, kErrorCanceled) == Bytes{0xA0, 0x61, 0x04, 0xFF});
  CHECK(encode_inquiry_answer(1, {0x02}) == Bytes{0x90, 0x50, 0x02, 0xFF});
  CHECK(encode_inquiry_answer(1, {}) == Bytes{0x90, 0x50, 0xFF});
  CHECK(encode_position(1, -2267, 1200) ==
        Bytes{0x90, 0x50, 0x0F, 0x07, 0x02, 0x05, 0x00, 0x04, 0x0B, 0x00, 0xFF});
  CHECK(encode_position(2, 0, -1) ==
        Bytes{0xA0, 0x50, 0x00, 0x00, 0x00, 0x00, 0x0F, 0x0F, 0x0F, 0x0F, 0xFF});
  CHECK(encode_inquiry_answer(1, Bytes(13, 0x01)).size() == kMaxPacket);
  CHECK_THROWS_AS(encode_inquiry_answer(1, Bytes(14, 0x01)), std::invalid_argument);
  CHECK_THROWS_AS(encode_inquiry_answer(1, {0x01, 0xFF}), std::invalid_argument);
  CHECK_THROWS_AS(encode_ack(0, 1), std::invalid_argument);
  CHECK_THROWS_AS(encode_ack(8, 1), std::invalid_argument);
  CHECK_THROWS_AS(encode_ack(1, 16), std::invalid_argument);
  CHECK_THROWS_AS(encode_completion(1, -1), std::invalid_argument);
  CHECK_THROWS_AS(encode_error(1, 1, 0xFF), std::invalid_argument);
  CHECK_THROWS_AS(encode_position(0, 0, 0), std::invalid_argument);
}

TEST_CASE("visca error codes are described") {
  CHECK(describe_error(0x01) == "message length error");
  CHECK(describe_error(0x02) == "syntax error");
  CHECK(describe_error(0x03) == "command buffer full");
  CHECK(describe_error(0x04) == "command canceled");
  CHECK(describe_error(0x05) == "no socket");
  CHECK(describe_error(0x41) == "command not executable");
  CHECK(describe_error(0x00) == "error 0x00");
  CHECK(describe_error(0x42) == "error 0x42");
  CHECK(describe_error(0xFE) == "error 0xFE");
}

TEST_CASE("visca client: initialize with one camera; a chain without the client's address") {
  ScriptedCamera camera([](Connection& c, const Bytes& packet, int) {
    if (packet == Bytes{0x88, 0x30, 0x01, 0xFF}) {
      c.reply(Bytes{0x90, 0x51, 0xFF});  // a completion left from before: counted
      c.reply(Bytes{0x81, 0x01, 0x06, 0x04, 0xFF});  // a command echoed: not from a camera
    }
    answer_setup(c, packet, 1);
  });
  saccade::device::ByteLink link(address_of(camera));
  link.open(1000ms);
  CHECK_THROWS_AS(ViscaClient(link, 0), std::invalid_argument);
  CHECK_THROWS_AS(ViscaClient(link, 8), std::invalid_argument);

  ViscaClient client(link, 1, 300ms, 1);
  client.initialize();
  CHECK(camera.received() ==
        std::vector<Bytes>{{0x88, 0x30, 0x01, 0xFF}, {0x88, 0x01, 0x00, 0x01, 0xFF}});
  CHECK(client.completions() == 1);
  CHECK(client.stray_replies() == 1);
  CHECK(client.timeouts() == 0);
  CHECK(client.stats().packets == 4);

  // The same chain for a client at address 2: no IF_Clear, the error names both.
  ViscaClient second(link, 2, 300ms, 1);
  const std::string expected = "VISCA camera 2 at " + camera.server.address() +
                               ": the chain has 1 camera, none at address 2 (AddressSet '88 30 "
                               "01 FF' answered '88 30 02 FF')";
  CHECK_THROWS_WITH_AS(second.initialize(), expected.c_str(), std::runtime_error);
  CHECK(camera.received().size() == 3);
}

TEST_CASE("visca client: a chain of two initializes camera 2; an address reply of 0 cameras") {
  ScriptedCamera camera([](Connection& c, const Bytes& packet, int k) {
    if (k == 0) c.reply(Bytes{0x88, 0x30, 0x03, 0xFF});
    if (k == 1) c.reply(Bytes{0x88, 0x01, 0x00, 0x01, 0xFF});
    if (k == 2) c.reply(Bytes{0x88, 0x30, 0x01, 0xFF});  // AddressSet back unchanged: nobody
    (void)packet;
  });
  saccade::device::ByteLink link(address_of(camera));
  link.open(1000ms);
  ViscaClient client(link, 2, 300ms, 1);
  client.initialize();
  CHECK(client.stray_replies() == 0);
  CHECK_THROWS_WITH_AS(client.initialize(),
                       doctest::Contains("the chain has 0 cameras, none at address 2"),
                       std::runtime_error);
  CHECK(camera.received() == std::vector<Bytes>{{0x88, 0x30, 0x01, 0xFF},
                                                {0x88, 0x01, 0x00, 0x01, 0xFF},
                                                {0x88, 0x30, 0x01, 0xFF}});
}

TEST_CASE("visca client: move_to returns the socket; earlier completion and cancellation counted") {
  const Bytes first{0x81, 0x01, 0x06, 0x02, 0x18, 0x17, 0x0F, 0x07, 0x02, 0x05,
                    0x00, 0x04, 0x0B, 0x00, 0xFF};
  const Bytes refused{0x81, 0x01, 0x06, 0x02, 0x18, 0x17, 0x0F, 0x0F, 0x0F, 0x0F,
                      0x00, 0x00, 0x00, 0x00, 0xFF};
  const Bytes full{0x81, 0x01, 0x06, 0x02, 0x01, 0x01, 0x00, 0x00, 0x00, 0x00,
                   0x00, 0x00, 0x00, 0x01, 0xFF};
  ScriptedCamera camera([&](Connection& c, const Bytes& packet, int) {
    if (packet == first) {
      c.reply(Bytes{0x90, 0x51, 0xFF});        // the move before it completed
      c.reply(Bytes{0xA0, 0x41, 0xFF});        // camera 2's ACK: not ours
      c.reply(Bytes{0x90, 0x50, 0x02, 0xFF});  // an inquiry's answer: not this one's
      c.reply(Bytes{0x90, 0x61, 0x04, 0xFF});  // the move in socket 1 canceled by this one
      c.reply(Bytes{0x90, 0x42, 0xFF});        // this one runs in socket 2
    }
    if (packet == refused) c.reply(Bytes{0x90, 0x61, 0x41, 0xFF});
    if (packet == full) c.reply(Bytes{0x90, 0x60, 0x03, 0xFF});
  });
  saccade::device::ByteLink link(address_of(camera));
  link.open(1000ms);
  ViscaClient client(link, 1, 300ms, 2);

  CHECK(client.move_to(0x18, 0x17, -2267, 1200) == 2);
  CHECK(client.completions() == 1);
  CHECK(client.cancellations() == 1);
  CHECK(client.stray_replies() == 2);
  CHECK(client.error_replies() == 0);

  const auto not_executable = visca_error([&] { client.move_to(0x18, 0x17, -1, 0); });
  REQUIRE(not_executable);
  CHECK(not_executable->code == kErrorNotExecutable);
  CHECK(std::string(not_executable->what()) ==
        "VISCA camera 1 at " + camera.server.address() +
            ": '81 01 06 02 18 17 0F 0F 0F 0F 00 00 00 00 FF' refused: 90 61 41 FF (command not "
            "executable)");
  const auto buffer_full = visca_error([&] { client.move_to(1, 1, 0, 1); });
  REQUIRE(buffer_full);
  CHECK(buffer_full->code == kErrorBufferFull);
  CHECK(std::string(buffer_full->what()).find("refused: 90 60 03 FF (command buffer full)") !=
        std::string::npos);
  CHECK(client.error_replies() == 2);
  CHECK(client.timeouts() == 0);
  CHECK(camera.received() == std::vector<Bytes>{first, refused, full});  // a refusal: no resend
  CHECK_THROWS_AS(client.move_to(0, 1, 0, 0), std::invalid_argument);
  CHECK(camera.received().size() == 3);
}

TEST_CASE("visca client: position reads the inquiry's answer; silence times out every attempt") {
  ScriptedCamera camera([](Connection& c, const Bytes& packet, int k) {
    if (packet != kPositionInquiry) return;
    if (k == 0) {
      c.reply(Bytes{0x90, 0x50, 0xFF});  // an empty answer (to a command, some cameras)
      c.reply(Bytes{0x90, 0x50, 0x0F, 0x07, 0x12, 0x05, 0x00, 0x04, 0x0B, 0x00, 0xFF});
      c.reply(Bytes{0x90, 0x52, 0xFF});
      c.reply(Bytes{0x90, 0x62, 0x04, 0xFF});
      c.reply(Bytes{0x90, 0x50, 0x0F, 0x07, 0x02, 0x05, 0x00, 0x04, 0x0B, 0x00, 0xFF});
    }
    if (k == 1) c.reply(Bytes{0x90, 0x60, 0x02, 0xFF});
    // Later inquiries: silence.
  });
  saccade::device::ByteLink link(address_of(camera));
  link.open(1000ms);
  ViscaClient client(link, 1, 100ms, 3);
  CHECK(client.position() == std::pair<int16_t, int16_t>{-2267, 1200});
  CHECK(client.stray_replies() == 2);
  CHECK(client.completions() == 1);
  CHECK(client.cancellations() == 1);

  const auto syntax = visca_error([&] { client.position(); });
  REQUIRE(syntax);
  CHECK(syntax->code == kErrorSyntax);
  CHECK(std::string(syntax->what()) == "VISCA camera 1 at " + camera.server.address() +
                                           ": '81 09 06 12 FF' refused: 90 60 02 FF (syntax error)");

  const std::string expected = "VISCA camera 1 at " + camera.server.address() +
                               ": no answer to '81 09 06 12 FF' within 100 ms, 3 tries";
  const auto start = std::chrono::steady_clock::now();
  CHECK_THROWS_WITH_AS(client.position(), doctest::Contains(expected.c_str()), ViscaTimeout);
  CHECK(std::chrono::steady_clock::now() - start >= 300ms);
  CHECK(client.timeouts() == 3);
  CHECK(camera.received().size() == 5);  // 1 + 1 + 3 sends
  CHECK(client.error_replies() == 1);
  CHECK(client.stray_replies() == 2);
}

TEST_CASE("visca client: a late answer after a resend does not answer the next inquiry") {
  // The first inquiry's answer comes after the timeout and the settling before the resend
  // (100 + 25 ms), the resend's right after it; the camera has moved for the third.
  ScriptedCamera camera([](Connection& c, const Bytes& packet, int k) {
    if (packet != kPositionInquiry) return;
    if (k == 0) c.sleep_for(175ms);
    c.reply(k < 2 ? encode_position(1, 10, 20) : encode_position(1, 30, -40));
  });
  saccade::device::ByteLink link(address_of(camera));
  link.open(1000ms);
  ViscaClient client(link, 1, 100ms, 3);
  CHECK(client.position() == std::pair<int16_t, int16_t>{10, 20});
  CHECK(client.timeouts() == 1);
  CHECK(client.position() == std::pair<int16_t, int16_t>{30, -40});
  CHECK(client.stray_replies() == 1);  // the answer of the other send
  CHECK(client.timeouts() == 1);
  CHECK(camera.received().size() == 3);
}

TEST_CASE("visca client: drain drops what arrives without counting it") {
  ScriptedCamera camera([](Connection& c, const Bytes& packet, int) {
    if (packet == Bytes{0x81, 0x01, 0x06, 0x04, 0xFF}) {
      c.reply(Bytes{0x90, 0x41, 0xFF});
      c.reply(Bytes{0x90, 0x51, 0xFF});
      c.reply(Bytes{0x90, 0x50, 0x00});  // cut short: its end never comes
    }
    if (packet == kPositionInquiry) c.reply(encode_position(1, 0, 0));
  });
  saccade::device::ByteLink link(address_of(camera));
  link.open(1000ms);
  ViscaClient client(link, 1, 300ms, 1);
  const Bytes home = pan_tilt_home(1);
  link.write_all(home.data(), home.size(), 300ms);
  std::this_thread::sleep_for(50ms);
  const auto start = std::chrono::steady_clock::now();
  client.drain(30ms);
  CHECK(std::chrono::steady_clock::now() - start < 500ms);
  CHECK(client.stats().packets == 2);
  CHECK(client.completions() == 0);
  CHECK(client.stray_replies() == 0);
  // The cut packet is forgotten: the answer reads whole.
  CHECK(client.position() == std::pair<int16_t, int16_t>{0, 0});
  CHECK(client.stray_replies() == 0);
  CHECK(client.stats().packets == 3);
}
