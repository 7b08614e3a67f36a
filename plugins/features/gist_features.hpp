// Holistic "gist" features of a gray image (the BIRON gist place-recognition paper, §3.1): 12
// filter responses (11 oriented edge filters, 1 corner filter) and the intensity itself, each
// reduced on 46 patches to its energy and kurtosis, 13 · 46 · 2 = 1196 features. Used by the
// saccade.features.gist node; plain C++ so that it can be tested on its own.
//
// Channels (r(x, y) per pixel; intensities nominally in [0, 1]; box means through one integral
// image of the border-replicated image; h = (s − 1) / 2 for a filter of s px):
//   0        intensity   r = I
//   1 – 11   edge<s>_<θ> r = cos θ · Dy_s + sin θ · Dx_s, where
//              Dy_s = mean of the s × h box above the pixel − mean of the s × h box below
//              Dx_s = mean of the h × s box left of it − mean of the h × s box right of it
//            (the pixel's own row / column is left out, Prewitt-like); θ is the edge's
//            direction, counterclockwise from horizontal: 0° responds to horizontal edges.
//            1 edge3_0   2 edge3_90
//            3 edge5_0   4 edge5_45   5 edge5_90   6 edge5_135
//            7 edge7_0   8 edge7_45   9 edge7_90  10 edge7_135
//           11 edge9_0
//   12       corner5     r = (mean TL + mean BR − mean TR − mean BL) / 2 over the four 2 × 2
//                        quadrants around the pixel (its row and column left out): the box
//                        approximation of ∂²I/∂x∂y, responds to corners and junctions
//
// Patches (W × H working image; grid n splits x at ⌊i·W/n⌋ and y at ⌊j·H/n⌋):
//   0        the whole image
//   1 – 4    2 × 2 grid, row-major          14 – 29  4 × 4 grid, row-major
//   5 – 13   3 × 3 grid, row-major          30 – 37  8 horizontal strips, top to bottom
//                                           38 – 45  8 vertical strips, left to right
//
// Per patch P and channel: energy e2 = mean over P of r², kurtosis e4 = mean over P of r⁴
// (the paper's "sum of the pixels to the power of 2 and 4", divided by the patch's area so that
// patches of different sizes, and working sizes, give comparable values).
// Feature index = (channel · 46 + patch) · 2 + moment (0 = e2, 1 = e4).
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace saccade::features {

constexpr int kGistChannels = 13;
constexpr int kGistPatches = 46;
constexpr int kGistFeatures = kGistChannels * kGistPatches * 2;  // 1196
constexpr int kGistMinSize = 16;  // px: the 8 strips need 2 px each, the 9 px filter fits

constexpr int gist_index(int channel, int patch, int moment) {
  return (channel * kGistPatches + patch) * 2 + moment;
}

// "intensity", "edge5_45", "corner5".
const char* gist_channel_name(int channel);
// "all", "g2 r0c1" (grid 2, row 0, column 1), "row3" (horizontal strip 3), "col7".
std::string gist_patch_name(int patch);
// "edge5_45 g3 r1c2 e4": channel, patch, moment (e2 / e4); shorter than 32 bytes.
std::string gist_feature_name(int index);
// Patch `patch` of a working image of `size` (half-open pixel rectangle).
cv::Rect gist_patch(cv::Size size, int patch);

// Computes a fixed selection of the features on images of one working size. Only the channels
// the selection needs are filtered, and each only on the pixels of its selected patches. Holds
// its buffers, so repeated calls do not allocate.
class GistExtractor {
 public:
  // `selected`: ascending feature indices below kGistFeatures. Throws std::invalid_argument for
  // a size below kGistMinSize or a bad index.
  GistExtractor(cv::Size size, std::vector<uint32_t> selected);

  cv::Size size() const { return size_; }
  const std::vector<uint32_t>& selected() const { return selected_; }
  // How many of the 13 channels the selection needs.
  int channels_needed() const;
  // Fraction of channel-pixels filtered per image (1 = every channel on every pixel).
  double work_fraction() const;

  // `gray`: size() pixels, CV_32FC1. Writes selected().size() values to `out`.
  void compute(const cv::Mat& gray, float* out);

 private:
  struct Atom {  // a cell of the union of all patch boundaries
    int id;       // row-major among all atoms
    int x0, x1, y0, y1;
    uint32_t channels;  // bit c: channel c needs this atom
    uint32_t bases;     // bit b: base response b is needed here
  };
  cv::Size size_;
  std::vector<uint32_t> selected_;
  std::vector<int> xs_, ys_;                // atom boundaries
  std::vector<cv::Vec4i> patch_atoms_;      // per patch: atom column and row ranges
  std::vector<Atom> atoms_;                 // needed atoms, row-major
  std::vector<double> sums_;                // [channel][atom index][moment]
  cv::Mat padded_, integral_;
  std::vector<std::vector<double>> rows_;   // one row of each base response
  std::vector<std::vector<ptrdiff_t>> box_offsets_;  // per base: 4 integral offsets per box
  std::vector<std::vector<double>> box_weights_;     // per base: one weight per box
};

}  // namespace saccade::features
