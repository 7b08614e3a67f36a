// Discrete AdaBoost with decision stumps, one-vs-all (see adaboost_model.hpp). Written by hand:
// OpenCV's ml::Boost is binary only, and its trees cannot report the stumps' thresholds,
// polarities and weights in the form the model file and the rejection features need.
#include "adaboost_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <numeric>
#include <set>
#include <sstream>
#include <stdexcept>

namespace saccade::classify {
namespace {

constexpr double kMinError = 1e-10;  // ε of a perfect stump, for a finite α
constexpr double kTie = 1e-12;       // errors closer than this are tied (rounding of sums)

struct Split {
  double error = 2.0;
  uint32_t feature = 0;
  float threshold = 0;
  int polarity = 1;
};

// The stump of least weighted error (labels 0/1) over every feature, using each feature's
// ascending sample order. Ties keep the first found: lowest feature, lowest threshold, p = +1.
Split best_stump(const std::vector<float>& x, uint32_t f_count, size_t n,
                 const std::vector<uint32_t>& order, const std::vector<uint8_t>& y,
                 const std::vector<double>& w) {
  double total_pos = 0, total_neg = 0;
  for (size_t i = 0; i < n; ++i) (y[i] ? total_pos : total_neg) += w[i];
  Split best;
  for (uint32_t j = 0; j < f_count; ++j) {
    const uint32_t* o = order.data() + size_t(j) * n;
    double below_pos = 0, below_neg = 0;
    for (size_t k = 0; k + 1 < n; ++k) {
      const uint32_t i = o[k];
      (y[i] ? below_pos : below_neg) += w[i];
      const float a = x[size_t(i) * f_count + j], b = x[size_t(o[k + 1]) * f_count + j];
      if (!(a < b)) continue;
      const float theta = float(0.5 * double(a) + 0.5 * double(b));
      if (!(a < theta && theta < b)) continue;  // adjacent floats: no threshold between them
      // p = +1: below votes for the class; errors are negatives below and positives above.
      const double e_plus = below_neg + (total_pos - below_pos);
      const double e_minus = below_pos + (total_neg - below_neg);
      if (e_plus < best.error - kTie) best = {e_plus, j, theta, 1};
      if (e_minus < best.error - kTie) best = {e_minus, j, theta, -1};
    }
  }
  return best;
}

inline bool fires(float x, float threshold, int polarity) {
  return polarity > 0 ? x < threshold : x > threshold;
}

StrongClassifier train_binary(const std::vector<float>& x, uint32_t f_count, size_t n,
                              const std::vector<uint32_t>& order, const std::vector<uint8_t>& y,
                              const TrainOptions& options, const std::function<void(int)>& done) {
  StrongClassifier strong;
  std::vector<double> w(n, 1.0 / double(n));
  for (int r = 0; r < options.rounds; ++r) {
    const Split s = best_stump(x, f_count, n, order, y, w);
    if (s.error > 1.0 || s.error >= 0.5 - 1e-12) break;  // nothing better than chance
    const double eps = std::max(s.error, kMinError);
    const double alpha = std::log((1.0 - eps) / eps);
    strong.stumps.push_back({s.feature, s.threshold, s.polarity, alpha});
    strong.errors.push_back(s.error);
    done(r);
    if (s.error <= 0) break;
    const double boost = std::exp(alpha);
    double sum = 0;
    for (size_t i = 0; i < n; ++i) {
      const bool h = fires(x[i * f_count + s.feature], s.threshold, s.polarity);
      if (h != bool(y[i])) w[i] *= boost;
      sum += w[i];
    }
    for (double& v : w) v /= sum;
  }
  return strong;
}

[[noreturn]] void bad_line(const std::string& source, int line, const std::string& what) {
  throw std::runtime_error("'" + source + "' line " + std::to_string(line) + ": " + what);
}

}  // namespace

AdaBoostModel::AdaBoostModel(std::vector<std::string> classes, uint32_t feature_count,
                             std::vector<StrongClassifier> strong)
    : classes_(std::move(classes)), feature_count_(feature_count), strong_(std::move(strong)) {
  if (classes_.size() < 2)
    throw std::invalid_argument("an AdaBoost model needs at least 2 classes, got " +
                                std::to_string(classes_.size()));
  if (strong_.size() != classes_.size())
    throw std::invalid_argument(std::to_string(classes_.size()) + " classes but " +
                                std::to_string(strong_.size()) + " strong classifiers");
  for (size_t u = 0; u < strong_.size(); ++u)
    for (const Stump& s : strong_[u].stumps)
      if (s.feature >= feature_count_ || (s.polarity != 1 && s.polarity != -1) ||
          !std::isfinite(s.threshold) || !(s.alpha > 0) || !std::isfinite(s.alpha))
        throw std::invalid_argument("class '" + classes_[u] + "': invalid stump (feature " +
                                    std::to_string(s.feature) + " of " +
                                    std::to_string(feature_count_) + ", polarity " +
                                    std::to_string(s.polarity) + ", alpha " +
                                    std::to_string(s.alpha) + ")");
  index();
}

void AdaBoostModel::index() {
  std::set<uint32_t> used;
  for (const auto& s : strong_)
    for (const Stump& t : s.stumps) used.insert(t.feature);
  used_.assign(used.begin(), used.end());
  compiled_.assign(strong_.size(), {});
  alpha_sum_.assign(strong_.size(), 0.0);
  best_.assign(strong_.size(), {});
  for (size_t u = 0; u < strong_.size(); ++u) {
    const auto& stumps = strong_[u].stumps;
    for (const Stump& t : stumps) {
      const uint32_t compact =
          uint32_t(std::lower_bound(used_.begin(), used_.end(), t.feature) - used_.begin());
      compiled_[u].push_back({t.feature, compact, t.threshold, t.polarity, t.alpha});
      alpha_sum_[u] += t.alpha;
    }
    std::vector<uint32_t> by_alpha(stumps.size());
    std::iota(by_alpha.begin(), by_alpha.end(), 0u);
    std::stable_sort(by_alpha.begin(), by_alpha.end(),
                     [&](uint32_t a, uint32_t b) { return stumps[a].alpha > stumps[b].alpha; });
    by_alpha.resize(std::min<size_t>(by_alpha.size(), kBestStumps));
    best_[u] = by_alpha;
  }
}

AdaBoostModel AdaBoostModel::train(const std::vector<std::string>& classes,
                                   uint32_t feature_count, const std::vector<float>& samples,
                                   const std::vector<uint32_t>& labels,
                                   const TrainOptions& options) {
  const size_t k_count = classes.size(), n = labels.size();
  if (k_count < 2)
    throw std::invalid_argument("training needs at least 2 classes, got " +
                                std::to_string(k_count));
  if (feature_count == 0) throw std::invalid_argument("training needs at least one feature");
  if (samples.size() != n * feature_count)
    throw std::invalid_argument(std::to_string(samples.size()) + " feature values for " +
                                std::to_string(n) + " samples of " +
                                std::to_string(feature_count));
  if (options.rounds < 1)
    throw std::invalid_argument("rounds = " + std::to_string(options.rounds) + " must be >= 1");
  std::vector<size_t> per_class(k_count, 0);
  for (size_t i = 0; i < n; ++i) {
    if (labels[i] >= k_count)
      throw std::invalid_argument("sample " + std::to_string(i) + ": label " +
                                  std::to_string(labels[i]) + " is not below " +
                                  std::to_string(k_count) + " classes");
    ++per_class[labels[i]];
  }
  for (size_t u = 0; u < k_count; ++u)
    if (per_class[u] == 0)
      throw std::invalid_argument("class '" + classes[u] + "' has no training sample");
  for (size_t i = 0; i < samples.size(); ++i)
    if (!std::isfinite(samples[i]))
      throw std::invalid_argument("sample " + std::to_string(i / feature_count) + ", feature " +
                                  std::to_string(i % feature_count) + " is not finite");

  // Each feature's samples in ascending order, once: the weights change, the order does not.
  std::vector<uint32_t> order(size_t(feature_count) * n);
  for (uint32_t j = 0; j < feature_count; ++j) {
    uint32_t* o = order.data() + size_t(j) * n;
    std::iota(o, o + n, 0u);
    std::stable_sort(o, o + n, [&](uint32_t a, uint32_t b) {
      return samples[size_t(a) * feature_count + j] < samples[size_t(b) * feature_count + j];
    });
  }
  const size_t trained = k_count == 2 ? 1 : k_count;
  std::vector<StrongClassifier> strong(k_count);
  std::vector<uint8_t> y(n);
  for (size_t t = 0; t < trained; ++t) {
    const size_t u = k_count == 2 ? 1 : t;
    for (size_t i = 0; i < n; ++i) y[i] = labels[i] == u;
    strong[u] = train_binary(samples, feature_count, n, order, y, options, [&](int r) {
      if (options.progress)
        options.progress((double(t) + double(r + 1) / options.rounds) / double(trained));
    });
    if (strong[u].stumps.empty())
      throw std::invalid_argument("class '" + classes[u] +
                                  "': no stump is better than chance (are all features constant?)");
  }
  if (k_count == 2) {  // class 0 is the mirror of class 1
    strong[0] = strong[1];
    for (Stump& s : strong[0].stumps) s.polarity = -s.polarity;
  }
  return AdaBoostModel(classes, feature_count, std::move(strong));
}

uint32_t AdaBoostModel::classify(const float* x, bool compact, double* scores,
                                 double* confidence) const {
  const size_t k_count = classes_.size();
  uint32_t winner = 0;
  for (size_t u = 0; u < k_count; ++u) {
    double sum = 0;
    for (const Compiled& c : compiled_[u]) {
      const float v = x[compact ? c.compact : c.full];
      sum += fires(v, c.threshold, c.polarity) ? c.alpha : -c.alpha;
    }
    scores[u] = alpha_sum_[u] > 0 ? sum / alpha_sum_[u] : 0.0;
    if (scores[u] > scores[winner]) winner = uint32_t(u);
  }
  if (confidence) {
    double total = 0;
    for (int k = 0; k < kBestStumps; ++k) {
      double d = 0;
      if (size_t(k) < best_[winner].size()) {
        const Compiled& c = compiled_[winner][best_[winner][k]];
        d = c.polarity * (double(c.threshold) - double(x[compact ? c.compact : c.full]));
      }
      confidence[k] = d;
      total += d;
    }
    confidence[kBestStumps] = total;
    confidence[kBestStumps + 1] = scores[winner];
    size_t at = kBestStumps + 2;
    for (size_t u = 0; u < k_count; ++u)
      if (u != winner) confidence[at++] = scores[u] - scores[winner];
  }
  return winner;
}

Decision AdaBoostModel::decide(const std::vector<float>& x) const {
  if (x.size() != feature_count_)
    throw std::invalid_argument(std::to_string(x.size()) + " features given, the model needs " +
                                std::to_string(feature_count_));
  Decision d;
  d.scores.resize(classes_.size());
  d.confidence.resize(confidence_size());
  d.label = classify(x.data(), false, d.scores.data(), d.confidence.data());
  return d;
}

double AdaBoostModel::error_rate(const std::vector<float>& samples,
                                 const std::vector<uint32_t>& labels) const {
  if (labels.empty()) return 0.0;
  std::vector<double> scores(classes_.size());
  size_t wrong = 0;
  for (size_t i = 0; i < labels.size(); ++i)
    wrong += classify(samples.data() + i * feature_count_, false, scores.data(), nullptr) !=
             labels[i];
  return double(wrong) / double(labels.size());
}

std::string AdaBoostModel::to_text() const {
  std::ostringstream out;
  char buf[128];
  out << "# saccade.classify.adaboost model: discrete AdaBoost, decision stumps, one-vs-all\n"
      << "# stump <feature> <threshold> <polarity> <alpha>: votes for its class when\n"
      << "# polarity * x[feature] < polarity * threshold\n";
  out << "saccade_adaboost 1\n";
  out << "feature_count " << feature_count_ << "\n";
  out << "used " << used_.size();
  for (uint32_t i : used_) out << ' ' << i;
  out << "\nclasses " << classes_.size() << "\n";
  for (const auto& c : classes_) out << "class " << c << "\n";
  for (size_t u = 0; u < strong_.size(); ++u) {
    out << "strong " << u << ' ' << strong_[u].stumps.size() << "\n";
    for (const Stump& s : strong_[u].stumps) {
      std::snprintf(buf, sizeof buf, "stump %u %.9g %d %.17g\n", s.feature, double(s.threshold),
                    s.polarity, s.alpha);
      out << buf;
    }
  }
  return out.str();
}

void AdaBoostModel::save(const std::string& path) const {
  if (empty()) throw std::runtime_error("no model to save to '" + path + "' (train or load one)");
  std::ofstream out(path, std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write the model file '" + path + "'");
  out << to_text();
  out.close();
  if (!out) throw std::runtime_error("cannot write the model file '" + path + "'");
}

AdaBoostModel AdaBoostModel::load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the model file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return from_text(text.str(), path);
}

AdaBoostModel AdaBoostModel::from_text(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line, key;
  int number = 0;
  bool header = false;
  int64_t feature_count = -1, class_count = -1;
  std::vector<uint32_t> used;
  bool has_used = false;
  std::vector<std::string> classes;
  std::vector<StrongClassifier> strong;
  int64_t remaining = 0;  // stumps still expected in the current block
  while (std::getline(in, line)) {
    ++number;
    std::istringstream s(line);
    if (!(s >> key) || key[0] == '#') continue;
    if (!header) {
      int version = 0;
      if (key != "saccade_adaboost" || !(s >> version))
        bad_line(source, number, "expected 'saccade_adaboost 1' (not an AdaBoost model file)");
      if (version != 1)
        bad_line(source, number, "format version " + std::to_string(version) +
                                     " is not supported (this node reads version 1)");
      header = true;
    } else if (remaining > 0) {
      Stump t;
      int64_t feature = -1;
      std::string extra;
      if (key != "stump" || !(s >> feature >> t.threshold >> t.polarity >> t.alpha) ||
          (s >> extra))
        bad_line(source, number, "expected 'stump <feature> <threshold> <polarity> <alpha>' (" +
                                     std::to_string(remaining) + " more in this block)");
      if (feature < 0 || feature >= feature_count)
        bad_line(source, number, "feature " + std::to_string(feature) + " is outside [0, " +
                                     std::to_string(feature_count) + ")");
      if (t.polarity != 1 && t.polarity != -1)
        bad_line(source, number, "polarity must be 1 or -1");
      if (!std::isfinite(t.threshold) || !std::isfinite(t.alpha) || !(t.alpha > 0))
        bad_line(source, number, "threshold must be finite and alpha finite and > 0");
      t.feature = uint32_t(feature);
      strong.back().stumps.push_back(t);
      --remaining;
    } else if (key == "feature_count") {
      if (!(s >> feature_count) || feature_count < 1 || feature_count > int64_t(UINT32_MAX))
        bad_line(source, number, "expected 'feature_count N' with N >= 1");
    } else if (key == "used") {
      int64_t n = -1;
      if (!(s >> n) || n < 0) bad_line(source, number, "expected 'used N i1 ... iN'");
      for (int64_t k = 0; k < n; ++k) {
        int64_t i = -1;
        if (!(s >> i) || i < 0) bad_line(source, number, "expected " + std::to_string(n) + " indices");
        used.push_back(uint32_t(i));
      }
      has_used = true;
    } else if (key == "classes") {
      if (!(s >> class_count) || class_count < 2)
        bad_line(source, number, "expected 'classes K' with K >= 2");
    } else if (key == "class") {
      std::string name;
      std::getline(s, name);
      const size_t b = name.find_first_not_of(" \t"), e = name.find_last_not_of(" \t\r");
      name = b == std::string::npos ? "" : name.substr(b, e - b + 1);
      if (name.empty()) bad_line(source, number, "a class needs a name");
      if (std::find(classes.begin(), classes.end(), name) != classes.end())
        bad_line(source, number, "class '" + name + "' is listed twice");
      classes.push_back(name);
    } else if (key == "strong") {
      int64_t u = -1, rounds = -1;
      if (feature_count < 1 || class_count < 2 || int64_t(classes.size()) != class_count)
        bad_line(source, number, "'feature_count', 'classes' and every 'class' line come first");
      if (!(s >> u >> rounds) || u != int64_t(strong.size()) || rounds < 0)
        bad_line(source, number, "expected 'strong " + std::to_string(strong.size()) +
                                     " <rounds>' (blocks in class order)");
      strong.emplace_back();
      remaining = rounds;
    } else {
      bad_line(source, number, "unknown key '" + key + "'");
    }
  }
  if (!header) throw std::runtime_error("'" + source + "' is empty, not an AdaBoost model file");
  if (remaining > 0)
    throw std::runtime_error("'" + source + "' ends " + std::to_string(remaining) +
                             " stumps before the end of strong classifier " +
                             std::to_string(strong.size() - 1));
  if (int64_t(strong.size()) != class_count)
    throw std::runtime_error("'" + source + "' has " + std::to_string(strong.size()) +
                             " strong classifiers for " + std::to_string(class_count) +
                             " classes");
  AdaBoostModel model(classes, uint32_t(feature_count), std::move(strong));
  if (has_used && used != model.used())
    throw std::runtime_error("'" + source + "': the 'used' line does not list the features the "
                             "stumps read, in ascending order");
  if (!has_used) throw std::runtime_error("'" + source + "' has no 'used' line");
  return model;
}

}  // namespace saccade::classify
