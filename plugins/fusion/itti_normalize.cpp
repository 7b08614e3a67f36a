// saccade.fusion.itti_normalize — Itti, Koch & Niebur's map normalization operator N(), applied
// to each map and the results summed: the fusion BILAS argues against (Frintrop, Rome, Nüchter,
// Surmann 2005, §4.2), here for comparison. Itti, Koch, Niebur 1998, A model of saliency-based
// visual attention for rapid scene analysis, §II.B:
//   N(map) = map' · (M − m̄)²,  map' = map rescaled to [0, M],
// with m̄ the mean of the local maxima of map' other than its global maximum. A map with one
// strong peak keeps its weight M²; a map with two equally high peaks gets (M − M)² = 0 — the
// case BILAS's w() was made for.
//
// Ports: in `in0` (GRAY32F, required; sets the output size), `in1` … `in7` (GRAY32F, optional)
//        → out `fused` (GRAY32F, the size of `in0`),
//          out `peaks` (vector [in0 … in7]: local maxima counted, the global one included;
//          0 = skipped),
//          out `weights` (vector [in0 … in7]: (M − m̄)², 0 = skipped).
// Steps, for the maps present this call:
//   1. Clean: NaN, ±Inf and negative values → 0; resized to the size of in0 (`interpolation`).
//      An absent, all-zero or flat map is skipped (flat: nothing to rescale).
//   2. map' = (map − min) · M / (max − min), Itti's rescaling to the fixed range [0, M].
//   3. Local maxima of map' with value ≥ peak_fraction · M: regional maxima as in
//      saccade.fusion.uniqueness (8-connected plateaus of equal value with every neighbour
//      lower, each counted once). The global maximum is one of them; m̄ = mean of the others
//      (two plateaus at M: m̄ = M), 0 when there is no other.
//   4. S = Σ map' · (M − m̄)²;  then (`scale`) one: S / max(S); inputs_max: S · (largest cleaned
//      input value) / max(S); none (default): S as summed (the next N() rescales it anyway).
// Params:
//   range          float > 0 (default 1): M, the fixed range maps are rescaled to
//   peak_fraction  float [0, 1] (default 0.1): local maxima below this fraction of M are not
//                  averaged into m̄; the 1998 paper averages all of them, which lets a map's
//                  smallest ripples decide its weight; 0 = all maxima above 0
//   scale          enum inputs_max|one|none (default none), see step 4
//   interpolation  enum linear|area|nearest (default linear)
//
//   intensity_nvt:
//     plugin: saccade.fusion.itti_normalize
//     inputs: { in0: depth_cs.on_off, in1: depth_cs.off_on }
#include "fusion_support.hpp"

#include <array>

namespace saccade::fusion {
namespace {

constexpr uint32_t kIttiInputs = 8;
constexpr std::array<const char*, kIttiInputs> kIttiNames = {"in0", "in1", "in2", "in3",
                                                     "in4", "in5", "in6", "in7"};

class IttiNormalize : public Node {
 public:
  static Description describe() {
    Description d("saccade.fusion.itti_normalize");
    d.name("Itti normalization N()")
        .version("1.0.0")
        .summary("Maps rescaled to [0, M], multiplied by (M - mean of the other local maxima)^2 "
                 "and summed (Itti, Koch, Niebur's N())")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Itti, Koch, Niebur 1998, A model of saliency-based visual attention for rapid "
               "scene analysis, §II.B; compared in Frintrop, Rome, Nüchter, Surmann 2005, A "
               "bimodal laser-based attention system, §4.2")
        .tags({"fusion", "saliency"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("in0", {SACCADE_PIXEL_GRAY32F})
                   .doc("First map; the output has its size. Skipped when all zero or flat."));
    for (uint32_t k = 1; k < kIttiInputs; ++k)
      d.input(Port::image(kIttiNames[k], {SACCADE_PIXEL_GRAY32F})
                  .optional()
                  .doc("Further map; resized to the size of in0; skipped when absent, all zero "
                       "or flat."));
    d.output(Port::image("fused", {SACCADE_PIXEL_GRAY32F})
                 .doc("Sum of N(map) over the maps, scaled as `scale` says; the size of in0."))
        .output(Port::of("peaks", SACCADE_TYPE_VECTOR)
                    .doc("[in0 ... in7]: local maxima counted per map, the global one "
                         "included; 0 = skipped."))
        .output(Port::of("weights", SACCADE_TYPE_VECTOR)
                    .doc("[in0 ... in7]: (M - mean of the other maxima)^2 applied to each "
                         "rescaled map; 0 = skipped."))
        .param(Param::Float("range", 1.0)
                   .range(1e-6, 1e6)
                   .doc("M: the fixed range [0, M] every map is rescaled to first."))
        .param(Param::Float("peak_fraction", 0.1)
                   .range(0.0, 1.0)
                   .step(0.05)
                   .doc("Local maxima below this fraction of M are left out of the mean; 0 "
                        "averages every maximum above 0 (the 1998 paper)."))
        .param(Param::Enum("scale", final_scale_labels(), "none")
                   .doc("none: the sum as it is; one: scaled to a maximum of 1; inputs_max: "
                        "scaled to the largest input value."))
        .param(Param::Enum("interpolation", interpolation_labels(), "linear")
                   .doc("How maps of another size are resized to the size of in0."));
    return d;
  }

  explicit IttiNormalize(const Params& p)
      : range_(static_cast<float>(p.get_float("range"))),
        peak_fraction_(static_cast<float>(p.get_float("peak_fraction"))),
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
    for (uint32_t k = 0; k < kIttiInputs; ++k) {
      const Input in = ctx.input(k);
      if (!in.present()) continue;
      const Range r = prepare_clipped(in.latest().image(), size, interpolation_, scratch_, map_);
      if (!(r.hi > r.lo)) continue;  // all zero or flat
      rescale_to_range(r);
      const Maxima maxima = find_maxima(map_, peak_fraction_ * range_, visited_, stack_);
      // The global maximum (value M) is one of the counted maxima: the others are the rest.
      const double others =
          maxima.count > 1 ? (maxima.sum - range_) / double(maxima.count - 1) : 0.0;
      const float factor = static_cast<float>((range_ - others) * (range_ - others));
      add_weighted_into(sum_, 1.0f, map_, factor);
      inputs_max = std::max(inputs_max, r.hi);
      peaks_[k] = static_cast<float>(maxima.count);
      weights_[k] = factor;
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
  // map_ = (map_ − lo) · M / (hi − lo); the maximum is set to exactly M so that it is found as
  // the value M (rounding could leave it an ulp off).
  void rescale_to_range(Range r) {
    const float k = range_ / (r.hi - r.lo);
    for (int y = 0; y < map_.rows; ++y) {
      float* p = map_.ptr<float>(y);
      for (int x = 0; x < map_.cols; ++x)
        p[x] = p[x] == r.hi ? range_ : std::min((p[x] - r.lo) * k, range_);
    }
  }

  static void write_vector(Context& ctx, const char* port,
                           const std::array<float, kIttiInputs>& values) {
    Output<saccade_vector_t> v = ctx.alloc_vector(port, kIttiInputs, true);
    for (uint32_t k = 0; k < kIttiInputs; ++k) {
      v->data[k] = values[k];
      set_name(*v, k, kIttiNames[k]);
    }
  }

  float range_, peak_fraction_;
  FinalScale scale_;
  int interpolation_;
  std::array<float, kIttiInputs> peaks_{}, weights_{};
  // Reused across calls.
  cv::Mat sum_, map_, scratch_, visited_;
  std::vector<cv::Point> stack_;
};

}  // namespace

SACCADE_NODE_CLASS(itti_normalize_node, IttiNormalize)

}  // namespace saccade::fusion
