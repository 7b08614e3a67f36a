// Tests of saccade.filter.majority_vote through the plugin ABI on hand-computed label
// sequences: the per-window winners and their shares, the vote across windows and its two tie
// rules, the averaged confidence vector, reset, and the refusals.
#include <saccade/test/harness.hpp>

using namespace saccade::test;

namespace majority_vote_test {
const char* kVoteId = "saccade.filter.majority_vote";

std::string text_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.text());
  return std::string(p.text()->data, p.text()->length);
}

struct Voted {
  std::string label;
  std::vector<float> agreement;
  std::vector<std::string> agreement_names;
  PacketRef mean_confidence;
};

Voted step(Harness& h, NodeInstance& node, const std::string& label,
           const std::vector<float>& confidence = {}) {
  PacketRef c;
  if (!confidence.empty()) c = h.vector(confidence);
  auto out = h.run(node, {h.packets->text(h.next_pool++, label), c});
  REQUIRE(out.size() == 3);
  return {text_of(out[0]), values_of(out[1]), names_of(out[1]), out[2]};
}
}  // namespace majority_vote_test

using namespace majority_vote_test;

TEST_CASE("majority_vote: windows 1, 3, 5 over A A B B A, shares and the voted label") {
  Harness h;
  auto node = h.make(kVoteId, {{"windows", "[5, 1, 3]"}});  // sorted: 1, 3, 5
  // Frame 1 (A): every window is [A].
  Voted v = step(h, *node, "A");
  CHECK(v.label == "A");
  CHECK(v.agreement == std::vector<float>{1, 1, 1, 1});
  CHECK(v.agreement_names ==
        std::vector<std::string>{"window1", "window3", "window5", "confidence"});
  CHECK(!v.mean_confidence);  // no confidence in, none out
  step(h, *node, "A");
  // Frame 3 (B), newest first B A A: window 1 → B (1/1), window 3 → A (2/3), window 5 (3 frames
  // so far) → A (2/3). A wins two windows. A's shares: 0, 2/3, 2/3 → confidence 4/9.
  v = step(h, *node, "B");
  CHECK(v.label == "A");
  REQUIRE(v.agreement.size() == 4);
  CHECK(v.agreement[0] == doctest::Approx(1.0));
  CHECK(v.agreement[1] == doctest::Approx(2.0 / 3));
  CHECK(v.agreement[2] == doctest::Approx(2.0 / 3));
  CHECK(v.agreement[3] == doctest::Approx(4.0 / 9));
  // Frame 4 (B), B B A A: window 1 → B; window 3 (B B A) → B 2/3; window 5 (4 frames) 2 to 2,
  // the tie goes to the label seen last, B (2/4). B: (1 + 2/3 + 1/2) / 3 = 13/18.
  v = step(h, *node, "B");
  CHECK(v.label == "B");
  CHECK(v.agreement[1] == doctest::Approx(2.0 / 3));
  CHECK(v.agreement[2] == doctest::Approx(0.5));
  CHECK(v.agreement[3] == doctest::Approx(13.0 / 18));
  // Frame 5 (A), A B B A A: window 1 → A; window 3 (A B B) → B 2/3; window 5 → A 3/5.
  // A wins two windows; its shares 1, 1/3, 3/5 → 29/45.
  v = step(h, *node, "A");
  CHECK(v.label == "A");
  CHECK(v.agreement[0] == doctest::Approx(1.0));
  CHECK(v.agreement[1] == doctest::Approx(2.0 / 3));
  CHECK(v.agreement[2] == doctest::Approx(3.0 / 5));
  CHECK(v.agreement[3] == doctest::Approx(29.0 / 45));
  // Frame 6 (C), C A B B A: window 5 is full now, the first A has left it.
  // Window 1 → C; window 3 (C A B): 1 each, the tie goes to the newest, C; window 5: A 2, B 2,
  // C 1: A was seen last (frame 5) → A (2/5). C wins two windows: shares 1, 1/3, 1/5.
  v = step(h, *node, "C");
  CHECK(v.label == "C");
  CHECK(v.agreement[1] == doctest::Approx(1.0 / 3));
  CHECK(v.agreement[2] == doctest::Approx(2.0 / 5));
  CHECK(v.agreement[3] == doctest::Approx((1 + 1.0 / 3 + 1.0 / 5) / 3));

  // reset forgets every frame: B alone wins everything.
  node->reset();
  v = step(h, *node, "B");
  CHECK(v.label == "B");
  CHECK(v.agreement == std::vector<float>{1, 1, 1, 1});
}

TEST_CASE("majority_vote: a tie between windows goes to the shortest window's winner") {
  Harness h;
  auto node = h.make(kVoteId, {{"windows", "[3, 1]"}});
  step(h, *node, "kitchen");
  step(h, *node, "kitchen");
  // Window 1 → hallway, window 3 → kitchen (2/3): one window each; window 1 is the shorter.
  Voted v = step(h, *node, "hallway");
  CHECK(v.label == "hallway");
  CHECK(v.agreement[2] == doctest::Approx((1.0 + 1.0 / 3) / 2));
  // The empty label is a label like any other.
  v = step(h, *node, "");
  CHECK(v.label == "");
  v = step(h, *node, "");
  CHECK(v.label == "");
  CHECK(v.agreement[1] == doctest::Approx(2.0 / 3));
}

TEST_CASE("majority_vote: the confidence vector is averaged per window, then over windows") {
  Harness h;
  auto node = h.make(kVoteId, {{"windows", "[1, 3, 5]"}});
  std::vector<float> expected_c;
  for (int k = 1; k <= 6; ++k) {
    // Frame k: c = k, rejected = k % 2.
    PacketRef c = h.packets->vector(h.next_pool++, 2, true);
    c.vector()->data[0] = float(k % 2);
    c.vector()->data[1] = float(k);
    std::snprintf(c.vector()->names, SACCADE_NAME_SIZE, "rejected");
    std::snprintf(c.vector()->names + SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "c");
    auto out = h.run(*node, {h.packets->text(h.next_pool++, "living"), c});
    REQUIRE(out[2]);
    const auto mean = values_of(out[2]);
    CHECK(names_of(out[2]) == std::vector<std::string>{"rejected", "c"});
    CAPTURE(k);
    if (k == 2) {
      // Window 1: c 2, rejected 0; window 3 (2 frames): 1.5, 0.5; window 5: 1.5, 0.5.
      CHECK(mean[1] == doctest::Approx((2 + 1.5 + 1.5) / 3));
      CHECK(mean[0] == doctest::Approx((0 + 0.5 + 0.5) / 3));
    }
    if (k == 6) {
      // Window 1: 6; window 3: (6 + 5 + 4) / 3 = 5; window 5: (6 + 5 + 4 + 3 + 2) / 5 = 4.
      // rejected: 0; 1/3; 2/5.
      CHECK(mean[1] == doctest::Approx(5.0));
      CHECK(mean[0] == doctest::Approx((0 + 1.0 / 3 + 2.0 / 5) / 3));
    }
  }
  // Frame 7 has no vector: no mean out; the label still votes.
  auto out = h.run(*node, {h.packets->text(h.next_pool++, "living"), PacketRef()});
  CHECK(text_of(out[0]) == "living");
  CHECK(!out[2]);
  // Frame 8 (c = 8): the means leave frame 7 out. Window 1: 8; window 3 (8, -, 6): 7; window 5
  // (8, -, 6, 5, 4): 23/4.
  out = h.run(*node, {h.packets->text(h.next_pool++, "living"), h.vector({0, 8})});
  REQUIRE(out[2]);
  CHECK(values_of(out[2])[1] == doctest::Approx((8 + 7 + 23.0 / 4) / 3));
  CHECK(names_of(out[2]) == std::vector<std::string>{"", ""});  // as this frame's vector
}

TEST_CASE("majority_vote: refusals name the param or the input") {
  Harness h;
  CHECK(contains(h.create_error(kVoteId, {{"windows", "[5, 2.5]"}}),
                 "param 'windows': 2.500000 is not a whole number of frames in [1, 100000]"));
  CHECK(contains(h.create_error(kVoteId, {{"windows", "[5, 5]"}}),
                 "param 'windows': window 5 twice"));
  CHECK(contains(h.create_error(kVoteId, {{"windows", "[]"}}),
                 "param 'windows': give at least one window"));

  auto node = h.make(kVoteId);
  try {
    h.run(*node, {h.packets->text(h.next_pool++, "a\nb"), PacketRef()});
    FAIL("two lines were accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "input 'label': 'a\nb' has several lines"));
  }
  h.run(*node, {h.packets->text(h.next_pool++, "a"), h.vector({1, 2})});
  try {
    h.run(*node, {h.packets->text(h.next_pool++, "a"), h.vector({1, 2, 3})});
    FAIL("a longer confidence vector was accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "input 'confidence': 3 values, earlier frames had 2"));
  }
  try {
    h.run(*node, {h.packets->text(h.next_pool++, "a"), h.vector({1, NAN})});
    FAIL("NaN was accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "input 'confidence': element 1 is not finite"));
  }
}
