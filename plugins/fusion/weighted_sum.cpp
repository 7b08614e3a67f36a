// saccade.fusion.weighted_sum — a base map plus weighted maps added one after the other, the
// dynamic fusion of Ratajczak et al. 2016 §III.E (fine motion 0.6, coarse motion 0.6, sound 0.3
// added to saliency × depth).
//
// Ports: in `base` (GRAY32F, required; sets the output size), `in0` … `in7` (GRAY32F, optional)
//        → out `fused` (GRAY32F in [0, 1], the size of `base`),
//          out `used` (vector [base, in0, …], one element per weight plus one: 1 where the map
//          took part, 0 where it was absent or all zero; named by `names`).
// The ABI has no variable number of inputs, hence the fixed optional ports in0..in7 whose
// weights are the elements of `weights`, in order; `names` says in the config which is which.
// Each map has NaN/±Inf replaced by 0, is resized to the size of `base` and normalized. Then,
// following the paper's order ("the non-zero dynamic biases are successively added", normalized
// after each step):
//   S = N(base);  for k = 0, 1, …: if in_k is present and not all zero, S = N(S ⊕ w_k · in_k)
// with S ⊕ w·x = S + w·x (combine: add) or (1 − w)·S + w·x (combine: blend).
// An absent or all-zero map is skipped: it neither adds nor renormalizes.
// Params:
//   weights           float list, 1..8 elements ≥ 0 (≤ 1 with blend) (default [0.6, 0.6, 0.3]):
//                     weight of in_k
//   names             string, comma-separated names of in0, in1, … for `used` (default "")
//   combine           enum add|blend (default add), see above
//   normalize         enum max|minmax|saturate (default max)
//                     max: clip negatives to 0, divide by the maximum; minmax: [min, max] → [0, 1];
//                     saturate: N clips S to [0, 1] without rescaling (8-bit saturating
//                     additions), while the maps themselves are still normalized by their maximum
//   normalize_inputs  bool (default true): normalize each map before weighting it
//   interpolation     enum linear|area|nearest (default linear): resizing of in0..in7
// A packet on in_k with k ≥ the number of weights is ignored, with a warning naming the port
// (once until reset).
//
//   fused:
//     plugin: saccade.fusion.weighted_sum
//     inputs: { base: static_map.fused, in0: fine_motion_bias.saliency, in1: coarse_motion.bias,
//               in2: sound.bias }
//     params: { weights: [0.6, 0.6, 0.3], names: "fine,coarse,sound" }
#include "fusion_support.hpp"

#include <array>
#include <sstream>
#include <stdexcept>

namespace saccade::fusion {
namespace {

constexpr uint32_t kMaxInputs = 8;
constexpr std::array<const char*, kMaxInputs> kWeightedSumInputs = {"in0", "in1", "in2", "in3",
                                                         "in4", "in5", "in6", "in7"};

std::vector<std::string> split_names(const std::string& text, size_t weight_count) {
  std::vector<std::string> names;
  if (!text.empty()) {
    std::stringstream stream(text);
    std::string name;
    while (std::getline(stream, name, ',')) {
      const size_t first = name.find_first_not_of(" \t");
      const size_t last = name.find_last_not_of(" \t");
      name = first == std::string::npos ? "" : name.substr(first, last - first + 1);
      if (name.empty() || name.size() >= SACCADE_NAME_SIZE)
        throw std::invalid_argument("param 'names' = \"" + text + "\": each name must have 1 to " +
                                    std::to_string(SACCADE_NAME_SIZE - 1) + " characters");
      names.push_back(name);
    }
    if (names.size() != weight_count)
      throw std::invalid_argument("param 'names' = \"" + text + "\" gives " +
                                  std::to_string(names.size()) + " names for " +
                                  std::to_string(weight_count) +
                                  " weights; give one name per weight, or none");
  }
  for (size_t k = names.size(); k < weight_count; ++k) names.push_back(kWeightedSumInputs[k]);
  names.insert(names.begin(), "base");
  return names;
}

class WeightedSum : public Node {
 public:
  static Description describe() {
    Description d("saccade.fusion.weighted_sum");
    d.name("Weighted map sum")
        .version("1.0.0")
        .summary("Base map plus weighted maps added in turn, absent or all-zero ones skipped, "
                 "normalized after each addition")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Ratajczak, Pellerin, Labourey, Garbay 2016, A fast audiovisual attention model "
               "for human detection and localization on a companion robot, §III.E")
        .tags({"fusion", "saliency"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("base", {SACCADE_PIXEL_GRAY32F})
                   .doc("Map the others are added to; the output has its size."));
    for (const char* name : kWeightedSumInputs)
      d.input(Port::image(name, {SACCADE_PIXEL_GRAY32F})
                  .optional()
                  .doc("Map added with the weight of the same index in `weights`; skipped when "
                       "absent or all zero."));
    d.output(Port::image("fused", {SACCADE_PIXEL_GRAY32F})
                 .doc("Normalized weighted sum in [0, 1], the size of `base`."))
        .output(Port::of("used", SACCADE_TYPE_VECTOR)
                    .doc("[base, in0, ...] (one per weight, plus base): 1 where the map took "
                         "part, else 0; element names from `names`."))
        .param(Param::FloatList("weights", {0.6, 0.6, 0.3})
                   .min(0.0)
                   .count(1, kMaxInputs)
                   .doc("Weight of in0, in1, ... in order (the paper: fine motion 0.6, coarse "
                        "motion 0.6, sound 0.3)."))
        .param(Param::String("names", "")
                   .doc("Comma-separated names of in0, in1, ... (one per weight), used to name "
                        "the elements of `used`; empty = in0, in1, ..."))
        .param(Param::Enum("combine", {"add", "blend"}, "add")
                   .doc("add: S + w·x; blend: (1 − w)·S + w·x; normalized after each step."))
        .param(Param::Enum("normalize", {"max", "minmax", "saturate"}, "max")
                   .doc("max: clip negatives to 0 and divide by the maximum (0 stays 0); "
                        "minmax: map [min, max] to [0, 1]; saturate: clip the sum to [0, 1] "
                        "after each addition, without rescaling (maps still divided by their "
                        "maximum)."))
        .param(Param::Bool("normalize_inputs", true)
                   .doc("Normalize each map before weighting it (the paper's biases are "
                        "normalized by the step that makes them)."))
        .param(Param::Enum("interpolation", interpolation_labels(), "linear")
                   .doc("How maps of another size are resized to the size of `base`."));
    return d;
  }

  explicit WeightedSum(const Params& p)
      : weights_(p.get_list("weights")),
        names_(split_names(p.get_string("names"), weights_.size())),
        blend_(p.get_enum_label("combine") == "blend"),
        mode_(static_cast<Normalization>(p.get_enum("normalize"))),
        input_mode_(mode_ == Normalization::saturate ? Normalization::max : mode_),
        normalize_inputs_(p.get_bool("normalize_inputs")),
        interpolation_(interpolation_of(p.get_enum("interpolation"))) {
    if (blend_)
      for (size_t k = 0; k < weights_.size(); ++k)
        if (weights_[k] > 1.0)
          throw std::invalid_argument("param 'weights': element " + std::to_string(k) + " = " +
                                      std::to_string(weights_[k]) +
                                      " is above 1, not allowed with combine: blend "
                                      "((1 − w)·S would be negative)");
    used_.resize(weights_.size() + 1);
  }

  void reset() { warned_.fill(false); }

  void process(Context& ctx) {
    const ImageView base = ctx.image("base");
    const cv::Size size(static_cast<int>(base.width()), static_cast<int>(base.height()));
    std::fill(used_.begin(), used_.end(), 0.0f);
    if (prepare_input(base, size, interpolation_, normalize_inputs_, input_mode_, scratch_,
                      sum_)) {
      if (!normalize_inputs_) rescale(sum_, range_of(sum_), mode_);
      used_[0] = 1.0f;
    } else {
      sum_.create(size, CV_32F);
      sum_.setTo(0.0f);
    }
    for (uint32_t k = 0; k < kMaxInputs; ++k) {
      const Input in = ctx.input(k + 1);
      if (!in.present()) continue;
      const ImageView view = in.latest().image();  // type and format checked even if ignored
      if (k >= weights_.size()) {
        // Connected but without a weight: ignored, with one warning per run (the validator and
        // generic tools connect every optional input).
        if (!warned_[k])
          warn(std::string("input '") + kWeightedSumInputs[k] + "' has a packet but param 'weights' gives " +
               "only " + std::to_string(weights_.size()) + " weights (in0..in" +
               std::to_string(weights_.size() - 1) + "): it is ignored; add its weight");
        warned_[k] = true;
        continue;
      }
      if (!prepare_input(view, size, interpolation_, normalize_inputs_, input_mode_, scratch_,
                         term_))
        continue;
      const float w = static_cast<float>(weights_[k]);
      rescale(sum_, add_weighted_into(sum_, blend_ ? 1.0f - w : 1.0f, term_, w), mode_);
      used_[k + 1] = 1.0f;
    }

    OutputImage out = ctx.alloc_image("fused", base.width(), base.height(),
                                      SACCADE_PIXEL_GRAY32F);
    if (base.has_intrinsics()) out.set_intrinsics(base.intrinsics());
    cv::Mat dst = cv_view(out);
    sum_.copyTo(dst);

    Output<saccade_vector_t> flags =
        ctx.alloc_vector("used", static_cast<uint32_t>(used_.size()), true);
    for (uint32_t k = 0; k < used_.size(); ++k) {
      flags->data[k] = used_[k];
      set_name(*flags, k, names_[k]);
    }
  }

 private:
  std::vector<double> weights_;
  std::vector<std::string> names_;
  bool blend_;
  Normalization mode_;
  Normalization input_mode_;  // saturate clips the sum only; the maps are divided by their max
  bool normalize_inputs_;
  int interpolation_;
  std::vector<float> used_;
  std::array<bool, kMaxInputs> warned_{};
  cv::Mat sum_, term_, scratch_;  // reused across calls
};

}  // namespace

SACCADE_NODE_CLASS(weighted_sum_node, WeightedSum)

}  // namespace saccade::fusion
