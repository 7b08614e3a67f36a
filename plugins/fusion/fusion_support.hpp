// Shared steps of the fusion nodes: turning an input map into a clean float map of the output's
// size (non-finite values → 0, resized), telling whether it carries anything (the paper skips
// all-zero biases), and normalizing a map to [0, 1].
#pragma once

#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

namespace saccade::fusion {

enum class Normalization { max, minmax };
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

// Copies `in` into `clean` (CV_32F, same size) with NaN and ±Inf replaced by 0, and returns
// whether any value is non-zero. Hand-written: cv::patchNaNs leaves Inf and works in place
// only, and the input packet is read-only.
inline bool copy_finite(const ImageView& in, cv::Mat& clean) {
  clean.create(static_cast<int>(in.height()), static_cast<int>(in.width()), CV_32F);
  bool nonzero = false;
  for (uint32_t y = 0; y < in.height(); ++y) {
    const float* s = in.row<float>(y);
    float* d = clean.ptr<float>(static_cast<int>(y));
    for (uint32_t x = 0; x < in.width(); ++x) {
      const float v = std::isfinite(s[x]) ? s[x] : 0.0f;
      d[x] = v;
      nonzero = nonzero || v != 0.0f;
    }
  }
  return nonzero;
}

// Rescales `m` (CV_32F) in place to [0, 1]. max: negative values are clipped to 0, then the
// map is divided by its maximum (0 stays 0, the absence of information). minmax: the smallest
// value becomes 0 and the largest 1. A map with nothing to scale (max ≤ 0, or flat in minmax
// mode) becomes all zeros.
inline void normalize_map(cv::Mat& m, Normalization mode) {
  double lo = 0, hi = 0;
  if (mode == Normalization::max) {
    cv::threshold(m, m, 0.0, 0.0, cv::THRESH_TOZERO);
    cv::minMaxLoc(m, nullptr, &hi);
    if (hi > 0) {
      m.convertTo(m, CV_32F, 1.0 / hi);
    } else {
      m.setTo(0.0f);
    }
    return;
  }
  cv::minMaxLoc(m, &lo, &hi);
  if (hi > lo) {
    m.convertTo(m, CV_32F, 1.0 / (hi - lo), -lo / (hi - lo));
    cv::min(m, 1.0, m);  // rounding of the affine map may overshoot by an ulp
  } else {
    m.setTo(0.0f);
  }
}

// A clean map of `size` from input `in`, into `out` (through `scratch` when resizing), or false
// if the input is all zero, before or after resizing and normalizing (then `out` is unspecified). Normalized when `normalize` is set.
inline bool prepare_input(const ImageView& in, cv::Size size, int interpolation, bool normalize,
                          Normalization mode, cv::Mat& scratch, cv::Mat& out) {
  const bool same_size = static_cast<int>(in.width()) == size.width &&
                         static_cast<int>(in.height()) == size.height;
  cv::Mat& clean = same_size ? out : scratch;
  if (!copy_finite(in, clean)) return false;
  if (!same_size) cv::resize(clean, out, size, 0, 0, interpolation);
  if (normalize) normalize_map(out, mode);
  // Resizing can lose a lone non-zero pixel and normalizing can clip a negative map to 0.
  return cv::countNonZero(out) > 0;
}

// Names for the `used` vector's elements, written into a vector packet's names block.
inline void set_name(const saccade_vector_t& v, uint32_t index, const std::string& name) {
  if (!v.names) return;
  char* slot = v.names + static_cast<size_t>(index) * SACCADE_NAME_SIZE;
  const size_t n = std::min(name.size(), static_cast<size_t>(SACCADE_NAME_SIZE - 1));
  std::memcpy(slot, name.data(), n);
  slot[n] = '\0';
}

}  // namespace saccade::fusion
