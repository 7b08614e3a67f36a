// Shared by the BILAS feature nodes (center_surround.cpp, gabor_orientation.cpp): the Gaussian
// pyramid of Frintrop et al. §4 (scale i + 1 = cv::pyrDown of scale i: 5×5 binomial low-pass,
// every second pixel, borders reflected without repeating the edge; size ((w + 1) / 2,
// (h + 1) / 2)), the parsing of the scale lists, and the inter-scale addition at the finest
// used scale by bilinear interpolation on the pyramid's grid (Upsampler).
#pragma once

#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::saliency::pyramid {

constexpr int kMaxLevel = 8;

// The whole numbers of FloatList param `name`, each in [lo, hi], distinct, sorted ascending.
inline std::vector<int> whole_numbers(const Params& p, const char* name, int lo, int hi) {
  std::vector<int> out;
  for (double v : p.get_list(name)) {
    if (v != std::floor(v) || v < lo || v > hi)
      throw std::invalid_argument("param '" + std::string(name) + "': " + std::to_string(v) +
                                  " must be a whole number in [" + std::to_string(lo) + ", " +
                                  std::to_string(hi) + "]");
    if (std::find(out.begin(), out.end(), int(v)) != out.end())
      throw std::invalid_argument("param '" + std::string(name) + "' lists " +
                                  std::to_string(int(v)) + " twice");
    out.push_back(int(v));
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Scales 0..top of a gray input as float in its format's full scale: GRAY8 / 255,
// GRAY16 / 65535, GRAY32F as it is. Buffers are kept between calls.
class Gaussian {
 public:
  // Builds the levels; `in` must stay alive while the levels are used (scale 0 may view it).
  void build(const ImageView& in, int top) {
    const cv::Mat src = cv_view(in);
    if (in.format() == SACCADE_PIXEL_GRAY32F) {
      if (!cv::checkRange(src))
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'image': GRAY32F values must be finite (NaN or Inf found)");
      level_[0] = src;  // a view: no copy
    } else {
      const double scale = in.format() == SACCADE_PIXEL_GRAY8 ? 1.0 / 255.0 : 1.0 / 65535.0;
      src.convertTo(owned0_, CV_32F, scale);
      level_[0] = owned0_;
    }
    for (size_t k = 1; k <= size_t(top); ++k) {
      cv::pyrDown(level_[k - 1], owned_[k]);
      level_[k] = owned_[k];
    }
  }
  const cv::Mat& operator[](int k) const { return level_[size_t(k)]; }

  // Size of scale k of a width × height input, without building anything.
  static cv::Size size_at(int width, int height, int k) {
    for (int i = 0; i < k; ++i) {
      width = (width + 1) / 2;
      height = (height + 1) / 2;
    }
    return {width, height};
  }

 private:
  std::array<cv::Mat, kMaxLevel + 1> level_;  // headers: scale 0 may view the input
  std::array<cv::Mat, kMaxLevel + 1> owned_;  // buffers of scales 1..top
  cv::Mat owned0_;                            // scale 0 of a non-float input
};

// Inter-scale addition (§4.2: coarser scales interpolated to the finest, then added point by
// point): acc += map, where map is `octaves` scales coarser than acc, bilinearly interpolated
// on the pyramid's grid. cv::pyrDown keeps every second pixel, so pixel x of scale k + n lies on
// pixel x · 2ⁿ of scale k: map is sampled at (x / 2ⁿ, y / 2ⁿ), its last row and column
// replicated. Written by hand: cv::resize assumes pixel-area centres ((x + 0.5) / 2ⁿ − 0.5,
// which would shift a scale-4 map by 1.5 px at scale 2) and cv::warpAffine, which can take
// this grid, costs about 30 µs per 91 × 53 map. Bilinear interpolation on a dyadic grid is n
// steps of 2× (midpoints), each to the next scale's size; buffers are kept between calls, one
// per step (the step to k scales above acc always has the same size), so none is reallocated.
class Upsampler {
 public:
  void add(const cv::Mat& map, int octaves, cv::Mat& acc) {
    const cv::Mat* src = &map;
    for (int step = octaves; step >= 1; --step) {
      cv::Mat& dst = steps_[size_t(step - 1)];
      double_size(*src, dst, Gaussian::size_at(acc.cols, acc.rows, step - 1),
                  rows_[size_t(step - 1)]);
      src = &dst;
    }
    cv::add(acc, *src, acc);
  }

 private:
  // dst (size, each side 2n − 1 or 2n of src's n) = src at (x / 2, y / 2), edges replicated.
  void double_size(const cv::Mat& src, cv::Mat& dst, cv::Size size, cv::Mat& row) {
    dst.create(size, CV_32FC1);
    row.create(1, src.cols, CV_32FC1);
    const int last_x = src.cols - 1, last_y = src.rows - 1;
    float* r = row.ptr<float>();
    for (int y = 0; y < size.height; ++y) {
      const float* a = src.ptr<float>(std::min(y / 2, last_y));
      const float* b = src.ptr<float>(std::min((y + 1) / 2, last_y));  // = a for even y
      for (int x = 0; x <= last_x; ++x) r[x] = 0.5f * (a[x] + b[x]);
      float* d = dst.ptr<float>(y);
      for (int x = 0; x < size.width; ++x)
        d[x] = 0.5f * (r[std::min(x / 2, last_x)] + r[std::min((x + 1) / 2, last_x)]);
    }
  }

  std::array<cv::Mat, kMaxLevel> steps_;  // steps_[k]: the map at k scales above acc
  std::array<cv::Mat, kMaxLevel> rows_;   // rows_[k]: one row of the input of step k + 1
};

}  // namespace saccade::saliency::pyramid
