// saccade.classify.reject — rejection of a classifier's doubtful decisions, the two schemes of
// the gist place recognition paper §3.3: `threshold` rejects when the winner's output is below
// t_max (the simple scheme: Table 1's "H < 0" with t_max = 0); `perceptron` computes
// c = wᵀz + b over the confidence features (reject_model.hpp) and rejects when c < 0 (the
// advanced scheme: Table 1's "c < 0"). Trainable: saccade.ext.train/1 and saccade.ext.state/1
// (`saccade train`) on samples of the classes "accept" (the classifier was right) and "reject"
// (it was wrong); with other names, the second of the two classes is the accepted one.
//
// Ports:
//   in  `confidence`  vector: one row, or rows × F (row r = elements [r·F, (r+1)·F)): the
//                     confidence features of saccade.classify.adaboost (d1..d4, d_sum, margin,
//                     diff1..); threshold reads the element named `element`, perceptron all F
//                     (the model's feature count)
//   in  `label`       text, optional: the classifier's label of each row, rows separated by
//                     '\n' (its line count is then the row count)
//   out `decision`    text: "accept" or "reject" per row, rows separated by '\n'
//   out `class`       text (only when `label` came in): each row's label, or `reject_label`
//                     when the row is rejected
//   out `rejection`   vector rows × 2: `rejected` (1 or 0) and `margin` (threshold: the
//                     element's value) or `c` (perceptron)
// Params:
//   mode          enum threshold | perceptron, default perceptron
//   t_max         float, default 0: threshold rejects when the element < t_max
//   element       string, default "margin": the element threshold reads
//   model         path, default "": the perceptron's model file (perceptron mode; empty = train
//                 the node first)
//   reject_label  string, default "unknown": the `class` of a rejected row
//   epochs        int in [1, 1000000], default 1000: most training epochs
//   standardize   bool, default true: train on features standardized by the training set's
//                 mean and standard deviation (kept in the model)
// Without `label`, the row count is F's multiple (perceptron) or the number of elements named
// `element` (threshold).
//
//   rejection:
//     plugin: saccade.classify.reject
//     inputs: { confidence: places.confidence, label: places.label }
//     params: { mode: perceptron, model: models/places_reject.txt }
#include "reject_model.hpp"

#include <saccade/plugin.hpp>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::classify {
namespace reject_detail {

constexpr const char* kAccept = "accept";
constexpr const char* kReject = "reject";

bool name_is(const char* names, size_t k, const std::string& name) {
  return names && std::strncmp(names + k * SACCADE_NAME_SIZE, name.c_str(), SACCADE_NAME_SIZE) == 0;
}

class Reject : public Node {
 public:
  static constexpr const char* model_param = "model";

  static Description describe() {
    return Description("saccade.classify.reject")
        .name("Rejection of doubtful classifications")
        .version("1.0.0")
        .summary("Rejects a classifier's decision by a threshold on its output or by a "
                 "perceptron on its confidence features (c < 0 rejects); trainable")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"classification", "rejection", "perceptron", "trainable"})
        .paper("Gist place recognition with active vision (BIRON), Section 3.3; F. Rosenblatt, "
               "The perceptron, Psychological Review 1958")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("confidence", SACCADE_TYPE_VECTOR)
                   .doc("Confidence features, one row or rows x F (e.g. adaboost's "
                        "'confidence')."))
        .input(Port::of("label", SACCADE_TYPE_TEXT)
                   .optional()
                   .doc("The classifier's label of each row, one line per row."))
        .output(Port::of("decision", SACCADE_TYPE_TEXT)
                    .doc("accept or reject, one line per row."))
        .output(Port::of("class", SACCADE_TYPE_TEXT)
                    .doc("Each row's label, or reject_label when rejected (needs 'label')."))
        .output(Port::of("rejection", SACCADE_TYPE_VECTOR)
                    .doc("rows x 2: rejected (1/0), and margin (threshold) or c (perceptron)."))
        .param(Param::Enum("mode", {"threshold", "perceptron"}, "perceptron")
                   .doc("threshold: reject when element < t_max; perceptron: reject when "
                        "c = w'z + b < 0."))
        .param(Param::Float("t_max", 0.0).range(-1e9, 1e9).doc(
            "threshold mode: rejects a row whose element is below this."))
        .param(Param::String("element", "margin")
                   .doc("threshold mode: the element of 'confidence' compared with t_max."))
        .param(Param::Path("model", "").doc(
            "perceptron mode: model file (saved by saccade train); empty = train the node "
            "first."))
        .param(Param::String("reject_label", "unknown")
                   .doc("The 'class' output of a rejected row."))
        .param(Param::Int("epochs", 1000).range(1, 1000000).doc(
            "Most training epochs (training also stops after an epoch without an error)."))
        .param(Param::Bool("standardize", true).doc(
            "Train on features standardized by the training set's mean and std (kept in the "
            "model)."));
  }

  explicit Reject(const Params& p)
      : perceptron_(p.get_enum_label("mode") == "perceptron"),
        t_max_(p.get_float("t_max")),
        element_(p.get_string("element")),
        reject_label_(p.get_string("reject_label")),
        epochs_(int(p.get_int("epochs"))),
        standardize_(p.get_bool("standardize")) {
    if (!perceptron_ && (element_.empty() || element_.size() >= SACCADE_NAME_SIZE))
      throw std::invalid_argument("param 'element': an element name of 1 to " +
                                  std::to_string(SACCADE_NAME_SIZE - 1) + " bytes, got '" +
                                  element_ + "'");
    if (reject_label_.find('\n') != std::string::npos)
      throw std::invalid_argument("param 'reject_label': one line (no newline)");
    const std::string path = p.get_path("model");
    if (!path.empty()) {
      if (!perceptron_)
        throw std::invalid_argument("param 'model': a model is for mode perceptron; mode is "
                                    "threshold");
      set_model(read_model(path, "param 'model': "));
    }
  }

  void process(Context& ctx) {
    if (perceptron_ && model_.empty())
      throw Error(SACCADE_ERROR_UNSUPPORTED, "no model: give param 'model' a perceptron model "
                                             "file, or train the node first");
    const saccade_vector_t& v = ctx.input("confidence").latest().vector();
    if (v.count > 0 && !v.data)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'confidence': vector without data");
    Input label_in = ctx.input("label");
    const saccade_text_t* labels = label_in.present() ? &label_in.latest().text() : nullptr;
    if (labels && labels->length > 0 && !labels->data)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'label': text without data");

    // Rows: the label's lines, else the vector's rows.
    line_starts_.clear();
    if (labels && (labels->length > 0 || v.count > 0)) {
      line_starts_.push_back(0);
      for (uint32_t k = 0; k < labels->length; ++k)
        if (labels->data[k] == '\n') line_starts_.push_back(k + 1);
    }
    uint32_t rows = 0;
    if (labels) {
      rows = uint32_t(line_starts_.size());
    } else if (perceptron_) {
      const uint32_t f = uint32_t(model_.feature_count());
      if (v.count % f != 0)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'confidence': " + std::to_string(v.count) + " values are not rows of "
                        "the perceptron model's " + std::to_string(f) + " features");
      rows = v.count / f;
    } else {
      for (uint32_t k = 0; k < v.count; ++k) rows += name_is(v.names, k, element_);
      if (rows == 0 && v.count > 0) rows = 1;  // refused below, naming the element
    }
    if ((rows == 0) != (v.count == 0) || (rows > 0 && v.count % rows != 0))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'confidence': " + std::to_string(v.count) + " values do not make " +
                      std::to_string(rows) + " row(s) of equal length" +
                      (labels ? " (one per line of input 'label')" : ""));
    const uint32_t width = rows > 0 ? v.count / rows : 0;
    if (perceptron_ && rows > 0 && width != model_.feature_count())
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'confidence': " + std::to_string(width) + " values per row, the "
                      "perceptron model has " + std::to_string(model_.feature_count()) +
                      " features");
    if (perceptron_ && rows > 0 && v.names && !model_.names.empty())
      for (uint32_t j = 0; j < width; ++j)
        if (!name_is(v.names, j, model_.names[j]))
          throw Error(SACCADE_ERROR_BAD_INPUT,
                      "input 'confidence': element " + std::to_string(j) + " is named '" +
                          std::string(v.names + size_t(j) * SACCADE_NAME_SIZE,
                                      strnlen(v.names + size_t(j) * SACCADE_NAME_SIZE,
                                              SACCADE_NAME_SIZE)) +
                          "', the model's feature " + std::to_string(j) + " is '" +
                          model_.names[j] + "'");
    for (uint32_t k = 0; k < v.count; ++k)
      if (!std::isfinite(v.data[k]))
        throw Error(SACCADE_ERROR_BAD_INPUT, "input 'confidence': row " +
                                                 std::to_string(k / width) + ", element " +
                                                 std::to_string(k % width) + " is not finite");

    values_.resize(rows);
    rejected_.resize(rows);
    for (uint32_t r = 0; r < rows; ++r) {
      const float* row = v.data + size_t(r) * width;
      if (perceptron_) {
        values_[r] = model_.confidence(row);
        rejected_[r] = values_[r] < 0;
      } else {
        uint32_t at = width;
        for (uint32_t j = 0; j < width && at == width; ++j)
          if (name_is(v.names, size_t(r) * width + j, element_)) at = j;
        if (at == width)
          throw Error(SACCADE_ERROR_BAD_INPUT,
                      "input 'confidence': row " + std::to_string(r) + " has no element named '" +
                          element_ + "' (param 'element')" +
                          (v.names ? "" : "; the vector has no element names"));
        values_[r] = row[at];
        rejected_[r] = values_[r] < t_max_;
      }
    }

    size_t bytes = 0;
    for (uint32_t r = 0; r < rows; ++r)
      bytes += (r > 0) + std::strlen(rejected_[r] ? kReject : kAccept);
    Output<saccade_text_t> decision = ctx.alloc_text("decision", uint32_t(bytes));
    char* out = decision->data;
    for (uint32_t r = 0; r < rows; ++r) {
      if (r > 0) *out++ = '\n';
      const char* word = rejected_[r] ? kReject : kAccept;
      std::memcpy(out, word, std::strlen(word));
      out += std::strlen(word);
    }
    *out = '\0';
    decision->length = uint32_t(bytes);

    if (labels) {
      bytes = 0;
      for (uint32_t r = 0; r < rows; ++r)
        bytes += (r > 0) + (rejected_[r] ? reject_label_.size() : line_length(*labels, r));
      Output<saccade_text_t> cls = ctx.alloc_text("class", uint32_t(bytes));
      out = cls->data;
      for (uint32_t r = 0; r < rows; ++r) {
        if (r > 0) *out++ = '\n';
        const size_t n = rejected_[r] ? reject_label_.size() : line_length(*labels, r);
        std::memcpy(out, rejected_[r] ? reject_label_.data() : labels->data + line_starts_[r], n);
        out += n;
      }
      *out = '\0';
      cls->length = uint32_t(bytes);
    }

    Output<saccade_vector_t> rejection = ctx.alloc_vector("rejection", 2 * rows, true);
    const char* value_name = perceptron_ ? "c" : "margin";
    std::memset(rejection->names, 0, size_t(2 * rows) * SACCADE_NAME_SIZE);
    for (uint32_t r = 0; r < rows; ++r) {
      rejection->data[2 * r] = rejected_[r] ? 1.0f : 0.0f;
      rejection->data[2 * r + 1] = float(values_[r]);
      std::memcpy(rejection->names + size_t(2 * r) * SACCADE_NAME_SIZE, "rejected", 9);
      std::memcpy(rejection->names + size_t(2 * r + 1) * SACCADE_NAME_SIZE, value_name,
                  std::strlen(value_name) + 1);
    }
  }

  // saccade.ext.state/1: the perceptron's model file.
  void save(const std::string& path) {
    if (model_.empty())
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "save: the node has no perceptron yet (train it or give param 'model')");
    try {
      model_.save(path);
    } catch (const std::runtime_error& e) {
      throw Error(SACCADE_ERROR_IO, std::string("save: ") + e.what());
    }
  }
  void load(const std::string& path) { set_model(read_model(path, "")); }

  // saccade.ext.train/1: two classes; the accepted one is the class named "accept", else the
  // one not named "reject", else the second (e.g. "1" of "0", "1").
  void train_begin(const std::vector<std::string>& classes, uint32_t sample_count) {
    if (!perceptron_)
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "train: param 'mode' is threshold, which learns nothing; set mode=perceptron");
    std::string list;
    for (const std::string& c : classes) list += (list.empty() ? "" : ", ") + c;
    if (classes.size() != 2)
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "train: two classes are needed, 'accept' (the classifier was right) and "
                  "'reject' (it was wrong); got " + std::to_string(classes.size()) + ": " + list);
    if (classes[0] == kAccept || classes[1] == kAccept)
      accept_index_ = classes[0] == kAccept ? 0 : 1;
    else if (classes[0] == kReject || classes[1] == kReject)
      accept_index_ = classes[0] == kReject ? 1 : 0;
    else
      accept_index_ = 1;
    samples_.clear();
    accept_.clear();
    names_.clear();
    width_ = 0;
    if (sample_count > 0 && sample_count < (1u << 20)) accept_.reserve(sample_count);
  }
  void train_add(Context& ctx, uint32_t label) {
    const saccade_vector_t& v = ctx.input("confidence").latest().vector();
    if (v.count == 0 || !v.data)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'confidence': empty vector");
    if (width_ == 0) {
      width_ = v.count;
      if (v.names)
        for (uint32_t j = 0; j < v.count; ++j)
          names_.emplace_back(v.names + size_t(j) * SACCADE_NAME_SIZE,
                              strnlen(v.names + size_t(j) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE));
    }
    if (v.count != width_)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'confidence': " + std::to_string(v.count) +
                                               " values, the first sample had " +
                                               std::to_string(width_));
    for (uint32_t j = 0; j < v.count; ++j)
      if (!std::isfinite(v.data[j]))
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'confidence': element " + std::to_string(j) + " is not finite");
    samples_.insert(samples_.end(), v.data, v.data + v.count);
    accept_.push_back(int(label) == accept_index_);
  }
  void train_fit() {
    RejectPerceptron m;
    try {
      m = RejectPerceptron::train(samples_, width_, accept_, epochs_, standardize_, names_);
    } catch (const std::invalid_argument& e) {
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT, std::string("fit: ") + e.what());
    }
    info("perceptron on " + std::to_string(accept_.size()) + " samples of " +
         std::to_string(width_) + " features: " + std::to_string(m.epochs_run) + " epoch(s), " +
         std::to_string(m.training_errors) + " training sample(s) on the wrong side");
    set_model(std::move(m));
    samples_ = {};
    accept_ = {};
  }

 private:
  static size_t line_length(const saccade_text_t& t, size_t r, const std::vector<uint32_t>& s) {
    const uint32_t end = r + 1 < s.size() ? s[r + 1] - 1 : t.length;
    return end - s[r];
  }
  size_t line_length(const saccade_text_t& t, uint32_t r) const {
    return line_length(t, r, line_starts_);
  }

  static RejectPerceptron read_model(const std::string& path, const std::string& prefix) {
    try {
      return RejectPerceptron::load(path);
    } catch (const std::runtime_error& e) {
      throw Error(SACCADE_ERROR_BAD_INPUT, prefix + e.what());
    }
  }

  void set_model(RejectPerceptron m) {
    model_ = std::move(m);
    values_.reserve(64);
    rejected_.reserve(64);
  }

  bool perceptron_;
  double t_max_;
  std::string element_, reject_label_;
  int epochs_;
  bool standardize_;
  RejectPerceptron model_;
  std::vector<uint32_t> line_starts_;
  std::vector<double> values_;
  std::vector<char> rejected_;
  // Training session.
  int accept_index_ = -1;
  uint32_t width_ = 0;
  std::vector<float> samples_;
  std::vector<bool> accept_;
  std::vector<std::string> names_;
};

}  // namespace reject_detail

SACCADE_NODE_CLASS(reject_node, reject_detail::Reject)

}  // namespace saccade::classify
