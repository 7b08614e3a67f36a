// Tests of the rejection perceptron (reject_model.hpp) on its own: a two-sample case worked by
// hand, the weights of scikit-learn's Perceptron (penalty=None, eta0=1, shuffle=False,
// tol=None: the same algorithm) on the same data with and without standardization, zero
// training error on separable data, and the model file (round trip, errors naming file:line).
#include "reject_model.hpp"

#include <saccade/test/harness.hpp>

#include <sstream>

using namespace saccade::test;
using saccade::classify::RejectPerceptron;

namespace reject_model_test {

// Rows of `width` values from a fixed seed: accept when a noisy linear score is positive.
void make_data(uint32_t n, uint32_t width, double noise, uint32_t seed, std::vector<float>& x,
               std::vector<bool>& accept) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  x.clear();
  accept.clear();
  for (uint32_t i = 0; i < n; ++i) {
    double score = 0.3;
    for (uint32_t j = 0; j < width; ++j) {
      // Features of different scales and offsets, as confidence features are.
      const float v = float(gauss(rng) * (1.0 + j) + 0.5 * j);
      x.push_back(v);
      score += (j % 2 ? -1.0 : 1.0) * (double(v) - 0.5 * j) / (1.0 + j);
    }
    accept.push_back(score + noise * gauss(rng) > 0);
  }
}

std::vector<double> numbers_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<double> out;
  for (double v; in >> v;) out.push_back(v);
  return out;
}

}  // namespace reject_model_test

using namespace reject_model_test;

TEST_CASE("reject perceptron: two samples by hand") {
  // x = 1 accept, x = -1 reject, learning rate 1 from w = b = 0. Epoch 1: sample 1, p = 0 ≤ 0:
  // w = 1, b = 1; sample 2, y = -1, p = -1 + 1 = 0 ≤ 0: w = 1 + 1 = 2, b = 0. Epoch 2: both on
  // their side (p = 2, p = -2): no update, training stops.
  const RejectPerceptron m = RejectPerceptron::train({1, -1}, 1, {true, false}, 100, false);
  REQUIRE(m.weights.size() == 1);
  CHECK(m.weights[0] == 2.0);
  CHECK(m.bias == 0.0);
  CHECK(m.epochs_run == 2);
  CHECK(m.training_errors == 0);
  const float x = 0.25f;
  CHECK(m.confidence(&x) == 0.5);
  // Standardized: mean 0, std 1 here, so the same hyperplane.
  const RejectPerceptron s = RejectPerceptron::train({1, -1}, 1, {true, false}, 100, true);
  CHECK(s.mean == std::vector<double>{0.0});
  CHECK(s.scale == std::vector<double>{1.0});
  CHECK(s.weights == m.weights);
}

TEST_CASE("reject perceptron: the weights of scikit-learn's Perceptron on the same data") {
  const fs::path dir = scratch_dir("reject_sklearn");
  std::vector<float> x;
  std::vector<bool> accept;
  const uint32_t n = 80, width = 6;
  make_data(n, width, 0.8, 7, x, accept);  // noisy: not separable, every epoch runs
  write_binary(dir / "X.f32", x);
  std::vector<uint32_t> y(accept.begin(), accept.end());
  write_binary(dir / "y.u32", y);
  const int epochs = 25;
  const std::string out = run_python(dir, R"(
import numpy as np
from sklearn.linear_model import Perceptron
X = np.fromfile("X.f32", dtype=np.float32).astype(np.float64).reshape(-1, 6)
y = np.where(np.fromfile("y.u32", dtype=np.uint32) == 1, "accept", "reject")
for standardize in (False, True):
    Z = X
    if standardize:
        mean, std = X.mean(axis=0), X.std(axis=0)
        Z = (X - mean) / std
        print(" ".join(repr(v) for v in mean))
        print(" ".join(repr(v) for v in std))
    p = Perceptron(penalty=None, fit_intercept=True, max_iter=25, tol=None, shuffle=False,
                   eta0=1.0, early_stopping=False)
    p.fit(Z, y)
    assert list(p.classes_) == ["accept", "reject"]
    print(" ".join(repr(v) for v in p.coef_[0]), repr(p.intercept_[0]), p.n_iter_,
          int((p.predict(Z) != y).sum()))
)");
  std::istringstream lines(out);
  std::string plain, mean, std_line, standardized;
  std::getline(lines, plain);
  std::getline(lines, mean);
  std::getline(lines, std_line);
  std::getline(lines, standardized);

  for (bool standardize : {false, true}) {
    CAPTURE(standardize);
    const RejectPerceptron m = RejectPerceptron::train(x, width, accept, epochs, standardize);
    const std::vector<double> ref = numbers_of(standardize ? standardized : plain);
    REQUIRE(ref.size() == width + 3);
    // scikit-learn's positive class is "reject": its hyperplane is the negated one.
    for (uint32_t j = 0; j < width; ++j)
      CHECK(m.weights[j] == doctest::Approx(-ref[j]).epsilon(1e-9));
    CHECK(m.bias == doctest::Approx(-ref[width]).epsilon(1e-9));
    CHECK(m.epochs_run == int(ref[width + 1]));
    CHECK(m.epochs_run == epochs);  // the data is not separable
    CHECK(m.training_errors == size_t(ref[width + 2]));
    CHECK(m.training_errors > 0);
    if (standardize) {
      const std::vector<double> mu = numbers_of(mean), sd = numbers_of(std_line);
      for (uint32_t j = 0; j < width; ++j) {
        CHECK(m.mean[j] == doctest::Approx(mu[j]).epsilon(1e-12));
        CHECK(m.scale[j] == doctest::Approx(sd[j]).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("reject perceptron: separable data is learned without a training error") {
  std::vector<float> x;
  std::vector<bool> accept;
  const uint32_t width = 5;
  make_data(200, width, 0.0, 3, x, accept);  // no noise: a hyperplane separates the classes
  for (bool standardize : {false, true}) {
    const RejectPerceptron m = RejectPerceptron::train(x, width, accept, 100000, standardize);
    CHECK(m.training_errors == 0);
    CHECK(m.epochs_run < 100000);  // stopped by an epoch without an update
    for (size_t i = 0; i < accept.size(); ++i) {
      const double c = m.confidence(x.data() + i * width);
      CHECK((c >= 0) == accept[i]);
    }
  }
}

TEST_CASE("reject perceptron: training refusals") {
  CHECK_THROWS_WITH(RejectPerceptron::train({}, 2, {}, 10, true), "no training sample");
  CHECK_THROWS_WITH(RejectPerceptron::train({1, 2}, 1, {true, true}, 10, true),
                    "class 'reject' has no training sample");
  CHECK_THROWS_WITH(RejectPerceptron::train({1, NAN}, 1, {true, false}, 10, true),
                    "sample 1, feature 0 is not finite");
}

TEST_CASE("reject perceptron: the model file round trip and its errors name file and line") {
  const fs::path dir = scratch_dir("reject_model_file");
  std::vector<float> x;
  std::vector<bool> accept;
  make_data(50, 3, 0.5, 11, x, accept);
  const RejectPerceptron m =
      RejectPerceptron::train(x, 3, accept, 10, true, {"d1", "d_sum", "margin"});
  m.save((dir / "m.txt").string());
  const RejectPerceptron back = RejectPerceptron::load((dir / "m.txt").string());
  CHECK(back.weights == m.weights);  // 17 digits: exact
  CHECK(back.bias == m.bias);
  CHECK(back.mean == m.mean);
  CHECK(back.scale == m.scale);
  CHECK(back.names == std::vector<std::string>{"d1", "d_sum", "margin"});
  for (size_t i = 0; i < 50; ++i)
    CHECK(back.confidence(x.data() + 3 * i) == m.confidence(x.data() + 3 * i));

  const auto error_of = [&](const std::string& text) -> std::string {
    try {
      RejectPerceptron::parse(text, "bad.txt");
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    return "";
  };
  CHECK(error_of("saccade_reject_perceptron 1\nfeatures 3\n# c\nweights 1 2\nbias 0\n") ==
        "'bad.txt' line 4: 'weights' has 2 values, 'features' says 3");
  CHECK(error_of("saccade_adaboost 1\n") ==
        "'bad.txt' line 1: expected 'saccade_reject_perceptron 1' (not a rejection perceptron "
        "model file)");
  CHECK(error_of("saccade_reject_perceptron 2\n") ==
        "'bad.txt' line 1: format version 2 is not supported (this build reads version 1)");
  CHECK(error_of("saccade_reject_perceptron 1\nweights 1\n") ==
        "'bad.txt' line 2: 'features N' must come before 'weights'");
  CHECK(error_of("saccade_reject_perceptron 1\nfeatures 1\nstd 0\nmean 0\nweights 1\nbias 0\n") ==
        "'bad.txt' line 3: std of feature 0 is 0; it must be > 0");
  CHECK(error_of("saccade_reject_perceptron 1\nfeatures 1\nmean 0\nweights 1\nbias 0\n") ==
        "'bad.txt': 'mean' and 'std' go together (standardized features) or are both left out");
  CHECK(error_of("saccade_reject_perceptron 1\nfeatures 1\nweights x\nbias 0\n") ==
        "'bad.txt' line 3: 'x' in 'weights' is not a finite number");
  CHECK(error_of("saccade_reject_perceptron 1\nfeatures 1\nweights 1\n") ==
        "'bad.txt' has no 'bias' line");
  CHECK(error_of("saccade_reject_perceptron 1\nfeatures 1\nweights 1\nbias 0\ngain 2\n") ==
        "'bad.txt' line 5: unknown key 'gain' (features, names, mean, std, weights, bias)");
  CHECK(error_of("saccade_reject_perceptron 1\nfeatures 1\nweights 1\nweights 1\n") ==
        "'bad.txt' line 4: 'weights' is given twice");
  CHECK_THROWS_WITH(RejectPerceptron::load((dir / "missing.txt").string()),
                    doctest::Contains("cannot read the model file"));
}
