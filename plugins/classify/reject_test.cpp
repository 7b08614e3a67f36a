// Tests of saccade.classify.reject through the plugin ABI: the threshold scheme on adaboost's
// confidence vector (values by hand), the perceptron from a hand-written model file (c by
// hand), rows with labels, the train and state extensions (train → save → load gives the
// plain model class's c), and the refusals.
#include "reject_model.hpp"

#include <saccade/test/harness.hpp>

using namespace saccade::test;
using saccade::classify::RejectPerceptron;

namespace reject_test {
const char* kRejectId = "saccade.classify.reject";

std::string text_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.text());
  return std::string(p.text()->data, p.text()->length);
}

// adaboost's confidence layout for K = 3: d1..d4, d_sum, margin, diff1, diff2 (repeated per
// row).
PacketRef confidence(Harness& h, const std::vector<float>& values) {
  static const char* names[] = {"d1", "d2", "d3", "d4", "d_sum", "margin", "diff1", "diff2"};
  PacketRef p = h.packets->vector(h.next_pool++, uint32_t(values.size()), true);
  for (size_t k = 0; k < values.size(); ++k) {
    p.vector()->data[k] = values[k];
    std::snprintf(p.vector()->names + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                  names[k % 8]);
  }
  return p;
}

PacketRef text(Harness& h, const std::string& s) { return h.packets->text(h.next_pool++, s); }

void train(NodeInstance& node, Harness& h, const std::vector<std::string>& classes,
           const std::vector<std::vector<float>>& rows, const std::vector<uint32_t>& labels) {
  const saccade_node_t* raw = node.raw();
  const auto* ext =
      static_cast<const saccade_ext_train_t*>(raw->get_extension(raw, SACCADE_EXT_TRAIN));
  REQUIRE(ext);
  std::vector<const char*> names;
  for (const auto& c : classes) names.push_back(c.c_str());
  REQUIRE(ext->begin(raw, names.data(), uint32_t(names.size()), uint32_t(rows.size())) ==
          SACCADE_OK);
  for (size_t i = 0; i < rows.size(); ++i) {
    PacketRef v = h.vector(rows[i]);
    const saccade_packet_t* packets[] = {v.get()};
    const saccade_input_t inputs[2] = {{1, packets}, {0, nullptr}};
    REQUIRE(ext->add(raw, inputs, 2, labels[i]) == SACCADE_OK);
  }
  REQUIRE(ext->fit(raw) == SACCADE_OK);
}

std::string error_of(Harness& h, NodeInstance& node, const std::vector<PacketRef>& in) {
  try {
    h.run(node, in);
  } catch (const saccade::host::NodeError& e) {
    return e.what();
  }
  return "";
}
}  // namespace reject_test

using namespace reject_test;

TEST_CASE("reject: threshold on the winner's margin (the paper's simple scheme)") {
  Harness h;
  auto node = h.make(kRejectId, {{"mode", "threshold"}});  // t_max 0: Table 1's "H < 0"
  auto out = h.run(*node, {confidence(h, {1, 1, 1, 1, 4, 0.3f, -0.5f, -0.9f}), text(h, "kitchen")});
  REQUIRE(out.size() == 3);
  CHECK(text_of(out[0]) == "accept");
  CHECK(text_of(out[1]) == "kitchen");
  CHECK(values_of(out[2]) == std::vector<float>{0, 0.3f});
  CHECK(names_of(out[2]) == std::vector<std::string>{"rejected", "margin"});
  // Two rows (the label's two lines): margins -0.1 (rejected) and 0 (not below 0: accepted).
  out = h.run(*node, {confidence(h, {1, 1, 1, 1, 4, -0.1f, -0.5f, -0.9f,  //
                                     0, 0, 0, 0, 0, 0.0f, 0, 0}),
                      text(h, "living\nhallway")});
  CHECK(text_of(out[0]) == "reject\naccept");
  CHECK(text_of(out[1]) == "unknown\nhallway");
  CHECK(values_of(out[2]) == std::vector<float>{1, -0.1f, 0, 0});
  // Without a label: rows by the 'margin' elements, no class output.
  out = h.run(*node, {confidence(h, {1, 1, 1, 1, 4, -0.1f, -0.5f, -0.9f}), PacketRef()});
  CHECK(text_of(out[0]) == "reject");
  CHECK(!out[1]);
  // No rows: empty outputs.
  out = h.run(*node, {confidence(h, {}), text(h, "")});
  CHECK(text_of(out[0]).empty());
  CHECK(values_of(out[2]).empty());

  auto strict =
      h.make(kRejectId, {{"mode", "threshold"}, {"t_max", "0.5"}, {"reject_label", "no idea"}});
  out = h.run(*strict, {confidence(h, {1, 1, 1, 1, 4, 0.3f, -0.5f, -0.9f}), text(h, "kitchen")});
  CHECK(text_of(out[0]) == "reject");
  CHECK(text_of(out[1]) == "no idea");
  // Another element: d_sum against 5.
  auto by_sum = h.make(kRejectId, {{"mode", "threshold"}, {"element", "d_sum"}, {"t_max", "5"}});
  out = h.run(*by_sum, {confidence(h, {1, 1, 1, 1, 4, 0.3f, -0.5f, -0.9f}), PacketRef()});
  CHECK(text_of(out[0]) == "reject");
  CHECK(values_of(out[2]) == std::vector<float>{1, 4});
}

TEST_CASE("reject: perceptron from a model file (the paper's advanced scheme)") {
  Harness h;
  const fs::path dir = scratch_dir("reject_node_model");
  // c = 2 (x0 - 1) / 2 - 1 (x1 - 0) / 0.5 + 0.5 = (x0 - 1) - 2 x1 + 0.5.
  write_text(dir / "m.txt",
             "# hand-made\nsaccade_reject_perceptron 1\nfeatures 2\nnames margin diff1\n"
             "mean 1 0\nstd 2 0.5\nweights 2 -1\nbias 0.5\n");
  auto node = h.make(kRejectId, {{"mode", "perceptron"}, {"model", (dir / "m.txt").string()}});
  // Row 1: x = (3, 0.5): c = 2 - 1 + 0.5 = 1.5 → accept. Row 2: x = (1, 1): c = -2 + 0.5 =
  // -1.5 → reject.
  PacketRef v = h.packets->vector(h.next_pool++, 4, true);
  const float x[] = {3, 0.5f, 1, 1};
  const char* names[] = {"margin", "diff1", "margin", "diff1"};
  for (int k = 0; k < 4; ++k) {
    v.vector()->data[k] = x[k];
    std::snprintf(v.vector()->names + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s", names[k]);
  }
  auto out = h.run(*node, {v, text(h, "dining\nkitchen")});
  CHECK(text_of(out[0]) == "accept\nreject");
  CHECK(text_of(out[1]) == "dining\nunknown");
  CHECK(values_of(out[2]) == std::vector<float>{0, 1.5f, 1, -1.5f});
  CHECK(names_of(out[2]) == std::vector<std::string>{"rejected", "c", "rejected", "c"});
  // Without a label the rows come from the model's width.
  out = h.run(*node, {h.vector({3, 0.5f, 1, 1}), PacketRef()});
  CHECK(text_of(out[0]) == "accept\nreject");

  // Names that are not the model's are refused, naming both.
  std::snprintf(v.vector()->names + SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "d_sum");
  CHECK(contains(error_of(h, *node, {v, PacketRef()}),
                 "input 'confidence': element 1 is named 'd_sum', the model's feature 1 is "
                 "'diff1'"));
  CHECK(contains(error_of(h, *node, {h.vector({1, 2, 3}), PacketRef()}),
                 "input 'confidence': 3 values are not rows of the perceptron model's 2 "
                 "features"));
  CHECK(contains(error_of(h, *node, {h.vector({1, 2, 3}), text(h, "a\nb")}),
                 "input 'confidence': 3 values do not make 2 row(s) of equal length (one per "
                 "line of input 'label')"));
  CHECK(contains(error_of(h, *node, {h.vector({1, 2, 3}), text(h, "a")}),
                 "input 'confidence': 3 values per row, the perceptron model has 2 features"));

  write_text(dir / "bad.txt", "saccade_reject_perceptron 1\nfeatures 2\nweights 1\nbias 0\n");
  CHECK(contains(h.create_error(kRejectId, {{"mode", "perceptron"},
                                            {"model", (dir / "bad.txt").string()}}),
                 "param 'model': '" + (dir / "bad.txt").string() +
                     "' line 3: 'weights' has 1 values, 'features' says 2"));
  CHECK(contains(h.create_error(kRejectId, {{"mode", "threshold"},
                                            {"model", (dir / "m.txt").string()}}),
                 "param 'model': a model is for mode perceptron; mode is threshold"));
  auto untrained = h.make(kRejectId, {{"mode", "perceptron"}});
  CHECK(contains(error_of(h, *untrained, {h.vector({1, 2}), PacketRef()}),
                 "no model: give param 'model' a perceptron model file, or train the node first"));
}

TEST_CASE("reject: trained through the extensions, saved, loaded: the model class's c") {
  Harness h;
  const fs::path dir = scratch_dir("reject_node_train");
  // accept when x0 > x1 (+ some overlap at the border).
  std::vector<std::vector<float>> rows;
  std::vector<uint32_t> labels;  // classes {"reject", "accept"}: accept is index 1
  std::vector<float> flat;
  std::vector<bool> accept;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int i = 0; i < 60; ++i) {
    const float a = u(rng), b = u(rng);
    const bool ok = a - b + 0.2f * u(rng) > 0;
    rows.push_back({a, b, 0.5f});
    labels.push_back(ok ? 1 : 0);
    flat.insert(flat.end(), {a, b, 0.5f});
    accept.push_back(ok);
  }
  auto node = h.make(kRejectId, {{"mode", "perceptron"}, {"epochs", "30"}});
  train(*node, h, {"reject", "accept"}, rows, labels);
  const RejectPerceptron reference = RejectPerceptron::train(flat, 3, accept, 30, true);

  const saccade_node_t* raw = node->raw();
  const auto* state =
      static_cast<const saccade_ext_state_t*>(raw->get_extension(raw, SACCADE_EXT_STATE));
  REQUIRE(state);
  const std::string path = (dir / "trained.txt").string();
  REQUIRE(state->save(raw, path.c_str()) == SACCADE_OK);
  CHECK(RejectPerceptron::load(path).weights == reference.weights);

  auto loaded = h.make(kRejectId, {{"mode", "perceptron"}, {"model", path}});
  for (int i = 0; i < 60; ++i) {
    auto out = h.run(*loaded, {h.vector(rows[i]), PacketRef()});
    const double c = reference.confidence(rows[i].data());
    CHECK(values_of(out[2])[1] == doctest::Approx(c).epsilon(1e-6));
    CHECK(text_of(out[0]) == (c < 0 ? "reject" : "accept"));
  }
  size_t errors = 0;
  for (int i = 0; i < 60; ++i) errors += (reference.confidence(rows[i].data()) >= 0) != accept[i];
  CHECK(errors == reference.training_errors);

  // Other classes and the threshold mode are refused.
  const auto* ext =
      static_cast<const saccade_ext_train_t*>(raw->get_extension(raw, SACCADE_EXT_TRAIN));
  const char* three[] = {"accept", "reject", "maybe"};
  CHECK(ext->begin(raw, three, 3, 0) == SACCADE_ERROR_INVALID_ARGUMENT);
  CHECK(contains(node->last_error(), "train: two classes are needed, 'accept' (the classifier "
                                     "was right) and 'reject' (it was wrong); got 3: accept, "
                                     "reject, maybe"));
  // Other names: the second class is the accepted one ("wrong" has index 0 here).
  auto named = h.make(kRejectId, {{"epochs", "30"}});
  std::vector<uint32_t> right_wrong(labels);
  train(*named, h, {"wrong", "right"}, rows, right_wrong);
  for (int i = 0; i < 60; ++i)
    CHECK(text_of(h.run(*named, {h.vector(rows[i]), PacketRef()})[0]) ==
          (reference.confidence(rows[i].data()) < 0 ? "reject" : "accept"));
  auto threshold = h.make(kRejectId, {{"mode", "threshold"}});
  const saccade_node_t* t = threshold->raw();
  const auto* threshold_ext =
      static_cast<const saccade_ext_train_t*>(t->get_extension(t, SACCADE_EXT_TRAIN));
  const char* classes[] = {"accept", "reject"};
  CHECK(threshold_ext->begin(t, classes, 2, 0) == SACCADE_ERROR_INVALID_ARGUMENT);
  CHECK(contains(threshold->last_error(), "param 'mode' is threshold, which learns nothing"));
}

TEST_CASE("reject: threshold refusals name the element") {
  Harness h;
  auto node = h.make(kRejectId, {{"mode", "threshold"}});
  CHECK(contains(error_of(h, *node, {h.vector({1, 2}), text(h, "a")}),
                 "input 'confidence': row 0 has no element named 'margin' (param 'element'); "
                 "the vector has no element names"));
  CHECK(contains(error_of(h, *node, {confidence(h, {1, 1, 1, 1, 4, NAN, 0, 0}), text(h, "a")}),
                 "input 'confidence': row 0, element 5 is not finite"));
  CHECK(contains(h.create_error(kRejectId, {{"mode", "threshold"}, {"element", ""}}),
                 "param 'element'"));
}
