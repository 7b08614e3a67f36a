// saccade.saliency.center_surround — the intensity feature maps of BILAS (Frintrop et al., "A
// Bimodal Laser-Based Attention System", §4.1 and Fig. 4): a Gaussian pyramid of the image
// (pyramid.hpp), and at every center scale c and surround radius r the on-center-off-surround
// difference d_on = max(c − s, 0) and the off-center-on-surround difference d_off =
// max(s − c, 0), kept apart (Eqs. 2 and 3), where c is a pixel of that scale and s the mean of
// the (2r + 1)² box around it on the same scale. The maps of each kind are added across scales
// at the finest center scale (coarser ones bilinearly interpolated to it on the pyramid's grid,
// §4.2; pyramid.hpp) and divided by their number (the paper's "/6" for 3 centers × 2 radii).
//
// Ports: in `image` (GRAY8, GRAY16 or GRAY32F; taken as GRAY8 / 255, GRAY16 / 65535, GRAY32F
//        as is, which must be finite) → out `on_off` and `off_on` (GRAY32F, the size of scale
//        min(centers), ≥ 0, in those units: contrasts).
// Params:
//   centers  float list of whole numbers in [0, 8], 1–6 entries (default [2, 3, 4]): center
//            scales; the pyramid is built up to the largest (5 scales 0–4 by default)
//   radii    float list of whole numbers in [1, 31] px, 1–4 entries (default [3, 7]): surround
//            radii on the center's scale
//   mode     enum on_off|abs (default on_off). abs: the NVT's |c − s| (Itti et al.), summed the
//            same way, on `on_off`, with `off_on` all 0 — the combination the paper argues
//            against (§4.1, Fig. 5), for comparisons
// Surround: the box is clipped at the image border and s is the mean of the pixels inside it
// (a box sum with zero border, divided by the number of pixels inside), so no
// mirrored pixels count twice on the small coarse scales (23 × 14 at scale 4 of a 361 × 211
// scan, next to a 15 × 15 box). The box includes the center pixel; leaving it out would only
// scale each difference by n / (n − 1), n the box's pixel count ((2r + 1)² inside the image).
//
//   intensity:
//     plugin: saccade.saliency.center_surround
//     inputs: { image: depth_image.image }
//     params: { centers: [2, 3, 4], radii: [3, 7], mode: on_off }
#include "pyramid.hpp"

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::saliency {
namespace {

// on += max(c − s, 0), off += max(s − c, 0) with s = sum · inv_count, over one row; or, for
// abs, on += |c − s|. SIMD through OpenCV's universal intrinsics (one pass instead of five
// OpenCV calls over temporaries).
void accumulate_row(const float* c, const float* sum, const float* inv_count, float* on,
                    float* off, int n, bool abs_mode) {
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 zero = cv::v_setzero_f32();
  for (; x + 4 <= n; x += 4) {
    const cv::v_float32x4 d = cv::v_load(c + x) - cv::v_load(sum + x) * cv::v_load(inv_count + x);
    if (abs_mode) {
      cv::v_store(on + x, cv::v_load(on + x) + cv::v_abs(d));
    } else {
      cv::v_store(on + x, cv::v_load(on + x) + cv::v_max(d, zero));
      cv::v_store(off + x, cv::v_load(off + x) + cv::v_max(zero - d, zero));
    }
  }
#endif
  for (; x < n; ++x) {
    const float d = c[x] - sum[x] * inv_count[x];
    if (abs_mode) {
      on[x] += std::abs(d);
    } else {
      on[x] += std::max(d, 0.0f);
      off[x] += std::max(-d, 0.0f);
    }
  }
}

// sum = the (2r + 1)² box sum around every pixel of src, pixels beyond the border counting 0,
// as running sums in double (the precision cv::boxFilter sums float images in). Written by
// hand: cv::boxFilter builds a filter engine and allocates its buffers on every call (60
// allocations a call at 3 scales × 2 radii). rows (CV_64F, src's size) and column (the sums
// of one output row) are buffers kept by the caller.
void box_sum(const cv::Mat& src, int r, cv::Mat& rows, std::vector<double>& column,
             cv::Mat& sum) {
  const int w = src.cols, h = src.rows;
  rows.create(h, w, CV_64FC1);
  sum.create(h, w, CV_32FC1);
  for (int y = 0; y < h; ++y) {  // along x
    const float* in = src.ptr<float>(y);
    double* out = rows.ptr<double>(y);
    double run = 0;
    for (int x = 0; x < std::min(r, w); ++x) run += in[x];
    for (int x = 0; x < w; ++x) {
      if (x + r < w) run += in[x + r];
      if (x - r - 1 >= 0) run -= in[x - r - 1];
      out[x] = run;
    }
  }
  column.assign(size_t(w), 0.0);  // along y: column[x] = Σ rows[y − r .. y + r][x]
  for (int y = 0; y < std::min(r, h); ++y) {
    const double* in = rows.ptr<double>(y);
    for (int x = 0; x < w; ++x) column[size_t(x)] += in[x];
  }
  for (int y = 0; y < h; ++y) {
    if (y + r < h) {
      const double* in = rows.ptr<double>(y + r);
      for (int x = 0; x < w; ++x) column[size_t(x)] += in[x];
    }
    if (y - r - 1 >= 0) {
      const double* in = rows.ptr<double>(y - r - 1);
      for (int x = 0; x < w; ++x) column[size_t(x)] -= in[x];
    }
    float* out = sum.ptr<float>(y);
    for (int x = 0; x < w; ++x) out[x] = float(column[size_t(x)]);
  }
}

class CenterSurround : public Node {
 public:
  static Description describe() {
    return Description("saccade.saliency.center_surround")
        .name("Center-surround intensity maps")
        .version("1.0.0")
        .summary("On-off and off-on center-surround differences over a Gaussian pyramid, "
                 "added across scales")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "saliency", "attention", "pyramid"})
        .paper("S. Frintrop, E. Rome, A. Nuechter, H. Surmann. A Bimodal Laser-Based Attention "
               "System. Computer Vision and Image Understanding 100(1-2), 2005, Section 4.1, "
               "Eqs. 2-3, Fig. 4")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                     SACCADE_PIXEL_GRAY32F})
                   .doc("Gray image: GRAY8 / 255, GRAY16 / 65535, GRAY32F as is (finite)."))
        .output(Port::image("on_off", {SACCADE_PIXEL_GRAY32F})
                    .doc("Mean over centers and radii of max(c - s, 0) (bright on dark) at scale "
                         "min(centers); |c - s| in mode abs."))
        .output(Port::image("off_on", {SACCADE_PIXEL_GRAY32F})
                    .doc("Mean over centers and radii of max(s - c, 0) (dark on bright); all 0 in "
                         "mode abs."))
        .param(Param::FloatList("centers", {2, 3, 4})
                   .count(1, 6)
                   .doc("Center scales, whole numbers 0-8 (paper: 2, 3, 4); the output has the "
                        "size of the smallest."))
        .param(Param::FloatList("radii", {3, 7})
                   .count(1, 4)
                   .unit("px")
                   .doc("Surround radii on the center's scale, whole numbers 1-31 (paper: 3, "
                        "7)."))
        .param(Param::Enum("mode", {"on_off", "abs"}, "on_off")
                   .doc("on_off: the two differences apart (BILAS); abs: |c - s| on on_off, as "
                        "the NVT."));
  }

  explicit CenterSurround(const Params& p)
      : centers_(pyramid::whole_numbers(p, "centers", 0, pyramid::kMaxLevel)),
        radii_(pyramid::whole_numbers(p, "radii", 1, 31)),
        abs_(p.get_enum_label("mode") == "abs"),
        per_scale_(centers_.size()) {}

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    const cv::Size out_size =
        pyramid::Gaussian::size_at(int(in.width()), int(in.height()), centers_.front());
    OutputImage on_out = ctx.alloc_image("on_off", uint32_t(out_size.width),
                                         uint32_t(out_size.height), SACCADE_PIXEL_GRAY32F);
    OutputImage off_out = ctx.alloc_image("off_on", uint32_t(out_size.width),
                                          uint32_t(out_size.height), SACCADE_PIXEL_GRAY32F);
    if (in.width() != width_ || in.height() != height_) prepare(in.width(), in.height());
    levels_.build(in, centers_.back());

    total_on_.setTo(0);
    total_off_.setTo(0);
    for (size_t k = 0; k < centers_.size(); ++k) {
      Scale& s = per_scale_[k];
      const cv::Mat& center = levels_[centers_[k]];
      s.on.setTo(0);
      s.off.setTo(0);
      for (size_t r = 0; r < radii_.size(); ++r) {
        box_sum(center, radii_[r], row_sums_[k], column_, sum_[k]);
        for (int y = 0; y < center.rows; ++y)
          accumulate_row(center.ptr<float>(y), sum_[k].ptr<float>(y),
                         s.inv_count[r].ptr<float>(y), s.on.ptr<float>(y), s.off.ptr<float>(y),
                         center.cols, abs_);
      }
      const int octaves = centers_[k] - centers_.front();
      upsampler_.add(s.on, octaves, total_on_);
      if (!abs_) upsampler_.add(s.off, octaves, total_off_);
    }
    const double mean = 1.0 / double(centers_.size() * radii_.size());
    cv::Mat on_dst = cv_view(on_out), off_dst = cv_view(off_out);
    total_on_.convertTo(on_dst, CV_32F, mean);
    total_off_.convertTo(off_dst, CV_32F, mean);
    if (!same_buffer(on_dst, on_out) || !same_buffer(off_dst, off_out))
      throw Error(SACCADE_ERROR_INTERNAL, "center_surround: OpenCV reallocated an output");
  }

 private:
  struct Scale {
    cv::Mat on, off;                     // sums over the radii at this scale
    std::vector<cv::Mat> inv_count;      // per radius: 1 / (pixels of the clipped box)
  };

  // Buffers and the clipped boxes' pixel counts for a new input size.
  void prepare(uint32_t width, uint32_t height) {
    width_ = width;
    height_ = height;
    const cv::Size finest = pyramid::Gaussian::size_at(int(width), int(height), centers_.front());
    total_on_.create(finest, CV_32FC1);
    total_off_.create(finest, CV_32FC1);
    sum_.resize(centers_.size());
    row_sums_.resize(centers_.size());
    for (size_t k = 0; k < centers_.size(); ++k) {
      const cv::Size size = pyramid::Gaussian::size_at(int(width), int(height), centers_[k]);
      Scale& s = per_scale_[k];
      s.on.create(size, CV_32FC1);
      s.off.create(size, CV_32FC1);
      s.inv_count.resize(radii_.size());
      for (size_t r = 0; r < radii_.size(); ++r) {
        // The count is separable: (pixels of the row span) × (pixels of the column span).
        auto span = [rad = radii_[r]](int i, int n) {
          return std::min(i + rad, n - 1) - std::max(i - rad, 0) + 1;
        };
        s.inv_count[r].create(size, CV_32FC1);
        for (int y = 0; y < size.height; ++y) {
          float* row = s.inv_count[r].ptr<float>(y);
          for (int x = 0; x < size.width; ++x)
            row[x] = 1.0f / float(span(x, size.width) * span(y, size.height));
        }
      }
    }
  }

  std::vector<int> centers_, radii_;
  bool abs_;
  uint32_t width_ = 0, height_ = 0;
  pyramid::Gaussian levels_;
  std::vector<Scale> per_scale_;
  std::vector<cv::Mat> sum_;            // box sums, one buffer per scale
  std::vector<cv::Mat> row_sums_;       // their sums along x (double), one per scale
  std::vector<double> column_;
  pyramid::Upsampler upsampler_;
  cv::Mat total_on_, total_off_;  // reused between calls
};

}  // namespace

SACCADE_NODE_CLASS(center_surround_node, CenterSurround)

}  // namespace saccade::saliency
