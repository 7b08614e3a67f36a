// saccade.image.threshold — keeps the pixels above a threshold, fixed or relative to the
// image's maximum.
//
// Ports: in `image` (GRAY8, GRAY16, GRAY32F) → out `thresholded` (GRAY8 when output = binary,
//        otherwise the input's format).
// Params:
//   mode      enum fixed|relative (default relative)
//             fixed: t = value; relative: t = fraction · (largest finite pixel value)
//   value     float, threshold in the input's units for mode fixed (default 0.5)
//   fraction  float in [0, 1], fraction of the maximum for mode relative (default 0.5)
//   output    enum binary|keep (default binary)
//             binary: 255 where x > t, else 0 (GRAY8); keep: x where x > t, else 0 (input format)
// The comparison is strict, like OpenCV's THRESH_BINARY / THRESH_TOZERO; NaN pixels give 0.
// An all-zero image in relative mode gives all zeros.
//
//   hot:
//     plugin: saccade.image.threshold
//     inputs: { image: fused.map }
//     params: { mode: relative, fraction: 0.6, output: binary }
#include <saccade/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace saccade::image {
namespace {

class Threshold : public Node {
 public:
  static Description describe() {
    return Description("saccade.image.threshold")
        .name("Threshold")
        .version("1.0.0")
        .summary("Pixels above a fixed or max-relative threshold, as a 0/255 mask or values")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "segmentation"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                     SACCADE_PIXEL_GRAY32F})
                   .doc("Gray image or map."))
        .output(Port::image("thresholded", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                      SACCADE_PIXEL_GRAY32F})
                    .doc("GRAY8 mask (0/255) for output = binary, else the kept values in the "
                         "input's format."))
        .param(Param::Enum("mode", {"fixed", "relative"}, "relative")
                   .doc("fixed compares with `value`; relative with `fraction` times the "
                        "image's largest value."))
        .param(Param::Float("value", 0.5)
                   .doc("Threshold for mode fixed, in the input's units (GRAY8: 0-255)."))
        .param(Param::Float("fraction", 0.5)
                   .range(0.0, 1.0)
                   .step(0.05)
                   .doc("Threshold for mode relative, as a fraction of the largest value."))
        .param(Param::Enum("output", {"binary", "keep"}, "binary")
                   .doc("binary: 255 above the threshold, 0 elsewhere (GRAY8); keep: the input "
                        "value above the threshold, 0 elsewhere."));
  }

  explicit Threshold(const Params& p)
      : relative_(p.get_enum_label("mode") == "relative"),
        value_(p.get_float("value")),
        fraction_(p.get_float("fraction")),
        binary_(p.get_enum_label("output") == "binary") {}

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    OutputImage out = ctx.alloc_image("thresholded", in.width(), in.height(),
                                      binary_ ? SACCADE_PIXEL_GRAY8 : in.format());
    if (in.has_intrinsics()) out.set_intrinsics(in.intrinsics());
    switch (in.format()) {
      case SACCADE_PIXEL_GRAY8: run<uint8_t>(in, out); break;
      case SACCADE_PIXEL_GRAY16: run<uint16_t>(in, out); break;
      default: run<float>(in, out); break;
    }
  }

 private:
  template <class T>
  void run(const ImageView& in, const OutputImage& out) const {
    double t = value_;
    if (relative_) {
      double hi = -std::numeric_limits<double>::infinity();
      for (uint32_t y = 0; y < in.height(); ++y) {
        const T* s = in.row<T>(y);
        for (uint32_t x = 0; x < in.width(); ++x)
          if (std::isfinite(double(s[x]))) hi = std::max(hi, double(s[x]));
      }
      t = fraction_ * hi;  // no finite pixel: -inf * fraction; NaN compares false below
      if (!std::isfinite(t)) t = std::numeric_limits<double>::infinity();
    }
    for (uint32_t y = 0; y < in.height(); ++y) {
      const T* s = in.row<T>(y);
      if (binary_) {
        uint8_t* d = out.row<uint8_t>(y);
        for (uint32_t x = 0; x < in.width(); ++x) d[x] = double(s[x]) > t ? 255 : 0;
      } else {
        T* d = out.row<T>(y);
        for (uint32_t x = 0; x < in.width(); ++x) d[x] = double(s[x]) > t ? s[x] : T(0);
      }
    }
  }

  bool relative_;
  double value_, fraction_;
  bool binary_;
};

}  // namespace

SACCADE_NODE_CLASS(threshold_node, Threshold)

}  // namespace saccade::image
