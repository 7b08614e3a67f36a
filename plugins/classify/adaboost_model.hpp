// Discrete AdaBoost with decision stumps, one-vs-all over K classes (Freund & Schapire 1997;
// Viola & Jones 2004 §3; as used by Frintrop et al., BILAS §6, and by the gist place
// recognition of Section 3.2 of its paper). Plain C++ (no ABI), used by the
// saccade.classify.adaboost node and testable on its own.
//
// Weak classifier (stump) on feature j with threshold θ, polarity p ∈ {+1, −1}:
//   h(x) = 1 if p·x_j < p·θ, else 0.
// Strong classifier of class u over rounds r: H_u(x) = Σ_r α_r h_r(x); its score (margin)
//   m_u(x) = Σ_r α_r (2 h_r(x) − 1) / Σ_r α_r   in [−1, 1],
// > 0 when the weighted majority of the stumps says "class u" (Viola–Jones's H ≥ ½ Σα). The
// class is argmax_u m_u (normalized so that classifiers with different Σα compare).
//
// Training of one strong classifier (class u against the rest, labels y_i ∈ {0, 1}):
//   w_i = 1/n; each round: the stump of least weighted error ε = Σ w_i [h(x_i) ≠ y_i] over every
//   feature, threshold (midpoints between consecutive distinct values of the feature) and
//   polarity; α = ln((1 − ε)/ε); w_i ← w_i·e^α for the misclassified samples, then w ← w/Σw.
// This is scikit-learn's AdaBoostClassifier(algorithm="SAMME") with two classes, the
// update of Viola and Jones (w·β^(1−e) with β = ε/(1−ε), normalized) written additively.
// A round stops training early when ε = 0 (α is then computed with ε = 1e-10, so that the
// perfect stump decides) or when ε ≥ 0.5 (no stump better than chance; not kept).
// Ties (errors within 1e-12): the lowest feature index, then the lowest threshold, then p = +1.
// With K = 2 one classifier is trained (class 1 against class 0) and class 0's is its mirror
// (the same stumps with opposite polarity), so it is plain binary AdaBoost.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace saccade::classify {

struct Stump {
  uint32_t feature = 0;  // index in the full feature vector
  float threshold = 0;
  int polarity = 1;  // +1: x < θ votes for the class; −1: x > θ does
  double alpha = 0;  // weight of the round, > 0
};

struct StrongClassifier {
  std::vector<Stump> stumps;  // in round order
  // Weighted training error ε of each round (set by train, not saved).
  std::vector<double> errors;
};

struct TrainOptions {
  int rounds = 50;  // per strong classifier
  // Called after each round of each class with the fraction done; may be empty.
  std::function<void(double)> progress;
};

// What the classifier says about one sample.
struct Decision {
  uint32_t label = 0;            // argmax of the scores
  std::vector<double> scores;    // m_u per class
  // The rejection features of the gist paper §3.3 (see AdaBoostModel::confidence).
  std::vector<double> confidence;
};

class AdaBoostModel {
 public:
  static constexpr int kBestStumps = 4;

  AdaBoostModel() = default;
  // Throws std::invalid_argument when the classes or classifiers are inconsistent.
  AdaBoostModel(std::vector<std::string> classes, uint32_t feature_count,
                std::vector<StrongClassifier> strong);

  // Fits on n samples of `feature_count` values each (row-major, n × feature_count) with
  // labels in [0, classes.size()). Throws std::invalid_argument naming the problem (fewer than
  // 2 classes, a class without samples, a label out of range, a non-finite feature value).
  static AdaBoostModel train(const std::vector<std::string>& classes, uint32_t feature_count,
                             const std::vector<float>& samples,
                             const std::vector<uint32_t>& labels, const TrainOptions& options);

  // The text format of docs/nodes/classify.md. save throws std::runtime_error naming the path;
  // load throws std::runtime_error naming the path, the line and what was expected.
  void save(const std::string& path) const;
  static AdaBoostModel load(const std::string& path);
  std::string to_text() const;
  static AdaBoostModel from_text(const std::string& text, const std::string& source);

  bool empty() const { return classes_.empty(); }
  const std::vector<std::string>& classes() const { return classes_; }
  uint32_t feature_count() const { return feature_count_; }
  const std::vector<StrongClassifier>& strong() const { return strong_; }
  // Ascending indices of the features the stumps read.
  const std::vector<uint32_t>& used() const { return used_; }
  // Length of the confidence vector: 4 distances, their sum, the winner's score, and the
  // K − 1 differences to the other scores.
  size_t confidence_size() const { return classes_.empty() ? 0 : kBestStumps + 1 + classes_.size(); }

  // Scores of one sample: `x` holds either every feature (`compact` false: feature_count
  // values) or only the used ones in the order of used() (`compact` true). Writes K scores,
  // and, when `confidence` is not null, confidence_size() values:
  //   [d_1 .. d_4, d_1 + .. + d_4, m_c, m_u − m_c for each u ≠ c in class order]
  // where c is the winning class and d_k = p·(θ − x_j) is the signed distance of the sample's
  // feature to the threshold of the k-th best stump of class c (by α; the paper's x − θ, signed
  // so that d > 0 means the stump votes for c), 0 when c has fewer stumps. Returns c.
  uint32_t classify(const float* x, bool compact, double* scores, double* confidence) const;
  Decision decide(const std::vector<float>& x) const;

  // Fraction of the samples (n × feature_count) whose argmax label differs from `labels`.
  double error_rate(const std::vector<float>& samples, const std::vector<uint32_t>& labels) const;

 private:
  void index();
  std::vector<std::string> classes_;
  uint32_t feature_count_ = 0;
  std::vector<StrongClassifier> strong_;
  // Derived by index():
  std::vector<uint32_t> used_;
  struct Compiled {
    uint32_t full, compact;  // feature positions in the full and the compact vector
    float threshold;
    int polarity;
    double alpha;
  };
  std::vector<std::vector<Compiled>> compiled_;  // per class
  std::vector<double> alpha_sum_;
  std::vector<std::vector<uint32_t>> best_;  // per class: up to 4 stump indices by α
};

}  // namespace saccade::classify
