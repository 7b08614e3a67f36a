// Tests of saccade.classify.adaboost through the plugin ABI: a model file given by param
// (hand-made stumps, so the expected labels, margins and confidence features are computed by
// hand), rows × F with objects, compact rows, the train and state extensions (train → save →
// load → the same outputs as the plain model class), one-vs-all on 3 classes, and the errors.
#include "adaboost_model.hpp"

#include <saccade/test/harness.hpp>

using namespace saccade::test;
using saccade::classify::AdaBoostModel;
using saccade::classify::TrainOptions;

namespace {
const char* kId = "saccade.classify.adaboost";

// Two classes over 6 features; the stumps read features 1, 4 and 5.
//   cat: x1 < 0.5 (alpha 2), x4 > 1 (alpha 1), x5 < 0 (alpha 0.5); dog: the mirror.
const char* kModel =
    "saccade_adaboost 1\nfeature_count 6\nused 3 1 4 5\nclasses 2\nclass dog\nclass cat\n"
    "strong 0 3\nstump 1 0.5 -1 2\nstump 4 1 1 1\nstump 5 0 -1 0.5\n"
    "strong 1 3\nstump 1 0.5 1 2\nstump 4 1 -1 1\nstump 5 0 1 0.5\n";

std::string text_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.text());
  return std::string(p.text()->data, p.text()->length);
}

struct Sample {
  std::vector<float> x;
  uint32_t label;
};

// Calls the train extension through the C ABI.
void train(NodeInstance& node, Harness& h, const std::vector<std::string>& classes,
           const std::vector<Sample>& samples) {
  const saccade_node_t* raw = node.raw();
  const auto* ext =
      static_cast<const saccade_ext_train_t*>(raw->get_extension(raw, SACCADE_EXT_TRAIN));
  REQUIRE(ext);
  std::vector<const char*> names;
  for (const auto& c : classes) names.push_back(c.c_str());
  REQUIRE(ext->begin(raw, names.data(), uint32_t(names.size()), uint32_t(samples.size())) ==
          SACCADE_OK);
  for (const Sample& s : samples) {
    PacketRef v = h.vector(s.x);
    const saccade_packet_t* packets[] = {v.get()};
    const saccade_input_t inputs[2] = {{1, packets}, {0, nullptr}};
    REQUIRE(ext->add(raw, inputs, 2, s.label) == SACCADE_OK);
  }
  REQUIRE(ext->fit(raw) == SACCADE_OK);
}
}  // namespace

TEST_CASE("adaboost node: a hand-made model file, one row and rows with objects") {
  Harness h;
  const fs::path dir = scratch_dir("adaboost_node_file");
  write_text(dir / "model.txt", kModel);
  auto node = h.make(kId, {{"model", (dir / "model.txt").string()}});
  // x1 = 0 < 0.5: cat (+2); x4 = 0 is not > 1: against cat (-1); x5 = -1 < 0: cat (+0.5).
  // Cat's margin (2 - 1 + 0.5) / 3.5, dog's its negative.
  auto out = h.run(*node, {h.vector({9, 0, 9, 9, 0, -1}), PacketRef()});
  REQUIRE(out.size() == 4);
  CHECK(text_of(out[0]) == "cat");
  const auto scores = values_of(out[1]);
  REQUIRE(scores.size() == 2);
  CHECK(scores[1] == doctest::Approx(1.5 / 3.5));
  CHECK(scores[0] == doctest::Approx(-1.5 / 3.5));
  CHECK(names_of(out[1]) == std::vector<std::string>{"dog", "cat"});
  // Confidence: cat's stumps by alpha, d = p (theta - x): x1: 0.5 - 0 = 0.5; x4 (p = -1):
  // -(1 - 0) = -1 (it votes against cat); x5: 0 - (-1) = 1; no 4th stump: 0.
  const auto conf = values_of(out[2]);
  REQUIRE(conf.size() == 7);
  CHECK(conf[0] == doctest::Approx(0.5));
  CHECK(conf[1] == doctest::Approx(-1.0));
  CHECK(conf[2] == doctest::Approx(1.0));
  CHECK(conf[3] == 0.0f);
  CHECK(conf[4] == doctest::Approx(0.5));
  CHECK(conf[5] == doctest::Approx(1.5 / 3.5));
  CHECK(conf[6] == doctest::Approx(-3.0 / 3.5));
  CHECK(names_of(out[2])[4] == "d_sum");
  CHECK(!out[3]);  // no objects in, none out

  // Two rows with objects. Row 2: x1 = 1 (-2), x4 = 2 > 1 (+1), x5 = 1 (-0.5): dog, margin
  // 1.5 / 3.5.
  auto rows = h.run(*node, {h.vector({9, 0, 9, 9, 0, -1, 0, 1, 0, 0, 2, 1}),
                            h.objects({{"", 1, 2, 3, 4}, {"", 5, 6, 7, 8}})});
  CHECK(text_of(rows[0]) == "cat\ndog");
  REQUIRE(values_of(rows[1]).size() == 4);
  const saccade_objects_t& objects = *rows[3].objects();
  REQUIRE(objects.count == 2);
  CHECK(std::string(objects.items[0].label) == "cat");
  CHECK(std::string(objects.items[1].label) == "dog");
  CHECK(objects.items[1].score == doctest::Approx(1.5 / 3.5));
  CHECK(objects.items[1].box[2] == 7.0f);
  // Compact rows: features 1, 4, 5 only.
  auto compact = h.run(*node, {h.vector({0, 0, -1, 1, 2, 1}), h.objects({{"", 1, 2, 3, 4}, {"", 5, 6, 7, 8}})});
  CHECK(text_of(compact[0]) == "cat\ndog");
  CHECK(values_of(compact[1]) == values_of(rows[1]));
  // No objects: no rows.
  auto none = h.run(*node, {h.vector({}), h.objects({})});
  CHECK(text_of(none[0]).empty());
  CHECK(values_of(none[1]).empty());
}

TEST_CASE("adaboost node: bad inputs and models are refused with what was wrong") {
  Harness h;
  const fs::path dir = scratch_dir("adaboost_node_errors");
  write_text(dir / "model.txt", kModel);
  auto node = h.make(kId, {{"model", (dir / "model.txt").string()}});
  try {
    h.run(*node, {h.vector({1, 2, 3, 4}), PacketRef()});
    FAIL("a 4-value vector was accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "input 'features': 4 values for 1 row(s); the model needs 6 (every "
                             "feature) or 3 (its used features) per row"));
  }
  auto untrained = h.make(kId);
  try {
    h.run(*untrained, {h.vector({1, 2}), PacketRef()});
    FAIL("an untrained node classified");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "no model: give param 'model'"));
  }
  CHECK(contains(h.create_error(kId, {{"model", (dir / "none.txt").string()}}),
                 "param 'model': cannot read the model file"));
  write_text(dir / "broken.txt", "saccade_adaboost 1\nfeature_count 6\nused 1 2\nclasses 2\nclass a\n"
                                 "class b\nstrong 0 1\nstump 2 0.5 1 nan\n");
  CHECK(contains(h.create_error(kId, {{"model", (dir / "broken.txt").string()}}),
                 "broken.txt' line 8"));
  // State: nothing to save before training.
  const saccade_node_t* raw = untrained->raw();
  const auto* state =
      static_cast<const saccade_ext_state_t*>(raw->get_extension(raw, SACCADE_EXT_STATE));
  REQUIRE(state);
  CHECK(std::string(state->model_param) == "model");
  CHECK(state->save(raw, (dir / "empty.txt").string().c_str()) == SACCADE_ERROR_INVALID_ARGUMENT);
  CHECK(state->load(raw, (dir / "none.txt").string().c_str()) == SACCADE_ERROR_IO);
  CHECK(state->load(raw, (dir / "broken.txt").string().c_str()) == SACCADE_ERROR_BAD_INPUT);
}

TEST_CASE("adaboost node: trained through the extension, saved, loaded: same outputs as the model class") {
  Harness h;
  // Three classes, 4 features: class c has feature c shifted up by 2 (feature 3 is noise).
  std::mt19937 rng(5);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  std::vector<Sample> samples;
  std::vector<float> flat;
  std::vector<uint32_t> labels;
  for (int i = 0; i < 150; ++i) {
    Sample s{{}, uint32_t(i % 3)};
    for (uint32_t j = 0; j < 4; ++j) s.x.push_back(gauss(rng) + (j == s.label ? 2.0f : 0.0f));
    flat.insert(flat.end(), s.x.begin(), s.x.end());
    labels.push_back(s.label);
    samples.push_back(std::move(s));
  }
  const std::vector<std::string> classes = {"kitchen", "hallway", "living room"};
  auto node = h.create(kId, {{"rounds", "20"}});
  train(*node, h, classes, samples);
  node->start();
  TrainOptions o;
  o.rounds = 20;
  const AdaBoostModel reference = AdaBoostModel::train(classes, 4, flat, labels, o);
  const fs::path dir = scratch_dir("adaboost_node_train");
  const saccade_node_t* raw = node->raw();
  const auto* state =
      static_cast<const saccade_ext_state_t*>(raw->get_extension(raw, SACCADE_EXT_STATE));
  REQUIRE(state->save(raw, (dir / "model.txt").string().c_str()) == SACCADE_OK);
  CHECK(AdaBoostModel::load((dir / "model.txt").string()).to_text() == reference.to_text());
  auto loaded = h.make(kId, {{"model", (dir / "model.txt").string()}});
  int correct = 0;
  for (const Sample& s : samples) {
    const auto a = h.run(*node, {h.vector(s.x), PacketRef()});
    const auto b = h.run(*loaded, {h.vector(s.x), PacketRef()});
    const auto d = reference.decide(s.x);
    CHECK(text_of(a[0]) == classes[d.label]);
    CHECK(text_of(b[0]) == text_of(a[0]));
    CHECK(values_of(b[1]) == values_of(a[1]));
    CHECK(values_of(b[2]) == values_of(a[2]));
    correct += text_of(a[0]) == classes[s.label];
  }
  MESSAGE("3 classes, 20 rounds: training accuracy " << correct << "/150");
  CHECK(correct >= 120);

  // A sample of another length is refused, naming the port and both lengths.
  const auto* ext = static_cast<const saccade_ext_train_t*>(raw->get_extension(raw, SACCADE_EXT_TRAIN));
  const char* names[] = {"a", "b"};
  auto fresh = h.create(kId);
  const saccade_node_t* fr = fresh->raw();
  REQUIRE(ext->begin(fr, names, 2, 0) == SACCADE_OK);
  PacketRef v3 = h.vector({1, 2, 3}), v2 = h.vector({1, 2});
  const saccade_packet_t* p3[] = {v3.get()};
  const saccade_packet_t* p2[] = {v2.get()};
  const saccade_input_t in3[2] = {{1, p3}, {0, nullptr}}, in2[2] = {{1, p2}, {0, nullptr}};
  REQUIRE(ext->add(fr, in3, 2, 0) == SACCADE_OK);
  CHECK(ext->add(fr, in2, 2, 1) == SACCADE_ERROR_BAD_INPUT);
  CHECK(contains(fresh->last_error(), "input 'features': 2 values, the first sample had 3"));
  // Fitting with a class lacking samples fails and keeps the node untrained.
  CHECK(ext->fit(fr) == SACCADE_ERROR_INVALID_ARGUMENT);
  CHECK(contains(fresh->last_error(), "class 'b' has no training sample"));
}

TEST_CASE("adaboost node: time for 5 rows with a 50-round model (informative, not asserted)") {
  Harness h;
  std::mt19937 rng(1);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  const uint32_t f = 200;
  std::vector<float> x;
  std::vector<uint32_t> y;
  for (int i = 0; i < 200; ++i) {
    y.push_back(uint32_t(i % 3));
    for (uint32_t j = 0; j < f; ++j) x.push_back(gauss(rng) + (j % 3 == y.back() ? 0.7f : 0.0f));
  }
  TrainOptions o;
  const AdaBoostModel m = AdaBoostModel::train({"a", "b", "c"}, f, x, y, o);
  const fs::path dir = scratch_dir("adaboost_node_speed");
  m.save((dir / "m.txt").string());
  auto node = h.make(kId, {{"model", (dir / "m.txt").string()}});
  const PacketRef rows = h.vector(std::vector<float>(x.begin(), x.begin() + 5 * f));
  const PacketRef objects = h.objects({{"", 0, 0, 1, 1}, {"", 0, 0, 1, 1}, {"", 0, 0, 1, 1},
                                       {"", 0, 0, 1, 1}, {"", 0, 0, 1, 1}});
  const double us = cpu_us_per_call([&](int) { h.run(*node, {rows, objects}); }, 500);
  MESSAGE("5 rows, 3 classes x 50 rounds: " << us << " us per call");
}
