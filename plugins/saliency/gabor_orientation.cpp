// saccade.saliency.gabor_orientation — the orientation feature maps of BILAS (Frintrop et al.,
// "A Bimodal Laser-Based Attention System", §4.1 and Fig. 4): Gabor filters at 0°, 45°, 90° and
// 135° on the scales of a Gaussian pyramid (pyramid.hpp), taken as they are (no
// center-surround, unlike Itti et al.), rectified, added per orientation across scales at the
// finest scale (coarser ones bilinearly interpolated to it on the pyramid's grid, §4.2) and
// divided by the number of scales (the paper's "/3").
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
//   sigma        float px in [0.5, 32], the standard deviation of the circular Gaussian
//                envelope (default 2.5)
//   kernel_size  int px in [3, 63], odd (default 11: ±2 sigma)
//   response     enum even|energy (default even). even: |even Gabor| (cosine carrier, a bar
//                detector); energy: sqrt(even² + odd²) of the quadrature pair, which answers
//                edges and bars alike, at about twice the cost
// Kernel: g(u, v) = exp(−(u² + v²) / 2σ²) · cos(2πu / λ) (odd: sin), u across the bars, v
// along them — OpenCV's cv::getGaborKernel with gamma = 1 and theta = 90° − angle. The even
// kernel's mean is removed so that uniform regions give 0, then both are divided by the sum of
// the even kernel's positive taps, so a bar of contrast C filling the central lobe answers
// about C — the units of the center-surround maps.
// Filtering: with a circular envelope every kernel is a sum of separable ones (0°, 90°:
// g(x)·g(y)c(y) and its transpose; 45°, 135°: cos(a(x ± y)) = c(x)c(y) ∓ s(x)s(y)), so each
// scale costs four cv::sepFilter2D passes of 2 × 11 taps (eight for energy) and one box sum
// for the mean instead of four 121-tap cv::filter2D passes: about a fifth of the work, same
// result (correlation, borders reflected without repeating the edge).
//
//   orientation:
//     plugin: saccade.saliency.gabor_orientation
//     inputs: { image: depth_image.image }
//     params: { scales: [2, 3, 4], wavelength: 6, sigma: 2.5 }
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
        .param(Param::Float("sigma", 2.5)
                   .range(0.5, 32.0)
                   .unit("px")
                   .doc("Standard deviation of the circular envelope."))
        .param(Param::Int("kernel_size", 11)
                   .range(3, 63)
                   .unit("px")
                   .doc("Odd side of the kernels."))
        .param(Param::Enum("response", {"even", "energy"}, "even")
                   .doc("even: |even Gabor| (bars); energy: quadrature-pair magnitude (bars "
                        "and edges, twice the cost)."));
  }

  explicit GaborOrientation(const Params& p)
      : scales_(pyramid::whole_numbers(p, "scales", 0, pyramid::kMaxLevel)),
        energy_(p.get_enum_label("response") == "energy"),
        size_(static_cast<int>(p.get_int("kernel_size"))) {
    if (size_ % 2 == 0)
      throw std::invalid_argument("param 'kernel_size' = " + std::to_string(size_) +
                                  " must be odd (3, 5, ... 63)");
    const double lambda = p.get_float("wavelength"), sigma = p.get_float("sigma");
    // 1-D factors: envelope g, g·cos and g·sin along an axis (0°, 90°), and at frequency
    // 1/(λ√2) per axis for the diagonals.
    const int r = size_ / 2;
    const double k = 2 * CV_PI / lambda, kd = k / std::sqrt(2.0);
    for (auto* m : {&g_, &gc_, &gs_, &gcd_, &gsd_}) m->create(size_, 1, CV_32F);
    for (int i = 0; i < size_; ++i) {
      const double t = i - r, e = std::exp(-t * t / (2 * sigma * sigma));
      g_.at<float>(i) = float(e);
      gc_.at<float>(i) = float(e * std::cos(k * t));
      gs_.at<float>(i) = float(e * std::sin(k * t));
      gcd_.at<float>(i) = float(e * std::cos(kd * t));
      gsd_.at<float>(i) = float(e * std::sin(kd * t));
    }
    // The even 2-D kernels, for their means and gain: rows are y. 0° = g(x)·gc(y);
    // 45° = gcd(x)gcd(y) − gsd(x)gsd(y); 90° = gc(x)·g(y); 135° = gcd gcd + gsd gsd.
    const cv::Mat cc = gcd_ * gcd_.t(), ss = gsd_ * gsd_.t();
    const std::array<cv::Mat, 4> even = {gc_ * g_.t(), cc - ss, g_ * gc_.t(), cc + ss};
    for (size_t a = 0; a < 4; ++a) {
      mean_[a] = float(cv::mean(even[a])[0]);
      cv::Mat positive;
      cv::threshold(even[a] - mean_[a], positive, 0.0, 0.0, cv::THRESH_TOZERO);
      gain_[a] = float(1.0 / cv::sum(positive)[0]);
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
    for (cv::Mat& t : total_) {
      t.create(out_size, CV_32FC1);
      t.setTo(0);
    }
    for (int scale : scales_) {
      filter_scale(levels_[scale]);
      for (size_t a = 0; a < 4; ++a)
        upsampler_.add(response_[a], scale - scales_.front(), total_[a]);
    }
    const double mean = 1.0 / double(scales_.size());
    for (size_t a = 0; a < 4; ++a) {
      cv::Mat dst = cv_view(images[a]);
      total_[a].convertTo(dst, CV_32F, mean);
      if (!same_buffer(dst, images[a]))
        throw Error(SACCADE_ERROR_INTERNAL, "gabor_orientation: OpenCV reallocated an output");
    }
  }

 private:
  // response_[a] = the rectified response of orientation a on `level`.
  void filter_scale(const cv::Mat& level) {
    const cv::Point centre(-1, -1);
    const int border = cv::BORDER_REFLECT_101;
    auto sep = [&](const cv::Mat& along_x, const cv::Mat& along_y, cv::Mat& out) {
      cv::sepFilter2D(level, out, CV_32F, along_x, along_y, centre, 0, border);
    };
    cv::boxFilter(level, box_, CV_32F, cv::Size(size_, size_), centre, false, border);
    sep(g_, gc_, even_[0]);     // 0°: carrier along y
    sep(gc_, g_, even_[2]);     // 90°: carrier along x
    sep(gcd_, gcd_, cc_);
    sep(gsd_, gsd_, ss_);
    cv::subtract(cc_, ss_, even_[1]);
    cv::add(cc_, ss_, even_[3]);
    for (size_t a = 0; a < 4; ++a)  // remove the mean, apply the gain
      cv::scaleAdd(box_, -mean_[a], even_[a], even_[a]);
    if (energy_) {
      sep(g_, gs_, odd_[0]);
      sep(gs_, g_, odd_[2]);
      sep(gsd_, gcd_, cc_);  // s(x)c(y)
      sep(gcd_, gsd_, ss_);  // c(x)s(y)
      cv::add(cc_, ss_, odd_[1]);       // sin(a(x + y))
      cv::subtract(cc_, ss_, odd_[3]);  // sin(a(x − y))
      for (size_t a = 0; a < 4; ++a) {
        cv::magnitude(even_[a], odd_[a], response_[a]);
        response_[a].convertTo(response_[a], CV_32F, gain_[a]);
      }
    } else {
      for (size_t a = 0; a < 4; ++a) {
        cv::absdiff(even_[a], cv::Scalar::all(0), response_[a]);
        response_[a].convertTo(response_[a], CV_32F, gain_[a]);
      }
    }
  }

  std::vector<int> scales_;
  bool energy_;
  int size_;
  cv::Mat g_, gc_, gs_, gcd_, gsd_;  // 1-D kernel factors (size_ × 1)
  std::array<float, 4> mean_{}, gain_{};
  pyramid::Gaussian levels_;
  std::array<cv::Mat, 4> even_, odd_, response_, total_;
  pyramid::Upsampler upsampler_;
  cv::Mat box_, cc_, ss_;  // reused between calls
};

}  // namespace

SACCADE_NODE_CLASS(gabor_orientation_node, GaborOrientation)

}  // namespace saccade::saliency
