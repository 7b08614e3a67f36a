// Haar-like feature set and its evaluation through an integral image (see haar_features.hpp).
#include "haar_features.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace saccade::features {
namespace {

// Cells across and down of each type.
constexpr int kCellsX[] = {2, 1, 3, 1, 2};
constexpr int kCellsY[] = {1, 2, 1, 3, 2};

}  // namespace

const char* haar_type_name(HaarType t) {
  switch (t) {
    case HaarType::edge_h: return "edge_h";
    case HaarType::edge_v: return "edge_v";
    case HaarType::line_h: return "line_h";
    case HaarType::line_v: return "line_v";
    case HaarType::diagonal: return "diagonal";
  }
  return "?";
}

HaarFeatureSet::HaarFeatureSet(const HaarGeometry& g) : geometry_(g) {
  if (g.window < 2 || g.window > 255)
    throw std::invalid_argument("Haar window " + std::to_string(g.window) +
                                " px is outside [2, 255]");
  if (g.position_step < 1 || g.position_step > g.window)
    throw std::invalid_argument("Haar position step " + std::to_string(g.position_step) +
                                " px is outside [1, window " + std::to_string(g.window) + "]");
  if (g.size_step < 1 || g.size_step > g.window)
    throw std::invalid_argument("Haar size step " + std::to_string(g.size_step) +
                                " px is outside [1, window " + std::to_string(g.window) + "]");
  const int w = g.window;
  for (int t = 0; t < 5; ++t) {
    const int nx = kCellsX[t], ny = kCellsY[t];
    for (int cw = g.size_step; nx * cw <= w; cw += g.size_step)
      for (int ch = g.size_step; ny * ch <= w; ch += g.size_step)
        for (int y = 0; y + ny * ch <= w; y += g.position_step)
          for (int x = 0; x + nx * cw <= w; x += g.position_step)
            features_.push_back({HaarType(t), uint8_t(x), uint8_t(y), uint8_t(cw), uint8_t(ch)});
  }
}

std::string HaarFeatureSet::name(size_t i) const {
  const HaarFeature& f = features_.at(i);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s x%d y%d %dx%d", haar_type_name(f.type), f.x, f.y, f.cw,
                f.ch);
  return buf;
}

HaarEvaluator::HaarEvaluator(const HaarFeatureSet& set, double flat_sigma)
    : set_(set), flat_sigma_(flat_sigma) {
  const int w = set.geometry().window;
  window_f_.create(w, w, CV_64FC1);
  sum_.create(w + 1, w + 1, CV_64FC1);
  sqsum_.create(w + 1, w + 1, CV_64FC1);
}

void HaarEvaluator::set_window(const cv::Mat& window) {
  const int w = set_.geometry().window;
  if (window.rows != w || window.cols != w || window.channels() != 1)
    throw std::invalid_argument("Haar window must be " + std::to_string(w) + "x" +
                                std::to_string(w) + " with one channel");
  window.convertTo(window_f_, CV_64F);
  cv::integral(window_f_, sum_, sqsum_, CV_64F, CV_64F);
  const double n = double(w) * w;
  const double mean = sum_.at<double>(w, w) / n;
  const double var = sqsum_.at<double>(w, w) / n - mean * mean;
  sigma_ = var > 0 ? std::sqrt(var) : 0.0;
  inv_sigma_ = (std::isfinite(sigma_) && sigma_ > flat_sigma_) ? 1.0 / sigma_ : 0.0;
}

float HaarEvaluator::value(size_t index) const {
  if (inv_sigma_ == 0.0) return 0.0f;
  const HaarFeature& f = set_[index];
  const int x = f.x, y = f.y, cw = f.cw, ch = f.ch;
  double white = 0, black = 0;
  int white_cells = 1, black_cells = 1;
  switch (f.type) {
    case HaarType::edge_h:
      white = rect_sum(x, y, cw, ch);
      black = rect_sum(x + cw, y, cw, ch);
      break;
    case HaarType::edge_v:
      white = rect_sum(x, y, cw, ch);
      black = rect_sum(x, y + ch, cw, ch);
      break;
    case HaarType::line_h:
      white = rect_sum(x, y, 3 * cw, ch);
      black = rect_sum(x + cw, y, cw, ch);
      white -= black;
      white_cells = 2;
      break;
    case HaarType::line_v:
      white = rect_sum(x, y, cw, 3 * ch);
      black = rect_sum(x, y + ch, cw, ch);
      white -= black;
      white_cells = 2;
      break;
    case HaarType::diagonal: {
      const double all = rect_sum(x, y, 2 * cw, 2 * ch);
      white = rect_sum(x, y, cw, ch) + rect_sum(x + cw, y + ch, cw, ch);
      black = all - white;
      white_cells = black_cells = 2;
      break;
    }
  }
  const double cell = double(cw) * ch;
  return float((white / white_cells - black / black_cells) / cell * inv_sigma_);
}

}  // namespace saccade::features
