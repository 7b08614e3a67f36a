// Area-weighted downsampling that leaves out pixels without a value: each output cell is the
// mean of the valid input pixels under it, each weighted by its overlap with the cell (OpenCV's
// INTER_AREA weights when shrinking), or "no value" if none is valid. When enlarging, a cell
// takes the input pixel(s) it overlaps (OpenCV's INTER_AREA would interpolate bilinearly).
// Used for depth (0 mm / NaN = no reading) and, with every pixel valid, for gray images.
//
// Written out rather than cv::resize(INTER_AREA) on a (value, weight) pair: that costs ~1.5 ms
// at 640x480 because of the generic fractional-scale path; this separable pass over contiguous
// runs is several times faster. Header-only, shared by the saliency and motion plugins.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <vector>

namespace saccade::area_mean {

// The source pixels covering output cell j of `dst` cells over `src` pixels: a partial pixel
// at each end (weight < 1, or absent) and whole pixels in between.
struct Run {
  int left = -1;
  float left_weight = 0;
  int full_begin = 0, full_end = 0;
  int right = -1;
  float right_weight = 0;
};

inline std::vector<Run> runs(int src, int dst) {
  std::vector<Run> out(size_t(std::max(dst, 0)));
  const double scale = double(src) / dst;
  for (int j = 0; j < dst; ++j) {
    const double a = j * scale, b = std::min((j + 1) * scale, double(src));
    Run& r = out[size_t(j)];
    const int ia = int(std::floor(a)), ib = int(std::floor(b));
    if (ia == ib || (ib == ia + 1 && b == ib && a != ia)) {
      // Inside one source pixel (upsampling or a tiny cell).
      r.left = std::min(ia, src - 1);
      r.left_weight = float(b - a);
      r.full_begin = r.full_end = 0;
      continue;
    }
    int first_full = ia;
    if (a > ia) {
      r.left = ia;
      r.left_weight = float(ia + 1 - a);
      first_full = ia + 1;
    }
    r.full_begin = first_full;
    r.full_end = ib;
    if (b > ib && ib < src) {
      r.right = ib;
      r.right_weight = float(b - ib);
    }
  }
  return out;
}

// A reusable downsampler for one input size and output size.
class Downsampler {
 public:
  // `dst` receives CV_32FC1 means; cells with no valid pixel get `empty`. `valid(v)` says
  // whether a source value counts; `to_value(v)` converts it (e.g. mm -> m).
  template <class T, class Valid, class Convert>
  void run(const cv::Mat& src, cv::Mat& dst, cv::Size size, float empty, Valid valid,
           Convert to_value) {
    prepare(src, size);
    const int w = size.width;
    sum_.create(src.rows, w, CV_32FC1);
    weight_.create(src.rows, w, CV_32FC1);
    for (int y = 0; y < src.rows; ++y) {
      const T* s = src.ptr<T>(y);
      float* sum = sum_.ptr<float>(y);
      float* weight = weight_.ptr<float>(y);
      for (int j = 0; j < w; ++j) {
        const Run& r = cols_[size_t(j)];
        float sv = 0, sw = 0;
        for (int x = r.full_begin; x < r.full_end; ++x)
          if (valid(s[x])) sv += to_value(s[x]), sw += 1.0f;
        if (r.left >= 0 && valid(s[r.left]))
          sv += r.left_weight * to_value(s[r.left]), sw += r.left_weight;
        if (r.right >= 0 && valid(s[r.right]))
          sv += r.right_weight * to_value(s[r.right]), sw += r.right_weight;
        sum[j] = sv;
        weight[j] = sw;
      }
    }
    dst.create(size, CV_32FC1);
    acc_sum_.assign(size_t(w), 0.0f);
    acc_weight_.assign(size_t(w), 0.0f);
    for (int i = 0; i < size.height; ++i) {
      const Run& r = rows_[size_t(i)];
      std::fill(acc_sum_.begin(), acc_sum_.end(), 0.0f);
      std::fill(acc_weight_.begin(), acc_weight_.end(), 0.0f);
      auto add = [&](int y, float k) {
        const float* sum = sum_.ptr<float>(y);
        const float* weight = weight_.ptr<float>(y);
        for (int j = 0; j < w; ++j) {
          acc_sum_[size_t(j)] += k * sum[j];
          acc_weight_[size_t(j)] += k * weight[j];
        }
      };
      for (int y = r.full_begin; y < r.full_end; ++y) add(y, 1.0f);
      if (r.left >= 0) add(r.left, r.left_weight);
      if (r.right >= 0) add(r.right, r.right_weight);
      float* d = dst.ptr<float>(i);
      // A weight below float noise is no value.
      for (int j = 0; j < w; ++j)
        d[j] = acc_weight_[size_t(j)] > 1e-6f ? acc_sum_[size_t(j)] / acc_weight_[size_t(j)]
                                              : empty;
    }
  }

  // The same for float depth in metres, a reading being > 0 and finite (0, negative, NaN and
  // infinity are holes), rows first: each output row sums its source rows across the whole
  // width in SIMD, then its cells add up the column runs of those sums. At 640x480 to 64x64
  // depth_bias took 0.12 ms with it against 0.22 ms with run(), whose inner loop tests each
  // pixel in scalar code.
  void run_depth32f(const cv::Mat& src, cv::Mat& dst, cv::Size size, float empty) {
    prepare(src, size);
    const int sw = src.cols;
    row_sum_.resize(size_t(sw));
    row_weight_.resize(size_t(sw));
    dst.create(size, CV_32FC1);
    for (int i = 0; i < size.height; ++i) {
      const Run& r = rows_[size_t(i)];
      float* as = row_sum_.data();
      float* aw = row_weight_.data();
      std::fill(as, as + sw, 0.0f);
      std::fill(aw, aw + sw, 0.0f);
      auto add = [&](int y, float k) {
        const float* s = src.ptr<float>(y);
        int x = 0;
#if CV_SIMD128
        const cv::v_float32x4 vk = cv::v_setall_f32(k), zero = cv::v_setzero_f32(),
                              top = cv::v_setall_f32(FLT_MAX);
        for (; x + 4 <= sw; x += 4) {
          const cv::v_float32x4 v = cv::v_load(s + x);
          const cv::v_float32x4 ok = (v > zero) & (v <= top);  // NaN: false
          cv::v_store(as + x, cv::v_load(as + x) + cv::v_select(ok, vk * v, zero));
          cv::v_store(aw + x, cv::v_load(aw + x) + cv::v_select(ok, vk, zero));
        }
#endif
        for (; x < sw; ++x)
          if (s[x] > 0 && s[x] <= FLT_MAX) as[x] += k * s[x], aw[x] += k;
      };
      for (int y = r.full_begin; y < r.full_end; ++y) add(y, 1.0f);
      if (r.left >= 0) add(r.left, r.left_weight);
      if (r.right >= 0) add(r.right, r.right_weight);
      float* d = dst.ptr<float>(i);
      for (int j = 0; j < size.width; ++j) {
        const Run& c = cols_[size_t(j)];
        float cs = 0, cw = 0;
        for (int x = c.full_begin; x < c.full_end; ++x) cs += as[x], cw += aw[x];
        if (c.left >= 0) cs += c.left_weight * as[c.left], cw += c.left_weight * aw[c.left];
        if (c.right >= 0) cs += c.right_weight * as[c.right], cw += c.right_weight * aw[c.right];
        d[j] = cw > 1e-6f ? cs / cw : empty;  // a weight below float noise is no value
      }
    }
  }

 private:
  void prepare(const cv::Mat& src, cv::Size size) {
    if (src.cols != src_size_.width || size.width != dst_size_.width)
      cols_ = runs(src.cols, size.width);
    if (src.rows != src_size_.height || size.height != dst_size_.height)
      rows_ = runs(src.rows, size.height);
    src_size_ = src.size();
    dst_size_ = size;
  }

  cv::Size src_size_{-1, -1}, dst_size_{-1, -1};
  std::vector<Run> cols_, rows_;
  cv::Mat sum_, weight_;
  std::vector<float> acc_sum_, acc_weight_;
  std::vector<float> row_sum_, row_weight_;  // run_depth32f: one output row's source rows
};

}  // namespace saccade::area_mean
