// Tests of saccade.classify.svm through the plugin ABI: hand-made libsvm models (linear kernel,
// so the decision values are computed by hand), class names from the param, the sidecar file
// and the labels, rows with objects; training through the extension gives the very model file
// `svm-train` writes for the same samples (Debian libsvm-tools), and its probabilities are
// `svm-predict -b 1`'s; save -> load keeps every output; bad models and inputs are refused with
// what was wrong. (The parity test through `saccade train` is tests/systems/libsvm_parity_test.py.)
#include "svm_model_file.hpp"

#include <saccade/test/harness.hpp>

#include <cstdlib>
#include <sstream>

using namespace saccade::test;

namespace {
const char* kId = "saccade.classify.svm";

// Two classes, labels 1 and -1: f(x) = 1·<(1,2,0), x> - 1·<(-1,0,1), x> - 0.5
//                                    = 2 x1 + 2 x2 - x3 - 0.5  (> 0: label 1).
const char* kBinary =
    "svm_type c_svc\nkernel_type linear\nnr_class 2\ntotal_sv 2\nrho 0.5\nlabel 1 -1\n"
    "nr_sv 1 1\nSV\n1 1:1 2:2 \n-1 1:-1 3:1 \n";

// Three classes in the model order labels 3, 1, 2, one support vector each (e1, e2, e3), rho 0.
// libsvm's pair (i, j) sums class i's vectors with their coefficient j - 1 and class j's with
// coefficient i: (0,1): x1 - x2; (0,2): x1 - x3; (1,2): x2 - x3. The largest coordinate wins.
const char* kThree =
    "svm_type c_svc\nkernel_type linear\nnr_class 3\ntotal_sv 3\nrho 0 0 0\nlabel 3 1 2\n"
    "nr_sv 1 1 1\nSV\n1 1 1:1 \n-1 1 2:1 \n-1 -1 3:1 \n";

std::string text_of(const PacketRef& p) {
  REQUIRE(p);
  REQUIRE(p.text());
  return std::string(p.text()->data, p.text()->length);
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  REQUIRE_MESSAGE(in.good(), "cannot read " << file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

const saccade_ext_state_t* state_of(NodeInstance& node) {
  const saccade_node_t* raw = node.raw();
  return static_cast<const saccade_ext_state_t*>(raw->get_extension(raw, SACCADE_EXT_STATE));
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
  REQUIRE_MESSAGE(ext->fit(raw) == SACCADE_OK, node.last_error());
}

// Three overlapping Gaussian classes in 5 dimensions; values are multiples of 1/1024 so that
// the text of the libsvm file is exact both as float (the node's input) and as double
// (svm-train's).
std::vector<Sample> gaussian_classes(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Sample> out;
  for (int i = 0; i < n; ++i) {
    Sample s{{}, uint32_t(i % 3)};
    for (uint32_t j = 0; j < 5; ++j)
      s.x.push_back(float(std::round((gauss(rng) + (j == s.label ? 1.5 : 0.0)) * 1024) / 1024));
    out.push_back(std::move(s));
  }
  return out;
}

void write_libsvm(const fs::path& file, const std::vector<Sample>& samples,
                  const std::vector<int>& labels) {
  std::ofstream out(file);
  char value[64];
  for (const Sample& s : samples) {
    out << labels[s.label];
    for (size_t j = 0; j < s.x.size(); ++j) {
      std::snprintf(value, sizeof value, "%.17g", double(s.x[j]));  // exact: k / 1024
      if (s.x[j] != 0.0f) out << " " << j + 1 << ":" << value;
    }
    out << "\n";
  }
  REQUIRE(out.good());
}

void run_command(const std::string& command) {
  const int status = std::system((command + " > /dev/null 2>&1").c_str());
  REQUIRE_MESSAGE(status == 0, "failed (libsvm-tools installed?): " << command);
}
}  // namespace

TEST_CASE("svm node: a hand-made binary model: labels, decision values, hand-computed") {
  Harness h;
  const fs::path dir = scratch_dir("svm_binary");
  write_text(dir / "binary.model", kBinary);
  auto node = h.make(kId, {{"model", (dir / "binary.model").string()}});
  auto out = h.run(*node, {h.vector({1, 0, 0}), PacketRef()});
  REQUIRE(out.size() == 4);
  CHECK(text_of(out[0]) == "1");  // no names: the label's text
  CHECK(values_of(out[1]) == std::vector<float>{1.5f});
  CHECK(names_of(out[1]) == std::vector<std::string>{"1/-1"});
  CHECK(!out[2]);  // no probability information in the model
  CHECK(!out[3]);  // no objects
  // 2·0.25 + 2·0 - 2 - 0.5 = -2: label -1. A vector longer than the support vectors is fine
  // (libsvm's sparse semantics: the 4th feature meets zeros).
  out = h.run(*node, {h.vector({0.25f, 0, 2, 7}), PacketRef()});
  CHECK(text_of(out[0]) == "-1");
  CHECK(values_of(out[1])[0] == doctest::Approx(-2.0));
}

TEST_CASE("svm node: three classes, the classes param, rows with objects") {
  Harness h;
  const fs::path dir = scratch_dir("svm_three");
  write_text(dir / "three.model", kThree);
  // Names in ascending label order: 1 = one, 2 = two, 3 = three.
  auto node = h.make(kId, {{"model", (dir / "three.model").string()}, {"classes", "one, two,three"}});
  // (0.2, 0.9, 0.1): pairs (3,1): -0.7 -> 1; (3,2): 0.1 -> 3; (1,2): 0.8 -> 1. Label 1 wins both
  // its pairs. Row 2, (0.1, 0.3, 0.5): -0.2 -> 1, -0.4 -> 2, -0.2 -> 2: label 2, two votes.
  auto out = h.run(*node, {h.vector({0.2f, 0.9f, 0.1f, 0.1f, 0.3f, 0.5f}),
                           h.objects({{"person", 1, 2, 3, 4}, {"person", 5, 6, 7, 8}})});
  CHECK(text_of(out[0]) == "one\ntwo");
  const auto d = values_of(out[1]);
  REQUIRE(d.size() == 6);
  CHECK(d[0] == doctest::Approx(-0.7));
  CHECK(d[1] == doctest::Approx(0.1));
  CHECK(d[2] == doctest::Approx(0.8));
  CHECK(d[5] == doctest::Approx(-0.2));
  CHECK(names_of(out[1])[0] == "three/one");
  CHECK(names_of(out[1])[2] == "one/two");
  const saccade_objects_t& objects = *out[3].objects();
  REQUIRE(objects.count == 2);
  CHECK(std::string(objects.items[0].label) == "one");
  CHECK(std::string(objects.items[1].label) == "two");
  CHECK(objects.items[1].score == 1.0f);  // 2 of the K - 1 = 2 pairwise votes
  CHECK(objects.items[1].box[2] == 7.0f);
  // No objects: no rows.
  out = h.run(*node, {h.vector({}), h.objects({})});
  CHECK(text_of(out[0]).empty());
  CHECK(values_of(out[1]).empty());

  // The sidecar names the labels when the param does not.
  write_text(dir / "three.model.classes", "# names\n3 C\n1 A\n2 B\n");
  auto named = h.make(kId, {{"model", (dir / "three.model").string()}});
  CHECK(text_of(h.run(*named, {h.vector({0.9f, 0.2f, 0.1f}), PacketRef()})[0]) == "C");
  // The param comes first.
  auto both = h.make(kId, {{"model", (dir / "three.model").string()}, {"classes", "x,y,z"}});
  CHECK(text_of(h.run(*both, {h.vector({0.9f, 0.2f, 0.1f}), PacketRef()})[0]) == "z");
  // save writes the model as libsvm does and the names beside it.
  REQUIRE(state_of(*named)->save(named->raw(), (dir / "copy.model").string().c_str()) == SACCADE_OK);
  CHECK(read_text(dir / "copy.model.classes").find("3 C\n") != std::string::npos);
  auto copy = h.make(kId, {{"model", (dir / "copy.model").string()}});
  CHECK(text_of(h.run(*copy, {h.vector({0.1f, 0.2f, 0.9f}), PacketRef()})[0]) == "B");
}

TEST_CASE("svm node: trained through the extension = svm-train on the same file; save -> load") {
  Harness h;
  const fs::path dir = scratch_dir("svm_train");
  const std::vector<Sample> samples = gaussian_classes(150, 11);
  const std::vector<Sample> test = gaussian_classes(60, 12);

  SUBCASE("numeric class names are the labels: the model file is svm-train's") {
    write_libsvm(dir / "train.svm", samples, {1, 2, 3});
    run_command("svm-train -q -t 2 -c 4 -g 0.25 '" + (dir / "train.svm").string() + "' '" +
                (dir / "reference.model").string() + "'");
    auto node = h.create(kId, {{"kernel", "rbf"}, {"c", "4"}, {"gamma", "0.25"}});
    train(*node, h, {"1", "2", "3"}, samples);
    node->start();
    REQUIRE(state_of(*node)->save(node->raw(), (dir / "trained.model").string().c_str()) == SACCADE_OK);
    CHECK(read_text(dir / "trained.model") == read_text(dir / "reference.model"));
    CHECK(!fs::exists(dir / "trained.model.classes"));
    // The svm-train model predicts the held-out rows as svm-predict does.
    write_libsvm(dir / "test.svm", test, {1, 2, 3});
    run_command("svm-predict '" + (dir / "test.svm").string() + "' '" +
                (dir / "reference.model").string() + "' '" + (dir / "predicted.txt").string() + "'");
    std::istringstream predicted(read_text(dir / "predicted.txt"));
    auto loaded = h.make(kId, {{"model", (dir / "reference.model").string()}});
    int agree = 0;
    for (const Sample& s : test) {
      std::string expected;
      predicted >> expected;
      const auto a = h.run(*node, {h.vector(s.x), PacketRef()});
      const auto b = h.run(*loaded, {h.vector(s.x), PacketRef()});
      agree += text_of(a[0]) == expected;
      CHECK(text_of(b[0]) == text_of(a[0]));
      CHECK(values_of(b[1]) == values_of(a[1]));
    }
    CHECK(agree == int(test.size()));
  }

  SUBCASE("named classes: labels 1..K and the sidecar; probabilities are svm-predict -b 1's") {
    write_libsvm(dir / "train.svm", samples, {1, 2, 3});
    run_command("svm-train -q -b 1 -t 1 -d 2 -r 1 -g 0.5 '" + (dir / "train.svm").string() +
                "' '" + (dir / "reference.model").string() + "'");
    auto node = h.create(kId, {{"kernel", "poly"}, {"degree", "2"}, {"coef0", "1"},
                               {"gamma", "0.5"}, {"probability", "true"}});
    train(*node, h, {"frontal", "turned", "away"}, samples);
    node->start();
    REQUIRE(state_of(*node)->save(node->raw(), (dir / "trained.model").string().c_str()) == SACCADE_OK);
    CHECK(read_text(dir / "trained.model") == read_text(dir / "reference.model"));
    CHECK(read_text(dir / "trained.model.classes").find("2 turned\n") != std::string::npos);
    write_libsvm(dir / "test.svm", test, {1, 2, 3});
    run_command("svm-predict -b 1 '" + (dir / "test.svm").string() + "' '" +
                (dir / "reference.model").string() + "' '" + (dir / "predicted.txt").string() + "'");
    std::istringstream predicted(read_text(dir / "predicted.txt"));
    std::string word;
    std::vector<int> order(3);
    predicted >> word >> order[0] >> order[1] >> order[2];  // "labels 1 2 3": the model's order
    REQUIRE(word == "labels");
    const std::vector<std::string> names = {"frontal", "turned", "away"};
    auto loaded = h.make(kId, {{"model", (dir / "trained.model").string()}, {"probability", "true"}});
    for (const Sample& s : test) {
      int expected = 0;
      double p[3];
      predicted >> expected >> p[0] >> p[1] >> p[2];
      const auto out = h.run(*loaded, {h.vector(s.x), PacketRef()});
      CHECK(text_of(out[0]) == names[size_t(expected - 1)]);
      const auto probabilities = values_of(out[2]);
      REQUIRE(probabilities.size() == 3);
      for (int k = 0; k < 3; ++k)  // svm-predict prints 6 significant digits
        CHECK(probabilities[size_t(k)] == doctest::Approx(p[k]).epsilon(1e-5));
      CHECK(names_of(out[2])[0] == names[size_t(order[0] - 1)]);
      const auto a = h.run(*node, {h.vector(s.x), PacketRef()});
      CHECK(values_of(a[2]) == probabilities);
    }
  }
}

TEST_CASE("svm node: bad models, params and inputs are refused with what was wrong") {
  Harness h;
  const fs::path dir = scratch_dir("svm_errors");
  auto refused = [&](const std::string& text, const std::string& expected,
                     std::map<std::string, std::string> params = {}) {
    write_text(dir / "bad.model", text);
    params["model"] = (dir / "bad.model").string();
    const std::string message = h.create_error(kId, params);
    CHECK_MESSAGE(contains(message, expected), message);
  };
  const std::string header = "svm_type c_svc\nkernel_type linear\nnr_class 2\ntotal_sv 2\n";
  refused(header + "rho 0.5\nlabel 1 -1\nnr_sv 1 1\nSV\n1 1:1\n", "1 support vector lines, total_sv is 2");
  refused("svm_type c_svc\nkernel_type linear\nrho 0.5\n", "'rho' before 'nr_class'");
  refused(header + "label 1 -1\nnr_sv 1 1\nSV\n1 1:1\n-1 1:2\n", "the header has no 'rho'");
  refused(header + "rho 0.5 1\nlabel 1 -1\nnr_sv 1 1\nSV\n", "'rho' needs 1 values, got 2");
  refused(header + "rho 0.5\nlabel 1 -1\nnr_sv 1 2\nSV\n", "nr_sv sums to 3, total_sv is 2");
  refused(header + "rho 0.5\nlabel 1 -1\nnr_sv 1 1\nSV\n1 2:1 1:1\n-1 1:2\n",
          "line 9: '1:1': indices start at 1 and ascend strictly");
  refused("svm_type one_class\nkernel_type rbf\n" + std::string(kBinary).substr(std::string(kBinary).find("nr_class")),
          "svm_type one_class: saccade.classify.svm takes classification models");
  refused("svm_type c_svc\nkernel_type rbf\nnr_class 2\ntotal_sv 2\nrho 0.5\nlabel 1 -1\nnr_sv 1 1\nSV\n",
          "kernel rbf needs 'gamma'");
  refused("hello world\n", "'hello' is not a libsvm model header key");
  refused(kBinary, "param 'classes': 3 names for a model of 2 classes", {{"classes", "a,b,c"}});
  refused(kBinary, "param 'probability' is true but", {{"probability", "true"}});
  write_text(dir / "ok.model", kBinary);
  write_text(dir / "ok.model.classes", "1 yes\n5 no\n");
  CHECK(contains(h.create_error(kId, {{"model", (dir / "ok.model").string()}}),
                 "ok.model.classes' line 2: label 5 is not one of the model's labels"));
  CHECK(contains(h.create_error(kId, {{"model", (dir / "none.model").string()}}),
                 "param 'model': cannot read the model file"));

  write_text(dir / "three.model", kThree);
  auto node = h.make(kId, {{"model", (dir / "three.model").string()}});
  auto fails = [&](const std::vector<PacketRef>& in, const std::string& expected) {
    try {
      h.run(*node, in);
      FAIL("accepted: " << expected);
    } catch (const saccade::host::NodeError& e) {
      CHECK_MESSAGE(contains(e.what(), expected), e.what());
    }
  };
  fails({h.vector({1, 2, 3}), h.objects({{"", 0, 0, 1, 1}, {"", 0, 0, 1, 1}})},
        "input 'features': 3 values do not make 2 row(s) of equal length");
  fails({h.vector({}), PacketRef()}, "(empty vector)");
  fails({h.vector({1, std::nanf(""), 3}), PacketRef()}, "row 0, element 1 is not finite");
  auto untrained = h.make(kId);
  try {
    h.run(*untrained, {h.vector({1, 2}), PacketRef()});
    FAIL("an untrained node classified");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "no model: give param 'model'"));
  }
  const saccade_node_t* raw = untrained->raw();
  CHECK(std::string(state_of(*untrained)->model_param) == "model");
  CHECK(state_of(*untrained)->save(raw, (dir / "x.model").string().c_str()) ==
        SACCADE_ERROR_INVALID_ARGUMENT);
  write_text(dir / "bad.model", "hello world\n");
  CHECK(state_of(*untrained)->load(raw, (dir / "bad.model").string().c_str()) == SACCADE_ERROR_BAD_INPUT);
  // A failed load keeps the previous model.
  CHECK(state_of(*node)->load(node->raw(), (dir / "bad.model").string().c_str()) == SACCADE_ERROR_BAD_INPUT);
  CHECK(text_of(h.run(*node, {h.vector({0.9f, 0.2f, 0.1f}), PacketRef()})[0]) == "3");

  // Training: a class without samples, and samples of another length.
  const auto* ext =
      static_cast<const saccade_ext_train_t*>(raw->get_extension(raw, SACCADE_EXT_TRAIN));
  REQUIRE(ext);
  const char* names[] = {"a", "b"};
  REQUIRE(ext->begin(raw, names, 2, 0) == SACCADE_OK);
  PacketRef v3 = h.vector({1, 2, 3}), v2 = h.vector({1, 2});
  const saccade_packet_t* p3[] = {v3.get()};
  const saccade_packet_t* p2[] = {v2.get()};
  const saccade_input_t in3[2] = {{1, p3}, {0, nullptr}}, in2[2] = {{1, p2}, {0, nullptr}};
  REQUIRE(ext->add(raw, in3, 2, 0) == SACCADE_OK);
  CHECK(ext->add(raw, in2, 2, 1) == SACCADE_ERROR_BAD_INPUT);
  CHECK(contains(untrained->last_error(), "input 'features': 2 values, the first sample had 3"));
  CHECK(ext->fit(raw) == SACCADE_ERROR_INVALID_ARGUMENT);
  CHECK(contains(untrained->last_error(), "class 'b' has no training sample"));
}
