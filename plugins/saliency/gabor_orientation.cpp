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
// scale costs four separable passes of 2 × 11 taps (eight for energy) and one box sum for the
// mean instead of four 121-tap 2-D passes: about a fifth of the work (correlation, borders
// reflected without repeating the edge, as OpenCV's BORDER_REFLECT_101). The passes share
// their horizontal halves (four row filters feed the four even responses and the box sum) and
// run by hand over buffers kept between calls: on the 91 × 53 and smaller scales,
// cv::sepFilter2D's set-up per call (a filter engine and its buffers, allocated every call)
// cost more than the filtering itself.
//
//   orientation:
//     plugin: saccade.saliency.gabor_orientation
//     inputs: { image: depth_image.image }
//     params: { scales: [2, 3, 4], wavelength: 6, sigma: 2.5 }
#include "pyramid.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::saliency {
namespace {

constexpr std::array<int, 4> kAngles = {0, 45, 90, 135};
constexpr std::array<const char*, 4> kPorts = {"o0", "o45", "o90", "o135"};

// dst[x] = Σ_i k[i] · src[x + i] for x in [0, n): one row of a correlation along x, src
// already padded by the kernel's radius on both sides.
void correlate_row(const float* src, const float* k, int taps, float* dst, int n) {
  int x = 0;
#if CV_SIMD128
  for (; x + 4 <= n; x += 4) {
    cv::v_float32x4 acc = cv::v_setzero_f32();
    for (int i = 0; i < taps; ++i) acc += cv::v_setall_f32(k[i]) * cv::v_load(src + x + i);
    cv::v_store(dst + x, acc);
  }
#endif
  for (; x < n; ++x) {
    float acc = 0;
    for (int i = 0; i < taps; ++i) acc += k[i] * src[x + i];
    dst[x] = acc;
  }
}

// dst[x] = Σ_i k[i] · rows[i][x] for x in [0, n): one output row of a correlation along y.
void correlate_column(const float* const* rows, const float* k, int taps, float* dst, int n) {
  int x = 0;
#if CV_SIMD128
  for (; x + 4 <= n; x += 4) {
    cv::v_float32x4 acc = cv::v_setzero_f32();
    for (int i = 0; i < taps; ++i) acc += cv::v_setall_f32(k[i]) * cv::v_load(rows[i] + x);
    cv::v_store(dst + x, acc);
  }
#endif
  for (; x < n; ++x) {
    float acc = 0;
    for (int i = 0; i < taps; ++i) acc += k[i] * rows[i][x];
    dst[x] = acc;
  }
}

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
    ones_ = cv::Mat::ones(size_, 1, CV_32F);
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
      Buffers& b = per_scale_[size_t(scale)];
      filter_scale(levels_[scale], b);
      for (size_t a = 0; a < 4; ++a)
        upsampler_.add(b.response[a], scale - scales_.front(), total_[a]);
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
  // Row filters (along x): the factors every response starts with, and the box sum's.
  enum Row { kG, kGc, kGcd, kGsd, kOnes, kGs, kRows };
  // A column filter (along y) of a row-filtered level: row filter, column filter, output.
  struct Pass {
    Row row;
    const cv::Mat* along_y;
    cv::Mat* out;
  };

  // Buffers of one scale, kept between calls (a scale's sizes do not change while the input's
  // do not, so nothing is reallocated).
  struct Buffers {
    std::array<cv::Mat, 6> row_pass;  // the row-filtered level, one per row filter
    std::array<cv::Mat, 4> even, odd, response;
    cv::Mat box, cc, ss, sc, cs, padded;
    std::vector<int> column_of, row_of;  // padded column / row -> column / row of the level
  };

  // b.response[a] = the rectified response of orientation a on `level`.
  void filter_scale(const cv::Mat& level, Buffers& b) {
    const int w = level.cols, h = level.rows, r = size_ / 2;
    const std::array<const cv::Mat*, kRows> along_x = {&g_, &gc_, &gcd_, &gsd_, &ones_, &gs_};
    const int rows_used = energy_ ? kRows : kGs;
    b.padded.create(1, w + 2 * r, CV_32FC1);
    float* pad = b.padded.ptr<float>();
    b.column_of.resize(size_t(w + 2 * r));
    for (int j = 0; j < w + 2 * r; ++j)
      b.column_of[size_t(j)] = cv::borderInterpolate(j - r, w, cv::BORDER_REFLECT_101);
    for (int k = 0; k < rows_used; ++k) b.row_pass[size_t(k)].create(h, w, CV_32FC1);
    for (int y = 0; y < h; ++y) {
      const float* src = level.ptr<float>(y);
      for (int j = 0; j < w + 2 * r; ++j) pad[j] = src[b.column_of[size_t(j)]];
      for (int k = 0; k < rows_used; ++k)
        correlate_row(pad, along_x[size_t(k)]->ptr<float>(), size_,
                      b.row_pass[size_t(k)].ptr<float>(y), w);
    }
    std::vector<Pass>& passes = passes_;
    passes.assign({{kG, &gc_, &b.even[0]},      // 0°: carrier along y
                   {kGc, &g_, &b.even[2]},      // 90°: carrier along x
                   {kGcd, &gcd_, &b.cc},        // c(x)c(y)
                   {kGsd, &gsd_, &b.ss},        // s(x)s(y)
                   {kOnes, &ones_, &b.box}});   // the box sum, for the kernels' means
    if (energy_)
      passes.insert(passes.end(), {{kG, &gs_, &b.odd[0]},
                                   {kGs, &g_, &b.odd[2]},
                                   {kGsd, &gcd_, &b.sc},    // s(x)c(y)
                                   {kGcd, &gsd_, &b.cs}});  // c(x)s(y)
    std::vector<const float*>& rows = row_ptrs_;
    rows.resize(size_t(size_));
    b.row_of.resize(size_t(h + 2 * r));
    for (int j = 0; j < h + 2 * r; ++j)
      b.row_of[size_t(j)] = cv::borderInterpolate(j - r, h, cv::BORDER_REFLECT_101);
    for (const Pass& p : passes) {
      p.out->create(h, w, CV_32FC1);
      const cv::Mat& in = b.row_pass[size_t(p.row)];
      for (int y = 0; y < h; ++y) {
        for (int i = 0; i < size_; ++i) rows[size_t(i)] = in.ptr<float>(b.row_of[size_t(y + i)]);
        correlate_column(rows.data(), p.along_y->ptr<float>(), size_, p.out->ptr<float>(y), w);
      }
    }
    cv::subtract(b.cc, b.ss, b.even[1]);
    cv::add(b.cc, b.ss, b.even[3]);
    for (size_t a = 0; a < 4; ++a)  // remove the mean, apply the gain
      cv::scaleAdd(b.box, -mean_[a], b.even[a], b.even[a]);
    if (energy_) {
      cv::add(b.sc, b.cs, b.odd[1]);       // sin(a(x + y))
      cv::subtract(b.sc, b.cs, b.odd[3]);  // sin(a(x − y))
      for (size_t a = 0; a < 4; ++a) {
        cv::magnitude(b.even[a], b.odd[a], b.response[a]);
        b.response[a].convertTo(b.response[a], CV_32F, gain_[a]);
      }
    } else {
      for (size_t a = 0; a < 4; ++a) {
        cv::absdiff(b.even[a], cv::Scalar::all(0), b.response[a]);
        b.response[a].convertTo(b.response[a], CV_32F, gain_[a]);
      }
    }
  }

  std::vector<int> scales_;
  bool energy_;
  int size_;
  cv::Mat g_, gc_, gs_, gcd_, gsd_, ones_;  // 1-D kernel factors (size_ × 1)
  std::array<float, 4> mean_{}, gain_{};
  pyramid::Gaussian levels_;
  std::array<cv::Mat, 4> total_;
  pyramid::Upsampler upsampler_;
  std::array<Buffers, pyramid::kMaxLevel + 1> per_scale_;
  std::vector<const float*> row_ptrs_;
  std::vector<Pass> passes_;
};

}  // namespace

SACCADE_NODE_CLASS(gabor_orientation_node, GaborOrientation)

}  // namespace saccade::saliency
