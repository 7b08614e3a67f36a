// saccade.classify.adaboost — discrete AdaBoost with decision stumps, one-vs-all over K classes
// (adaboost_model.hpp): the boosted classifier of Frintrop et al., BILAS §6, applied to the
// Haar features of focus regions, and of the gist place recognition paper §3.2–3.3 (50 rounds,
// argmax of the strong classifiers, rejection features). Trainable: saccade.ext.train/1 and
// saccade.ext.state/1 (`saccade train`), or interactively through its `teach` input (the gist
// paper §4, teach_session.hpp); the model is a text file (docs/nodes/classify.md).
//
// Ports:
//   in  `features`   vector: one row, or rows × F with `objects` (row r = elements
//                    [r·F, (r+1)·F)). F is the model's feature_count (every feature) or the
//                    number of its used features (the compact rows of saccade.features.haar
//                    given the same model, in ascending feature order)
//   in  `objects`    objects, optional: the rows' objects (its count is the row count)
//   in  `teach`      text, optional: training commands, one a line ("this is the kitchen",
//                    "label <name>", "stop", "retrain"; teach_session.hpp). While a label is
//                    active every frame's rows are collected under it (full rows: every
//                    feature); "retrain" fits a new model on all rows collected so far (classes
//                    = the labels in the order of their first row, at least 2), saves it to
//                    `save_to` if given, and classifies with it from this frame on
//   out `label`      text: the class name of each row, rows separated by '\n'
//   out `scores`     vector rows × K: per row the margin m_u ∈ [−1, 1] of each class's strong
//                    classifier (Σ α(2h − 1) / Σ α), named by class
//   out `confidence` vector rows × (K + 5): per row the rejection features of the gist paper
//                    §3.3: signed distances d1..d4 of the features to the thresholds of the
//                    winner's 4 best stumps (by α; d = p·(θ − x) > 0 when the stump votes for
//                    the winner), their sum, the winner's margin, and the K − 1 differences
//                    m_u − m_winner of the other classes in class order
//   out `labeled`    the input objects (only when given) with label = class, score = margin
// Params:
//   model   path, default "" (untrained: process refuses until trained or loaded): model file
//   rounds  int in [1, 10000], default 50 (the gist paper's): boosting rounds per class when
//           trained
//   save_to path, default "": where "retrain" on `teach` saves the model (folders created)
// Untrained, process refuses, unless `teach` has delivered a packet or `save_to` is set: then
// it outputs nothing until the first retrain.
//
//   classifier:
//     plugin: saccade.classify.adaboost
//     inputs: { features: haar.features, objects: foa.foci }
//     params: { model: models/bilas_objects.txt }
#include "adaboost_model.hpp"
#include "teach_session.hpp"
#include "training_set.hpp"

#include <saccade/plugin.hpp>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::classify {
namespace {

const saccade_object_t& object_at(const saccade_objects_t& o, uint32_t k) {
  return *reinterpret_cast<const saccade_object_t*>(reinterpret_cast<const uint8_t*>(o.items) +
                                                    size_t(k) * o.item_size);
}

class AdaBoost : public Node {
 public:
  static constexpr const char* model_param = "model";

  static Description describe() {
    return Description("saccade.classify.adaboost")
        .name("AdaBoost classifier")
        .version("1.0.0")
        .summary("Discrete AdaBoost with decision stumps, one-vs-all over K classes; trainable")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"classification", "boosting", "trainable"})
        .paper("Y. Freund, R. Schapire 1997; P. Viola, M. Jones, IJCV 2004, Section 3; as used "
               "by S. Frintrop et al., BILAS, Section 6, and by the gist place recognition "
               "paper, Sections 3.2-3.3")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("features", SACCADE_TYPE_VECTOR)
                   .doc("One feature row, or rows x F with 'objects' giving the row count."))
        .input(Port::of("objects", SACCADE_TYPE_OBJECTS)
                   .optional()
                   .doc("The objects the rows describe (one row per object)."))
        .input(Port::of("teach", SACCADE_TYPE_TEXT)
                   .optional()
                   .doc("Training commands: 'this is the <label>', 'label <name>', 'stop', "
                        "'retrain'."))
        .output(Port::of("label", SACCADE_TYPE_TEXT)
                    .doc("Class name of each row, one line per row."))
        .output(Port::of("scores", SACCADE_TYPE_VECTOR)
                    .doc("rows x K margins in [-1, 1], one per class."))
        .output(Port::of("confidence", SACCADE_TYPE_VECTOR)
                    .doc("rows x (K+5): 4 best stumps' distances, their sum, winner's margin, "
                         "differences to the other margins."))
        .output(Port::of("labeled", SACCADE_TYPE_OBJECTS)
                    .doc("The input objects labeled with their class and margin."))
        .param(Param::Path("model", "").doc(
            "AdaBoost model file (saved by saccade train); empty = train the node first."))
        .param(Param::Int("rounds", 50).range(1, 10000).doc(
            "Boosting rounds per class when trained (the gist paper: 50)."))
        .param(Param::Path("save_to", "").doc(
            "Model file written by each 'retrain' on input 'teach'; empty = not saved."));
  }

  explicit AdaBoost(const Params& p)
      : rounds_(int(p.get_int("rounds"))), save_to_(p.get_path("save_to")) {
    const std::string path = p.get_path("model");
    if (!path.empty()) set_model(read_model(path, "param 'model': "));
  }

  saccade_status_t process(Context& ctx) {
    const saccade_vector_t& v = ctx.input("features").latest().vector();
    if (v.count > 0 && !v.data)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'features': vector without data");
    const int retrains = teach_.take(ctx.input("teach"), [this](const std::string& m) { info(m); });
    if (teach_.collecting()) collect(ctx, v);
    if (retrains > 0) retrain();
    if (model_.empty()) {
      if (teach_.seen() || !save_to_.empty()) return SACCADE_NO_OUTPUT;
      throw Error(SACCADE_ERROR_UNSUPPORTED,
                  "no model: give param 'model' a model file, or train the node first (saccade "
                  "train, or 'retrain' on input 'teach')");
    }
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
    const uint32_t full = model_.feature_count(), compact_n = uint32_t(model_.used().size());
    uint32_t width = 0;
    if (rows > 0 && uint64_t(v.count) == uint64_t(rows) * full)
      width = full;
    else if (rows > 0 && uint64_t(v.count) == uint64_t(rows) * compact_n)
      width = compact_n;
    else if (!(rows == 0 && v.count == 0))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'features': " + std::to_string(v.count) + " values for " +
                      std::to_string(rows) + " row(s); the model needs " + std::to_string(full) +
                      " (every feature) or " + std::to_string(compact_n) +
                      " (its used features) per row");
    const bool compact = width != full;
    const size_t k_count = model_.classes().size(), c_size = model_.confidence_size();

    Output<saccade_vector_t> scores = ctx.alloc_vector("scores", uint32_t(rows * k_count), true);
    Output<saccade_vector_t> confidence =
        ctx.alloc_vector("confidence", uint32_t(rows * c_size), true);
    winners_.resize(rows);
    size_t text_bytes = 0;
    for (uint32_t r = 0; r < rows; ++r) {
      const uint32_t c = model_.classify(v.data + size_t(r) * width, compact, scores_.data(),
                                         confidence_.data());
      winners_[r] = c;
      text_bytes += model_.classes()[c].size() + (r > 0);
      for (size_t u = 0; u < k_count; ++u) {
        scores->data[r * k_count + u] = float(scores_[u]);
        std::memcpy(scores->names + (r * k_count + u) * SACCADE_NAME_SIZE,
                    score_names_.data() + u * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE);
      }
      for (size_t k = 0; k < c_size; ++k) {
        confidence->data[r * c_size + k] = float(confidence_[k]);
        std::memcpy(confidence->names + (r * c_size + k) * SACCADE_NAME_SIZE,
                    confidence_names_.data() + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE);
      }
    }
    Output<saccade_text_t> label = ctx.alloc_text("label", uint32_t(text_bytes));
    char* at = label->data;
    for (uint32_t r = 0; r < rows; ++r) {
      if (r > 0) *at++ = '\n';
      const std::string& name = model_.classes()[winners_[r]];
      std::memcpy(at, name.data(), name.size());
      at += name.size();
    }
    *at = '\0';
    label->length = uint32_t(text_bytes);

    if (objects) {
      Output<saccade_objects_t> out = ctx.alloc_objects("labeled", rows);
      for (uint32_t r = 0; r < rows; ++r) {
        saccade_object_t& o = *reinterpret_cast<saccade_object_t*>(
            reinterpret_cast<uint8_t*>(out->items) + size_t(r) * out->item_size);
        o = object_at(*objects, r);
        std::snprintf(o.label, sizeof o.label, "%s", model_.classes()[winners_[r]].c_str());
        o.score = scores->data[r * k_count + winners_[r]];
        o.attribute_count = std::min<uint32_t>(o.attribute_count, SACCADE_OBJECT_MAX_ATTRIBUTES);
      }
      out->count = rows;
    }
    return SACCADE_OK;
  }

  // saccade.ext.state/1
  void save(const std::string& path) {
    if (model_.empty())
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "save: the node has no model yet (train it or give param 'model')");
    try {
      model_.save(path);
    } catch (const std::runtime_error& e) {
      throw Error(SACCADE_ERROR_IO, e.what());
    }
  }
  void load(const std::string& path) { set_model(read_model(path, "")); }

  // saccade.ext.train/1: samples are kept and the model fitted in train_fit.
  void train_begin(const std::vector<std::string>& classes, uint32_t sample_count) {
    training_.begin(classes, sample_count);
  }
  void train_add(Context& ctx, uint32_t label) { training_.add(ctx, label); }
  void train_fit() {
    if (training_.labels.empty()) throw Error(SACCADE_ERROR_INVALID_ARGUMENT, "fit: no sample was added");
    TrainOptions options;
    options.rounds = rounds_;
    options.progress = [this](double f) { progress(f, "boosting"); };
    AdaBoostModel fitted =
        AdaBoostModel::train(training_.classes, training_.width, training_.samples, training_.labels, options);
    info("trained " + std::to_string(fitted.classes().size()) + " classes on " +
         std::to_string(training_.labels.size()) + " samples of " + std::to_string(training_.width) +
         " features; training error " + std::to_string(fitted.error_rate(training_.samples, training_.labels)) +
         ", " + std::to_string(fitted.used().size()) + " features used");
    set_model(std::move(fitted));
    training_.release();
  }

 private:
  // Interactive training: this frame's rows under the active label (one row, or one per object).
  void collect(Context& ctx, const saccade_vector_t& v) {
    Input objects_in = ctx.input("objects");
    const uint32_t rows = objects_in.present() ? objects_in.latest().objects().count : 1;
    if (rows == 0) return;
    if (v.count % rows != 0)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'features': " + std::to_string(v.count) +
                                               " values do not split into " + std::to_string(rows) +
                                               " rows (input 'objects')");
    const uint32_t width = v.count / rows;
    for (uint32_t r = 0; r < rows; ++r) teach_.add(v.data + size_t(r) * width, width);
  }

  // Interactive training: fits on every taught row; the old model stays when that cannot be done.
  void retrain() {
    if (teach_.classes().size() < 2) {
      warn("teach: retrain needs rows of at least 2 labels, has " + teach_.summary() +
           "; the model is unchanged");
      return;
    }
    TrainOptions options;
    options.rounds = rounds_;
    AdaBoostModel fitted = AdaBoostModel::train(teach_.classes(), teach_.width(), teach_.samples(),
                                                teach_.labels(), options);
    info("teach: trained on " + teach_.summary() + "; training error " +
         std::to_string(fitted.error_rate(teach_.samples(), teach_.labels())) + ", " +
         std::to_string(fitted.used().size()) + " features used");
    set_model(std::move(fitted));
    if (save_to_.empty()) return;
    std::error_code ec;
    const std::filesystem::path parent = std::filesystem::path(save_to_).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent, ec);
    if (ec)
      throw Error(SACCADE_ERROR_IO, "param 'save_to': cannot create directory '" + parent.string() +
                                        "': " + ec.message());
    save(save_to_);
    info("teach: saved the model to '" + save_to_ + "'");
  }

  static AdaBoostModel read_model(const std::string& path, const std::string& prefix) {
    if (!std::ifstream(path))
      throw Error(SACCADE_ERROR_IO, prefix + "cannot read the model file '" + path + "'");
    try {
      return AdaBoostModel::load(path);
    } catch (const std::exception& e) {
      throw Error(SACCADE_ERROR_BAD_INPUT, prefix + e.what());
    }
  }

  void set_model(AdaBoostModel m) {
    model_ = std::move(m);
    const size_t k_count = model_.classes().size(), c_size = model_.confidence_size();
    scores_.assign(k_count, 0.0);
    confidence_.assign(c_size, 0.0);
    score_names_.assign(k_count * SACCADE_NAME_SIZE, '\0');
    for (size_t u = 0; u < k_count; ++u)
      std::snprintf(score_names_.data() + u * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                    model_.classes()[u].c_str());
    confidence_names_.assign(c_size * SACCADE_NAME_SIZE, '\0');
    for (size_t k = 0; k < c_size; ++k) {
      char* dst = confidence_names_.data() + k * SACCADE_NAME_SIZE;
      if (k < 4)
        std::snprintf(dst, SACCADE_NAME_SIZE, "d%zu", k + 1);
      else if (k == 4)
        std::snprintf(dst, SACCADE_NAME_SIZE, "d_sum");
      else if (k == 5)
        std::snprintf(dst, SACCADE_NAME_SIZE, "margin");
      else
        std::snprintf(dst, SACCADE_NAME_SIZE, "diff%zu", k - 5);
    }
  }

  int rounds_;
  std::string save_to_;
  AdaBoostModel model_;
  std::vector<double> scores_, confidence_;
  std::vector<char> score_names_, confidence_names_;
  std::vector<uint32_t> winners_;
  // Training session (saccade.ext.train/1) and interactive training (input 'teach').
  TrainingSet training_;
  TeachSession teach_;
};

}  // namespace

SACCADE_NODE_CLASS(adaboost_node, AdaBoost)

}  // namespace saccade::classify
