// Tests of saccade.attention.presence through the plugin ABI: the decision's truth table,
// attributes on the boxes, keep = present, attribute overwrite and overflow.
#include <saccade/test/harness.hpp>

using namespace saccade::test;

namespace {
const char* kPresenceId = "saccade.attention.presence";

const saccade_object_t& presence_item(const PacketRef& p, uint32_t k) {
  REQUIRE(p.objects());
  REQUIRE(k < p.objects()->count);
  return *reinterpret_cast<const saccade_object_t*>(
      reinterpret_cast<const uint8_t*>(p.objects()->items) + size_t(k) * p.objects()->item_size);
}
}  // namespace

TEST_CASE("presence: present = fine motion OR sound, for every combination") {
  Harness h;
  auto node = h.make(kPresenceId);
  // -1: input absent this call.
  const int cases[][3] = {  // motion, sound, expected
      {-1, -1, 0}, {0, -1, 0}, {1, -1, 1}, {-1, 0, 0}, {-1, 1, 1},
      {0, 0, 0},   {1, 0, 1},  {0, 1, 1},  {1, 1, 1}};
  for (const auto& c : cases) {
    CAPTURE(c[0]);
    CAPTURE(c[1]);
    const PacketRef boxes = h.objects({{"attention", 10, 20, 30, 40, {{"area", 5}}},
                                       {"attention", 1, 2, 3, 4}});
    const PacketRef motion = c[0] < 0 ? PacketRef() : h.vector({float(c[0]), 7});
    const PacketRef sound = c[1] < 0 ? PacketRef() : h.vector({float(c[1])});
    auto out = h.run(*node, {boxes, motion, sound});
    CHECK(values_of(out[1]) == std::vector<float>{float(c[2]), c[0] == 1 ? 1.0f : 0.0f,
                                                  c[1] == 1 ? 1.0f : 0.0f});
    CHECK(names_of(out[1]) == std::vector<std::string>{"present", "motion", "sound"});
    REQUIRE(out[0].objects()->count == 2);
    for (uint32_t k = 0; k < 2; ++k) {
      const saccade_object_t& o = presence_item(out[0], k);
      CHECK(attribute(o, "present") == float(c[2]));
      CHECK(attribute(o, "motion") == (c[0] == 1 ? 1.0f : 0.0f));
      CHECK(attribute(o, "sound") == (c[1] == 1 ? 1.0f : 0.0f));
    }
    // The boxes themselves pass unchanged, with their own attributes first.
    CHECK(presence_item(out[0], 0).box[2] == 30);
    CHECK(presence_item(out[0], 0).attribute_count == 4);
    CHECK(attribute(presence_item(out[0], 0), "area") == 5);
    CHECK(presence_item(out[0], 1).attribute_count == 3);
  }
  // An empty vector and NaN are not detections.
  auto out = h.run(*node, {h.objects({}), h.vector({}),
                           h.vector({std::numeric_limits<float>::quiet_NaN()})});
  CHECK(values_of(out[1]) == std::vector<float>{0, 0, 0});
  CHECK(out[0].objects()->count == 0);
}

TEST_CASE("presence: keep = present drops the boxes when nobody is present") {
  Harness h;
  auto node = h.make(kPresenceId, {{"keep", "present"}});
  const auto boxes = [&] { return h.objects({{"attention", 10, 20, 30, 40}}); };
  auto out = h.run(*node, {boxes(), h.vector({0}), h.vector({0})});
  CHECK(out[0].objects()->count == 0);
  CHECK(values_of(out[1])[0] == 0);
  out = h.run(*node, {boxes(), h.vector({0}), h.vector({1})});
  REQUIRE(out[0].objects()->count == 1);
  CHECK(attribute(presence_item(out[0], 0), "present") == 1);
}

TEST_CASE("presence: existing decision attributes are overwritten; a full box is refused") {
  Harness h;
  auto node = h.make(kPresenceId);
  auto out = h.run(*node, {h.objects({{"attention", 0, 0, 1, 1, {{"present", 1}, {"x", 2}}}}),
                           h.vector({0})});
  CHECK(presence_item(out[0], 0).attribute_count == 4);
  CHECK(attribute(presence_item(out[0], 0), "present") == 0);
  CHECK(attribute(presence_item(out[0], 0), "x") == 2);

  std::vector<std::pair<std::string, float>> full;
  for (const char* name : {"a0", "a1", "a2", "a3", "a4", "a5", "a6", "a7"})
    full.push_back({name, 0});
  REQUIRE(full.size() == SACCADE_OBJECT_MAX_ATTRIBUTES);
  try {
    h.run(*node, {h.objects({{"attention", 0, 0, 1, 1, full}})});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(std::string(e.what()).find("input 'boxes': object 0 already has 8 attributes, no room "
                                     "for 'present'") != std::string::npos);
  }
}
