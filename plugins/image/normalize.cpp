// saccade.image.normalize — rescales a gray image or map to [0, max] as GRAY32F.
//
// Ports: in `image` (GRAY8, GRAY16, GRAY32F) → out `normalized` (GRAY32F).
// Params:
//   mode  enum minmax|scale (default minmax)
//         minmax: out = (x − min) / (max_x − min) · max   (the smallest value becomes 0)
//         scale:  out = x / max_x · max                   (0 stays 0; for non-negative maps)
//         where min and max_x are the smallest and largest finite input values.
//   max   float ≥ 0, the output's largest value (default 1)
// A flat image (max_x = min in minmax mode, max_x ≤ 0 in scale mode) gives all zeros, never
// NaN. Non-finite input pixels (NaN, ±Inf) are ignored for min/max and give 0.
//
//   normalized:
//     plugin: saccade.image.normalize
//     inputs: { image: saliency.map }
//     params: { mode: minmax, max: 1.0 }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <cmath>
#include <limits>

namespace saccade::image {
namespace {

class Normalize : public Node {
 public:
  static Description describe() {
    return Description("saccade.image.normalize")
        .name("Normalize")
        .version("1.0.0")
        .summary("Rescales a gray image or map to [0, max] (min-max or scale to max)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "saliency"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                     SACCADE_PIXEL_GRAY32F})
                   .doc("Gray image or map to rescale."))
        .output(Port::image("normalized", {SACCADE_PIXEL_GRAY32F})
                    .doc("Rescaled map in [0, max]; flat input gives all zeros."))
        .param(Param::Enum("mode", {"minmax", "scale"}, "minmax")
                   .doc("minmax maps [min, max_x] to [0, max]; scale divides by the largest "
                        "value so that 0 stays 0."))
        .param(Param::Float("max", 1.0)
                   .min(0.0)
                   .doc("Largest output value, in the output's units."));
  }

  explicit Normalize(const Params& p)
      : minmax_(p.get_enum_label("mode") == "minmax"), max_(p.get_float("max")) {}

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    OutputImage out = ctx.alloc_image("normalized", in.width(), in.height(), SACCADE_PIXEL_GRAY32F);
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
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (uint32_t y = 0; y < in.height(); ++y) {
      const T* s = in.row<T>(y);
      for (uint32_t x = 0; x < in.width(); ++x) {
        const double v = s[x];
        if (!std::isfinite(v)) continue;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
    }
    const double offset = minmax_ ? lo : 0.0;
    const double range = hi - offset;
    // Flat, non-positive or without any finite value: all zeros.
    const double k = (std::isfinite(range) && range > 0) ? max_ / range : 0.0;
    for (uint32_t y = 0; y < in.height(); ++y) {
      const T* s = in.row<T>(y);
      float* d = out.row<float>(y);
      for (uint32_t x = 0; x < in.width(); ++x) {
        const double v = s[x];
        d[x] = (k > 0 && std::isfinite(v)) ? static_cast<float>((v - offset) * k) : 0.0f;
      }
    }
  }

  bool minmax_;
  double max_;
};

}  // namespace

SACCADE_NODE_CLASS(normalize_node, Normalize)

}  // namespace saccade::image
