// saccade.laser.reflectance_image — laser reflectance (remission) rendered as a gray image, the
// second mode of Frintrop et al., "A Bimodal Laser-Based Attention System", §3.1 ("the
// reflection data can directly be converted into a gray scale intensity image"). The value is
// scaled so that `white` maps to full intensity, clipped to [0, 1]:
//     p = I · min(r / white, 1)   for a reading r > 0,   p = 0 for no reading,
// I the format's full intensity (255 for GRAY8, 1 for GRAY32F).
//
// Ports: in `reflectance` (GRAY32F, GRAY16 or GRAY8 — saccade.drivers.sick3d outputs GRAY32F
//        in [0, 1], 0 = no reading) → out `image` (GRAY8 or GRAY32F by `format`, same size).
// Params:
//   normalize   enum fixed|percentile (default fixed). fixed: white = full_scale. percentile:
//               white = the `percentile`-th percentile of this scan's readings (numpy's default
//               linear interpolation between order statistics), so a few specular returns do
//               not darken the whole image; a scan with no reading is all 0
//   full_scale  float ≥ 0 in the input's units (default 0 = the format's full scale: 1 for
//               GRAY32F, 255 for GRAY8, 65535 for GRAY16); used by `fixed`
//   percentile  float % in [1, 100] (default 99); used by `percentile`
//   format      enum gray8|gray32f (default gray32f): GRAY8 rounds to the nearest level
// No reading = 0: zero, negative, NaN or Inf.
//
//   reflectance_image:
//     plugin: saccade.laser.reflectance_image
//     inputs: { reflectance: scanner.reflectance }
//     params: { normalize: fixed, format: gray32f }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace saccade::laser {
namespace {

// One row of p = I · min(r · gain, 1) for r > 0, else 0; SIMD as in range_image.cpp.
void scale_row(const float* r, float* out, int n, float gain, float intensity) {
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 zero = cv::v_setzero_f32(), one = cv::v_setall_f32(1.0f),
                        vg = cv::v_setall_f32(gain), vi = cv::v_setall_f32(intensity),
                        inf = cv::v_setall_f32(INFINITY);
  for (; x + 4 <= n; x += 4) {
    const cv::v_float32x4 v = cv::v_load(r + x);
    const cv::v_float32x4 valid = (v > zero) & (v < inf);  // false for NaN
    const cv::v_float32x4 p = vi * cv::v_min(v * vg, one);
    cv::v_store(out + x, cv::v_select(valid, p, zero));
  }
#endif
  for (; x < n; ++x) {
    const float v = r[x];
    out[x] = v > 0.0f && v < INFINITY ? intensity * std::min(v * gain, 1.0f) : 0.0f;
  }
}

class ReflectanceImage : public Node {
 public:
  static Description describe() {
    return Description("saccade.laser.reflectance_image")
        .name("Laser reflectance image")
        .version("1.0.0")
        .summary("Reflectance rendered as gray, scaled to a fixed full scale or a percentile")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"laser", "reflectance", "image", "attention"})
        .paper("S. Frintrop, E. Rome, A. Nuechter, H. Surmann. A Bimodal Laser-Based Attention "
               "System. Computer Vision and Image Understanding 100(1-2), 2005, Section 3.1")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("reflectance",
                           {SACCADE_PIXEL_GRAY32F, SACCADE_PIXEL_GRAY16, SACCADE_PIXEL_GRAY8})
                   .doc("Reflectance; 0, negative, NaN or Inf = no reading."))
        .output(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY32F})
                    .doc("I * min(r/white, 1), 0 = no reading; I = 255 (GRAY8) or 1 (GRAY32F)."))
        .param(Param::Enum("normalize", {"fixed", "percentile"}, "fixed")
                   .doc("White level: fixed = full_scale; percentile = that percentile of the "
                        "scan's readings."))
        .param(Param::Float("full_scale", 0.0)
                   .range(0.0, 1e9)
                   .doc("White level for 'fixed', input units; 0 = the format's full scale (1, "
                        "255 or 65535)."))
        .param(Param::Float("percentile", 99.0)
                   .range(1.0, 100.0)
                   .unit("%")
                   .doc("Percentile of the readings mapped to white, for 'percentile'."))
        .param(Param::Enum("format", {"gray8", "gray32f"}, "gray32f")
                   .doc("gray8: 0-255, rounded; gray32f: 0-1."));
  }

  explicit ReflectanceImage(const Params& p)
      : percentile_mode_(p.get_enum_label("normalize") == "percentile"),
        full_scale_(p.get_float("full_scale")),
        percentile_(p.get_float("percentile")),
        gray8_(p.get_enum_label("format") == "gray8") {}

  void process(Context& ctx) {
    const ImageView in = ctx.image("reflectance");
    OutputImage out = ctx.alloc_image("image", in.width(), in.height(),
                                      gray8_ ? SACCADE_PIXEL_GRAY8 : SACCADE_PIXEL_GRAY32F);
    cv::Mat dst = cv_view(out);
    const cv::Mat src = cv_view(in);
    const cv::Mat* values = &src;
    if (in.format() != SACCADE_PIXEL_GRAY32F) {
      src.convertTo(values_, CV_32F);
      values = &values_;
    }
    double white = full_scale_;
    if (percentile_mode_) {
      white = scan_percentile(*values);
    } else if (white <= 0) {
      white = in.format() == SACCADE_PIXEL_GRAY8 ? 255.0 : in.format() == SACCADE_PIXEL_GRAY16
                                                              ? 65535.0
                                                              : 1.0;
    }
    // A scan without readings has white 0: gain 0 gives all 0.
    const float gain = white > 0 ? static_cast<float>(1.0 / white) : 0.0f;
    const float intensity = gray8_ ? 255.0f : 1.0f;
    cv::Mat& target = gray8_ ? intensity_ : dst;
    if (gray8_) intensity_.create(src.size(), CV_32FC1);
    for (int y = 0; y < src.rows; ++y)
      scale_row(values->ptr<float>(y), target.ptr<float>(y), src.cols, gain, intensity);
    if (gray8_) intensity_.convertTo(dst, CV_8U);  // rounds to nearest, saturates
    if (!same_buffer(dst, out))
      throw Error(SACCADE_ERROR_INTERNAL, "reflectance_image: OpenCV reallocated the output");
  }

 private:
  // numpy.percentile(readings, q) (linear interpolation) of the readings (> 0, finite); 0 if
  // there are none. Two partial selections over a reused buffer: O(n), no sort.
  double scan_percentile(const cv::Mat& values) {
    if (readings_.size() < values.total()) readings_.resize(values.total());
    size_t n = 0;
    for (int y = 0; y < values.rows; ++y) {
      const float* v = values.ptr<float>(y);
      for (int x = 0; x < values.cols; ++x) {
        readings_[n] = v[x];
        n += v[x] > 0.0f && v[x] < INFINITY;  // branch-free compaction
      }
    }
    if (n == 0) return 0.0;
    const auto begin = readings_.begin(), end = begin + long(n);
    const double index = percentile_ / 100.0 * double(n - 1);
    const size_t low = static_cast<size_t>(std::floor(index));
    std::nth_element(begin, begin + long(low), end);
    const double a = readings_[low];
    if (low + 1 >= n) return a;
    const double b = *std::min_element(begin + long(low) + 1, end);
    return a + (index - double(low)) * (b - a);
  }

  bool percentile_mode_;
  double full_scale_;
  double percentile_;
  bool gray8_;
  cv::Mat values_, intensity_;  // reused between calls
  std::vector<float> readings_;
};

}  // namespace

SACCADE_NODE_CLASS(reflectance_image_node, ReflectanceImage)

}  // namespace saccade::laser
