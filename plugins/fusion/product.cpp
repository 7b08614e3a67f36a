// saccade.fusion.product — element-wise product of up to four maps, the static fusion of
// Ratajczak et al. 2016 §III.E (saliency × depth bias).
//
// Ports: in `a` (GRAY32F, required; sets the output size), `b`, `c`, `d` (GRAY32F, optional)
//        → out `fused` (GRAY32F in [0, 1], the size of `a`),
//          out `used` (vector [a, b, c, d], 1 where the input took part, 0 where it was absent
//          or all zero).
// The ABI has no variable number of inputs, hence the fixed optional ports b, c, d.
// Each input has NaN/±Inf replaced by 0, is resized to the size of `a` and normalized; an
// absent or all-zero input is skipped, not multiplied as zero (a switched-off depth bias must
// not blank the saliency). The running product is normalized after each multiplication, as the
// paper normalizes after each step:  P = N(a);  P = N(P ⊙ N(x)) for each present x in b, c, d.
// No input carrying anything gives all zeros.
// Params:
//   normalize         enum max|minmax (default max)
//                     max: clip negatives to 0, divide by the maximum; minmax: [min, max] → [0, 1]
//   normalize_inputs  bool (default true): normalize each input before it is used
//   interpolation     enum linear|area|nearest (default linear): resizing of b, c, d
//
//   static_map:
//     plugin: saccade.fusion.product
//     inputs: { a: saliency.saliency, b: depth_bias.bias }
//     params: { normalize: max }
#include "fusion_support.hpp"

#include <array>

namespace saccade::fusion {
namespace {

constexpr std::array<const char*, 4> kInputs = {"a", "b", "c", "d"};

class Product : public Node {
 public:
  static Description describe() {
    Description d("saccade.fusion.product");
    d.name("Map product")
        .version("1.0.0")
        .summary("Element-wise product of up to four maps, absent or all-zero ones skipped, "
                 "normalized after each step")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Ratajczak, Pellerin, Labourey, Garbay 2016, A fast audiovisual attention model "
               "for human detection and localization on a companion robot, §III.E")
        .tags({"fusion", "saliency"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("a", {SACCADE_PIXEL_GRAY32F})
                   .doc("First factor; the output has its size."));
    for (size_t k = 1; k < kInputs.size(); ++k)
      d.input(Port::image(kInputs[k], {SACCADE_PIXEL_GRAY32F})
                  .optional()
                  .doc("Further factor, resized to the size of `a`; skipped when absent or all "
                       "zero."));
    d.output(Port::image("fused", {SACCADE_PIXEL_GRAY32F})
                 .doc("Normalized product in [0, 1], the size of `a`."))
        .output(Port::of("used", SACCADE_TYPE_VECTOR)
                    .doc("[a, b, c, d]: 1 where the input took part in the product, else 0."))
        .param(Param::Enum("normalize", normalization_labels(), "max")
                   .doc("max: clip negatives to 0 and divide by the maximum (0 stays 0); "
                        "minmax: map [min, max] to [0, 1]."))
        .param(Param::Bool("normalize_inputs", true)
                   .doc("Normalize each input before multiplying (the paper's maps are "
                        "normalized by the step that makes them)."))
        .param(Param::Enum("interpolation", interpolation_labels(), "linear")
                   .doc("How inputs of another size are resized to the size of `a`."));
    return d;
  }

  explicit Product(const Params& p)
      : mode_(static_cast<Normalization>(p.get_enum("normalize"))),
        normalize_inputs_(p.get_bool("normalize_inputs")),
        interpolation_(interpolation_of(p.get_enum("interpolation"))) {}

  void process(Context& ctx) {
    const ImageView first = ctx.image("a");
    const cv::Size size(static_cast<int>(first.width()), static_cast<int>(first.height()));
    std::array<float, kInputs.size()> used{};
    bool any = false;
    for (uint32_t k = 0; k < kInputs.size(); ++k) {
      const Input in = ctx.input(k);
      if (!in.present()) continue;
      const ImageView view = in.latest().image();
      cv::Mat& target = any ? factor_ : product_;
      if (!prepare_input(view, size, interpolation_, normalize_inputs_, mode_, scratch_, target))
        continue;
      if (any) {
        rescale(product_, multiply_into(product_, factor_), mode_);
      } else if (!normalize_inputs_) {
        rescale(product_, range_of(product_), mode_);
      }
      any = true;
      used[k] = 1.0f;
    }

    OutputImage out = ctx.alloc_image("fused", first.width(), first.height(),
                                      SACCADE_PIXEL_GRAY32F);
    if (first.has_intrinsics()) out.set_intrinsics(first.intrinsics());
    cv::Mat dst = cv_view(out);
    if (any) {
      product_.copyTo(dst);
    } else {
      dst.setTo(0.0f);
    }

    Output<saccade_vector_t> flags = ctx.alloc_vector("used", kInputs.size(), true);
    for (uint32_t k = 0; k < kInputs.size(); ++k) {
      flags->data[k] = used[k];
      set_name(*flags, k, kInputs[k]);
    }
  }

 private:
  Normalization mode_;
  bool normalize_inputs_;
  int interpolation_;
  cv::Mat product_, factor_, scratch_;  // reused across calls
};

}  // namespace

SACCADE_NODE_CLASS(product_node, Product)

}  // namespace saccade::fusion
