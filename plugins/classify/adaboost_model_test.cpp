// Tests of the AdaBoost model (plain C++): a hand-computed two-round case, every round of a
// 50-round binary and a 3-class one-vs-all training against a plain numpy discrete AdaBoost
// (adaboost_reference.py) and 15 rounds against scikit-learn's AdaBoostClassifier(SAMME) with
// stumps, the training error and Freund–Schapire's bound, the confidence features, and the
// model file (save → load → same outputs; its errors).
#include "adaboost_model.hpp"

#include <saccade/test/harness.hpp>

#include <fstream>
#include <sstream>

using namespace saccade::test;
using saccade::classify::AdaBoostModel;
using saccade::classify::Stump;
using saccade::classify::StrongClassifier;
using saccade::classify::TrainOptions;

namespace {

struct Data {
  uint32_t n = 0, f = 0, k = 0;
  std::vector<float> x;
  std::vector<uint32_t> y;
};

// Gaussian classes: feature j's mean depends on the class, more for low j.
Data gaussian_data(uint32_t n, uint32_t f, uint32_t k, unsigned seed) {
  Data d{n, f, k, {}, {}};
  std::mt19937 rng(seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  for (uint32_t i = 0; i < n; ++i) {
    const uint32_t label = i % k;
    d.y.push_back(label);
    for (uint32_t j = 0; j < f; ++j)
      d.x.push_back(gauss(rng) + 1.2f * float((label + j) % k) / float(j % 3 + 1));
  }
  return d;
}

void write_data(const fs::path& dir, const Data& d) {
  write_binary(dir / "X.f32", d.x);
  write_binary(dir / "y.u32", d.y);
  write_text(dir / "shape.txt", std::to_string(d.n) + " " + std::to_string(d.f) + " " +
                                    std::to_string(d.k) + "\n");
}

Data read_data(const fs::path& dir) {
  Data d;
  std::ifstream shape(dir / "shape.txt");
  shape >> d.n >> d.f >> d.k;
  d.x = read_binary<float>(dir / "X.f32");
  d.y = read_binary<uint32_t>(dir / "y.u32");
  REQUIRE(d.x.size() == size_t(d.n) * d.f);
  return d;
}

void run_reference(const fs::path& dir, const std::string& args) {
  const std::string cmd = "/usr/bin/python3 '" SACCADE_CLASSIFY_SOURCE_DIR
                          "/adaboost_reference.py' " + args + " > '" + (dir / "log.txt").string() +
                          "' 2>&1";
  REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0,
                  "failed: " << cmd << " (needs /usr/bin/python3 with numpy and scikit-learn)");
}

struct RefStump {
  uint32_t cls, feature;
  double threshold;
  int polarity;
  double alpha;
};

std::vector<RefStump> read_stumps(const fs::path& file) {
  std::ifstream in(file);
  REQUIRE(in.good());
  std::vector<RefStump> v;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    RefStump r{};
    REQUIRE(bool(s >> r.cls >> r.feature >> r.threshold >> r.polarity >> r.alpha));
    v.push_back(r);
  }
  return v;
}

void check_same_stumps(const AdaBoostModel& m, const std::vector<RefStump>& ref) {
  size_t at = 0;
  const size_t first = m.classes().size() == 2 ? 1 : 0;
  for (size_t u = first; u < m.classes().size(); ++u)
    for (const Stump& s : m.strong()[u].stumps) {
      REQUIRE(at < ref.size());
      const RefStump& r = ref[at++];
      CAPTURE(u);
      CAPTURE(at);
      CHECK(r.cls == u);
      CHECK(s.feature == r.feature);
      CHECK(double(s.threshold) == doctest::Approx(r.threshold).epsilon(1e-7));
      CHECK(s.polarity == r.polarity);
      CHECK(s.alpha == doctest::Approx(r.alpha).epsilon(1e-6));
    }
  CHECK(at == ref.size());
}

std::vector<double> all_scores(const AdaBoostModel& m, const Data& d) {
  std::vector<double> out(size_t(d.n) * m.classes().size());
  for (uint32_t i = 0; i < d.n; ++i)
    m.classify(d.x.data() + size_t(i) * d.f, false, out.data() + size_t(i) * m.classes().size(),
               nullptr);
  return out;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

std::vector<std::string> names(uint32_t k) {
  std::vector<std::string> v;
  for (uint32_t u = 0; u < k; ++u) v.push_back("class" + std::to_string(u));
  return v;
}

}  // namespace

TEST_CASE("adaboost model: two rounds computed by hand") {
  // x = 1..5, labels 1 1 0 1 0. Round 1: the least error is 1/5, at threshold 2.5 (x = 4 wrong)
  // and at 4.5 (x = 3 wrong); the lower threshold wins: alpha = ln(0.8/0.2) = ln 4. The weight
  // of x = 4 grows 4x: w = (1 1 1 4 1)/8. Round 2: threshold 4.5, only x = 3 wrong: error 1/8,
  // alpha = ln 7.
  const std::vector<float> x = {1, 2, 3, 4, 5};
  const std::vector<uint32_t> y = {1, 1, 0, 1, 0};
  TrainOptions o;
  o.rounds = 2;
  const AdaBoostModel m = AdaBoostModel::train({"no", "yes"}, 1, x, y, o);
  const auto& s = m.strong()[1].stumps;
  REQUIRE(s.size() == 2);
  CHECK(s[0].threshold == 2.5f);
  CHECK(s[0].polarity == 1);
  CHECK(s[0].alpha == doctest::Approx(std::log(4.0)));
  CHECK(m.strong()[1].errors[0] == doctest::Approx(0.2));
  CHECK(s[1].threshold == 4.5f);
  CHECK(s[1].polarity == 1);
  CHECK(s[1].alpha == doctest::Approx(std::log(7.0)));
  CHECK(m.strong()[1].errors[1] == doctest::Approx(1.0 / 8));
  // Class 0 is the mirror.
  CHECK(m.strong()[0].stumps[0].polarity == -1);
  // x = 4: round 1 says no (-ln 4), round 2 yes (+ln 7).
  const double m4 = (std::log(7.0) - std::log(4.0)) / (std::log(7.0) + std::log(4.0));
  const auto d = m.decide({4.0f});
  CHECK(d.label == 1);
  CHECK(d.scores[1] == doctest::Approx(m4));
  CHECK(d.scores[0] == doctest::Approx(-m4));
  // x = 3: round 1 (3 > 2.5) says no, round 2 (3 < 4.5) yes, with the larger alpha.
  CHECK(m.decide({3.0f}).label == 1);
  CHECK(m.decide({5.0f}).label == 0);
  CHECK(m.decide({1.0f}).scores[1] == doctest::Approx(1.0));
  // A perfectly separating stump ends training with a large finite alpha.
  const AdaBoostModel perfect =
      AdaBoostModel::train({"a", "b"}, 1, {1, 2, 3, 4}, {1, 1, 0, 0}, TrainOptions{});
  REQUIRE(perfect.strong()[1].stumps.size() == 1);
  CHECK(perfect.strong()[1].stumps[0].alpha == doctest::Approx(std::log((1 - 1e-10) / 1e-10)));
}

TEST_CASE("adaboost model: 50 rounds equal a numpy discrete AdaBoost (binary and 3 classes)") {
  for (uint32_t k : {2u, 3u}) {
    CAPTURE(k);
    const fs::path dir = scratch_dir("adaboost_numpy_" + std::to_string(k));
    const Data d = gaussian_data(240, 7, k, 40 + k);
    write_data(dir, d);
    run_reference(dir, "numpy '" + dir.string() + "' 50");
    TrainOptions o;
    o.rounds = 50;
    const AdaBoostModel m = AdaBoostModel::train(names(k), d.f, d.x, d.y, o);
    for (size_t u = (k == 2 ? 1 : 0); u < k; ++u) CHECK(m.strong()[u].stumps.size() == 50);
    check_same_stumps(m, read_stumps(dir / "numpy_stumps.txt"));
    const double diff = max_abs_diff(all_scores(m, d), read_binary<double>(dir / "numpy_scores.f64"));
    MESSAGE(k << " classes: max |margin - numpy| = " << diff << ", training error "
              << m.error_rate(d.x, d.y));
    CHECK(diff < 1e-6);
  }
}

TEST_CASE("adaboost model: 15 rounds equal scikit-learn's AdaBoostClassifier(SAMME, stumps)") {
  // scikit-learn's stumps minimize the Gini impurity, not the weighted error; on these binary
  // features (seed 1) both choose the same stump in each of the first 15 rounds.
  const fs::path dir = scratch_dir("adaboost_sklearn");
  run_reference(dir, "sklearn '" + dir.string() + "' 15 1");
  const Data d = read_data(dir);
  TrainOptions o;
  o.rounds = 15;
  const AdaBoostModel m = AdaBoostModel::train({"neg", "pos"}, d.f, d.x, d.y, o);
  check_same_stumps(m, read_stumps(dir / "sklearn_stumps.txt"));
  const std::vector<double> scores = all_scores(m, d);
  const std::vector<double> ref = read_binary<double>(dir / "sklearn_scores.f64");
  REQUIRE(ref.size() == d.n);
  double worst = 0;
  for (uint32_t i = 0; i < d.n; ++i) worst = std::max(worst, std::abs(scores[2 * i + 1] - ref[i]));
  MESSAGE("max |margin - sklearn decision_function| = " << worst);
  CHECK(worst < 1e-6);
}

TEST_CASE("adaboost model: training error falls and stays under Freund-Schapire's bound") {
  const Data d = gaussian_data(300, 6, 2, 9);
  TrainOptions o;
  o.rounds = 50;
  const AdaBoostModel m = AdaBoostModel::train(names(2), d.f, d.x, d.y, o);
  const auto& strong = m.strong()[1];
  double bound = 1.0;
  std::vector<double> errors;
  for (size_t r = 0; r < strong.stumps.size(); ++r) {
    const double e = strong.errors[r];
    CHECK(e < 0.5);
    bound *= 2.0 * std::sqrt(e * (1.0 - e));
    StrongClassifier first;
    first.stumps.assign(strong.stumps.begin(), strong.stumps.begin() + long(r + 1));
    StrongClassifier mirror = first;
    for (auto& s : mirror.stumps) s.polarity = -s.polarity;
    const AdaBoostModel partial(names(2), d.f, {mirror, first});
    errors.push_back(partial.error_rate(d.x, d.y));
    CHECK(errors.back() <= bound + 1e-12);
  }
  MESSAGE("training error after 1, 10, 50 rounds: " << errors[0] << ", " << errors[9] << ", "
                                                    << errors.back() << "; bound " << bound);
  CHECK(errors[9] < errors[0]);
  CHECK(errors.back() < errors[9]);
}

TEST_CASE("adaboost model: confidence features of the winner's 4 best stumps") {
  // Class 1 "b": stumps with alphas 0.5, 3, 1, 2, 4 on features 0..4, all p = +1 threshold 1;
  // class 0 "a": one stump on feature 0.
  StrongClassifier a, b;
  a.stumps = {{0, 0.0f, 1, 1.0}};
  for (uint32_t j = 0; j < 5; ++j) b.stumps.push_back({j, 1.0f, 1, std::vector<double>{0.5, 3, 1, 2, 4}[j]});
  const AdaBoostModel m({"a", "b"}, 5, {a, b});
  const std::vector<float> x = {0.5f, 0.0f, 3.0f, 0.25f, -1.0f};
  const auto d = m.decide(x);
  // b: fires on 0, 1, 3, 4 (x < 1), not 2: (0.5 + 3 - 1 + 2 + 4) / 10.5; a: x0 < 0 is false: -1.
  REQUIRE(d.label == 1);
  CHECK(d.scores[1] == doctest::Approx(8.5 / 10.5));
  CHECK(d.scores[0] == doctest::Approx(-1.0));
  // Best by alpha: features 4 (alpha 4), 1 (3), 3 (2), 2 (1); d = 1 - x.
  REQUIRE(d.confidence.size() == 7);
  CHECK(d.confidence[0] == doctest::Approx(2.0));
  CHECK(d.confidence[1] == doctest::Approx(1.0));
  CHECK(d.confidence[2] == doctest::Approx(0.75));
  CHECK(d.confidence[3] == doctest::Approx(-2.0));
  CHECK(d.confidence[4] == doctest::Approx(1.75));
  CHECK(d.confidence[5] == doctest::Approx(8.5 / 10.5));
  CHECK(d.confidence[6] == doctest::Approx(-1.0 - 8.5 / 10.5));
  // Compact rows (only the used features, ascending) give the same decision.
  std::vector<double> s(2), c(7);
  CHECK(m.classify(x.data(), true, s.data(), c.data()) == 1);  // used = 0..4: same layout
  CHECK(c[3] == doctest::Approx(-2.0));
}

TEST_CASE("adaboost model: save, load, same outputs; the file's errors name the line") {
  const Data d = gaussian_data(150, 5, 3, 3);
  TrainOptions o;
  o.rounds = 12;
  const AdaBoostModel m = AdaBoostModel::train({"chair", "robot", "back ground"}, d.f, d.x, d.y, o);
  const fs::path dir = scratch_dir("adaboost_file");
  m.save((dir / "m.txt").string());
  const AdaBoostModel back = AdaBoostModel::load((dir / "m.txt").string());
  CHECK(back.classes() == m.classes());
  CHECK(back.used() == m.used());
  CHECK(back.to_text() == m.to_text());
  CHECK(all_scores(back, d) == all_scores(m, d));

  auto error_of = [&](const std::string& text) {
    try {
      AdaBoostModel::from_text(text, "x.txt");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string head = "saccade_adaboost 1\nfeature_count 4\nused 1 2\nclasses 2\nclass a\nclass b\n";
  CHECK(error_of(head + "strong 0 1\nstump 2 0.5 1 0.7\nstrong 1 1\nstump 2 0.5 -1 0.7\n").empty());
  CHECK(contains(error_of("P2\n"), "'x.txt' line 1: expected 'saccade_adaboost 1'"));
  CHECK(contains(error_of("saccade_adaboost 2\n"), "format version 2 is not supported"));
  CHECK(contains(error_of(head + "strong 0 1\nstump 9 0.5 1 0.7\n"),
                 "line 8: feature 9 is outside [0, 4)"));
  CHECK(contains(error_of(head + "strong 0 1\nstump 2 0.5 0 0.7\n"), "line 8: polarity"));
  CHECK(contains(error_of(head + "strong 0 1\nstump 2 0.5 1 -1\n"), "alpha finite and > 0"));
  CHECK(contains(error_of(head + "strong 0 2\nstump 2 0.5 1 0.7\n"), "ends 1 stumps before"));
  CHECK(contains(error_of(head + "strong 1 1\n"), "expected 'strong 0 <rounds>'"));
  CHECK(contains(error_of(head + "strong 0 1\nstump 2 0.5 1 0.7\nstrong 1 1\nstump 3 0.5 1 0.7\n"),
                 "the 'used' line does not list"));
  CHECK(contains(error_of(head + "colour red\n"), "line 7: unknown key 'colour'"));
  CHECK(contains(error_of("saccade_adaboost 1\nclass a\nclass a\n"), "class 'a' is listed twice"));
  CHECK_THROWS_WITH_AS(AdaBoostModel::load((dir / "none.txt").string()),
                       doctest::Contains("cannot read the model file"), std::runtime_error);
}

TEST_CASE("adaboost model: training refuses bad data with what was wrong") {
  TrainOptions o;
  CHECK_THROWS_WITH_AS(AdaBoostModel::train({"a"}, 1, {1}, {0}, o),
                       doctest::Contains("at least 2 classes"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(AdaBoostModel::train({"a", "b", "c"}, 1, {1, 2}, {0, 1}, o),
                       doctest::Contains("class 'c' has no training sample"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(AdaBoostModel::train({"a", "b"}, 1, {1, 2}, {0, 5}, o),
                       doctest::Contains("sample 1: label 5"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(AdaBoostModel::train({"a", "b"}, 2, {1, 2, std::nanf(""), 0}, {0, 1}, o),
                       doctest::Contains("sample 1, feature 0 is not finite"), std::invalid_argument);
  CHECK_THROWS_WITH_AS(AdaBoostModel::train({"a", "b"}, 1, {1, 1}, {0, 1}, o),
                       doctest::Contains("no stump is better than chance"), std::invalid_argument);
}
