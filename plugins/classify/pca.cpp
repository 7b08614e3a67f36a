// saccade.classify.pca — projection onto the first K principal components of a trained PCA
// model: y = W (x - mean), W the K x D matrix of unit components. The dimensionality reduction
// of Aguirre et al., §3.1 (48x40 gray heads, D = 1920, onto the first 50 components before the
// SVM); generic over any vector, or a gray image flattened row by row. Trainable (unsupervised:
// labels are ignored) through saccade.ext.train/1 and saccade.ext.state/1 (`saccade train`);
// the model is an OpenCV FileStorage YAML file (docs/nodes/classify.md).
//
// Fit: the mean and the eigenvectors of the sample covariance (Eigen's self-adjoint solver on
// the D x D covariance, or on the n x n Gram matrix when there are fewer samples than
// dimensions), largest variance first, each signed so that its largest-magnitude element is
// positive: scikit-learn's PCA up to the sign of each component.
//
// Ports:
//   in  `features`    vector, optional: one row of D values, or rows x D with `objects`
//   in  `image`       image GRAY8 | GRAY16 | GRAY32F, optional: instead of `features`, the pixel
//                     values (not rescaled) row by row; with `objects`, the rows' crops stacked
//                     vertically (height = rows x crop height)
//   in  `objects`     objects, optional: the rows' objects (its count is the row count)
//   out `projection`  vector rows x K: the coordinates on the components, named pc1 ... pcK
// Params:
//   model       path, default "" (untrained: process refuses until trained or loaded)
//   components  int in [0, 100000], default 50 (the paper's): K, the components kept when
//               trained and used when projecting; 0 = all of the model's (when trained:
//               min(n - 1, D) for n samples of D values)
//
//   pca:
//     plugin: saccade.classify.pca
//     inputs: { image: heads.crops, objects: tracker.people }
//     params: { model: models/head_pca.yml, components: 50 }
#include <saccade/plugin.hpp>

#include <Eigen/Dense>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace saccade::classify {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowVector = Eigen::RowVectorXd;

constexpr const char* kFormat = "saccade_pca";
constexpr int kVersion = 1;

struct PcaModel {
  RowVector mean;     // 1 x D
  Matrix components;  // K x D, unit rows, largest variance first
  RowVector variances;  // K: the sample variance (n - 1) along each component
  int samples = 0;
  bool empty() const { return components.rows() == 0; }
};

class Pca : public Node {
 public:
  static constexpr const char* model_param = "model";

  static Description describe() {
    return Description("saccade.classify.pca")
        .name("PCA projection")
        .version("1.0.0")
        .summary("Projection onto the first K principal components of a trained PCA model; "
                 "trainable")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"dimensionality reduction", "pca", "features", "trainable"})
        .paper("E. Aguirre et al., fuzzy interest detection with SVM head pose, Section 3.1 "
               "(PCA of 48x40 head images, first 50 components)")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("features", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("One row of D values, or rows x D with 'objects' (or give 'image')."))
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                     SACCADE_PIXEL_GRAY32F})
                   .optional()
                   .doc("Instead of 'features': a gray image flattened row by row (crops "
                        "stacked vertically with 'objects')."))
        .input(Port::of("objects", SACCADE_TYPE_OBJECTS)
                   .optional()
                   .doc("The objects the rows describe (one row per object)."))
        .output(Port::of("projection", SACCADE_TYPE_VECTOR)
                    .doc("rows x K coordinates on the components, named pc1..pcK."))
        .param(Param::Path("model", "").doc(
            "PCA model file (FileStorage YAML saved by saccade train); empty = train the node "
            "first."))
        .param(Param::Int("components", 50).range(0, 100000).doc(
            "Components kept when trained and used when projecting (the paper: 50); 0 = all "
            "of the model's."));
  }

  explicit Pca(const Params& p) : components_(int(p.get_int("components"))) {
    const std::string path = p.get_path("model");
    if (!path.empty()) set_model(read_model(path, "param 'model': "));
  }

  void process(Context& ctx) {
    if (model_.empty())
      throw Error(SACCADE_ERROR_UNSUPPORTED,
                  "no model: give param 'model' a PCA model file, or train the node first");
    const float* data = nullptr;
    const uint64_t count = sample_values(ctx, data, "");
    Input objects = ctx.input("objects");
    uint64_t rows = 1;
    if (objects.present()) {
      const saccade_objects_t& o = objects.latest().objects();
      if (o.count > o.capacity) throw Error(SACCADE_ERROR_BAD_INPUT, "input 'objects': malformed objects packet");
      rows = o.count;
    }
    const uint64_t d = uint64_t(model_.mean.size());
    if (count != rows * d)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  std::string("input '") + source_ + "': " + std::to_string(count) +
                      " values for " + std::to_string(rows) + " row(s); the model projects " +
                      std::to_string(d) + " per row" + shape_hint(d));
    const Eigen::Index k = Eigen::Index(used_);
    Output<saccade_vector_t> out = ctx.alloc_vector("projection", uint32_t(rows * uint64_t(k)), true);
    for (uint64_t r = 0; r < rows; ++r) {
      centered_ = Eigen::Map<const Eigen::RowVectorXf>(data + r * d, Eigen::Index(d)).cast<double>() -
                  model_.mean;
      projected_.noalias() = centered_ * model_.components.topRows(k).transpose();
      for (Eigen::Index j = 0; j < k; ++j) {
        out->data[r * uint64_t(k) + uint64_t(j)] = float(projected_[j]);
        std::memcpy(out->names + (r * uint64_t(k) + uint64_t(j)) * SACCADE_NAME_SIZE,
                    names_.data() + size_t(j) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE);
      }
    }
  }

  // saccade.ext.state/1
  void save(const std::string& path) {
    if (model_.empty())
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "save: the node has no model yet (train it or give param 'model')");
    try {
      cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
      if (!fs.isOpened()) throw Error(SACCADE_ERROR_IO, "save: cannot write '" + path + "'");
      cv::Mat mean, components, variances;
      cv::eigen2cv(Eigen::MatrixXd(model_.mean), mean);
      cv::eigen2cv(Eigen::MatrixXd(model_.components), components);
      cv::eigen2cv(Eigen::MatrixXd(model_.variances), variances);
      fs << "format" << kFormat << "version" << kVersion;
      fs << "dimension" << int(model_.mean.size()) << "components" << int(model_.components.rows());
      fs << "samples" << model_.samples;
      fs << "mean" << mean << "eigenvectors" << components << "variances" << variances;
      fs.release();
    } catch (const cv::Exception& e) {
      throw Error(SACCADE_ERROR_IO, "save: cannot write '" + path + "': " + e.what());
    }
    if (!std::ifstream(path)) throw Error(SACCADE_ERROR_IO, "save: cannot write '" + path + "'");
  }
  void load(const std::string& path) { set_model(read_model(path, "")); }

  // saccade.ext.train/1: unsupervised, the labels are not used.
  void train_begin(const std::vector<std::string>&, uint32_t sample_count) {
    samples_.clear();
    sample_width_ = 0;
    if (sample_count > 0 && sample_count < (1u << 16)) samples_.reserve(sample_count);
  }
  void train_add(Context& ctx, uint32_t /*label*/) {
    const float* data = nullptr;
    const uint64_t count = sample_values(ctx, data, "train add: ");
    Input objects = ctx.input("objects");
    if (objects.present() && objects.latest().objects().count != 1)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'objects': a training sample is one row, got " +
                      std::to_string(objects.latest().objects().count) + " objects");
    if (count == 0 || count > (1u << 24))
      throw Error(SACCADE_ERROR_BAD_INPUT, std::string("input '") + source_ + "': " +
                                               std::to_string(count) +
                                               " values; a sample has 1 to 2^24");
    if (sample_width_ == 0) sample_width_ = uint32_t(count);
    if (count != sample_width_)
      throw Error(SACCADE_ERROR_BAD_INPUT, std::string("input '") + source_ + "': " +
                                               std::to_string(count) +
                                               " values, the first sample had " +
                                               std::to_string(sample_width_));
    for (uint64_t j = 0; j < count; ++j)
      if (!std::isfinite(data[j]))
        throw Error(SACCADE_ERROR_BAD_INPUT, std::string("input '") + source_ + "': element " +
                                                 std::to_string(j) + " is not finite");
    samples_.emplace_back(data, data + count);
  }
  void train_fit() {
    const Eigen::Index n = Eigen::Index(samples_.size()), d = Eigen::Index(sample_width_);
    if (n < 2)
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "fit: " + std::to_string(n) + " sample(s); PCA needs at least 2");
    const Eigen::Index most = std::min(n - 1, d);  // centered samples span at most n - 1 dims
    const Eigen::Index k = components_ == 0 ? most : Eigen::Index(components_);
    if (k > most)
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  "fit: param 'components' " + std::to_string(components_) + " is more than the " +
                      std::to_string(most) + " components " + std::to_string(n) +
                      " samples of " + std::to_string(d) + " values have (min(n - 1, D)); give "
                      "at most " + std::to_string(most) + " or 0");
    progress(0.0, "PCA");
    Matrix x(n, d);
    for (Eigen::Index i = 0; i < n; ++i)
      x.row(i) = Eigen::Map<const Eigen::RowVectorXf>(samples_[size_t(i)].data(), d).cast<double>();
    PcaModel m;
    m.samples = int(n);
    m.mean = x.colwise().mean();
    x.rowwise() -= m.mean;
    m.components.resize(k, d);
    m.variances.resize(k);
    if (d <= n) {
      Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(d, d);
      covariance.selfadjointView<Eigen::Lower>().rankUpdate(x.transpose(), 1.0 / double(n - 1));
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(covariance);
      if (solver.info() != Eigen::Success)
        throw Error(SACCADE_ERROR_INTERNAL, "fit: the eigen decomposition did not converge");
      for (Eigen::Index j = 0; j < k; ++j) {  // eigenvalues ascend
        m.components.row(j) = solver.eigenvectors().col(d - 1 - j).transpose();
        m.variances[j] = std::max(0.0, solver.eigenvalues()[d - 1 - j]);
      }
    } else {
      // Fewer samples than dimensions: eigenvectors u of the Gram matrix X X' / (n - 1) give
      // the components X' u / |X' u| with the same eigenvalues.
      Eigen::MatrixXd gram = Eigen::MatrixXd::Zero(n, n);
      gram.selfadjointView<Eigen::Lower>().rankUpdate(x, 1.0 / double(n - 1));
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(gram);
      if (solver.info() != Eigen::Success)
        throw Error(SACCADE_ERROR_INTERNAL, "fit: the eigen decomposition did not converge");
      for (Eigen::Index j = 0; j < k; ++j) {
        RowVector v = (x.transpose() * solver.eigenvectors().col(n - 1 - j)).transpose();
        const double norm = v.norm();
        if (!(norm > 0))
          throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                      "fit: the samples span fewer than " + std::to_string(k) +
                          " dimensions (param 'components')");
        m.components.row(j) = v / norm;
        m.variances[j] = std::max(0.0, solver.eigenvalues()[n - 1 - j]);
      }
    }
    for (Eigen::Index j = 0; j < k; ++j) {
      Eigen::Index at = 0;
      m.components.row(j).cwiseAbs().maxCoeff(&at);
      if (m.components(j, at) < 0) m.components.row(j) *= -1.0;
    }
    info("PCA of " + std::to_string(n) + " samples of " + std::to_string(d) + " values: " +
         std::to_string(k) + " components, " +
         std::to_string(100.0 * m.variances.sum() / std::max(1e-300, x.squaredNorm() / double(n - 1))) +
         " % of the variance");
    progress(1.0, "PCA");
    set_model(std::move(m));
    samples_ = {};
  }

 private:
  // The values of this call's sample: the vector, or the image's pixels (converted into a
  // buffer of this node). Exactly one of 'features' and 'image'.
  uint64_t sample_values(Context& ctx, const float*& data, const std::string& prefix) {
    Input features = ctx.input("features");
    Input image = ctx.input("image");
    if (features.present() == image.present())
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  prefix + (features.present() ? "both inputs 'features' and 'image' have a packet; "
                                                 "give one"
                                               : "no packet on 'features' or 'image'"));
    if (features.present()) {
      const saccade_vector_t& v = features.latest().vector();
      if (v.count > 0 && !v.data)
        throw Error(SACCADE_ERROR_BAD_INPUT, "input 'features': vector without data");
      source_ = "features";
      image_w_ = image_h_ = 0;
      data = v.data;
      return v.count;
    }
    const ImageView im = image.latest().image();
    source_ = "image";
    image_w_ = im.width();
    image_h_ = im.height();
    pixels_.resize(size_t(im.width()) * im.height());
    float* out = pixels_.data();
    for (uint32_t y = 0; y < im.height(); ++y)
      for (uint32_t x = 0; x < im.width(); ++x) {
        switch (im.format()) {
          case SACCADE_PIXEL_GRAY8: *out++ = float(im.row<uint8_t>(y)[x]); break;
          case SACCADE_PIXEL_GRAY16: *out++ = float(im.row<uint16_t>(y)[x]); break;
          default: *out++ = im.row<float>(y)[x]; break;
        }
      }
    data = pixels_.data();
    return pixels_.size();
  }

  std::string shape_hint(uint64_t d) const {
    if (image_w_ == 0) return "";
    return " (the image is " + std::to_string(image_w_) + "x" + std::to_string(image_h_) +
           "; the model's rows are " + std::to_string(d) + " pixels, e.g. 48x40 = 1920)";
  }

  PcaModel read_model(const std::string& path, const std::string& prefix) const {
    if (!std::ifstream(path))
      throw Error(SACCADE_ERROR_IO, prefix + "cannot read the model file '" + path + "'");
    const std::string what = prefix + "'" + path + "': ";
    PcaModel m;
    try {
      cv::FileStorage fs(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
      if (!fs.isOpened()) throw Error(SACCADE_ERROR_BAD_INPUT, what + "not a YAML file");
      if (!fs["format"].isString() || std::string(fs["format"]) != kFormat)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    what + "not a PCA model (expected 'format: saccade_pca')");
      if (int(fs["version"]) != kVersion)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    what + "version " + std::to_string(int(fs["version"])) + "; this node reads "
                    "version " + std::to_string(kVersion));
      const int d = int(fs["dimension"]), k = int(fs["components"]);
      cv::Mat mean, components, variances;
      fs["mean"] >> mean;
      fs["eigenvectors"] >> components;
      fs["variances"] >> variances;
      if (d < 1 || k < 1 || k > d)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    what + "dimension " + std::to_string(d) + " and components " +
                        std::to_string(k) + ": expected 1 <= components <= dimension");
      auto expect = [&](const cv::Mat& mat, int rows, int cols, const char* name) {
        if (mat.rows != rows || mat.cols != cols || mat.type() != CV_64FC1)
          throw Error(SACCADE_ERROR_BAD_INPUT,
                      what + "'" + name + "' must be a " + std::to_string(rows) + "x" +
                          std::to_string(cols) + " matrix of doubles (dt: d)");
        if (!cv::checkRange(mat))
          throw Error(SACCADE_ERROR_BAD_INPUT, what + "'" + name + "' holds a non-finite value");
      };
      expect(mean, 1, d, "mean");
      expect(components, k, d, "eigenvectors");
      expect(variances, 1, k, "variances");
      Eigen::MatrixXd e;
      cv::cv2eigen(mean, e);
      m.mean = e.row(0);
      cv::cv2eigen(components, e);
      m.components = e;
      cv::cv2eigen(variances, e);
      m.variances = e.row(0);
      m.samples = int(fs["samples"]);
    } catch (const cv::Exception& e) {
      throw Error(SACCADE_ERROR_BAD_INPUT, what + "not a readable FileStorage YAML file (" +
                                               e.err + ")");
    }
    if (components_ > m.components.rows())
      throw Error(SACCADE_ERROR_INVALID_ARGUMENT,
                  prefix + "param 'components' " + std::to_string(components_) + ": the model '" +
                      path + "' has " + std::to_string(m.components.rows()) +
                      " components; give at most that, or 0 for all");
    return m;
  }

  void set_model(PcaModel m) {
    model_ = std::move(m);
    used_ = components_ == 0 ? int(model_.components.rows()) : components_;
    names_.assign(size_t(used_) * SACCADE_NAME_SIZE, '\0');
    for (int j = 0; j < used_; ++j)
      std::snprintf(names_.data() + size_t(j) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "pc%d", j + 1);
    centered_.resize(model_.mean.size());
    projected_.resize(used_);
  }

  int components_;
  int used_ = 0;
  PcaModel model_;
  std::vector<char> names_;
  RowVector centered_, projected_;
  std::vector<float> pixels_;
  const char* source_ = "features";
  uint32_t image_w_ = 0, image_h_ = 0;
  // Training session.
  std::vector<std::vector<float>> samples_;
  uint32_t sample_width_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(pca_node, Pca)

}  // namespace saccade::classify
