// Shared by the BILAS feature nodes (center_surround.cpp, gabor_orientation.cpp): the Gaussian
// pyramid of Frintrop et al. §4 (scale i + 1 = cv::pyrDown of scale i: 5×5 binomial low-pass,
// every second pixel, borders reflected without repeating the edge; size ((w + 1) / 2,
// (h + 1) / 2)), the parsing of the scale lists, and the inter-scale addition at the finest
// used scale by bilinear interpolation on the pyramid's grid.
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

// acc += map, where map is `octaves` scales coarser than acc, bilinearly interpolated to acc's
// grid (inter-scale addition, §4.2: coarser scales interpolated to the finest, then added point
// by point). cv::pyrDown keeps every second pixel, so pixel x of scale k + n lies on pixel
// x · 2ⁿ of scale k: the interpolation samples map at (x / 2ⁿ, y / 2ⁿ), replicating its last
// row and column. cv::resize would assume pixel-area centres ((x + 0.5) / 2ⁿ − 0.5) and shift a
// scale-4 map by 1.5 px at scale 2; cv::warpAffine takes the exact grid (its 1/32 px
// interpolation steps hold 1/2ⁿ exactly up to n = 5).
inline void add_at_scale(const cv::Mat& map, int octaves, cv::Mat& acc, cv::Mat& scratch) {
  if (octaves == 0) {
    cv::add(acc, map, acc);
    return;
  }
  const double shrink = 1.0 / double(1 << octaves);
  const cv::Matx23d to_map(shrink, 0, 0, 0, shrink, 0);
  cv::warpAffine(map, scratch, to_map, acc.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  cv::add(acc, scratch, acc);
}

}  // namespace saccade::saliency::pyramid
