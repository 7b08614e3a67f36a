// saccade.motion.coarse_blobs — coarse 3D motion of Ratajczak et al. 2016 §III.D.4: gray and
// depth frames (the reference images) subsampled to size × size, the absolute differences of
// consecutive frames of each, their mean, averaged over kernel × kernel pixels (the paper's
// Eq. 2, "applied on the subsampled reference images"), binarized at `fraction` of its maximum; connected
// blobs of at least `min_area` pixels; each blob's centroid becomes a vertical Gaussian band
// (exp(−(x − cx)²/(2σ²)) over the whole height) whose width depends on the mean depth of the
// 3 × 3 neighbourhood of the centroid — nearer is wider. Only computed when fine motion was
// detected (`gate`).
//
// Ports: in `gray` (GRAY8, GRAY16, GRAY32F), in `depth` (DEPTH16 in mm; DEPTH32F or GRAY32F in
//        metres; 0 / NaN = no reading), in `gate` (vector, optional: element 0 is a detection
//        flag, e.g. the `detected` output of saccade.motion.mean_abs_diff)
//        → out `bias` (GRAY32F, size × size, in [0, 1]),
//          out `detected` (vector [detected, blobs], named: 1 if at least one blob was kept).
// Params:
//   size           int px in [8, 512], side of the working maps and the output (default 64)
//   gray_range     float > 0, gray units of full scale (default 255: GRAY8, or GRAY32F gray
//                  references in 0–255 units)
//   depth_range    float m > 0 (default 6.0)
//                  The two differences are made comparable as fractions of their full scale:
//                  |Δgray| / gray_range and |Δdepth| / depth_range, both in [0, 1].
//   kernel         int px in [1, 63], odd: side of Eq. 2's box mean over the mean difference
//                  (default 7, the paper's N = 7; 1 = no mean). At 64 × 64 the difference of a
//                  walking person is a pair of thin edges; the mean joins them into one blob.
//   fraction       float in [0, 1]: pixels of the mean difference above fraction × its
//                  maximum form the blobs (default 0.6, the paper's 60 %)
//   min_area       int px ≥ 1: smaller blobs are dropped (default 40, the paper's 40 pixels)
//   sigma_at_1m    float px·m > 0: the band's σ = sigma_at_1m / depth (default 6.5: a 0.45 m
//                  wide person spans about 4σ at any distance on a 64-px map of a 58° wide view)
//   sigma_min      float px > 0 (default 1), sigma_max float px (default 16): σ is clamped
//   shape          enum band|blob (default band). band: the vertical Gaussian read as the sound
//                  bias's, a column over the whole height; blob: the centroid convolved with a
//                  2D Gaussian, σ across as for the band and σ_y = sigma_y_at_1m / depth.
//   sigma_y_at_1m  float px·m > 0 (default 32: a 1.7 m person spans about 4σ_y on a 64-px map
//                  of a 45° high view); only with shape blob, clamped below by sigma_min
//   interpolation  enum area|linear (default area). area: each cell the mean of the pixels
//                  under it, depth holes left out; linear: gray bilinear and depth nearest
//                  (fast; never blends a reading with a hole). An input already at size ×
//                  size is used as is.
// Details: a depth difference counts only where both frames have a reading (holes appearing
// or vanishing are not motion). Blobs are 8-connected (cv::connectedComponentsWithStats). The
// centroid's depth is the mean of the readings in its 3 × 3 neighbourhood (clipped to the map);
// with none there, the mean of the blob's readings; with none at all, depth_range / 2. Bands of
// several blobs add up (the centroid image convolved with the band), then the result is divided
// by its maximum. The paper thresholds at "60 % of the maximal possible value"; since its maps
// are normalized after each step, that is 60 % of the maximum here.
// The output is all zero when: the first frame (after reset or a change of size or format of
// either input), the gate is connected and its element 0 is below 0.5 (or NaN, or the vector is
// empty), nothing changed, or no blob is large enough. The previous frames are updated in every
// case, so an opened gate compares consecutive frames. Blobs of shape blob add up too, and the
// sum is divided by its maximum.
//
//   coarse_motion:
//     plugin: saccade.motion.coarse_blobs
//     inputs: { gray: gray_reference.reference, depth: depth_reference.reference,
//               gate: fine_motion.detected }
//     params: { size: 64, fraction: 0.6, min_area: 40 }
#include "../saliency/area_mean.hpp"

#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::motion {
namespace {

void set_blob_name(const saccade_vector_t& v, uint32_t index, const char* name) {
  if (v.names)
    std::strncpy(v.names + size_t(index) * SACCADE_NAME_SIZE, name, SACCADE_NAME_SIZE - 1);
}

bool reading(float metres) { return metres > 0 && std::isfinite(metres); }

class CoarseBlobs : public Node {
 public:
  static Description describe() {
    return Description("saccade.motion.coarse_blobs")
        .name("Coarse 3D motion blobs")
        .version("1.0.0")
        .summary("Blobs of gray+depth frame differences at 64x64, as vertical Gaussian bands "
                 "sized by depth")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"image", "depth", "motion"})
        .paper("R. Ratajczak, D. Pellerin, Q. Labourey, C. Garbay. A Fast Audiovisual Attention "
               "Model for Human Detection and Localization on a Companion Robot. VISUAL 2016, "
               "Section III.D.4")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("gray", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16,
                                    SACCADE_PIXEL_GRAY32F})
                   .doc("Gray frame (e.g. the gray reference image)."))
        .input(Port::image("depth", {SACCADE_PIXEL_DEPTH16, SACCADE_PIXEL_DEPTH32F,
                                     SACCADE_PIXEL_GRAY32F})
                   .doc("Depth frame: DEPTH16 in mm, DEPTH32F or GRAY32F in metres."))
        .input(Port::of("gate", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("Fine motion flag (element 0 >= 0.5 = detected); when connected and "
                        "not detected, the output is all zero."))
        .output(Port::image("bias", {SACCADE_PIXEL_GRAY32F})
                    .doc("Coarse motion bias, size x size, in [0, 1]: vertical Gaussian bands "
                         "at the blobs' centroids."))
        .output(Port::of("detected", SACCADE_TYPE_VECTOR)
                    .doc("[detected (1/0), number of blobs kept]."))
        .param(Param::Int("size", 64)
                   .range(8, 512)
                   .unit("px")
                   .doc("Side of the working maps and of the output (paper: 64)."))
        .param(Param::Float("gray_range", 255.0)
                   .range(1e-6, 1e9)
                   .doc("Full scale of the gray input; |gray difference| is divided by it."))
        .param(Param::Float("depth_range", 6.0)
                   .range(1e-3, 100.0)
                   .unit("m")
                   .doc("Full scale of depth; |depth difference| in m is divided by it."))
        .param(Param::Int("kernel", 7)
                   .range(1, 63)
                   .unit("px")
                   .doc("Odd side of the box mean over the mean difference (paper's Eq. 2: "
                        "N = 7; 1 = none)."))
        .param(Param::Float("fraction", 0.6)
                   .range(0.0, 1.0)
                   .step(0.05)
                   .doc("Binarization threshold as a fraction of the maximum (paper: 0.6)."))
        .param(Param::Int("min_area", 40)
                   .range(1, 1 << 20)
                   .unit("px")
                   .doc("Smallest blob kept, in map pixels (paper: 40)."))
        .param(Param::Float("sigma_at_1m", 6.5)
                   .range(1e-3, 1e4)
                   .unit("px*m")
                   .doc("Band sigma = sigma_at_1m / depth of the centroid (nearer = wider)."))
        .param(Param::Float("sigma_min", 1.0)
                   .range(1e-3, 1e4)
                   .unit("px")
                   .doc("Smallest band sigma."))
        .param(Param::Float("sigma_max", 16.0)
                   .range(1e-3, 1e4)
                   .unit("px")
                   .doc("Largest band sigma."))
        .param(Param::Enum("interpolation", {"area", "linear"}, "area")
                   .doc("Subsampling: area means (depth holes left out) or linear gray with "
                        "nearest depth (fast)."))
        .param(Param::Enum("shape", {"band", "blob"}, "band")
                   .doc("band: a Gaussian profile across x over the whole height; blob: a 2D "
                        "Gaussian at the centroid, taller than wide (sigma_y_at_1m)."))
        .param(Param::Float("sigma_y_at_1m", 32.0)
                   .range(1e-3, 1e4)
                   .unit("px*m")
                   .doc("shape blob: vertical sigma = sigma_y_at_1m / depth of the centroid."));
  }

  explicit CoarseBlobs(const Params& p)
      : size_(static_cast<int>(p.get_int("size"))),
        gray_range_(static_cast<float>(p.get_float("gray_range"))),
        depth_range_(static_cast<float>(p.get_float("depth_range"))),
        kernel_(static_cast<int>(p.get_int("kernel"))),
        fraction_(static_cast<float>(p.get_float("fraction"))),
        min_area_(static_cast<int>(p.get_int("min_area"))),
        sigma_at_1m_(static_cast<float>(p.get_float("sigma_at_1m"))),
        sigma_min_(static_cast<float>(p.get_float("sigma_min"))),
        sigma_max_(static_cast<float>(p.get_float("sigma_max"))),
        area_(p.get_enum_label("interpolation") == "area"),
        blob_(p.get_enum_label("shape") == "blob"),
        sigma_y_at_1m_(static_cast<float>(p.get_float("sigma_y_at_1m"))) {
    if (kernel_ % 2 == 0)
      throw std::invalid_argument("param 'kernel' = " + std::to_string(kernel_) +
                                  " must be odd (1, 3, 5, ... 63)");
    if (sigma_min_ > sigma_max_)
      throw std::invalid_argument("param 'sigma_min' = " + std::to_string(sigma_min_) +
                                  " is larger than 'sigma_max' = " + std::to_string(sigma_max_));
    const cv::Size s(size_, size_);
    for (cv::Mat* m : {&gray_, &depth_, &previous_gray_, &previous_depth_, &mean_})
      m->create(s, CV_32FC1);
    binary_.create(s, CV_8UC1);
    profile_.assign(size_t(size_), 0.0f);
    across_.assign(size_t(size_), 0.0f);
  }

  void reset() { have_previous_ = false; }

  void process(Context& ctx) {
    const ImageView gray = ctx.image("gray");
    const ImageView depth = ctx.image("depth");
    const Input gate = ctx.input("gate");
    bool gated_off = false;
    if (gate.present()) {
      const saccade_vector_t& flag = gate.latest().vector();
      gated_off = !(flag.count > 0 && flag.data && flag.data[0] >= 0.5f);  // NaN: off
    }

    OutputImage out =
        ctx.alloc_image("bias", uint32_t(size_), uint32_t(size_), SACCADE_PIXEL_GRAY32F);
    cv::Mat dst = cv_view(out);
    small_gray(gray);
    small_depth(depth);
    const Shape shape{gray.width(), gray.height(), gray.format(),
                      depth.width(), depth.height(), depth.format()};
    if (have_previous_ && !(shape == previous_shape_)) {
      info("input size or format changed; restarting from this frame");
      have_previous_ = false;
    }
    int blobs = 0;
    if (have_previous_ && !gated_off)
      blobs = draw_bands(dst);
    else
      dst.setTo(0);
    std::swap(gray_, previous_gray_);
    std::swap(depth_, previous_depth_);
    previous_shape_ = shape;
    have_previous_ = true;

    Output<saccade_vector_t> detected = ctx.alloc_vector("detected", 2, true);
    detected->data[0] = blobs > 0 ? 1.0f : 0.0f;
    detected->data[1] = float(blobs);
    set_blob_name(*detected, 0, "detected");
    set_blob_name(*detected, 1, "blobs");
  }

 private:
  struct Shape {
    uint32_t gray_width = 0, gray_height = 0;
    int32_t gray_format = 0;
    uint32_t depth_width = 0, depth_height = 0;
    int32_t depth_format = 0;
    bool operator==(const Shape&) const = default;
  };

  // gray_ = the gray input at size × size, float in its units.
  void small_gray(const ImageView& in) {
    const cv::Mat src = cv_view(in);
    const cv::Size s(size_, size_);
    if (src.size() == s) {  // already at size: no resampling
      src.convertTo(gray_, CV_32F);
      return;
    }
    if (!area_) {
      cv::resize(src, resized_, s, 0, 0, cv::INTER_LINEAR);
      resized_.convertTo(gray_, CV_32F);
      return;
    }
    auto all = [](auto) { return true; };
    auto as_float = [](auto v) { return float(v); };
    switch (in.format()) {
      case SACCADE_PIXEL_GRAY8:
        gray_down_.run<uint8_t>(src, gray_, s, 0.0f, all, as_float);
        break;
      case SACCADE_PIXEL_GRAY16:
        gray_down_.run<uint16_t>(src, gray_, s, 0.0f, all, as_float);
        break;
      default: gray_down_.run<float>(src, gray_, s, 0.0f, all, as_float); break;
    }
  }

  // depth_ = the depth input at size × size in metres, 0 = no reading.
  void small_depth(const ImageView& in) {
    const cv::Mat src = cv_view(in);
    const cv::Size s(size_, size_);
    const bool mm = in.format() == SACCADE_PIXEL_DEPTH16;
    if (area_ && src.size() != s) {
      if (mm)
        depth_down_.run<uint16_t>(
            src, depth_, s, 0.0f, [](uint16_t v) { return v != 0; },
            [](uint16_t v) { return float(v) * 0.001f; });
      else
        depth_down_.run<float>(src, depth_, s, 0.0f, reading, [](float v) { return v; });
      return;
    }
    // Nearest, or already at size: one pixel per cell.
    const cv::Mat* cells = &src;
    if (src.size() != s) {
      cv::resize(src, resized_, s, 0, 0, cv::INTER_NEAREST);
      cells = &resized_;
    }
    for (int y = 0; y < size_; ++y) {
      float* d = depth_.ptr<float>(y);
      if (mm) {
        const uint16_t* r = cells->ptr<uint16_t>(y);
        for (int x = 0; x < size_; ++x) d[x] = float(r[x]) * 0.001f;
      } else {
        const float* r = cells->ptr<float>(y);
        for (int x = 0; x < size_; ++x) d[x] = reading(r[x]) ? r[x] : 0.0f;
      }
    }
  }

  // The bands of the blobs of the current difference into dst; returns the number of blobs.
  int draw_bands(cv::Mat& dst) {
    float peak = 0;
    for (int y = 0; y < size_; ++y) {
      const float* g = gray_.ptr<float>(y);
      const float* pg = previous_gray_.ptr<float>(y);
      const float* d = depth_.ptr<float>(y);
      const float* pd = previous_depth_.ptr<float>(y);
      float* m = mean_.ptr<float>(y);
      for (int x = 0; x < size_; ++x) {
        const float dg = std::abs(g[x] - pg[x]) / gray_range_;
        const float dd = d[x] > 0 && pd[x] > 0 ? std::abs(d[x] - pd[x]) / depth_range_ : 0.0f;
        m[x] = 0.5f * (dg + dd);
      }
    }
    // Border cells average the mirrored neighbourhood, as in saccade.motion.mean_abs_diff.
    if (kernel_ > 1) cv::boxFilter(mean_, mean_, CV_32F, cv::Size(kernel_, kernel_));
    for (int y = 0; y < size_; ++y) {
      const float* m = mean_.ptr<float>(y);
      for (int x = 0; x < size_; ++x)
        if (m[x] > peak) peak = m[x];  // NaN compares false
    }
    dst.setTo(0);
    if (!(peak > 0) || !std::isfinite(peak)) return 0;
    const float t = fraction_ * peak;
    for (int y = 0; y < size_; ++y) {
      const float* m = mean_.ptr<float>(y);
      uint8_t* b = binary_.ptr<uint8_t>(y);
      for (int x = 0; x < size_; ++x) b[x] = m[x] > t ? 255 : 0;
    }
    const int labels =
        cv::connectedComponentsWithStats(binary_, labels_, stats_, centroids_, 8, CV_32S);
    std::fill(profile_.begin(), profile_.end(), 0.0f);
    int kept = 0;
    for (int k = 1; k < labels; ++k) {
      if (stats_.at<int>(k, cv::CC_STAT_AREA) < min_area_) continue;
      ++kept;
      const double cx = centroids_.at<double>(k, 0), cy = centroids_.at<double>(k, 1);
      const float metres = centroid_depth(k, int(std::lround(cx)), int(std::lround(cy)));
      const float sigma = std::clamp(sigma_at_1m_ / metres, sigma_min_, sigma_max_);
      const float inv = 1.0f / (2.0f * sigma * sigma);
      if (blob_) {  // separable: the across profile times the vertical one
        const float sy = std::max(sigma_y_at_1m_ / metres, sigma_min_);
        const float inv_y = 1.0f / (2.0f * sy * sy);
        for (int x = 0; x < size_; ++x) {
          const float u = float(x - cx);
          across_[size_t(x)] = std::exp(-u * u * inv);
        }
        for (int y = 0; y < size_; ++y) {
          const float v = float(y - cy);
          const float gy = std::exp(-v * v * inv_y);
          float* d = dst.ptr<float>(y);
          for (int x = 0; x < size_; ++x) d[x] += gy * across_[size_t(x)];
        }
        continue;
      }
      for (int x = 0; x < size_; ++x) {
        const float u = float(x - cx);
        profile_[size_t(x)] += std::exp(-u * u * inv);
      }
    }
    if (kept == 0) return 0;
    if (blob_) {
      double lo = 0, hi = 0;
      cv::minMaxLoc(dst, &lo, &hi);
      if (hi > 0) dst *= float(1.0 / hi);
      return kept;
    }
    const float top = *std::max_element(profile_.begin(), profile_.end());
    for (float& v : profile_) v /= top;
    for (int y = 0; y < size_; ++y)
      std::memcpy(dst.ptr<float>(y), profile_.data(), size_t(size_) * sizeof(float));
    return kept;
  }

  // Mean depth of the readings around (x, y); else of blob k's readings; else depth_range / 2.
  float centroid_depth(int k, int x, int y) const {
    float sum = 0;
    int n = 0;
    for (int v = std::max(y - 1, 0); v <= std::min(y + 1, size_ - 1); ++v)
      for (int u = std::max(x - 1, 0); u <= std::min(x + 1, size_ - 1); ++u)
        if (const float d = depth_.at<float>(v, u); d > 0) sum += d, ++n;
    if (n > 0) return sum / float(n);
    for (int v = 0; v < size_; ++v)
      for (int u = 0; u < size_; ++u)
        if (labels_.at<int>(v, u) == k)
          if (const float d = depth_.at<float>(v, u); d > 0) sum += d, ++n;
    return n > 0 ? sum / float(n) : 0.5f * depth_range_;
  }

  int size_;
  float gray_range_, depth_range_;
  int kernel_;
  float fraction_;
  int min_area_;
  float sigma_at_1m_, sigma_min_, sigma_max_;
  bool area_;
  bool blob_;
  float sigma_y_at_1m_;
  bool have_previous_ = false;
  Shape previous_shape_;
  area_mean::Downsampler gray_down_, depth_down_;
  // Reused between calls.
  cv::Mat resized_, gray_, depth_, previous_gray_, previous_depth_, mean_, binary_;
  cv::Mat labels_, stats_, centroids_;
  std::vector<float> profile_;
  std::vector<float> across_;  // shape blob: one blob's profile across x
};

}  // namespace

SACCADE_NODE_CLASS(coarse_blobs_node, CoarseBlobs)

}  // namespace saccade::motion
