// The rejection perceptron of the gist place recognition paper §3.3: a hyperplane over the
// confidence features of the place classifier (saccade.classify.adaboost's `confidence`:
// d1..d4, d_sum, margin, diff1..) that splits the frames it classified right (accept) from the
// ones it got wrong (reject); c = wᵀz + b, c < 0 rejects. Plain C++ (no ABI), used by the
// saccade.classify.reject node and testable on its own.
//
// z is x itself, or x standardized with the training set's mean and population standard
// deviation, z_j = (x_j − mean_j) / std_j (std_j = 1 where the feature is constant).
// Training is Rosenblatt's perceptron with learning rate 1 from w = 0, b = 0: the samples in
// their given order, epoch after epoch; a sample with y·(wᵀz + b) ≤ 0 (y = +1 accept, −1
// reject) updates w ← w + y·z, b ← b + y. Training stops after an epoch without an update or
// after `epochs` epochs. This is scikit-learn's Perceptron(penalty=None, eta0=1, shuffle=False,
// tol=None, max_iter=epochs) with its classes' order: its coef_ is −w ("reject" is its
// positive class).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace saccade::classify {

struct RejectPerceptron {
  std::vector<std::string> names;  // the features' names, or empty when not known
  std::vector<double> mean, scale;  // both empty: no standardization
  std::vector<double> weights;
  double bias = 0;

  // What training did: epochs run and samples still misclassified at the end (set by train,
  // not saved).
  int epochs_run = 0;
  size_t training_errors = 0;

  size_t feature_count() const { return weights.size(); }
  bool empty() const { return weights.empty(); }
  bool standardized() const { return !mean.empty(); }

  // c for one row of feature_count() values.
  double confidence(const float* x) const;

  // Fits on n rows of `width` values (row-major) with accept[i] true for the accepted rows.
  // Throws std::invalid_argument naming the problem (no sample, a class without samples, a
  // non-finite value, a size mismatch).
  static RejectPerceptron train(const std::vector<float>& samples, uint32_t width,
                                const std::vector<bool>& accept, int epochs, bool standardize,
                                std::vector<std::string> names = {});

  // The text format of docs/nodes/classify.md. save throws std::runtime_error naming the path;
  // load throws std::runtime_error naming the file, the line and what was expected.
  std::string to_text() const;
  void save(const std::string& path) const;
  static RejectPerceptron load(const std::string& path);
  static RejectPerceptron parse(const std::string& text, const std::string& source);
};

}  // namespace saccade::classify
