// saccade.classify.svm — a libsvm C-SVC classifier (libsvm 3.24, linked: the model, training
// and prediction are libsvm's own): the head-pose SVM of Aguirre et al., §3.1 (classes A, B, C
// on the first 50 principal components of 48x40 gray heads, 93.14 % on a 15 % test split), and
// any classifier over feature vectors. Models are libsvm model files (svm_save_model /
// svm_load_model), so a model from `svm-train` loads unchanged and predicts what `svm-predict`
// predicts. Trainable: saccade.ext.train/1 and saccade.ext.state/1 (`saccade train`).
//
// Class names: libsvm labels are integers. The name of each label is, in this order, taken
// from the `classes` param (names of the labels in ascending order), from the file MODEL.classes
// beside the model ("LABEL NAME" lines, written by save when the names are not the labels'
// own text), or the label's decimal text ("1", "-1"). Trained on classes whose names are all
// integers as libsvm writes them ("1", "2", "-1"), those integers are the labels (a model
// identical to svm-train's on the same file); otherwise class k of the session is label k + 1.
//
// Ports:
//   in  `features`      vector: one row, or rows x F with `objects` (row r = elements
//                       [r·F, (r+1)·F)); element j is libsvm's index j + 1 (zeros are left
//                       out, as in a sparse libsvm data line)
//   in  `objects`       objects, optional: the rows' objects (its count is the row count)
//   out `label`         text: the class name of each row, rows separated by '\n'
//   out `decision`      vector rows x K(K-1)/2: libsvm's pairwise decision values, pairs (i, j)
//                       i < j in the model's class order, named "i/j" by class name (> 0 votes
//                       for i)
//   out `probabilities` vector rows x K, only when the model has probability information
//                       (trained with -b 1): libsvm's probability estimates, named by class
//   out `labeled`       the input objects (only when given) with label = class, score = its
//                       probability, or without probabilities its share of the K - 1 pairwise
//                       votes
// Params:
//   model        path, default "" (untrained: process refuses until trained or loaded)
//   classes      string, default "": names of the model's labels in ascending label order,
//                comma-separated (e.g. "A,B,C" for labels 1, 2, 3)
//   probability  bool, default false: train with probability estimates (svm-train -b 1) and
//                predict the most probable class (svm-predict -b 1); false predicts by votes
//   kernel       enum linear | poly | rbf | sigmoid, default rbf (svm-train -t)
//   c            float in [1e-9, 1e9], default 1: the cost C (svm-train -c)
//   gamma        float in [0, 1e9], default 0 = 1 / F (svm-train -g): poly, rbf, sigmoid
//   degree       int in [1, 20], default 3 (svm-train -d): poly
//   coef0        float in [-1e9, 1e9], default 0 (svm-train -r): poly, sigmoid
// Training uses libsvm's other defaults (cache 100 MB, eps 0.001, shrinking on, no class
// weights). kernel, c, gamma, degree and coef0 apply to training only: a model carries its own.
//
//   head_pose:
//     plugin: saccade.classify.svm
//     inputs: { features: pca.projection, objects: tracker.people }
//     params: { model: models/head_pose.model }
#include "svm_model_file.hpp"
#include "training_set.hpp"

#include <saccade/plugin.hpp>

#include <libsvm/svm.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::classify {
namespace {

namespace fs = std::filesystem;

const saccade_object_t& object_at(const saccade_objects_t& o, uint32_t k) {
  return *reinterpret_cast<const saccade_object_t*>(reinterpret_cast<const uint8_t*>(o.items) +
                                                    size_t(k) * o.item_size);
}

struct ModelDeleter {
  void operator()(svm_model* m) const { svm_free_and_destroy_model(&m); }
};
using ModelPtr = std::unique_ptr<svm_model, ModelDeleter>;

// libsvm prints training progress on stdout, which a plugin must not write to.
void discard_libsvm_output(const char*) {}

// A model with the names of its labels (both in the model's class order).
struct NamedModel {
  ModelPtr model;
  std::vector<int> labels;
  std::vector<std::string> names;
  bool has_probability = false;
};

class Svm : public Node {
 public:
  static constexpr const char* model_param = "model";

  static Description describe() {
    return Description("saccade.classify.svm")
        .name("SVM classifier (libsvm)")
        .version("1.0.0")
        .summary("libsvm C-SVC over feature vectors; models in libsvm's file format; trainable")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"classification", "svm", "libsvm", "trainable"})
        .paper("C.-C. Chang, C.-J. Lin, LIBSVM, ACM TIST 2011; as used by E. Aguirre et al., "
               "fuzzy interest detection with SVM head pose, Section 3.1")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("features", SACCADE_TYPE_VECTOR)
                   .doc("One feature row, or rows x F with 'objects' giving the row count; "
                        "element j is libsvm index j + 1."))
        .input(Port::of("objects", SACCADE_TYPE_OBJECTS)
                   .optional()
                   .doc("The objects the rows describe (one row per object)."))
        .output(Port::of("label", SACCADE_TYPE_TEXT)
                    .doc("Class name of each row, one line per row."))
        .output(Port::of("decision", SACCADE_TYPE_VECTOR)
                    .doc("rows x K(K-1)/2 pairwise decision values, named 'i/j'."))
        .output(Port::of("probabilities", SACCADE_TYPE_VECTOR)
                    .doc("rows x K probability estimates, named by class; only for models "
                         "with probability information."))
        .output(Port::of("labeled", SACCADE_TYPE_OBJECTS)
                    .doc("The input objects labeled with their class and its probability "
                         "(or share of votes)."))
        .param(Param::Path("model", "").doc(
            "libsvm model file (svm-train's or saved by saccade train); empty = train the node "
            "first."))
        .param(Param::String("classes", "").doc(
            "Names of the model's labels in ascending label order, comma-separated (A,B,C for "
            "labels 1,2,3); empty = MODEL.classes beside the model, else the label numbers."))
        .param(Param::Bool("probability", false).doc(
            "Train with probability estimates (svm-train -b 1) and predict the most probable "
            "class (svm-predict -b 1); false: predict by pairwise votes."))
        .param(Param::Enum("kernel", {"linear", "poly", "rbf", "sigmoid"}, "rbf").doc(
            "Kernel when trained (svm-train -t): u'v, (gamma u'v + coef0)^degree, "
            "exp(-gamma |u-v|^2), tanh(gamma u'v + coef0)."))
        .param(Param::Float("c", 1.0).range(1e-9, 1e9).doc("Cost C when trained (svm-train -c)."))
        .param(Param::Float("gamma", 0.0).range(0.0, 1e9).doc(
            "Kernel gamma when trained (svm-train -g); 0 = 1 / number of features."))
        .param(Param::Int("degree", 3).range(1, 20).doc(
            "Polynomial kernel degree when trained (svm-train -d)."))
        .param(Param::Float("coef0", 0.0).range(-1e9, 1e9).doc(
            "coef0 of the poly and sigmoid kernels when trained (svm-train -r)."));
  }

  explicit Svm(const Params& p)
      : classes_param_(p.get_string("classes")),
        probability_(p.get_bool("probability")),
        kernel_(int(p.get_enum("kernel"))),
        c_(p.get_float("c")),
        gamma_(p.get_float("gamma")),
        degree_(int(p.get_int("degree"))),
        coef0_(p.get_float("coef0")) {
    const std::string path = p.get_path("model");
    if (!path.empty()) set_model(read_model(path, "param 'model': "));
  }

  void process(Context& ctx) {
    if (!m_.model)
      throw Error(SACCADE_ERROR_UNSUPPORTED,
                  "no model: give param 'model' a libsvm model file, or train the node first");
    const saccade_vector_t& v = ctx.input("features").latest().vector();
    if (v.count > 0 && !v.data)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'features': vector without data");
    Input objects_in = ctx.input("objects");
    const saccade_objects_t* objects = nullptr;
    uint32_t rows = 1;
    if (objects_in.present()) {
      objects = &objects_in.latest().objects();
      if (objects->count > objects->capacity || (objects->count > 0 && !objects->items) ||
          objects->item_size < sizeof(saccade_object_t))
        throw Error(SACCADE_ERROR_BAD_INPUT, "input 'objects': malformed objects packet");
      rows = objects->count;
    }
    if (rows == 0 && v.count != 0)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'features': " + std::to_string(v.count) +
                                               " values for 0 objects");
    if (rows > 0 && (v.count == 0 || v.count % rows != 0))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'features': " + std::to_string(v.count) + " values do not make " +
                      std::to_string(rows) + " row(s) of equal length" +
                      (v.count == 0 ? " (empty vector)" : ""));
    const uint32_t width = rows > 0 ? v.count / rows : 0;
    const size_t k_count = m_.labels.size(), pair_count = k_count * (k_count - 1) / 2;

    Output<saccade_vector_t> decision =
        ctx.alloc_vector("decision", uint32_t(rows * pair_count), true);
    float* probabilities = nullptr;
    char* probability_names = nullptr;
    if (m_.has_probability) {
      Output<saccade_vector_t> out = ctx.alloc_vector("probabilities", uint32_t(rows * k_count), true);
      probabilities = out->data;
      probability_names = out->names;
    }
    winners_.resize(rows);
    scores_.resize(rows);
    size_t text_bytes = 0;
    for (uint32_t r = 0; r < rows; ++r) {
      const float* x = v.data + size_t(r) * width;
      nodes_.clear();
      for (uint32_t j = 0; j < width; ++j) {
        if (!std::isfinite(x[j]))
          throw Error(SACCADE_ERROR_BAD_INPUT, "input 'features': row " + std::to_string(r) +
                                                   ", element " + std::to_string(j) +
                                                   " is not finite");
        if (x[j] != 0.0f) nodes_.push_back({int(j + 1), double(x[j])});
      }
      nodes_.push_back({-1, 0.0});
      double label = svm_predict_values(m_.model.get(), nodes_.data(), decision_.data());
      if (m_.has_probability) {
        const double by_probability =
            svm_predict_probability(m_.model.get(), nodes_.data(), probability_values_.data());
        if (probability_) label = by_probability;
      }
      const uint32_t c = class_of(label);
      winners_[r] = c;
      text_bytes += m_.names[c].size() + (r > 0);
      for (size_t k = 0; k < pair_count; ++k) {
        decision->data[r * pair_count + k] = float(decision_[k]);
        std::memcpy(decision->names + (r * pair_count + k) * SACCADE_NAME_SIZE,
                    pair_names_.data() + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE);
      }
      if (probabilities) {
        for (size_t k = 0; k < k_count; ++k) {
          probabilities[r * k_count + k] = float(probability_values_[k]);
          std::memcpy(probability_names + (r * k_count + k) * SACCADE_NAME_SIZE,
                      class_names_.data() + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE);
        }
        scores_[r] = float(probability_values_[c]);
      } else {
        scores_[r] = float(votes_of(c)) / float(k_count - 1);
      }
    }
    Output<saccade_text_t> text = ctx.alloc_text("label", uint32_t(text_bytes));
    char* at = text->data;
    for (uint32_t r = 0; r < rows; ++r) {
      if (r > 0) *at++ = '\n';
      const std::string& name = m_.names[winners_[r]];
      std::memcpy(at, name.data(), name.size());
      at += name.size();
    }
    *at = '\0';
    text->length = uint32_t(text_bytes);

    if (objects) {
      Output<saccade_objects_t> out = ctx.alloc_objects("labeled", rows);
      for (uint32_t r = 0; r < rows; ++r) {
        saccade_object_t& o = *reinterpret_cast<saccade_object_t*>(
            reinterpret_cast<uint8_t*>(out->items) + size_t(r) * out->item_size);
        o = object_at(*objects, r);
        std::snprintf(o.label, sizeof o.label, "%s", m_.names[winners_[r]].c_str());
        o.score = scores_[r];
        o.attribute_count = std::min<uint32_t>(o.attribute_count, SACCADE_OBJECT_MAX_ATTRIBUTES);
      }
      out->count = rows;
    }
  }

  // saccade.ext.state/1: the libsvm model file, and MODEL.classes when the names are not the
  // labels' own text (a stale one is removed otherwise).
  void save(const std::string& path) {
    if (!m_.model)
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "save: the node has no model yet (train it or give param 'model')");
    if (svm_save_model(path.c_str(), m_.model.get()) != 0)
      throw Error(SACCADE_ERROR_IO, "save: cannot write the model file '" + path + "'");
    bool own_text = true;
    for (size_t k = 0; k < m_.labels.size(); ++k)
      own_text = own_text && m_.names[k] == std::to_string(m_.labels[k]);
    const std::string sidecar = classes_file_of(path);
    if (own_text) {
      std::error_code ec;
      fs::remove(sidecar, ec);
      return;
    }
    try {
      write_classes_file(sidecar, m_.labels, m_.names);
    } catch (const std::runtime_error& e) {
      throw Error(SACCADE_ERROR_IO, std::string("save: ") + e.what());
    }
  }
  void load(const std::string& path) { set_model(read_model(path, "")); }

  // saccade.ext.train/1: samples are kept and libsvm trains in train_fit.
  void train_begin(const std::vector<std::string>& classes, uint32_t sample_count) {
    training_.begin(classes, sample_count);
  }
  void train_add(Context& ctx, uint32_t label) { training_.add(ctx, label); }
  void train_fit() {
    if (training_.labels.empty()) throw Error(SACCADE_ERROR_INVALID_ARGUMENT, "fit: no sample was added");
    std::vector<size_t> per_class(training_.classes.size(), 0);
    for (uint32_t l : training_.labels) ++per_class[l];
    for (size_t k = 0; k < per_class.size(); ++k)
      if (per_class[k] == 0)
        throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                    "fit: class '" + training_.classes[k] + "' has no training sample");

    // libsvm labels: the class names themselves when all are integers, else k + 1.
    std::vector<int> class_label(training_.classes.size());
    bool numeric = true;
    for (size_t k = 0; k < training_.classes.size(); ++k)
      numeric = numeric && is_label_text(training_.classes[k], class_label[k]);
    if (!numeric)
      for (size_t k = 0; k < class_label.size(); ++k) class_label[k] = int(k + 1);

    const size_t n = training_.labels.size();
    std::vector<double> y(n);
    std::vector<svm_node*> x(n);
    std::vector<size_t> start(n);
    std::vector<svm_node> space;
    for (size_t i = 0; i < n; ++i) {
      start[i] = space.size();
      const float* row = training_.samples.data() + i * training_.width;
      for (uint32_t j = 0; j < training_.width; ++j)
        if (row[j] != 0.0f) space.push_back({int(j + 1), double(row[j])});
      space.push_back({-1, 0.0});
      y[i] = class_label[training_.labels[i]];
    }
    for (size_t i = 0; i < n; ++i) x[i] = space.data() + start[i];
    svm_problem problem{int(n), y.data(), x.data()};

    static constexpr int kernels[] = {LINEAR, POLY, RBF, SIGMOID};
    svm_parameter param{};
    param.svm_type = C_SVC;
    param.kernel_type = kernels[kernel_];
    param.degree = degree_;
    param.gamma = gamma_ > 0 ? gamma_ : 1.0 / double(training_.width);
    param.coef0 = coef0_;
    param.cache_size = 100;
    param.eps = 1e-3;
    param.C = c_;
    param.nu = 0.5;
    param.p = 0.1;
    param.shrinking = 1;
    param.probability = probability_ ? 1 : 0;
    if (const char* problem_text = svm_check_parameter(&problem, &param))
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT, std::string("fit: libsvm: ") + problem_text);

    progress(0.0, "libsvm training");
    svm_set_print_string_function(&discard_libsvm_output);
    // -b 1 cross-validates with rand(); seeded as in a fresh svm-train process (which never
    // seeds it), so that a fit here gives svm-train's model.
    if (probability_) std::srand(1);
    ModelPtr trained(svm_train(&problem, &param));
    if (!trained) throw Error(SACCADE_ERROR_INTERNAL, "fit: libsvm returned no model");
    // libsvm saves to and loads from named files only. The model goes through one so that
    // process uses exactly what save writes (support vector values keep 8 digits there), and
    // owns its support vectors (svm_train's point into the training problem).
    const fs::path temporary = temporary_file();
    const int saved = svm_save_model(temporary.c_str(), trained.get());
    trained.reset();
    NamedModel m;
    try {
      if (saved != 0) throw std::runtime_error("cannot write '" + temporary.string() + "'");
      check_svm_model_file(temporary.string());
      m.model.reset(svm_load_model(temporary.c_str()));
      if (!m.model) throw std::runtime_error("libsvm cannot read '" + temporary.string() + "'");
    } catch (const std::runtime_error& e) {
      std::error_code ec;
      fs::remove(temporary, ec);
      throw Error(SACCADE_ERROR_IO, std::string("fit: the trained model: ") + e.what());
    }
    std::error_code ec;
    fs::remove(temporary, ec);
    m.labels.resize(size_t(svm_get_nr_class(m.model.get())));
    svm_get_labels(m.model.get(), m.labels.data());
    for (int l : m.labels)
      for (size_t k = 0; k < class_label.size(); ++k)
        if (class_label[k] == l) m.names.push_back(training_.classes[k]);
    m.has_probability = svm_check_probability_model(m.model.get()) != 0;
    info("trained " + std::to_string(m.labels.size()) + " classes on " + std::to_string(n) +
         " samples of " + std::to_string(training_.width) + " features: " +
         std::to_string(svm_get_nr_sv(m.model.get())) + " support vectors");
    progress(1.0, "libsvm training");
    set_model(std::move(m));
    training_.release();
  }

 private:
  static fs::path temporary_file() {
    std::string name = (fs::temp_directory_path() / "saccade-svm-XXXXXX").string();
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw Error(SACCADE_ERROR_IO, "fit: cannot create a temporary file in " +
                                                  fs::temp_directory_path().string());
    ::close(fd);
    return name;
  }

  NamedModel read_model(const std::string& path, const std::string& prefix) const {
    if (!std::ifstream(path))
      throw Error(SACCADE_ERROR_IO, prefix + "cannot read the model file '" + path + "'");
    NamedModel m;
    try {
      check_svm_model_file(path);
    } catch (const std::runtime_error& e) {
      throw Error(SACCADE_ERROR_BAD_INPUT, prefix + e.what());
    }
    m.model.reset(svm_load_model(path.c_str()));
    if (!m.model)
      throw Error(SACCADE_ERROR_BAD_INPUT, prefix + "libsvm cannot read the model file '" + path + "'");
    m.labels.resize(size_t(svm_get_nr_class(m.model.get())));
    svm_get_labels(m.model.get(), m.labels.data());
    m.has_probability = svm_check_probability_model(m.model.get()) != 0;
    if (probability_ && !m.has_probability)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  prefix + "param 'probability' is true but '" + path +
                      "' has no probability information (train it with svm-train -b 1)");
    const std::string sidecar = classes_file_of(path);
    std::error_code ec;
    try {
      if (!classes_param_.empty()) {
        m.names = names_from_list(classes_param_, m.labels);
      } else if (fs::exists(sidecar, ec)) {
        m.names = read_classes_file(sidecar, m.labels);
      } else {
        for (int l : m.labels) m.names.push_back(std::to_string(l));
      }
    } catch (const std::invalid_argument& e) {
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT, prefix + e.what());
    } catch (const std::runtime_error& e) {
      throw Error(SACCADE_ERROR_BAD_INPUT, prefix + e.what());
    }
    return m;
  }

  uint32_t class_of(double label) const {
    for (size_t k = 0; k < m_.labels.size(); ++k)
      if (double(m_.labels[k]) == label) return uint32_t(k);
    throw Error(SACCADE_ERROR_INTERNAL, "libsvm predicted label " + std::to_string(label) +
                                            ", which the model does not have");
  }

  // Pairwise votes of class c, libsvm's rule: a decision value > 0 votes for the first class.
  uint32_t votes_of(uint32_t c) const {
    const size_t k_count = m_.labels.size();
    uint32_t votes = 0;
    size_t p = 0;
    for (size_t i = 0; i < k_count; ++i)
      for (size_t j = i + 1; j < k_count; ++j, ++p)
        votes += (decision_[p] > 0 ? i : j) == c;
    return votes;
  }

  void set_model(NamedModel m) {
    m_ = std::move(m);
    const size_t k_count = m_.labels.size(), pair_count = k_count * (k_count - 1) / 2;
    decision_.assign(pair_count, 0.0);
    probability_values_.assign(k_count, 0.0);
    class_names_.assign(k_count * SACCADE_NAME_SIZE, '\0');
    for (size_t k = 0; k < k_count; ++k)
      std::snprintf(class_names_.data() + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                    m_.names[k].c_str());
    pair_names_.assign(pair_count * SACCADE_NAME_SIZE, '\0');
    size_t p = 0;
    for (size_t i = 0; i < k_count; ++i)
      for (size_t j = i + 1; j < k_count; ++j, ++p)
        std::snprintf(pair_names_.data() + p * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s/%s",
                      m_.names[i].c_str(), m_.names[j].c_str());
  }

  std::string classes_param_;
  bool probability_;
  int kernel_;
  double c_, gamma_;
  int degree_;
  double coef0_;
  NamedModel m_;
  std::vector<svm_node> nodes_;
  std::vector<double> decision_, probability_values_;
  std::vector<char> class_names_, pair_names_;
  std::vector<uint32_t> winners_;
  std::vector<float> scores_;
  // Training session.
  TrainingSet training_;
};

}  // namespace

SACCADE_NODE_CLASS(svm_node_class, Svm)

}  // namespace saccade::classify
