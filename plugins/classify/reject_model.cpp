// The rejection perceptron: training, c = wᵀz + b, and its text model file (reject_model.hpp).
#include "reject_model.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace saccade::classify {
namespace reject_model_detail {

[[noreturn]] void bad_line(const std::string& source, int line, const std::string& what) {
  throw std::runtime_error("'" + source + "' line " + std::to_string(line) + ": " + what);
}

std::string number_text(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

// Names go to the file only when each is one whitespace-free word.
bool writable_names(const std::vector<std::string>& names) {
  for (const std::string& n : names)
    if (n.empty() || n.find_first_of(" \t\r\n#") != std::string::npos) return false;
  return !names.empty();
}

void append_row(std::string& out, const char* key, const std::vector<double>& values) {
  out += key;
  for (double v : values) out += " " + number_text(v);
  out += "\n";
}

}  // namespace reject_model_detail

double RejectPerceptron::confidence(const float* x) const {
  double c = bias;
  for (size_t j = 0; j < weights.size(); ++j) {
    const double z = standardized() ? (double(x[j]) - mean[j]) / scale[j] : double(x[j]);
    c += weights[j] * z;
  }
  return c;
}

RejectPerceptron RejectPerceptron::train(const std::vector<float>& samples, uint32_t width,
                                         const std::vector<bool>& accept, int epochs,
                                         bool standardize, std::vector<std::string> names) {
  const size_t n = accept.size();
  if (n == 0 || width == 0) throw std::invalid_argument("no training sample");
  if (samples.size() != n * width)
    throw std::invalid_argument(std::to_string(samples.size()) + " values for " +
                                std::to_string(n) + " samples of " + std::to_string(width));
  if (epochs < 1) throw std::invalid_argument("epochs must be >= 1");
  size_t accepted = 0;
  for (bool a : accept) accepted += a;
  if (accepted == 0 || accepted == n)
    throw std::invalid_argument(std::string("class '") + (accepted == 0 ? "accept" : "reject") +
                                "' has no training sample");
  for (size_t k = 0; k < samples.size(); ++k)
    if (!std::isfinite(samples[k]))
      throw std::invalid_argument("sample " + std::to_string(k / width) + ", feature " +
                                  std::to_string(k % width) + " is not finite");

  RejectPerceptron m;
  if (names.size() == width) m.names = std::move(names);
  std::vector<double> z(samples.begin(), samples.end());
  if (standardize) {
    m.mean.assign(width, 0.0);
    m.scale.assign(width, 0.0);
    for (size_t i = 0; i < n; ++i)
      for (uint32_t j = 0; j < width; ++j) m.mean[j] += z[i * width + j];
    for (uint32_t j = 0; j < width; ++j) m.mean[j] /= double(n);
    for (size_t i = 0; i < n; ++i)
      for (uint32_t j = 0; j < width; ++j) {
        const double d = z[i * width + j] - m.mean[j];
        m.scale[j] += d * d;
      }
    for (uint32_t j = 0; j < width; ++j) {
      m.scale[j] = std::sqrt(m.scale[j] / double(n));
      if (!(m.scale[j] > 0)) m.scale[j] = 1.0;  // a constant feature: centred only
    }
    for (size_t i = 0; i < n; ++i)
      for (uint32_t j = 0; j < width; ++j)
        z[i * width + j] = (z[i * width + j] - m.mean[j]) / m.scale[j];
  }

  m.weights.assign(width, 0.0);
  for (int e = 0; e < epochs; ++e) {
    ++m.epochs_run;
    bool updated = false;
    for (size_t i = 0; i < n; ++i) {
      const double y = accept[i] ? 1.0 : -1.0;
      const double* row = z.data() + i * width;
      double p = m.bias;
      for (uint32_t j = 0; j < width; ++j) p += m.weights[j] * row[j];
      if (y * p <= 0) {
        for (uint32_t j = 0; j < width; ++j) m.weights[j] += y * row[j];
        m.bias += y;
        updated = true;
      }
    }
    if (!updated) break;
  }
  for (size_t i = 0; i < n; ++i) {
    double p = m.bias;
    for (uint32_t j = 0; j < width; ++j) p += m.weights[j] * z[i * width + j];
    m.training_errors += accept[i] != (p >= 0);
  }
  return m;
}

std::string RejectPerceptron::to_text() const {
  using namespace reject_model_detail;
  std::string out =
      "# saccade.classify.reject perceptron: c = sum_j w_j z_j + b, c < 0 rejects;\n"
      "# z_j = (x_j - mean_j) / std_j when mean and std are given, else x_j\n"
      "saccade_reject_perceptron 1\n"
      "features " + std::to_string(weights.size()) + "\n";
  if (writable_names(names)) {
    out += "names";
    for (const std::string& n : names) out += " " + n;
    out += "\n";
  }
  if (standardized()) {
    append_row(out, "mean", mean);
    append_row(out, "std", scale);
  }
  append_row(out, "weights", weights);
  out += "bias " + number_text(bias) + "\n";
  return out;
}

void RejectPerceptron::save(const std::string& path) const {
  if (empty()) throw std::runtime_error("no model to save to '" + path + "' (train or load one)");
  std::ofstream out(path, std::ios::binary);
  out << to_text();
  out.close();
  if (!out) throw std::runtime_error("cannot write the model file '" + path + "'");
}

RejectPerceptron RejectPerceptron::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read the model file '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), path);
}

RejectPerceptron RejectPerceptron::parse(const std::string& text, const std::string& source) {
  using namespace reject_model_detail;
  RejectPerceptron m;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool header = false, has_features = false, has_bias = false, has_std = false;
  size_t count = 0;
  std::vector<std::string> seen;
  // The line's `count` numbers after its key.
  auto numbers = [&](std::istringstream& s, const std::string& key) {
    std::vector<double> values;
    std::string word;
    while (s >> word) {
      char* end = nullptr;
      const double v = std::strtod(word.c_str(), &end);
      if (*end != '\0' || !std::isfinite(v))
        bad_line(source, number, "'" + word + "' in '" + key + "' is not a finite number");
      values.push_back(v);
    }
    if (values.size() != count)
      bad_line(source, number, "'" + key + "' has " + std::to_string(values.size()) +
                                   " values, 'features' says " + std::to_string(count));
    return values;
  };
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream s(line);
    std::string key;
    if (!(s >> key) || key[0] == '#') continue;
    if (!header) {
      int version = 0;
      if (key != "saccade_reject_perceptron")
        bad_line(source, number, "expected 'saccade_reject_perceptron 1' (not a rejection "
                                 "perceptron model file)");
      if (!(s >> version) || version != 1)
        bad_line(source, number, "format version " + std::to_string(version) +
                                     " is not supported (this build reads version 1)");
      header = true;
      continue;
    }
    for (const std::string& k : seen)
      if (k == key) bad_line(source, number, "'" + key + "' is given twice");
    seen.push_back(key);
    if (key == "features") {
      long long n = 0;
      std::string rest;
      if (!(s >> n) || n < 1 || n > 1000000 || (s >> rest))
        bad_line(source, number, "expected 'features N' with N in [1, 1000000]");
      count = size_t(n);
      has_features = true;
      continue;
    }
    if (!has_features) bad_line(source, number, "'features N' must come before '" + key + "'");
    if (key == "names") {
      for (std::string name; s >> name;) m.names.push_back(name);
      if (m.names.size() != count)
        bad_line(source, number, "'names' has " + std::to_string(m.names.size()) +
                                     " names, 'features' says " + std::to_string(count));
    } else if (key == "mean") {
      m.mean = numbers(s, key);
    } else if (key == "std") {
      m.scale = numbers(s, key);
      for (size_t j = 0; j < count; ++j)
        if (!(m.scale[j] > 0))
          bad_line(source, number, "std of feature " + std::to_string(j) + " is " +
                                       number_text(m.scale[j]) + "; it must be > 0");
      has_std = true;
    } else if (key == "weights") {
      m.weights = numbers(s, key);
    } else if (key == "bias") {
      std::string word, rest;
      char* end = nullptr;
      if (!(s >> word) || (s >> rest)) bad_line(source, number, "expected 'bias B' (one number)");
      const double v = std::strtod(word.c_str(), &end);
      if (*end != '\0' || !std::isfinite(v))
        bad_line(source, number, "bias '" + word + "' is not a finite number");
      m.bias = v;
      has_bias = true;
    } else {
      bad_line(source, number, "unknown key '" + key + "' (features, names, mean, std, "
                               "weights, bias)");
    }
  }
  if (!header) throw std::runtime_error("'" + source + "' is empty (no model)");
  if (m.weights.empty()) throw std::runtime_error("'" + source + "' has no 'weights' line");
  if (!has_bias) throw std::runtime_error("'" + source + "' has no 'bias' line");
  if (m.mean.empty() != !has_std)
    throw std::runtime_error("'" + source + "': 'mean' and 'std' go together (standardized "
                             "features) or are both left out");
  return m;
}

}  // namespace saccade::classify
