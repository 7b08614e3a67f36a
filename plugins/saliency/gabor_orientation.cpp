// saccade.saliency.gabor_orientation — the orientation feature maps of BILAS (Frintrop et al.,
// "A Bimodal Laser-Based Attention System", §4.1 and Fig. 4): Gabor filters at 0°, 45°, 90° and
// 135° on the scales of a Gaussian pyramid (pyramid.hpp), taken as they are (no
// center-surround, unlike Itti et al.), rectified, added per orientation across scales at the
// finest scale (coarser ones bilinearly interpolated to it, §4.2) and divided by the number of
// scales (the paper's "/3").
//
// Ports: in `image` (GRAY8, GRAY16 or GRAY32F; GRAY8 / 255, GRAY16 / 65535, GRAY32F as is,
//        finite) → out `o0`, `o45`, `o90`, `o135` (GRAY32F, the size of scale min(scales),
//        ≥ 0). The angle is that of the bars a map responds to, counter-clockwise from the
//        image's horizontal as seen on screen: o0 horizontal bars, o90 vertical ones, o45 bars
//        rising to the right ("/"), o135 bars falling to the right ("\").
// Params:
//   scales       float list of whole numbers in [0, 8], 1–6 entries (default [2, 3, 4])
//   wavelength   float px in [2, 64], the carrier's period λ (default 6: bars about λ/2 = 3 px
//                wide on their scale, 12–48 px at scales 2–4)
//   sigma        float px in [0.5, 32], the envelope's standard deviation across the bars
//                (default 2)
//   aspect       float in [0.1, 1], across / along ratio of the envelope (OpenCV's gamma): the
//                envelope is sigma / aspect long along the bars (default 0.75)
//   kernel_size  int px in [3, 31], odd (default 11: ±2.5 sigma; OpenCV filters kernels under
//                130 taps directly, larger ones by DFT)
//   response     enum even|energy (default even). even: |even Gabor| (cosine carrier, a bar
//                detector); energy: sqrt(even² + odd²) of the quadrature pair, which answers
//                edges and bars alike, at twice the cost
// Kernels: cv::getGaborKernel with OpenCV's theta (the carrier's direction) = 90° − angle; the
// even kernel's mean is removed so that uniform regions give 0, then both kernels are divided
// by the sum of the even kernel's positive taps, so a bar of contrast C filling the central
// lobe answers about C — the units of the center-surround maps. Filtering by cv::filter2D
// (correlation, borders reflected without repeating the edge).
//
//   orientation:
//     plugin: saccade.saliency.gabor_orientation
//     inputs: { image: depth_image.image }
//     params: { scales: [2, 3, 4], wavelength: 6, sigma: 2, aspect: 0.75 }
#include "pyramid.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::saliency {
namespace {

constexpr std::array<int, 4> kAngles = {0, 45, 90, 135};
constexpr std::array<const char*, 4> kPorts = {"o0", "o45", "o90", "o135"};

class GaborOrientation : public Node {
 public:
  static Description describe() {
    Description d = Description("saccade.saliency.gabor_orientation")
        .name("Gabor orientation maps")
        .version("1.0.0")
        .summary("Gabor responses at 0/45/90/135 deg over a Gaussian pyramid, added across "
                 "scales per orientation")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "saliency", "attention", "pyramid", "orientation"})
        .paper("S. Frintrop, E. Rome, A. Nuechter, H. Surmann. A Bimodal Laser-Based Attention "
               "System. Computer Vision and Image Understanding 100(1-2), 2005, Section 4.1, "
               "Fig. 4")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                     SACCADE_PIXEL_GRAY32F})
                   .doc("Gray image: GRAY8 / 255, GRAY16 / 65535, GRAY32F as is (finite)."));
    for (size_t k = 0; k < kPorts.size(); ++k)
      d.output(Port::image(kPorts[k], {SACCADE_PIXEL_GRAY32F})
                   .doc("Mean over the scales of the rectified Gabor response to bars at " +
                        std::to_string(kAngles[k]) +
                        " deg (counter-clockwise from horizontal), at scale min(scales)."));
    return d.param(Param::FloatList("scales", {2, 3, 4})
                       .count(1, 6)
                       .doc("Pyramid scales filtered, whole numbers 0-8 (paper: 2, 3, 4); the "
                            "output has the size of the smallest."))
        .param(Param::Float("wavelength", 6.0)
                   .range(2.0, 64.0)
                   .unit("px")
                   .doc("Period of the carrier on each scale."))
        .param(Param::Float("sigma", 2.0)
                   .range(0.5, 32.0)
                   .unit("px")
                   .doc("Standard deviation of the envelope across the bars."))
        .param(Param::Float("aspect", 0.75)
                   .range(0.1, 1.0)
                   .doc("Across/along ratio of the envelope (OpenCV's gamma)."))
        .param(Param::Int("kernel_size", 11)
                   .range(3, 31)
                   .unit("px")
                   .doc("Odd side of the kernels."))
        .param(Param::Enum("response", {"even", "energy"}, "even")
                   .doc("even: |even Gabor| (bars); energy: quadrature-pair magnitude (bars "
                        "and edges, twice the cost)."));
  }

  explicit GaborOrientation(const Params& p)
      : scales_(pyramid::whole_numbers(p, "scales", 0, pyramid::kMaxLevel)),
        energy_(p.get_enum_label("response") == "energy") {
    const int size = static_cast<int>(p.get_int("kernel_size"));
    if (size % 2 == 0)
      throw std::invalid_argument("param 'kernel_size' = " + std::to_string(size) +
                                  " must be odd (3, 5, ... 31)");
    const double lambda = p.get_float("wavelength"), sigma = p.get_float("sigma"),
                 gamma = p.get_float("aspect");
    for (size_t k = 0; k < kAngles.size(); ++k) {
      const double theta = (90.0 - kAngles[k]) * CV_PI / 180.0;
      cv::Mat even = cv::getGaborKernel(cv::Size(size, size), sigma, theta, lambda, gamma, 0.0,
                                        CV_32F);
      even -= cv::mean(even)[0];
      cv::Mat positive;
      cv::threshold(even, positive, 0.0, 0.0, cv::THRESH_TOZERO);
      const double gain = 1.0 / cv::sum(positive)[0];
      even_[k] = even * gain;
      if (energy_) {
        cv::Mat odd = cv::getGaborKernel(cv::Size(size, size), sigma, theta, lambda, gamma,
                                         CV_PI / 2, CV_32F);
        odd -= cv::mean(odd)[0];
        odd_[k] = odd * gain;
      }
    }
  }

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    const cv::Size out_size =
        pyramid::Gaussian::size_at(int(in.width()), int(in.height()), scales_.front());
    auto alloc = [&](size_t k) {
      return ctx.alloc_image(kPorts[k], uint32_t(out_size.width), uint32_t(out_size.height),
                             SACCADE_PIXEL_GRAY32F);
    };
    const std::array<OutputImage, 4> images = {alloc(0), alloc(1), alloc(2), alloc(3)};
    levels_.build(in, scales_.back());
    for (size_t k = 0; k < kAngles.size(); ++k) {
      total_[k].create(out_size, CV_32FC1);
      total_[k].setTo(0);
    }
    for (int scale : scales_) {
      const cv::Mat& level = levels_[scale];
      for (size_t k = 0; k < kAngles.size(); ++k) {
        cv::filter2D(level, even_response_, CV_32F, even_[k]);
        if (energy_) {
          cv::filter2D(level, odd_response_, CV_32F, odd_[k]);
          cv::magnitude(even_response_, odd_response_, even_response_);
        } else {
          cv::absdiff(even_response_, cv::Scalar::all(0), even_response_);
        }
        pyramid::add_at_scale(even_response_, scale - scales_.front(), total_[k], resized_);
      }
    }
    const double mean = 1.0 / double(scales_.size());
    for (size_t k = 0; k < kAngles.size(); ++k) {
      cv::Mat dst = cv_view(images[k]);
      total_[k].convertTo(dst, CV_32F, mean);
      if (!same_buffer(dst, images[k]))
        throw Error(SACCADE_ERROR_INTERNAL, "gabor_orientation: OpenCV reallocated an output");
    }
  }

 private:
  std::vector<int> scales_;
  bool energy_;
  std::array<cv::Mat, 4> even_, odd_;  // kernels per orientation
  pyramid::Gaussian levels_;
  std::array<cv::Mat, 4> total_;        // sums over the scales
  cv::Mat even_response_, odd_response_, resized_;  // reused between calls
};

}  // namespace

SACCADE_NODE_CLASS(gabor_orientation_node, GaborOrientation)

}  // namespace saccade::saliency
