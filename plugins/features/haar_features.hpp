// Viola–Jones Haar-like features over a square base window (P. Viola, M. Jones, "Robust
// Real-Time Face Detection", IJCV 2004, §2): the feature set, its index order, and evaluation
// on one window through its integral image. Used by the saccade.features.haar node; plain C++
// so that it can be tested on its own.
//
// Five types, made of equal cells (+ = white, − = black):
//   edge_h   [+ −]        edge_v   [+ / −]        (two-rectangle)
//   line_h   [+ − +]      line_v   [+ / − / +]    (three-rectangle)
//   diagonal [+ − / − +]                          (four-rectangle)
// A feature is a type, a cell width cw and height ch (multiples of size_step px) and a top-left
// corner (x, y) (multiples of position_step px) such that it lies inside the window.
// Index order: type in the order above, then cw, then ch, then y, then x, each ascending.
// With window 24 and both steps 1 this is Viola and Jones's full set: 162,336 features.
//
// Value of a feature on a window: (mean of its white pixels − mean of its black pixels) / σ,
// where σ is the standard deviation of the window's pixels (Viola–Jones's variance
// normalization; as white and black weights sum to zero, the window's mean cancels). A window
// with σ ≤ flat_sigma gives 0 for every feature.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace saccade::features {

enum class HaarType : uint8_t { edge_h = 0, edge_v = 1, line_h = 2, line_v = 3, diagonal = 4 };

const char* haar_type_name(HaarType t);

struct HaarFeature {
  HaarType type;
  uint8_t x, y;    // top-left corner in the window, px
  uint8_t cw, ch;  // cell width and height, px
};

struct HaarGeometry {
  int window = 24;        // side of the square base window, px
  int position_step = 1;  // step of x and y, px
  int size_step = 1;      // cell sizes are multiples of this, px
};

class HaarFeatureSet {
 public:
  // Enumerates every feature of `g` in index order. Throws std::invalid_argument for a window
  // outside [2, 255] or a step outside [1, window].
  explicit HaarFeatureSet(const HaarGeometry& g);

  const HaarGeometry& geometry() const { return geometry_; }
  size_t size() const { return features_.size(); }
  const HaarFeature& operator[](size_t i) const { return features_[i]; }
  // "edge_h x3 y0 4x2" (type, corner, cell width x height): a vector element name (< 32 bytes).
  std::string name(size_t i) const;

 private:
  HaarGeometry geometry_;
  std::vector<HaarFeature> features_;
};

// Evaluates features on one window (window × window, any OpenCV depth, one channel). Holds its
// buffers, so repeated calls do not allocate.
class HaarEvaluator {
 public:
  explicit HaarEvaluator(const HaarFeatureSet& set, double flat_sigma = 1e-6);

  // Sets the window (must be geometry().window square, one channel).
  void set_window(const cv::Mat& window);
  // Whether the window is flat (σ ≤ flat_sigma): every value is 0.
  bool flat() const { return inv_sigma_ == 0.0; }
  double sigma() const { return sigma_; }
  // Value of feature `index` on the current window.
  float value(size_t index) const;

 private:
  double rect_sum(int x, int y, int w, int h) const {
    const double* top = sum_.ptr<double>(y);
    const double* bottom = sum_.ptr<double>(y + h);
    return bottom[x + w] - bottom[x] - top[x + w] + top[x];
  }
  const HaarFeatureSet& set_;
  double flat_sigma_;
  cv::Mat window_f_, sum_, sqsum_;
  double sigma_ = 0, inv_sigma_ = 0;
};

}  // namespace saccade::features
