// saccade.laser.range_image — a laser range image rendered as an intensity image with the
// double proximity bias of Frintrop et al., "A Bimodal Laser-Based Attention System", §3.1,
// Eq. 1: only ranges up to max_range count, and they are coded by their square root, so that
// near range discontinuities get a finer gray scale than far ones:
//     p = I − sqrt(d / max_range) · I   for 0 < d ≤ max_range,   p = 0 otherwise,
// I the format's full intensity (255 for GRAY8, 1 for GRAY32F). Near = bright; d = max_range
// gives 0, continuous with "beyond".
//
// Ports: in `range` (GRAY32F or DEPTH32F in metres, DEPTH16 in millimetres — what
//        saccade.drivers.sick3d outputs on `range`: GRAY32F metres, 0 = no reading)
//        → out `image` (GRAY8 or GRAY32F by `format`, the input's size).
// Params:
//   max_range  float m in [0.01, 1000], the distance coded as 0 and beyond which readings are
//              dropped (default 10, the paper's 1000 cm; raise it outdoors)
//   format     enum gray8|gray32f (default gray32f): GRAY8 rounds I·(…) to the nearest level
//              with I = 255; GRAY32F keeps I = 1 without rounding
// No reading = 0: a range of 0 (the SICK's and DEPTH16's "none"), negative, NaN or Inf.
//
//   depth_image:
//     plugin: saccade.laser.range_image
//     inputs: { range: scanner.range }
//     params: { max_range: 10.0, format: gray32f }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/core/hal/intrin.hpp>

#include <cmath>

namespace saccade::laser {
namespace {

// One row of Eq. 1 for ranges in metres; SIMD through OpenCV's universal intrinsics, since
// the select-and-sqrt loop is left scalar by GCC at -O2.
void proximity_row(const float* range, float* out, int n, float max_range, float intensity) {
  const float inv_max = 1.0f / max_range;
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 zero = cv::v_setzero_f32(), vmax = cv::v_setall_f32(max_range),
                        vinv = cv::v_setall_f32(inv_max), vi = cv::v_setall_f32(intensity);
  for (; x + 4 <= n; x += 4) {
    const cv::v_float32x4 d = cv::v_load(range + x);
    const cv::v_float32x4 valid = (d > zero) & (d <= vmax);  // false for NaN, Inf and beyond
    const cv::v_float32x4 root = cv::v_sqrt(cv::v_select(valid, d * vinv, zero));
    const cv::v_float32x4 p = cv::v_max(vi - vi * root, zero);
    cv::v_store(out + x, cv::v_select(valid, p, zero));
  }
#endif
  for (; x < n; ++x) {
    const float d = range[x];
    const bool valid = d > 0.0f && d <= max_range;
    out[x] = valid ? std::max(intensity - intensity * std::sqrt(d * inv_max), 0.0f) : 0.0f;
  }
}

class RangeImage : public Node {
 public:
  static Description describe() {
    return Description("saccade.laser.range_image")
        .name("Laser range image")
        .version("1.0.0")
        .summary("Range rendered as intensity with the square-root proximity bias (near = bright)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"laser", "depth", "image", "attention"})
        .paper("S. Frintrop, E. Rome, A. Nuechter, H. Surmann. A Bimodal Laser-Based Attention "
               "System. Computer Vision and Image Understanding 100(1-2), 2005, Section 3.1, "
               "Eq. 1")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("range", {SACCADE_PIXEL_GRAY32F, SACCADE_PIXEL_DEPTH32F,
                                     SACCADE_PIXEL_DEPTH16})
                   .doc("Range: GRAY32F or DEPTH32F in metres, DEPTH16 in mm; 0, negative, NaN "
                        "or Inf = no reading."))
        .output(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY32F})
                    .doc("I - sqrt(d/max_range)*I for 0 < d <= max_range, else 0; I = 255 "
                         "(GRAY8) or 1 (GRAY32F)."))
        .param(Param::Float("max_range", 10.0)
                   .range(0.01, 1000.0)
                   .unit("m")
                   .doc("Range coded as 0; farther readings are dropped (paper: 10 m)."))
        .param(Param::Enum("format", {"gray8", "gray32f"}, "gray32f")
                   .doc("gray8: 0-255, rounded; gray32f: 0-1."));
  }

  explicit RangeImage(const Params& p)
      : max_range_(static_cast<float>(p.get_float("max_range"))),
        gray8_(p.get_enum_label("format") == "gray8") {}

  void process(Context& ctx) {
    const ImageView in = ctx.image("range");
    OutputImage out = ctx.alloc_image("image", in.width(), in.height(),
                                      gray8_ ? SACCADE_PIXEL_GRAY8 : SACCADE_PIXEL_GRAY32F);
    cv::Mat dst = cv_view(out);
    const cv::Mat src = cv_view(in);
    const cv::Mat* metres = &src;
    if (in.format() == SACCADE_PIXEL_DEPTH16) {
      src.convertTo(metres_, CV_32F, 0.001);  // 0 mm stays 0 = no reading
      metres = &metres_;
    }
    const float intensity = gray8_ ? 255.0f : 1.0f;
    cv::Mat& target = gray8_ ? intensity_ : dst;
    if (gray8_) intensity_.create(src.size(), CV_32FC1);
    for (int y = 0; y < src.rows; ++y)
      proximity_row(metres->ptr<float>(y), target.ptr<float>(y), src.cols, max_range_, intensity);
    if (gray8_) intensity_.convertTo(dst, CV_8U);  // rounds to nearest, saturates
    if (!same_buffer(dst, out))
      throw Error(SACCADE_ERROR_INTERNAL, "range_image: OpenCV reallocated the output");
  }

 private:
  float max_range_;
  bool gray8_;
  cv::Mat metres_, intensity_;  // reused between calls
};

}  // namespace

SACCADE_NODE_CLASS(range_image_node, RangeImage)

}  // namespace saccade::laser
