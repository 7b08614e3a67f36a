// saccade.saliency.spectral_residual — static visual saliency by the spectral residual of Hou &
// Zhang (CVPR 2007), as used by Ratajczak et al. 2016 §III.D.1: the image is resized to
// size × size gray, its log amplitude spectrum minus a mean_size × mean_size box mean of it is
// the "residual"; the inverse DFT with the original phase, squared (Hou & Zhang) or not (the
// literal text of Ratajczak et al., `magnitude`) and Gaussian-filtered, is the saliency map.
//
// Ports: in `image` (GRAY8, GRAY16, GRAY32F, RGB8, BGR8) → out `saliency` (GRAY32F,
//        size × size, in [0, 1]).
// Params:
//   size           int px in [8, 1024], side of the square working image and output (default
//                  64, the paper's 64 × 64)
//   mean_size      int in [1, 15], odd: box mean over the log amplitude spectrum (default 3)
//   blur_size      int in [1, 31], odd: Gaussian post-filter size, 1 = none (default 7, the
//                  paper's 7 × 7)
//   blur_sigma     float px in [0, 100]: the post-filter's sigma; 0 = from blur_size by OpenCV's
//                  rule 0.3·((blur_size − 1)/2 − 1) + 0.8, i.e. 1.4 px for 7 (default 0)
//   flat_epsilon   float ≥ 0, in the input's gray units (GRAY8: 0–255): an image whose standard
//                  deviation after resizing is not above this is "flat" and gives an all-zero
//                  map (default 0.01)
//   interpolation  enum linear|area (default linear): resizing to size × size. linear reads 4
//                  pixels per output pixel (fast at 640×480) and is what OpenCV contrib's
//                  StaticSaliencySpectralResidual does; area averages every input pixel.
//   normalize      enum minmax|max (default minmax): minmax maps [min, max] to [0, 1] (Hou &
//                  Zhang's reference code); max divides by the maximum.
//   magnitude      enum power|amplitude (default power): the map is |IDFT|² (Hou & Zhang, as
//                  OpenCV contrib) or |IDFT| (Ratajczak et al. §III.D.1 describe no squaring).
//                  amplitude is flatter: its areas above half the maximum are larger.
// Details: color is resized first and then converted to gray (BT.601; both steps are linear, so
// the order changes only rounding and saves converting the full frame). The box mean uses
// replicated borders, as Hou & Zhang's code; the Gaussian reflects (OpenCV's default).
// Amplitudes below 1e-4 of the largest are raised to it: the log stays finite and exact zeros
// of synthetic images do not dominate the residual. Because the residual's amplitude is
// exp(log A − mean log A), the new spectrum is F · exp(−mean log A) (no phase computed).
// A non-finite map (NaN or Inf input) is output as zeros.
//
//   saliency:
//     plugin: saccade.saliency.spectral_residual
//     inputs: { image: gray_reference.reference }
//     params: { size: 64, mean_size: 3, blur_size: 7 }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <stdexcept>
#include <string>

namespace saccade::saliency {
namespace {

constexpr float kPowerFloor = 1e-8f;  // relative to the largest power: amplitude 1e-4

class SpectralResidual : public Node {
 public:
  static Description describe() {
    return Description("saccade.saliency.spectral_residual")
        .name("Spectral residual saliency")
        .version("1.0.0")
        .summary("Hou & Zhang's spectral residual saliency on a small square gray image")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "saliency", "attention"})
        .paper("X. Hou, L. Zhang. Saliency Detection: A Spectral Residual Approach. CVPR 2007; "
               "used as in R. Ratajczak et al., VISUAL 2016, Section III.D.1")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                     SACCADE_PIXEL_GRAY32F, SACCADE_PIXEL_RGB8,
                                     SACCADE_PIXEL_BGR8})
                   .doc("Image or map; color is converted to gray."))
        .output(Port::image("saliency", {SACCADE_PIXEL_GRAY32F})
                    .doc("Saliency map, size x size, in [0, 1]; all zero for a flat input."))
        .param(Param::Int("size", 64)
                   .range(8, 1024)
                   .unit("px")
                   .doc("Side of the square working image and of the output (paper: 64)."))
        .param(Param::Int("mean_size", 3)
                   .range(1, 15)
                   .doc("Odd size of the box mean over the log amplitude spectrum (paper: 3)."))
        .param(Param::Int("blur_size", 7)
                   .range(1, 31)
                   .unit("px")
                   .doc("Odd size of the Gaussian post-filter, 1 = none (paper: 7)."))
        .param(Param::Float("blur_sigma", 0.0)
                   .range(0.0, 100.0)
                   .unit("px")
                   .doc("Sigma of the post-filter; 0 = 0.3*((blur_size-1)/2-1)+0.8 (1.4 for 7)."))
        .param(Param::Float("flat_epsilon", 0.01)
                   .min(0.0)
                   .doc("Inputs whose standard deviation (input gray units, after resizing) is "
                        "not above this give an all-zero map."))
        .param(Param::Enum("interpolation", {"linear", "area"}, "linear")
                   .doc("Resizing filter: linear (fast, as OpenCV contrib) or area (averaging)."))
        .param(Param::Enum("normalize", {"minmax", "max"}, "minmax")
                   .doc("minmax: [min, max] -> [0, 1]; max: divide by the maximum."))
        .param(Param::Enum("magnitude", {"power", "amplitude"}, "power")
                   .doc("power: the squared magnitude of the inverse DFT (Hou & Zhang); "
                        "amplitude: its magnitude."));
  }

  explicit SpectralResidual(const Params& p)
      : size_(static_cast<int>(p.get_int("size"))),
        mean_size_(static_cast<int>(p.get_int("mean_size"))),
        blur_size_(static_cast<int>(p.get_int("blur_size"))),
        flat_epsilon_(p.get_float("flat_epsilon")),
        interpolation_(p.get_enum_label("interpolation") == "area" ? cv::INTER_AREA
                                                                   : cv::INTER_LINEAR),
        minmax_(p.get_enum_label("normalize") == "minmax"),
        amplitude_(p.get_enum_label("magnitude") == "amplitude") {
    if (mean_size_ % 2 == 0)
      throw std::invalid_argument("param 'mean_size' = " + std::to_string(mean_size_) +
                                  " must be odd (1, 3, 5, ... 15)");
    if (blur_size_ % 2 == 0)
      throw std::invalid_argument("param 'blur_size' = " + std::to_string(blur_size_) +
                                  " must be odd (1, 3, 5, ... 31)");
    double sigma = p.get_float("blur_sigma");
    if (sigma <= 0) sigma = 0.3 * ((blur_size_ - 1) * 0.5 - 1) + 0.8;
    // An explicit sigma: OpenCV would otherwise use fixed tables for sizes up to 7.
    kernel_ = cv::getGaussianKernel(blur_size_, sigma, CV_32F);
    const cv::Size s(size_, size_);
    gray_.create(s, CV_32FC1);
    power_.create(s, CV_32FC1);
    log_power_.create(s, CV_32FC1);
    gain_.create(s, CV_32FC1);
    blurred_.create(s, CV_32FC1);
  }

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    OutputImage out = ctx.alloc_image("saliency", uint32_t(size_), uint32_t(size_),
                                      SACCADE_PIXEL_GRAY32F);
    cv::Mat dst = cv_view(out);
    small_gray(in);
    cv::Scalar mean, stddev;
    cv::meanStdDev(gray_, mean, stddev);
    if (!(stddev[0] > flat_epsilon_)) {  // also NaN
      dst.setTo(0);
      return;
    }
    residual_map();
    write_normalized(dst);
  }

 private:
  // gray_ = the input as float gray, size × size.
  void small_gray(const ImageView& in) {
    const cv::Mat src = cv_view(in);
    const cv::Size target(size_, size_);
    const bool color = in.format() == SACCADE_PIXEL_RGB8 || in.format() == SACCADE_PIXEL_BGR8;
    const bool resize = src.size() != target;
    if (color) {
      if (resize) cv::resize(src, small_, target, 0, 0, interpolation_);
      cv::cvtColor(resize ? small_ : src, small8_,
                   in.format() == SACCADE_PIXEL_RGB8 ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
      small8_.convertTo(gray_, CV_32F);
    } else if (in.format() == SACCADE_PIXEL_GRAY32F) {
      if (resize)
        cv::resize(src, gray_, target, 0, 0, interpolation_);
      else
        src.copyTo(gray_);
    } else {
      if (resize) cv::resize(src, small_, target, 0, 0, interpolation_);
      (resize ? small_ : src).convertTo(gray_, CV_32F);
    }
  }

  // blurred_ = Gaussian(|IDFT(F · exp(−boxmean(log |F|)))|²) of gray_.
  void residual_map() {
    cv::dft(gray_, spectrum_, cv::DFT_COMPLEX_OUTPUT);
    const int n = size_;
    float peak = 0;
    for (int y = 0; y < n; ++y) {
      const cv::Vec2f* f = spectrum_.ptr<cv::Vec2f>(y);
      float* p = power_.ptr<float>(y);
      for (int x = 0; x < n; ++x) {
        p[x] = f[x][0] * f[x][0] + f[x][1] * f[x][1];
        peak = std::max(peak, p[x]);
      }
    }
    // Raise small amplitudes, keeping the phase (a zero gets phase 0, as numpy's angle(0)).
    const float floor = std::max(peak * kPowerFloor, FLT_MIN);
    for (int y = 0; y < n; ++y) {
      cv::Vec2f* f = spectrum_.ptr<cv::Vec2f>(y);
      float* p = power_.ptr<float>(y);
      for (int x = 0; x < n; ++x) {
        if (p[x] >= floor) continue;
        f[x] = p[x] > 0 ? f[x] * std::sqrt(floor / p[x]) : cv::Vec2f(std::sqrt(floor), 0.0f);
        p[x] = floor;
      }
    }
    cv::log(power_, log_power_);  // 2 · log amplitude
    cv::blur(log_power_, gain_, cv::Size(mean_size_, mean_size_), cv::Point(-1, -1),
             cv::BORDER_REPLICATE);
    gain_.convertTo(gain_, CV_32F, -0.5);  // −mean log amplitude
    cv::exp(gain_, gain_);
    for (int y = 0; y < n; ++y) {
      cv::Vec2f* f = spectrum_.ptr<cv::Vec2f>(y);
      const float* g = gain_.ptr<float>(y);
      for (int x = 0; x < n; ++x) f[x] *= g[x];
    }
    cv::dft(spectrum_, back_, cv::DFT_INVERSE | cv::DFT_SCALE);
    for (int y = 0; y < n; ++y) {
      const cv::Vec2f* b = back_.ptr<cv::Vec2f>(y);
      float* p = power_.ptr<float>(y);
      for (int x = 0; x < n; ++x) p[x] = b[x][0] * b[x][0] + b[x][1] * b[x][1];
      if (amplitude_)
        for (int x = 0; x < n; ++x) p[x] = std::sqrt(p[x]);
    }
    if (blur_size_ > 1)
      cv::sepFilter2D(power_, blurred_, CV_32F, kernel_, kernel_, cv::Point(-1, -1), 0,
                      cv::BORDER_REFLECT_101);
    else
      power_.copyTo(blurred_);
  }

  void write_normalized(cv::Mat& dst) const {
    double lo = 0, hi = 0;
    cv::minMaxLoc(blurred_, &lo, &hi);
    if (!minmax_) lo = 0;
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo)) {
      dst.setTo(0);
      return;
    }
    const float offset = float(lo), scale = float(1.0 / (hi - lo));
    for (int y = 0; y < size_; ++y) {
      const float* s = blurred_.ptr<float>(y);
      float* d = dst.ptr<float>(y);
      for (int x = 0; x < size_; ++x) d[x] = std::clamp((s[x] - offset) * scale, 0.0f, 1.0f);
    }
  }

  int size_, mean_size_, blur_size_;
  double flat_epsilon_;
  int interpolation_;
  bool minmax_, amplitude_;
  cv::Mat kernel_;
  // Reused between calls.
  cv::Mat small_, small8_, gray_, spectrum_, power_, log_power_, gain_, back_, blurred_;
};

}  // namespace

SACCADE_NODE_CLASS(spectral_residual_node, SpectralResidual)

}  // namespace saccade::saliency
