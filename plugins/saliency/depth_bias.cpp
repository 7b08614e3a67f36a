// saccade.saliency.depth_bias — the depth bias of Ratajczak et al. 2016 §III.D.2: the depth
// (reference) image subsampled to size × size, inverted so that near is bright, no reading or
// out of range = 0, then a morphological closing to fill small holes.
//
// Ports: in `depth` (DEPTH16 in mm; DEPTH32F or GRAY32F in metres) → out `bias` (GRAY32F,
//        size × size, in [0, 1]).
// Params:
//   size           int px in [1, 1024], side of the output (default 64, the paper's 64 × 64)
//   max_depth      float m in (0, 100]: bias = 1 − d / max_depth clipped to [0, 1], so depths
//                  at or beyond it give 0 (default 6.0, about the far limit of structured-light
//                  RGB-D sensors such as the paper's Xtion)
//   closing        int px in [1, 15], odd: side of the rectangular structuring element of the
//                  closing, 1 = none (default 3, the paper's 3 × 3)
//   interpolation  enum area|nearest (default area). area: each output cell is the mean of the
//                  readings it covers (OpenCV INTER_AREA weights), pixels without a reading
//                  (0 mm, NaN, ≤ 0, Inf) left out of both the sum and the weight; a cell with no
//                  reading at all is 0 (area_mean.hpp). nearest: one input pixel per cell
//                  (fast; holes stay holes until the closing). An input already at size ×
//                  size is used as is.
// The paper inverts the values and sets those out of the sensor's range to zero; it does not
// say how, so the inversion is linear in metres over [0, max_depth].
//
//   depth_bias:
//     plugin: saccade.saliency.depth_bias
//     inputs: { depth: depth_reference.reference }
//     params: { size: 64, max_depth: 6.0, closing: 3 }
#include "area_mean.hpp"

#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace saccade::saliency {
namespace {

class DepthBias : public Node {
 public:
  static Description describe() {
    return Description("saccade.saliency.depth_bias")
        .name("Depth bias")
        .version("1.0.0")
        .summary("Subsampled, inverted depth (near = bright, no reading = 0), closed")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"depth", "saliency", "attention"})
        .paper("R. Ratajczak, D. Pellerin, Q. Labourey, C. Garbay. A Fast Audiovisual Attention "
               "Model for Human Detection and Localization on a Companion Robot. VISUAL 2016, "
               "Section III.D.2")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("depth", {SACCADE_PIXEL_DEPTH16, SACCADE_PIXEL_DEPTH32F,
                                     SACCADE_PIXEL_GRAY32F})
                   .doc("Depth: DEPTH16 in mm, DEPTH32F or GRAY32F in metres; 0/NaN = none."))
        .output(Port::image("bias", {SACCADE_PIXEL_GRAY32F})
                    .doc("Depth bias, size x size, in [0, 1]: 1 - d/max_depth, 0 = no reading."))
        .param(Param::Int("size", 64)
                   .range(1, 1024)
                   .unit("px")
                   .doc("Side of the square output (paper: 64)."))
        .param(Param::Float("max_depth", 6.0)
                   .range(1e-3, 100.0)
                   .unit("m")
                   .doc("Depth mapped to 0; nearer depths rise linearly to 1 at 0 m."))
        .param(Param::Int("closing", 3)
                   .range(1, 15)
                   .unit("px")
                   .doc("Odd side of the rectangular closing element, 1 = none (paper: 3)."))
        .param(Param::Enum("interpolation", {"area", "nearest"}, "area")
                   .doc("area: mean of the readings in each cell, holes left out; nearest: one "
                        "pixel per cell (fast)."));
  }

  explicit DepthBias(const Params& p)
      : size_(static_cast<int>(p.get_int("size"))),
        max_depth_(static_cast<float>(p.get_float("max_depth"))),
        closing_(static_cast<int>(p.get_int("closing"))),
        area_(p.get_enum_label("interpolation") == "area") {
    if (closing_ % 2 == 0)
      throw std::invalid_argument("param 'closing' = " + std::to_string(closing_) +
                                  " must be odd (1, 3, 5, ... 15)");
    element_ = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(closing_, closing_));
    bias_.create(size_, size_, CV_32FC1);
  }

  void process(Context& ctx) {
    const ImageView in = ctx.image("depth");
    OutputImage out =
        ctx.alloc_image("bias", uint32_t(size_), uint32_t(size_), SACCADE_PIXEL_GRAY32F);
    cv::Mat dst = cv_view(out);
    const float to_m = in.format() == SACCADE_PIXEL_DEPTH16 ? 0.001f : 1.0f;
    if (area_ && !(in.width() == uint32_t(size_) && in.height() == uint32_t(size_)))
      area_bias(cv_view(in), to_m);
    else
      nearest_bias(cv_view(in), to_m);
    if (closing_ > 1)
      cv::morphologyEx(bias_, dst, cv::MORPH_CLOSE, element_);
    else
      bias_.copyTo(dst);
    if (!same_buffer(dst, out))
      throw Error(SACCADE_ERROR_INTERNAL, "depth_bias: OpenCV reallocated the output");
  }

 private:
  float bias_of(float metres) const {
    return std::clamp(1.0f - metres / max_depth_, 0.0f, 1.0f);
  }
  static bool reading(float metres) { return metres > 0 && std::isfinite(metres); }

  void area_bias(const cv::Mat& src, float to_m) {
    const cv::Size size(size_, size_);
    if (src.type() == CV_16UC1)
      downsampler_.run<uint16_t>(
          src, small_, size, 0.0f, [](uint16_t v) { return v != 0; },
          [to_m](uint16_t v) { return float(v) * to_m; });
    else
      downsampler_.run_depth32f(src, small_, size, 0.0f);  // holes as reading() says
    for (int y = 0; y < size_; ++y) {
      const float* m = small_.ptr<float>(y);
      float* b = bias_.ptr<float>(y);
      for (int x = 0; x < size_; ++x) b[x] = m[x] > 0 ? bias_of(m[x]) : 0.0f;
    }
  }

  // Also the path for an input already at size (area and nearest agree there).
  void nearest_bias(const cv::Mat& src, float to_m) {
    const cv::Mat* cells = &src;
    if (src.size() != cv::Size(size_, size_)) {
      cv::resize(src, small_, cv::Size(size_, size_), 0, 0, cv::INTER_NEAREST);
      cells = &small_;
    }
    for (int y = 0; y < size_; ++y) {
      float* b = bias_.ptr<float>(y);
      if (cells->type() == CV_16UC1) {
        const uint16_t* s = cells->ptr<uint16_t>(y);
        for (int x = 0; x < size_; ++x) b[x] = s[x] ? bias_of(float(s[x]) * to_m) : 0.0f;
      } else {
        const float* s = cells->ptr<float>(y);
        for (int x = 0; x < size_; ++x) b[x] = reading(s[x]) ? bias_of(s[x]) : 0.0f;
      }
    }
  }

  int size_;
  float max_depth_;
  int closing_;
  bool area_;
  cv::Mat element_;
  area_mean::Downsampler downsampler_;
  cv::Mat small_, bias_;  // reused between calls
};

}  // namespace

SACCADE_NODE_CLASS(depth_bias_node, DepthBias)

}  // namespace saccade::saliency
