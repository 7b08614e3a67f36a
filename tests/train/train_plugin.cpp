// Test plugin for the state and train extensions and `saccade train` (not installed).
//
// test.train.nearest_centroid — a nearest-centroid classifier over vectors, trainable through
//   the C++ layer's save/load/train_* methods (saccade.ext.state/1, saccade.ext.train/1).
//   input  features (saccade.vector): one sample; every sample of a model has the same length
//   output scores (saccade.vector): minus the Euclidean distance to each class centroid, in
//          class order, element names = class names; the largest score is the prediction
//   param  model (path, default ""): a model file written by save, loaded at create
//   Model file (text): "saccade-test-nearest-centroid 1", then "K D", then per class one line
//   with its name and a second with its D centroid values (%.9g, exact for float32).
// test.train.image_stats — GRAY8 image → vector [mean, population standard deviation] of the
//   pixel values; not trainable (the missing-extension case).
// test.train.frames — a source of GRAY8 images that ends at once; stands for a camera in the
//   configs of the tests.
#include <saccade/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace {

constexpr const char* kMagic = "saccade-test-nearest-centroid";

class NearestCentroid : public saccade::Node {
 public:
  static constexpr const char* model_param = "model";

  static saccade::Description describe() {
    return saccade::Description("test.train.nearest_centroid")
        .name("Nearest centroid (test)")
        .version("1.0.0")
        .summary("Nearest-centroid classifier over vectors, trainable")
        .vendor("Saccade tests")
        .license("Apache-2.0")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(saccade::Port::of("features", SACCADE_TYPE_VECTOR).doc("one sample"))
        .output(saccade::Port::of("scores", SACCADE_TYPE_VECTOR)
                    .doc("minus the distance to each class centroid, in class order"))
        .param(saccade::Param::Path("model").doc("model file written by save; \"\" = untrained"));
  }

  explicit NearestCentroid(const saccade::Params& params) {
    const std::string path = params.get_path("model");
    if (!path.empty()) load(path);
  }

  void process(saccade::Context& ctx) {
    if (classes_.empty())
      throw saccade::Error(SACCADE_ERROR_INVALID_ARGUMENT,
                           "no model: train the node or give param 'model'");
    const saccade_vector_t& v = features(ctx);
    auto out = ctx.alloc_vector("scores", static_cast<uint32_t>(classes_.size()), true);
    for (size_t k = 0; k < classes_.size(); ++k) {
      double sum = 0;
      for (size_t j = 0; j < dim_; ++j) {
        const double d = double(v.data[j]) - centroids_[k][j];
        sum += d * d;
      }
      out->data[k] = static_cast<float>(-std::sqrt(sum));
      std::snprintf(out->names + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                    classes_[k].c_str());
    }
  }

  void save(const std::string& path) {
    if (classes_.empty())
      throw saccade::Error(SACCADE_ERROR_INVALID_ARGUMENT, "save: no model to save yet");
    std::ofstream out(path);
    out << kMagic << " 1\n" << classes_.size() << " " << dim_ << "\n";
    char buf[32];
    for (size_t k = 0; k < classes_.size(); ++k) {
      out << classes_[k] << "\n";
      for (size_t j = 0; j < dim_; ++j) {
        std::snprintf(buf, sizeof buf, "%.9g", double(centroids_[k][j]));
        out << (j ? " " : "") << buf;
      }
      out << "\n";
    }
    if (!out.flush()) throw saccade::Error(SACCADE_ERROR_IO, "save: cannot write '" + path + "'");
  }

  void load(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw saccade::Error(SACCADE_ERROR_IO, "load: cannot read '" + path + "'");
    std::string magic;
    int version = 0;
    size_t count = 0, dim = 0;
    if (!(in >> magic >> version >> count >> dim) || magic != kMagic || version != 1)
      throw saccade::Error(SACCADE_ERROR_BAD_INPUT,
                           "load: '" + path + "' is not a " + kMagic + " 1 model");
    std::vector<std::string> classes(count);
    std::vector<std::vector<float>> centroids(count, std::vector<float>(dim));
    for (size_t k = 0; k < count; ++k) {
      in >> classes[k];
      for (float& c : centroids[k]) in >> c;
    }
    if (!in || count < 2 || dim == 0)
      throw saccade::Error(SACCADE_ERROR_BAD_INPUT, "load: '" + path + "' is truncated");
    classes_ = std::move(classes);
    centroids_ = std::move(centroids);
    dim_ = dim;
  }

  void train_begin(const std::vector<std::string>& classes, uint32_t sample_count) {
    pending_classes_ = classes;
    samples_.clear();
    labels_.clear();
    samples_.reserve(sample_count);
  }

  void train_add(saccade::Context& ctx, uint32_t label) {
    const saccade_vector_t& v = features(ctx, samples_.empty() ? 0 : samples_.front().size());
    samples_.emplace_back(v.data, v.data + v.count);
    labels_.push_back(label);
  }

  void train_fit() {
    const size_t k_count = pending_classes_.size();
    if (samples_.empty()) throw saccade::Error(SACCADE_ERROR_INVALID_ARGUMENT, "fit: no samples");
    const size_t dim = samples_.front().size();
    std::vector<std::vector<double>> sums(k_count, std::vector<double>(dim, 0.0));
    std::vector<size_t> counts(k_count, 0);
    for (size_t i = 0; i < samples_.size(); ++i) {
      for (size_t j = 0; j < dim; ++j) sums[labels_[i]][j] += samples_[i][j];
      ++counts[labels_[i]];
      if (i % 64 == 0) progress(double(i) / double(samples_.size()), "summing samples");
    }
    for (size_t k = 0; k < k_count; ++k)
      if (counts[k] == 0)
        throw saccade::Error(SACCADE_ERROR_INVALID_ARGUMENT,
                             "fit: class '" + pending_classes_[k] + "' has no samples");
    centroids_.assign(k_count, std::vector<float>(dim));
    for (size_t k = 0; k < k_count; ++k)
      for (size_t j = 0; j < dim; ++j)
        centroids_[k][j] = static_cast<float>(sums[k][j] / double(counts[k]));
    classes_ = pending_classes_;
    dim_ = dim;
    samples_.clear();
    labels_.clear();
    progress(1.0, "centroids computed");
  }

 private:
  // The input vector, checked against the model's length (or `expected` while training).
  const saccade_vector_t& features(saccade::Context& ctx, size_t expected = 0) const {
    const saccade_vector_t& v = ctx.input("features").latest().vector();
    const size_t want = expected ? expected : dim_;
    if (v.count == 0 || (want && v.count != want))
      throw saccade::Error(SACCADE_ERROR_BAD_INPUT,
                           "input 'features': " + std::to_string(v.count) + " values, expected " +
                               (want ? std::to_string(want) : std::string("at least 1")));
    return v;
  }

  std::vector<std::string> classes_, pending_classes_;
  std::vector<std::vector<float>> centroids_;
  size_t dim_ = 0;
  std::vector<std::vector<float>> samples_;
  std::vector<uint32_t> labels_;
};

class ImageStats : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("test.train.image_stats")
        .name("Image statistics (test)")
        .version("1.0.0")
        .summary("GRAY8 image to [mean, standard deviation]")
        .vendor("Saccade tests")
        .license("Apache-2.0")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(saccade::Port::image("image", {SACCADE_PIXEL_GRAY8}).doc("input"))
        .output(saccade::Port::of("features", SACCADE_TYPE_VECTOR).doc("[mean, stddev]"));
  }
  void process(saccade::Context& ctx) {
    const saccade::ImageView in = ctx.image("image");
    double sum = 0, sum2 = 0;
    for (uint32_t y = 0; y < in.height(); ++y)
      for (uint32_t x = 0; x < in.width(); ++x) {
        const double v = in.row(y)[x];
        sum += v;
        sum2 += v * v;
      }
    const double n = double(in.width()) * double(in.height());
    const double mean = sum / n;
    auto out = ctx.alloc_vector("features", 2, false);
    out->data[0] = static_cast<float>(mean);
    out->data[1] = static_cast<float>(std::sqrt(std::max(0.0, sum2 / n - mean * mean)));
  }
};

class Frames : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("test.train.frames")
        .name("Frames (test)")
        .version("1.0.0")
        .summary("A GRAY8 source with no frames")
        .vendor("Saccade tests")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .output(saccade::Port::image("image", {SACCADE_PIXEL_GRAY8}).doc("frames"));
  }
  saccade_status_t process(saccade::Context&) { return SACCADE_END_OF_STREAM; }
};

}  // namespace

SACCADE_PLUGIN("saccade-test-train", "1.0.0", NearestCentroid, ImageStats, Frames);
