// Tests of saccade.filter.smooth through the plugin ABI, every expected value computed by hand
// from HP(t) = alpha HP(t-1) + (1 - alpha) x(t) (Aguirre et al. §3.1, Eq. 1): class labels,
// class numbers and plain values, per-id state, the timeout, the start rule, objects without
// an observation, and the refusals.
#include <saccade/test/harness.hpp>

using namespace saccade::test;

namespace {
const char* kId = "saccade.filter.smooth";

const saccade_object_t& item(const PacketRef& p, uint32_t k) {
  REQUIRE(p.objects());
  REQUIRE(k < p.objects()->count);
  return *reinterpret_cast<const saccade_object_t*>(
      reinterpret_cast<const uint8_t*>(p.objects()->items) + size_t(k) * p.objects()->item_size);
}

struct Tracked {
  int64_t id;
  std::string label;
  std::vector<std::pair<std::string, float>> attributes = {};
};

// One packet of tracked objects at time `ms` through the node; returns the output objects.
PacketRef step(Harness& h, NodeInstance& node, const std::vector<Tracked>& objects, double ms) {
  std::vector<Harness::Box> boxes;
  for (const auto& o : objects) boxes.push_back({o.label, 1, 2, 3, 4, o.attributes});
  PacketRef in = h.objects(boxes);
  for (size_t k = 0; k < objects.size(); ++k) in.objects()->items[k].id = objects[k].id;
  const int64_t t = int64_t(ms * 1e6);
  in->timestamp_ns = t;
  auto out = h.run(node, {in}, t);
  REQUIRE(out.size() == 1);
  REQUIRE(out[0]);
  REQUIRE(out[0].objects()->count == objects.size());
  return out[0];
}

float attention(const PacketRef& out, uint32_t k) { return attribute(item(out, k), "attention"); }
}  // namespace

TEST_CASE("smooth: the paper's head pose classes A, B, C with alpha = 0.3") {
  Harness h;
  auto node = h.make(kId);  // the defaults are the paper's: alpha 0.3, A=1, B=0.5, C=0
  // A: first observation, HP = 1. A: 0.3*1 + 0.7*1 = 1. C: 0.3*1 + 0.7*0 = 0.3.
  // B: 0.3*0.3 + 0.7*0.5 = 0.44. C: 0.3*0.44 = 0.132.
  const char* labels[] = {"A", "A", "C", "B", "C"};
  const float expected[] = {1, 1, 0.3f, 0.44f, 0.132f};
  for (int k = 0; k < 5; ++k) {
    CAPTURE(k);
    const PacketRef out = step(h, *node, {{7, labels[k]}}, 33.3 * k);
    CHECK(attention(out, 0) == doctest::Approx(expected[k]).epsilon(1e-6));
    CHECK(item(out, 0).id == 7);
    CHECK(std::string(item(out, 0).label) == labels[k]);
    CHECK(item(out, 0).box[2] == 3);
  }
}

TEST_CASE("smooth: each id has its own state") {
  Harness h;
  auto node = h.make(kId);
  PacketRef out = step(h, *node, {{1, "C"}, {2, "A"}}, 0);
  CHECK(attention(out, 0) == 0);
  CHECK(attention(out, 1) == 1);
  // Order in the packet does not matter; id 3 is new.
  out = step(h, *node, {{2, "C"}, {3, "B"}, {1, "A"}}, 33);
  CHECK(attention(out, 0) == doctest::Approx(0.3).epsilon(1e-6));  // 0.3*1 + 0.7*0
  CHECK(attention(out, 1) == doctest::Approx(0.5).epsilon(1e-6));  // first observation
  CHECK(attention(out, 2) == doctest::Approx(0.7).epsilon(1e-6));  // 0.3*0 + 0.7*1
}

TEST_CASE("smooth: alpha, the start rule and the output attribute") {
  Harness h;
  auto start = h.make(kId, {{"start", "value"}, {"start_value", "0"}, {"output", "hp"}});
  PacketRef out = step(h, *start, {{4, "A"}}, 0);
  CHECK(attribute(item(out, 0), "hp") == doctest::Approx(0.7).epsilon(1e-6));  // 0.3*0 + 0.7
  out = step(h, *start, {{4, "A"}}, 33);
  CHECK(attribute(item(out, 0), "hp") == doctest::Approx(0.91).epsilon(1e-6));  // 0.21 + 0.7
  CHECK(std::isnan(attribute(item(out, 0), "attention")));

  auto none = h.make(kId, {{"alpha", "0"}});  // no smoothing: x itself
  auto frozen = h.make(kId, {{"alpha", "1"}});  // the first observation forever
  for (const char* label : {"B", "A", "C"}) {
    const float x = label[0] == 'A' ? 1.0f : label[0] == 'B' ? 0.5f : 0.0f;
    CHECK(attention(step(h, *none, {{0, label}}, 0), 0) == x);
    CHECK(attention(step(h, *frozen, {{0, label}}, 0), 0) == 0.5f);
  }
  // An existing attribute of the output name is overwritten in place.
  out = step(h, *none, {{0, "A", {{"attention", -5}, {"x", 2}}}}, 0);
  CHECK(item(out, 0).attribute_count == 2);
  CHECK(std::string(item(out, 0).attributes[0].name) == "attention");
  CHECK(attention(out, 0) == 1);
  CHECK(attribute(item(out, 0), "x") == 2);
}

TEST_CASE("smooth: ids absent for longer than timeout_ms are forgotten") {
  Harness h;
  for (const double back : {140.0, 200.0}) {
    CAPTURE(back);
    auto node = h.make(kId, {{"timeout_ms", "100"}});
    step(h, *node, {{3, "A"}}, 0);                                  // HP = 1
    CHECK(attention(step(h, *node, {{3, "C"}}, 50), 0) ==           // 0.3*1 = 0.3
          doctest::Approx(0.3).epsilon(1e-6));
    step(h, *node, {{9, "A"}}, 100);  // id 3 absent
    const float hp = attention(step(h, *node, {{3, "B"}}, back), 0);
    if (back - 50 <= 100)
      CHECK(hp == doctest::Approx(0.44).epsilon(1e-6));  // 0.3*0.3 + 0.7*0.5, remembered
    else
      CHECK(hp == doctest::Approx(0.5).epsilon(1e-6));  // forgotten: a first observation
  }
  // A timestamp earlier than an id's last one (a restarted stream) starts it afresh; so does
  // reset.
  auto node = h.make(kId);
  step(h, *node, {{3, "A"}}, 500);
  CHECK(attention(step(h, *node, {{3, "C"}}, 0), 0) == 0);
  node->reset();
  CHECK(attention(step(h, *node, {{3, "B"}}, 10), 0) == 0.5f);
}

TEST_CASE("smooth: class numbers and plain values from an attribute") {
  Harness h;
  // The simulator's truth head_pose: 0 = A, 1 = B, 2 = C, i.e. the entries of 'classes'.
  auto node = h.make(kId, {{"from", "class_index"}, {"input", "head_pose"}});
  const float poses[] = {0, 2, 1};
  const float expected[] = {1, 0.3f, 0.44f};
  for (int k = 0; k < 3; ++k)
    CHECK(attention(step(h, *node, {{5, "person", {{"head_pose", poses[k]}}}}, k), 0) ==
          doctest::Approx(expected[k]).epsilon(1e-6));
  for (const float bad : {3.0f, 1.5f, -1.0f}) {
    CAPTURE(bad);
    try {
      step(h, *node, {{5, "person", {{"head_pose", bad}}}}, 10);
      FAIL("expected an error");
    } catch (const saccade::host::NodeError& e) {
      CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
      CHECK(contains(e.what(), "input 'objects': object 0 (id 5): attribute 'head_pose' = "));
      CHECK(contains(e.what(), "is not a class number 0..2 of param 'classes'"));
    }
  }
  // The refused packets changed nothing: 0.3*0.44 + 0.7*0 = 0.132.
  CHECK(attention(step(h, *node, {{5, "person", {{"head_pose", 2}}}}, 11), 0) ==
        doctest::Approx(0.132).epsilon(1e-6));

  auto values = h.make(kId, {{"from", "value"}, {"input", "score"}, {"alpha", "0.5"}});
  CHECK(attention(step(h, *values, {{1, "", {{"score", 0.2f}}}}, 0), 0) ==
        doctest::Approx(0.2).epsilon(1e-6));
  CHECK(attention(step(h, *values, {{1, "", {{"score", 0.8f}}}}, 1), 0) ==
        doctest::Approx(0.5).epsilon(1e-6));  // 0.5*0.2 + 0.5*0.8
}

TEST_CASE("smooth: an object without an observation keeps its last value") {
  Harness h;
  auto node = h.make(kId);
  PacketRef out = step(h, *node, {{1, "person"}, {2, ""}}, 0);
  CHECK(item(out, 0).attribute_count == 0);  // nothing known yet
  CHECK(item(out, 1).attribute_count == 0);
  step(h, *node, {{1, "C"}}, 33);                       // 0
  out = step(h, *node, {{1, "person"}}, 66);            // unchanged
  CHECK(attention(out, 0) == 0);
  CHECK(attention(step(h, *node, {{1, "A"}}, 99), 0) ==  // 0.3*0 + 0.7*1
        doctest::Approx(0.7).epsilon(1e-6));
  // One warning for the unknown label, not one per packet.
  int warnings = 0;
  for (const auto& line : h.logs) warnings += contains(line, "label 'person'") ? 1 : 0;
  CHECK(warnings == 1);
  // Being present without an observation keeps an id alive past the timeout.
  auto short_memory = h.make(kId, {{"timeout_ms", "50"}});
  step(h, *short_memory, {{1, "C"}}, 0);
  for (int t = 40; t <= 200; t += 40) step(h, *short_memory, {{1, "?"}}, t);
  CHECK(attention(step(h, *short_memory, {{1, "A"}}, 240), 0) ==
        doctest::Approx(0.7).epsilon(1e-6));
}

TEST_CASE("smooth: bad params and bad inputs are refused with a message") {
  Harness h;
  CHECK(contains(h.create_error(kId, {{"classes", "A=1, B"}}),
                 "param 'classes': entry 'B' is not 'class=number' (e.g. 'A=1, B=0.5, C=0')"));
  CHECK(contains(h.create_error(kId, {{"classes", "A=high"}}), "entry 'A=high' is not"));
  CHECK(contains(h.create_error(kId, {{"classes", "A=1, A=0"}}), "class 'A' twice"));
  CHECK(contains(h.create_error(kId, {{"classes", ""}}),
                 "param 'classes': from = label needs at least one 'class=value' entry"));
  CHECK(contains(h.create_error(kId, {{"from", "value"}}),
                 "param 'input': from = value reads an attribute: give its name"));
  CHECK(contains(h.create_error(kId, {{"output", ""}}), "param 'output': attribute name ''"));
  CHECK(h.create_error(kId, {{"from", "value"}, {"input", "score"}, {"classes", ""}}).empty());

  auto node = h.make(kId);
  auto expect_error = [&](const std::vector<Tracked>& objects, const std::string& message) {
    try {
      step(h, *node, objects, 0);
      FAIL("expected an error: " << message);
    } catch (const saccade::host::NodeError& e) {
      CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
      CHECK_MESSAGE(contains(e.what(), message), e.what());
    }
  };
  expect_error({{1, "A"}, {-1, "A"}},
               "input 'objects': object 1 has id -1; smoothing needs tracked objects (ids >= 0)");
  std::vector<std::pair<std::string, float>> full;
  for (const char* name : {"a0", "a1", "a2", "a3", "a4", "a5", "a6", "a7"})
    full.push_back({name, 0});
  expect_error({{1, "A", full}},
               "input 'objects': object 0 already has 8 attributes, no room for 'attention'");
  // Neither refusal left state behind: id 1's first observation is still to come.
  CHECK(attention(step(h, *node, {{1, "B"}}, 1), 0) == 0.5f);
}
