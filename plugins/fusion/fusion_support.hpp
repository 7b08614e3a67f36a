// Shared steps of the fusion nodes: turning an input map into a clean float map of the output's
// size (non-finite values → 0, resized), telling whether it carries anything (the paper skips
// all-zero biases), combining two maps and normalizing the result to [0, 1].
// The per-pixel steps are hand-written loops followed by a SIMD range pass for the next
// normalization: on 64×64 maps OpenCV's calls (cv::multiply, cv::minMaxLoc, convertTo) cost
// more than the arithmetic.
#pragma once

#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace saccade::fusion {

// saturate: the running result of a weighted sum is clipped to [0, 1] instead of rescaled, as
// saturating 8-bit arithmetic (cv::add on CV_8U) would; inputs are still divided by their max.
enum class Normalization { max, minmax, saturate };
inline const std::vector<std::string>& normalization_labels() {
  static const std::vector<std::string> labels = {"max", "minmax"};
  return labels;
}

inline const std::vector<std::string>& interpolation_labels() {
  static const std::vector<std::string> labels = {"linear", "area", "nearest"};
  return labels;
}
inline int interpolation_of(int64_t index) {
  constexpr int flags[] = {cv::INTER_LINEAR, cv::INTER_AREA, cv::INTER_NEAREST};
  return flags[index];
}

// Smallest and largest value of a map.
struct Range {
  float lo = std::numeric_limits<float>::infinity();
  float hi = -std::numeric_limits<float>::infinity();
  void add(float v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool nonzero() const { return lo != 0.0f || hi != 0.0f; }
};

// Range of a map, with OpenCV's universal intrinsics: the compiler does not vectorize float
// min/max reductions by itself (NaN and signed-zero rules), and cv::minMaxLoc costs more than
// the pass on 64×64 maps.
inline Range range_of(const cv::Mat& m) {
  Range r;
  for (int y = 0; y < m.rows; ++y) {
    const float* p = m.ptr<float>(y);
    int x = 0;
#if CV_SIMD128
    if (m.cols >= 4) {
      cv::v_float32x4 lo = cv::v_load(p), hi = lo;
      for (x = 4; x + 4 <= m.cols; x += 4) {
        const cv::v_float32x4 v = cv::v_load(p + x);
        lo = cv::v_min(lo, v);
        hi = cv::v_max(hi, v);
      }
      r.add(cv::v_reduce_min(lo));
      r.add(cv::v_reduce_max(hi));
    }
#endif
    for (; x < m.cols; ++x) r.add(p[x]);
  }
  return r;
}

// Copies `in` into `out` (CV_32F, same size) with NaN and ±Inf replaced by 0.
inline Range copy_finite(const ImageView& in, cv::Mat& out) {
  out.create(static_cast<int>(in.height()), static_cast<int>(in.width()), CV_32F);
  constexpr float finite_max = std::numeric_limits<float>::max();
  for (uint32_t y = 0; y < in.height(); ++y) {
    const float* s = in.row<float>(y);
    float* d = out.ptr<float>(static_cast<int>(y));
    // |v| ≤ max is false for NaN and ±Inf; written without branches so that it vectorizes.
    for (uint32_t x = 0; x < in.width(); ++x) d[x] = std::fabs(s[x]) <= finite_max ? s[x] : 0.0f;
  }
  return range_of(out);
}

// Rescales `m` in place to [0, 1], given its range. max: negative values are clipped to 0,
// then the map is divided by its maximum (0 stays 0, the absence of information). minmax: the
// smallest value becomes 0 and the largest 1. saturate: values are clipped to [0, 1], not
// scaled. Returns false (and leaves all zeros) when there is nothing to scale: max ≤ 0, or a
// flat map in minmax mode.
inline bool rescale(cv::Mat& m, Range r, Normalization mode) {
  if (mode == Normalization::saturate) {
    if (!(r.hi > 0)) {
      m.setTo(0.0f);
      return false;
    }
    for (int y = 0; y < m.rows; ++y) {
      float* p = m.ptr<float>(y);
      for (int x = 0; x < m.cols; ++x) p[x] = std::clamp(p[x], 0.0f, 1.0f);
    }
    return true;
  }
  const bool by_max = mode == Normalization::max;
  const float offset = by_max ? 0.0f : r.lo;
  const float span = by_max ? r.hi : r.hi - r.lo;
  if (!(span > 0)) {
    m.setTo(0.0f);
    return false;
  }
  const float k = 1.0f / span;
  for (int y = 0; y < m.rows; ++y) {
    float* p = m.ptr<float>(y);
    // Clamped: clips negatives in max mode and an ulp of rounding overshoot in both.
    for (int x = 0; x < m.cols; ++x) p[x] = std::clamp((p[x] - offset) * k, 0.0f, 1.0f);
  }
  return true;
}

// A clean map of `size` from input `in`, into `out` (through `scratch` when resizing);
// normalized when `normalize` is set. Returns false if the map carries nothing (all zero
// before or after resizing, or nothing left to scale); then `out` is unspecified.
inline bool prepare_input(const ImageView& in, cv::Size size, int interpolation, bool normalize,
                          Normalization mode, cv::Mat& scratch, cv::Mat& out) {
  const bool same_size = static_cast<int>(in.width()) == size.width &&
                         static_cast<int>(in.height()) == size.height;
  Range r = copy_finite(in, same_size ? out : scratch);
  if (!r.nonzero()) return false;
  if (!same_size) {
    cv::resize(scratch, out, size, 0, 0, interpolation);
    r = range_of(out);  // resizing can lose a lone non-zero pixel
    if (!r.nonzero()) return false;
  }
  return normalize ? rescale(out, r, mode) : true;
}

// acc = acc ⊙ f, returning the range of the result.
inline Range multiply_into(cv::Mat& acc, const cv::Mat& f) {
  for (int y = 0; y < acc.rows; ++y) {
    float* a = acc.ptr<float>(y);
    const float* b = f.ptr<float>(y);
    for (int x = 0; x < acc.cols; ++x) a[x] *= b[x];
  }
  return range_of(acc);
}

// acc = keep · acc + w · f, returning the range of the result.
inline Range add_weighted_into(cv::Mat& acc, float keep, const cv::Mat& f, float w) {
  for (int y = 0; y < acc.rows; ++y) {
    float* a = acc.ptr<float>(y);
    const float* b = f.ptr<float>(y);
    for (int x = 0; x < acc.cols; ++x) a[x] = keep * a[x] + w * b[x];
  }
  return range_of(acc);
}

// Names for the `used` vector's elements, written into a vector packet's names block.
inline void set_name(const saccade_vector_t& v, uint32_t index, const std::string& name) {
  if (!v.names) return;
  char* slot = v.names + static_cast<size_t>(index) * SACCADE_NAME_SIZE;
  const size_t n = std::min(name.size(), static_cast<size_t>(SACCADE_NAME_SIZE - 1));
  std::memcpy(slot, name.data(), n);
  slot[n] = '\0';
}

// ---- Shared by saccade.fusion.uniqueness and saccade.fusion.itti_normalize ------------------

// Copies `in` into `out` (CV_32F, same size) with NaN, ±Inf and negative values replaced by 0:
// the maps these nodes weigh are non-negative responses, and a negative value carries no
// saliency. Returns the range of the result.
inline Range copy_clipped(const ImageView& in, cv::Mat& out) {
  out.create(static_cast<int>(in.height()), static_cast<int>(in.width()), CV_32F);
  constexpr float finite_max = std::numeric_limits<float>::max();
  for (uint32_t y = 0; y < in.height(); ++y) {
    const float* s = in.row<float>(y);
    float* d = out.ptr<float>(static_cast<int>(y));
    // NaN compares false, so it becomes 0 too; written without branches so that it vectorizes.
    for (uint32_t x = 0; x < in.width(); ++x) d[x] = (s[x] > 0 && s[x] <= finite_max) ? s[x] : 0;
  }
  return range_of(out);
}

// A clipped copy of `in` at `size` in `out` (through `scratch` when resizing). Returns its
// range; `nonzero()` is false when it carries nothing (then `out` is unspecified).
inline Range prepare_clipped(const ImageView& in, cv::Size size, int interpolation,
                             cv::Mat& scratch, cv::Mat& out) {
  const bool same_size = static_cast<int>(in.width()) == size.width &&
                         static_cast<int>(in.height()) == size.height;
  Range r = copy_clipped(in, same_size ? out : scratch);
  if (!r.nonzero() || same_size) return r;
  cv::resize(scratch, out, size, 0, 0, interpolation);
  return range_of(out);  // resizing can lose a lone non-zero pixel
}

// Sets every element of `m` to zero; cv::Mat::setTo allocates a scalar buffer on each call.
inline void set_zero(cv::Mat& m) {
  for (int y = 0; y < m.rows; ++y) std::memset(m.ptr(y), 0, m.cols * m.elemSize());
}

// The local maxima of a map that count for the weighting, as used by both nodes.
struct Maxima {
  uint32_t count = 0;  // local maxima with value ≥ the threshold
  double sum = 0;      // sum of their values (one value per maximum, not per pixel)
};

// Finds the local maxima of `m` (CV_32F, values ≥ 0) with value ≥ `threshold` and > 0.
// A local maximum is a regional maximum: a set of 8-connected pixels of one value (a single
// pixel, or a plateau) whose every 8-neighbour outside the set, within the image, is lower. A
// plateau therefore counts once, a flat shoulder beside a higher pixel never, and pixels beyond
// the border are ignored (a peak on the border counts). `visited` and `stack` are scratch
// buffers reused across calls. Written by hand: OpenCV has no regional-maximum operation, and a
// 3×3 dilation alone would count every pixel of a plateau.
inline Maxima find_maxima(const cv::Mat& m, float threshold, cv::Mat& visited,
                          std::vector<cv::Point>& stack) {
  Maxima found;
  const int rows = m.rows, cols = m.cols;
  visited.create(m.size(), CV_8U);
  set_zero(visited);
  const float floor = std::max(threshold, std::numeric_limits<float>::denorm_min());
  // True if a pixel beside (x, y) within the image is higher than v.
  const auto has_higher_neighbour = [&](int x, int y, float v) {
    for (int yy = std::max(y - 1, 0); yy <= std::min(y + 1, rows - 1); ++yy) {
      const float* r = m.ptr<float>(yy);
      for (int xx = std::max(x - 1, 0); xx <= std::min(x + 1, cols - 1); ++xx)
        if (r[xx] > v) return true;
    }
    return false;
  };
  for (int y = 0; y < rows; ++y) {
    const float* row = m.ptr<float>(y);
    for (int x = 0; x < cols; ++x) {
      const float v = row[x];
      if (!(v >= floor) || visited.at<uint8_t>(y, x)) continue;
      // Cheap rejection of most pixels: a higher pixel to the left or right, then any.
      if ((x > 0 && row[x - 1] > v) || (x + 1 < cols && row[x + 1] > v)) continue;
      if (has_higher_neighbour(x, y, v)) continue;
      // Flood the plateau of value v through (x, y); it is a maximum if no pixel of it has a
      // higher neighbour.
      bool is_max = true;
      stack.clear();
      stack.emplace_back(x, y);
      visited.at<uint8_t>(y, x) = 1;
      while (!stack.empty()) {
        const cv::Point p = stack.back();
        stack.pop_back();
        if (is_max && has_higher_neighbour(p.x, p.y, v)) is_max = false;
        for (int yy = std::max(p.y - 1, 0); yy <= std::min(p.y + 1, rows - 1); ++yy) {
          const float* r = m.ptr<float>(yy);
          uint8_t* seen = visited.ptr<uint8_t>(yy);
          for (int xx = std::max(p.x - 1, 0); xx <= std::min(p.x + 1, cols - 1); ++xx)
            if (!seen[xx] && r[xx] == v) {
              seen[xx] = 1;
              stack.emplace_back(xx, yy);
            }
        }
      }
      if (is_max) {
        ++found.count;
        found.sum += v;
      }
    }
  }
  return found;
}

// How the sum of the weighted maps is scaled at the end (uniqueness and itti_normalize).
enum class FinalScale { inputs_max, one, none };
inline const std::vector<std::string>& final_scale_labels() {
  static const std::vector<std::string> labels = {"inputs_max", "one", "none"};
  return labels;
}

// Multiplies `m` in place by k.
inline void scale_into(cv::Mat& m, float k) {
  for (int y = 0; y < m.rows; ++y) {
    float* p = m.ptr<float>(y);
    for (int x = 0; x < m.cols; ++x) p[x] *= k;
  }
}

}  // namespace saccade::fusion
