// saccade.features.haar — Viola–Jones Haar-like features (two-, three- and four-rectangle
// types, haar_features.hpp) of image regions, for a boosted classifier applied to focus regions
// (Frintrop et al., BILAS, §6; Viola & Jones 2004 §2).
//
// Each region (an object's box grown by `margin` on every side, clipped to the image; the
// whole image without `regions`) is resized to window × window (cv::INTER_AREA; the aspect ratio is not kept), converted to gray
// (BT.601) and its features computed from its integral image (cv::integral) with variance
// normalization: value = (mean of the white cells − mean of the black cells) / σ of the window.
// A flat window (σ ≤ 1e-6 input gray units) or one with a non-finite pixel gives zeros, as
// does a box lying outside the image.
//
// Ports:
//   in  `image`    image (GRAY8, GRAY16, GRAY32F, RGB8, BGR8)
//   in  `regions`  objects, optional: one feature row per object, in object order; every
//                  object needs a finite box (px of `image`)
//   out `features` vector of rows × F values: row r (object r) is elements [r·F, (r+1)·F);
//                  F = every feature of the set, or the model's used features; element names
//                  with `names`
// Params:
//   window         int px in [8, 64], side of the base window (default 24, Viola–Jones's)
//   position_step  int px in [1, 64]: step of the features' corners (default 2)
//   size_step      int px in [1, 64]: cell sizes are its multiples (default 2); steps 1, 1 give
//                  the full set (162,336 features at 24 px), the defaults 2, 2 a subset of
//                  10,344 (about 1/16: faster to train)
//   margin         float in [0, 2] (default 0): fraction of the box's width (height) added on
//                  its left and right (top and bottom) before clipping: context around a
//                  region, e.g. a focus region that lies inside its object
//   model          path, default "" (all features): a saccade.classify.adaboost model file; only
//                  its `used` features are computed, in the ascending order of the `used` line,
//                  and its `feature_count` must equal this set's size
//   names          bool (default false): name each element "edge_h x3 y0 4x2" (type, corner,
//                  cell size), or "#<index>" when a name would not fit
//
//   haar:
//     plugin: saccade.features.haar
//     inputs: { image: reflectance.image, regions: foa.foci }
//     params: { window: 24, margin: 0.5, model: models/bilas_objects.txt }
#include "adaboost_used.hpp"
#include "haar_features.hpp"

#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::features {
namespace {

class Haar : public Node {
 public:
  static Description describe() {
    return Description("saccade.features.haar")
        .name("Haar-like features")
        .version("1.0.0")
        .summary("Viola-Jones Haar-like features of image regions through integral images")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "features", "classification"})
        .paper("P. Viola, M. Jones. Robust Real-Time Face Detection. IJCV 2004, Section 2; "
               "used as in S. Frintrop et al., BILAS, Section 6")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                     SACCADE_PIXEL_GRAY32F, SACCADE_PIXEL_RGB8,
                                     SACCADE_PIXEL_BGR8})
                   .doc("Image the regions lie in; color is converted to gray."))
        .input(Port::of("regions", SACCADE_TYPE_OBJECTS)
                   .optional()
                   .doc("Objects whose boxes are the regions; absent = the whole image."))
        .output(Port::of("features", SACCADE_TYPE_VECTOR)
                    .doc("rows x F: F values per region, region after region."))
        .param(Param::Int("window", 24).range(8, 64).unit("px").doc(
            "Side of the square base window every region is resized to (Viola-Jones: 24)."))
        .param(Param::Int("position_step", 2).range(1, 64).unit("px").doc(
            "Step of the features' corners in the window; 1 = every position."))
        .param(Param::Int("size_step", 2).range(1, 64).unit("px").doc(
            "Cell sizes are multiples of this; 1 = every size."))
        .param(Param::Float("margin", 0.0).range(0.0, 2.0).doc(
            "Fraction of a box's width (height) added on its left and right (top and bottom)."))
        .param(Param::Path("model", "").doc(
            "AdaBoost model file: compute only its used features, in ascending index order."))
        .param(Param::Bool("names", false).doc("Name every element of the output vector."));
  }

  explicit Haar(const Params& p)
      : set_(geometry(p)),
        evaluator_(set_),
        names_(p.get_bool("names")),
        margin_(p.get_float("margin")) {
    const std::string model = p.get_path("model");
    if (model.empty()) {
      selected_.resize(set_.size());
      for (size_t i = 0; i < set_.size(); ++i) selected_[i] = uint32_t(i);
    } else {
      selected_ = read_adaboost_used(model, set_.size(),
                                     "this Haar set (window, position_step, size_step)");
    }
    if (names_) {
      for (uint32_t i : selected_) {
        std::string n = set_.name(i);
        if (n.size() >= SACCADE_NAME_SIZE) n = "#" + std::to_string(i);
        name_table_.push_back(n);
      }
    }
    const int w = set_.geometry().window;
    small_.create(w, w, CV_8UC3);
    gray_.create(w, w, CV_8UC1);
  }

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    const cv::Mat image = cv_view(in);
    const uint32_t f = uint32_t(selected_.size());
    Input regions = ctx.input("regions");
    if (!regions.present()) {
      Output<saccade_vector_t> out = ctx.alloc_vector("features", f, names_);
      row(image, in.format(), cv::Rect(0, 0, image.cols, image.rows), out->data);
      if (names_) write_names(out->names, 1);
      return;
    }
    const saccade_objects_t& objects = regions.latest().objects();
    if (objects.count > objects.capacity || (objects.count > 0 && !objects.items) ||
        objects.item_size < sizeof(saccade_object_t))
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'regions': malformed objects packet (count " +
                                               std::to_string(objects.count) + ", capacity " +
                                               std::to_string(objects.capacity) + ")");
    const uint64_t total = uint64_t(objects.count) * f;
    if (total > UINT32_MAX)
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'regions': " + std::to_string(objects.count) +
                                               " regions x " + std::to_string(f) +
                                               " features do not fit in one vector");
    // Check every box before allocating the output.
    for (uint32_t k = 0; k < objects.count; ++k) box_of(objects, k, image.size(), margin_);
    Output<saccade_vector_t> out = ctx.alloc_vector("features", uint32_t(total), names_);
    for (uint32_t k = 0; k < objects.count; ++k)
      row(image, in.format(), box_of(objects, k, image.size(), margin_),
          out->data + size_t(k) * f);
    if (names_) write_names(out->names, objects.count);
  }

 private:
  static HaarGeometry geometry(const Params& p) {
    HaarGeometry g;
    g.window = int(p.get_int("window"));
    g.position_step = int(p.get_int("position_step"));
    g.size_step = int(p.get_int("size_step"));
    if (g.position_step > g.window || g.size_step > g.window)
      throw std::invalid_argument(
          "params 'position_step' = " + std::to_string(g.position_step) + " and 'size_step' = " +
          std::to_string(g.size_step) + " must not exceed 'window' = " + std::to_string(g.window));
    if (g.size_step * 2 > g.window)
      throw std::invalid_argument("param 'size_step' = " + std::to_string(g.size_step) +
                                  " leaves no feature in a window of " +
                                  std::to_string(g.window) + " px (at most window / 2)");
    return g;
  }

  // The pixel rectangle of object k's box grown by `margin` (a fraction of its width and
  // height on each side), clipped to the image (may be empty).
  static cv::Rect box_of(const saccade_objects_t& objects, uint32_t k, cv::Size size,
                         double margin) {
    const auto* o = reinterpret_cast<const saccade_object_t*>(
        reinterpret_cast<const uint8_t*>(objects.items) + size_t(k) * objects.item_size);
    if (!(o->flags & SACCADE_OBJECT_HAS_BOX))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'regions': object " + std::to_string(k) + " has no box");
    const float* b = o->box;
    for (int i = 0; i < 4; ++i)
      if (!std::isfinite(b[i]) || (i >= 2 && b[i] < 0))
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'regions': object " + std::to_string(k) + " has an invalid box (" +
                        std::to_string(b[0]) + ", " + std::to_string(b[1]) + ", " +
                        std::to_string(b[2]) + " x " + std::to_string(b[3]) + ")");
    const double dx = margin * b[2], dy = margin * b[3];
    const double x0 = std::max(0.0, std::floor(double(b[0]) - dx));
    const double y0 = std::max(0.0, std::floor(double(b[1]) - dy));
    const double x1 = std::min(double(size.width), std::ceil(double(b[0]) + b[2] + dx));
    const double y1 = std::min(double(size.height), std::ceil(double(b[1]) + b[3] + dy));
    if (!(x1 > x0) || !(y1 > y0)) return {};
    return cv::Rect(int(x0), int(y0), int(x1 - x0), int(y1 - y0));
  }

  // Features of one region into `dst` (selected_.size() values).
  void row(const cv::Mat& image, int32_t format, const cv::Rect& r, float* dst) {
    if (r.empty()) {
      std::fill(dst, dst + selected_.size(), 0.0f);
      return;
    }
    const cv::Mat roi = image(r);
    const cv::Size target(set_.geometry().window, set_.geometry().window);
    const bool color = format == SACCADE_PIXEL_RGB8 || format == SACCADE_PIXEL_BGR8;
    // Resizing then converting to gray: both linear, and the window is far smaller.
    cv::resize(roi, color ? small_ : window_, target, 0, 0, cv::INTER_AREA);
    if (color) {
      cv::cvtColor(small_, gray_, format == SACCADE_PIXEL_RGB8 ? cv::COLOR_RGB2GRAY
                                                               : cv::COLOR_BGR2GRAY);
      evaluator_.set_window(gray_);
    } else {
      evaluator_.set_window(window_);
    }
    for (size_t k = 0; k < selected_.size(); ++k) dst[k] = evaluator_.value(selected_[k]);
  }

  void write_names(char* names, uint32_t rows) const {
    for (uint32_t r = 0; r < rows; ++r)
      for (size_t k = 0; k < name_table_.size(); ++k) {
        char* dst = names + (size_t(r) * name_table_.size() + k) * SACCADE_NAME_SIZE;
        std::snprintf(dst, SACCADE_NAME_SIZE, "%s", name_table_[k].c_str());
      }
  }

  HaarFeatureSet set_;
  HaarEvaluator evaluator_;
  bool names_;
  double margin_;
  std::vector<uint32_t> selected_;
  std::vector<std::string> name_table_;
  cv::Mat small_, gray_, window_;  // reused between calls
};

}  // namespace

SACCADE_NODE_CLASS(haar_node, Haar)

}  // namespace saccade::features
