// saccade.fusion.uniqueness — BILAS fusion by uniqueness weighting: each map divided by the
// square root of its number of strong local maxima, the weighted maps summed, the sum scaled
// back to the largest value of the inputs. Frintrop, Rome, Nüchter, Surmann 2005, A bimodal
// laser-based attention system, §4.2 and the algorithm of Fig. 4 (w() and n(0, m)). One node
// serves every fusion level of the paper: conspicuity maps (I from the on-off and off-on maps,
// O from the four orientation maps), mode maps S_i = w(I) + w(O) and the global map
// S = w(S_depth) + w(S_reflectance).
//
// Ports: in `in0` (GRAY32F, required; sets the output size), `in1` … `in7` (GRAY32F, optional)
//        → out `fused` (GRAY32F, the size of `in0`),
//          out `peaks` (vector [in0 … in7]: number of local maxima counted, 0 = skipped),
//          out `weights` (vector [in0 … in7]: 1 / sqrt(peaks), 0 = skipped).
// The ABI has no variable number of inputs, hence the fixed optional ports in1..in7.
// Steps, for the maps present this call:
//   1. Clean: NaN, ±Inf and negative values → 0; a map of another size is resized to the size
//      of in0 (`interpolation`). An absent or all-zero map (before or after resizing) is
//      skipped; an all-zero in0 is skipped too (it still sets the size).
//   2. m = the largest value of the cleaned maps.
//   3. w(map) = map / sqrt(n), n = number of local maxima of the map with value
//      ≥ peak_fraction · (the map's global maximum). A local maximum is a regional maximum: an
//      8-connected set of equal pixels (one pixel or a plateau) all of whose neighbours are
//      lower; pixels beyond the border are ignored.
//   4. S = Σ w(map);  then (`scale`) inputs_max: S · m / max(S), the paper's n(0, m);
//      one: S / max(S); none: S as summed.
// Nothing present or all zero gives all zeros. The paper's Fig. 4 takes m for the conspicuity
// maps over the 12 per-scale maps before the inter-scale sum; this node sees only the maps it
// is given, so m is their maximum.
// Params:
//   peak_fraction  float [0, 1] (default 0.5): a local maximum counts when its value is at
//                  least this fraction of the map's global maximum ("within a range of the
//                  global maximum"; the paper gives no value); 0 counts every maximum > 0
//   scale          enum inputs_max|one|none (default inputs_max), see step 4
//   interpolation  enum linear|area|nearest (default linear): resizing to the size of in0
//
//   intensity:
//     plugin: saccade.fusion.uniqueness
//     inputs: { in0: depth_cs.on_off, in1: depth_cs.off_on }
//     params: { peak_fraction: 0.5 }
#include "fusion_support.hpp"

#include <array>

namespace saccade::fusion {
namespace {

constexpr uint32_t kUniquenessInputs = 8;
constexpr std::array<const char*, kUniquenessInputs> kNames = {"in0", "in1", "in2", "in3",
                                                     "in4", "in5", "in6", "in7"};

class Uniqueness : public Node {
 public:
  static Description describe() {
    Description d("saccade.fusion.uniqueness");
    d.name("Uniqueness-weighted fusion")
        .version("1.0.0")
        .summary("Maps divided by the square root of their number of strong local maxima, "
                 "summed and scaled to the inputs' maximum (BILAS w() and n(0, m))")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Frintrop, Rome, Nüchter, Surmann 2005, A bimodal laser-based attention system, "
               "§4.2, Fig. 4")
        .tags({"fusion", "saliency"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("in0", {SACCADE_PIXEL_GRAY32F})
                   .doc("First map; the output has its size. Skipped when all zero."));
    for (uint32_t k = 1; k < kUniquenessInputs; ++k)
      d.input(Port::image(kNames[k], {SACCADE_PIXEL_GRAY32F})
                  .optional()
                  .doc("Further map; resized to the size of in0; skipped when absent or all "
                       "zero."));
    d.output(Port::image("fused", {SACCADE_PIXEL_GRAY32F})
                 .doc("Sum of the weighted maps, scaled as `scale` says; the size of in0."))
        .output(Port::of("peaks", SACCADE_TYPE_VECTOR)
                    .doc("[in0 ... in7]: local maxima counted per map; 0 = skipped."))
        .output(Port::of("weights", SACCADE_TYPE_VECTOR)
                    .doc("[in0 ... in7]: 1 / sqrt(peaks) applied to each map; 0 = skipped."))
        .param(Param::Float("peak_fraction", 0.5)
                   .range(0.0, 1.0)
                   .step(0.05)
                   .doc("A local maximum counts when it is at least this fraction of the map's "
                        "global maximum; 0 counts every maximum above 0."))
        .param(Param::Enum("scale", final_scale_labels(), "inputs_max")
                   .doc("inputs_max: the sum scaled so that its maximum is the largest input "
                        "value (the paper's n(0, m)); one: scaled to a maximum of 1; none: as "
                        "summed."))
        .param(Param::Enum("interpolation", interpolation_labels(), "linear")
                   .doc("How maps of another size are resized to the size of in0."));
    return d;
  }

  explicit Uniqueness(const Params& p)
      : peak_fraction_(static_cast<float>(p.get_float("peak_fraction"))),
        scale_(static_cast<FinalScale>(p.get_enum("scale"))),
        interpolation_(interpolation_of(p.get_enum("interpolation"))) {
    stack_.reserve(1024);
  }

  void process(Context& ctx) {
    const ImageView first = ctx.image("in0");
    const cv::Size size(static_cast<int>(first.width()), static_cast<int>(first.height()));
    sum_.create(size, CV_32F);
    set_zero(sum_);
    peaks_.fill(0.0f);
    weights_.fill(0.0f);
    float inputs_max = 0;
    for (uint32_t k = 0; k < kUniquenessInputs; ++k) {
      const Input in = ctx.input(k);
      if (!in.present()) continue;
      const Range r = prepare_clipped(in.latest().image(), size, interpolation_, scratch_, map_);
      if (!r.nonzero()) continue;
      const Maxima maxima = find_maxima(map_, peak_fraction_ * r.hi, visited_, stack_);
      // A map with a positive maximum has at least the regional maximum holding it.
      const float w = 1.0f / std::sqrt(static_cast<float>(std::max(maxima.count, 1u)));
      add_weighted_into(sum_, 1.0f, map_, w);
      inputs_max = std::max(inputs_max, r.hi);
      peaks_[k] = static_cast<float>(maxima.count);
      weights_[k] = w;
    }
    const float sum_max = range_of(sum_).hi;
    if (sum_max > 0 && scale_ != FinalScale::none)
      scale_into(sum_, (scale_ == FinalScale::inputs_max ? inputs_max : 1.0f) / sum_max);

    OutputImage out = ctx.alloc_image("fused", first.width(), first.height(),
                                      SACCADE_PIXEL_GRAY32F);
    if (first.has_intrinsics()) out.set_intrinsics(first.intrinsics());
    cv::Mat dst = cv_view(out);
    sum_.copyTo(dst);
    write_vector(ctx, "peaks", peaks_);
    write_vector(ctx, "weights", weights_);
  }

 private:
  static void write_vector(Context& ctx, const char* port,
                           const std::array<float, kUniquenessInputs>& values) {
    Output<saccade_vector_t> v = ctx.alloc_vector(port, kUniquenessInputs, true);
    for (uint32_t k = 0; k < kUniquenessInputs; ++k) {
      v->data[k] = values[k];
      set_name(*v, k, kNames[k]);
    }
  }

  float peak_fraction_;
  FinalScale scale_;
  int interpolation_;
  std::array<float, kUniquenessInputs> peaks_{}, weights_{};
  // Reused across calls.
  cv::Mat sum_, map_, scratch_, visited_;
  std::vector<cv::Point> stack_;
};

}  // namespace

SACCADE_NODE_CLASS(uniqueness_node, Uniqueness)

}  // namespace saccade::fusion
