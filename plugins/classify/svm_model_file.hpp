// libsvm model files as saccade.classify.svm reads them: a check of the file before libsvm's
// loader sees it, and the class names of a model's integer labels (the `classes` param, the
// MODEL.classes file beside the model, or the labels' own decimal text). docs/nodes/classify.md
// describes both files.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace saccade::classify {

// What the header of a libsvm model file says (the keys svm_save_model writes).
struct SvmModelHeader {
  std::string svm_type, kernel_type;
  int nr_class = 0, total_sv = 0;
  std::vector<int> labels;  // in the model's order
  bool has_probability = false;
};

// Checks that `path` is a libsvm classification model (c_svc or nu_svc, a kernel other than
// precomputed) that svm_load_model can read safely: every key libsvm needs present, counts
// consistent (rho and probA/probB of K(K-1)/2 values, label and nr_sv of K, nr_sv summing to
// total_sv), exactly total_sv support vector lines of K-1 coefficients and ascending
// INDEX:VALUE pairs. libsvm's loader trusts the header (a missing count is read uninitialized),
// hence the check. Throws std::runtime_error naming the file, the line and what was expected.
SvmModelHeader check_svm_model_file(const std::string& path);

// True if `name` is the decimal text of an int as libsvm writes labels ("3", "-1").
bool is_label_text(const std::string& name, int& label);

// Names of the model's labels from a comma-separated list (`classes` param), given in ascending
// order of label. Throws std::invalid_argument naming the param on a count mismatch or an empty
// name.
std::vector<std::string> names_from_list(const std::string& list, const std::vector<int>& labels);

// The sidecar class file of a model: MODEL + ".classes".
std::string classes_file_of(const std::string& model_path);

// Reads a sidecar: "LABEL NAME" per line ('#' comments, blank lines skipped); every model label
// exactly once. Returns names in the model's label order. Throws std::runtime_error naming the
// file and line.
std::vector<std::string> read_classes_file(const std::string& path, const std::vector<int>& labels);

// Writes a sidecar for `names` of `labels`; throws std::runtime_error if it cannot.
void write_classes_file(const std::string& path, const std::vector<int>& labels,
                        const std::vector<std::string>& names);

}  // namespace saccade::classify
