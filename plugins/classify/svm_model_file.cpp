// The checks and class-name files of svm_model_file.hpp.
#include "svm_model_file.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace saccade::classify {
namespace {

constexpr int kMaxClasses = 10000;
constexpr int kMaxSupportVectors = 100000000;

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::vector<std::string> tokens_of(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string t; in >> t;) out.push_back(t);
  return out;
}

// from_chars: locale-independent, like libsvm's loader (which switches to the "C" locale).
bool parse_double(const std::string& t, double& v) {
  const char* end = t.data() + t.size();
  auto r = std::from_chars(t.data(), end, v);
  return r.ec == std::errc() && r.ptr == end;
}

bool parse_int(const std::string& t, int& v) {
  const char* begin = t.data() + (!t.empty() && t[0] == '+');
  const char* end = t.data() + t.size();
  auto r = std::from_chars(begin, end, v);
  return begin != end && r.ec == std::errc() && r.ptr == end;
}

}  // namespace

bool is_label_text(const std::string& name, int& label) {
  int v = 0;
  if (!parse_int(name, v) || std::to_string(v) != name) return false;
  label = v;
  return true;
}

SvmModelHeader check_svm_model_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the model file '" + path + "'");
  SvmModelHeader h;
  std::set<std::string> seen;
  std::vector<int> nr_sv;
  size_t number = 0;
  std::string line;
  bool sv = false;
  auto where = [&] { return "'" + path + "' line " + std::to_string(number) + ": "; };
  auto need_classes = [&](const std::string& key) {
    if (h.nr_class == 0)
      throw std::runtime_error(where() + "'" + key + "' before 'nr_class'");
  };
  auto doubles = [&](const std::vector<std::string>& t, size_t count) {
    if (t.size() != count + 1)
      throw std::runtime_error(where() + "'" + t[0] + "' needs " + std::to_string(count) +
                               " values, got " + std::to_string(t.size() - 1));
    double v = 0;
    for (size_t k = 1; k < t.size(); ++k)
      if (!parse_double(t[k], v))
        throw std::runtime_error(where() + "'" + t[0] + "': '" + t[k] + "' is not a number");
  };
  auto ints = [&](const std::vector<std::string>& t, size_t count) {
    if (t.size() != count + 1)
      throw std::runtime_error(where() + "'" + t[0] + "' needs " + std::to_string(count) +
                               " integers, got " + std::to_string(t.size() - 1));
    std::vector<int> out;
    for (size_t k = 1; k < t.size(); ++k) {
      int v = 0;
      if (!parse_int(t[k], v))
        throw std::runtime_error(where() + "'" + t[0] + "': '" + t[k] + "' is not an integer");
      out.push_back(v);
    }
    return out;
  };
  while (!sv && std::getline(in, line)) {
    ++number;
    const std::vector<std::string> t = tokens_of(line);
    if (t.empty()) continue;
    const std::string& key = t[0];
    if (key.size() > 80 || !seen.insert(key).second)
      throw std::runtime_error(where() + (key.size() > 80 ? "not a libsvm model header key"
                                                          : "'" + key + "' given twice"));
    const size_t pair_count = size_t(h.nr_class) * size_t(h.nr_class - 1) / 2;
    if (key == "svm_type" || key == "kernel_type") {
      if (t.size() != 2) throw std::runtime_error(where() + "'" + key + "' needs one value");
      (key == "svm_type" ? h.svm_type : h.kernel_type) = t[1];
    } else if (key == "degree") {
      ints(t, 1);
    } else if (key == "gamma" || key == "coef0") {
      doubles(t, 1);
    } else if (key == "nr_class") {
      const int k = ints(t, 1)[0];
      if (k < 2 || k > kMaxClasses)
        throw std::runtime_error(where() + "nr_class " + std::to_string(k) +
                                 ": a classifier has 2 to " + std::to_string(kMaxClasses) +
                                 " classes");
      h.nr_class = k;
    } else if (key == "total_sv") {
      const int l = ints(t, 1)[0];
      if (l < 1 || l > kMaxSupportVectors)
        throw std::runtime_error(where() + "total_sv " + std::to_string(l) + " is not in [1, " +
                                 std::to_string(kMaxSupportVectors) + "]");
      h.total_sv = l;
    } else if (key == "rho" || key == "probA" || key == "probB") {
      need_classes(key);
      doubles(t, pair_count);
    } else if (key == "label") {
      need_classes(key);
      h.labels = ints(t, size_t(h.nr_class));
      if (std::set<int>(h.labels.begin(), h.labels.end()).size() != h.labels.size())
        throw std::runtime_error(where() + "a label is given twice");
    } else if (key == "nr_sv") {
      need_classes(key);
      nr_sv = ints(t, size_t(h.nr_class));
    } else if (key == "SV") {
      sv = true;
    } else {
      throw std::runtime_error(where() + "'" + key.substr(0, 40) +
                               "' is not a libsvm model header key (svm_type, kernel_type, "
                               "degree, gamma, coef0, nr_class, total_sv, rho, label, probA, "
                               "probB, nr_sv, SV)");
    }
  }
  const std::string file = "'" + path + "': ";
  if (!sv)
    throw std::runtime_error(file + "no 'SV' line; not a libsvm model file (svm_type ... SV, "
                             "then one support vector per line)");
  for (const char* key : {"svm_type", "kernel_type"})
    if (!seen.count(key))
      throw std::runtime_error(file + "the header has no '" + key + "'");
  if (h.svm_type != "c_svc" && h.svm_type != "nu_svc")
    throw std::runtime_error(file + "svm_type " + h.svm_type +
                             ": saccade.classify.svm takes classification models (c_svc, "
                             "nu_svc)");
  const std::vector<std::string> kernels = {"linear", "polynomial", "rbf", "sigmoid"};
  if (std::find(kernels.begin(), kernels.end(), h.kernel_type) == kernels.end())
    throw std::runtime_error(file + "kernel_type " + h.kernel_type +
                             ": expected linear, polynomial, rbf or sigmoid (a precomputed "
                             "kernel takes no feature vectors)");
  for (const char* key : {"nr_class", "total_sv", "rho", "label", "nr_sv"})
    if (!seen.count(key))
      throw std::runtime_error(file + "the header has no '" + key + "'");
  const bool poly = h.kernel_type == "polynomial", sigmoid = h.kernel_type == "sigmoid";
  if (poly && !seen.count("degree")) throw std::runtime_error(file + "a polynomial kernel needs 'degree'");
  if (h.kernel_type != "linear" && !seen.count("gamma"))
    throw std::runtime_error(file + "kernel " + h.kernel_type + " needs 'gamma'");
  if ((poly || sigmoid) && !seen.count("coef0"))
    throw std::runtime_error(file + "kernel " + h.kernel_type + " needs 'coef0'");
  if (seen.count("probA") != seen.count("probB"))
    throw std::runtime_error(file + "probA and probB come together");
  h.has_probability = seen.count("probA") > 0;
  long long sum = 0;
  for (int n : nr_sv) {
    if (n < 0) throw std::runtime_error(file + "nr_sv holds a negative count");
    sum += n;
  }
  if (sum != h.total_sv)
    throw std::runtime_error(file + "nr_sv sums to " + std::to_string(sum) + ", total_sv is " +
                             std::to_string(h.total_sv));

  int lines = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::vector<std::string> t = tokens_of(line);
    if (t.empty()) continue;
    if (++lines > h.total_sv)
      throw std::runtime_error(where() + "more support vector lines than total_sv " +
                               std::to_string(h.total_sv));
    const size_t coefficients = size_t(h.nr_class - 1);
    if (t.size() < coefficients)
      throw std::runtime_error(where() + "a support vector line starts with " +
                               std::to_string(coefficients) + " coefficients");
    double v = 0;
    for (size_t k = 0; k < coefficients; ++k)
      if (!parse_double(t[k], v))
        throw std::runtime_error(where() + "coefficient '" + t[k] + "' is not a number");
    int previous = 0;
    for (size_t k = coefficients; k < t.size(); ++k) {
      const size_t colon = t[k].find(':');
      int index = 0;
      if (colon == std::string::npos || !parse_int(t[k].substr(0, colon), index) ||
          !parse_double(t[k].substr(colon + 1), v))
        throw std::runtime_error(where() + "'" + t[k] + "' is not INDEX:VALUE");
      if (index <= previous)
        throw std::runtime_error(where() + "'" + t[k] +
                                 "': indices start at 1 and ascend strictly");
      previous = index;
    }
  }
  if (lines != h.total_sv)
    throw std::runtime_error(file + std::to_string(lines) + " support vector lines, total_sv is " +
                             std::to_string(h.total_sv));
  return h;
}

std::vector<std::string> names_from_list(const std::string& list, const std::vector<int>& labels) {
  std::vector<std::string> names;
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');) names.push_back(trim(name));
  if (!list.empty() && list.back() == ',') names.emplace_back();
  if (names.size() != labels.size())
    throw std::invalid_argument("param 'classes': " + std::to_string(names.size()) +
                                " names for a model of " + std::to_string(labels.size()) +
                                " classes");
  for (const auto& n : names)
    if (n.empty()) throw std::invalid_argument("param 'classes': an empty class name in '" + list + "'");
  std::vector<int> ascending = labels;
  std::sort(ascending.begin(), ascending.end());
  std::map<int, std::string> by_label;
  for (size_t k = 0; k < ascending.size(); ++k) by_label[ascending[k]] = names[k];
  std::vector<std::string> out;
  for (int l : labels) out.push_back(by_label[l]);
  return out;
}

std::string classes_file_of(const std::string& model_path) { return model_path + ".classes"; }

std::vector<std::string> read_classes_file(const std::string& path, const std::vector<int>& labels) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the class file '" + path + "'");
  std::map<int, std::string> by_label;
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const std::string where = "'" + path + "' line " + std::to_string(number) + ": ";
    const size_t space = t.find_first_of(" \t");
    int label = 0;
    if (space == std::string::npos || !parse_int(t.substr(0, space), label))
      throw std::runtime_error(where + "expected 'LABEL NAME' (an integer label, a class name)");
    const std::string name = trim(t.substr(space));
    if (std::find(labels.begin(), labels.end(), label) == labels.end())
      throw std::runtime_error(where + "label " + std::to_string(label) +
                               " is not one of the model's labels");
    if (!by_label.emplace(label, name).second)
      throw std::runtime_error(where + "label " + std::to_string(label) + " is named twice");
  }
  std::vector<std::string> out;
  for (int l : labels) {
    const auto it = by_label.find(l);
    if (it == by_label.end())
      throw std::runtime_error("'" + path + "': no name for the model's label " + std::to_string(l));
    out.push_back(it->second);
  }
  return out;
}

void write_classes_file(const std::string& path, const std::vector<int>& labels,
                        const std::vector<std::string>& names) {
  std::ofstream out(path);
  out << "# class names of the libsvm labels of the model beside this file: LABEL NAME\n";
  for (size_t k = 0; k < labels.size(); ++k) out << labels[k] << " " << names[k] << "\n";
  if (!out.flush()) throw std::runtime_error("cannot write the class file '" + path + "'");
}

}  // namespace saccade::classify
