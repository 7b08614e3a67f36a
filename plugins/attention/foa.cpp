// saccade.attention.foa — foci of attention in turn from a saliency map: the global maximum,
// the region grown around it over similar values, an elliptic focus from the region's width
// and height, inhibition of return on the region, then the next focus. Frintrop, Rome, Nüchter,
// Surmann 2005, A bimodal laser-based attention system, §4.3 and the loop at the end of Fig. 4.
//
// Ports: in `map` (GRAY32F, required), `image` (any format, optional: only its size is read,
//        the size the foci are scaled to)
//        → out `objects` (one object per focus, in the order attended),
//          out `foci_map` (GRAY8, the map's size: k in the region of focus k = 1, 2, …; 0
//          elsewhere; for display and debugging).
// Steps (on a copy of the map with NaN, ±Inf and negative values set to 0):
//   1. v = the largest value, at the top-most, then left-most pixel holding it. Stop when
//      v ≤ 0, when `max_foci` foci were found, or when v < stop_fraction · (first focus's v).
//   2. Region: the pixels connected (`connectivity`) to that pixel with value
//      ≥ (1 − similarity) · v (region growing over values "within a certain range").
//   3. Focus: the ellipse inscribed in the region's bounding box — centre at the box's centre,
//      semi-axes half its width and height — with the region's mean and peak (= v) saliency.
//   4. Inhibition of return: the pixels connected to the peak with value
//      ≥ min(inhibition, 1 − similarity) · v are set to 0; with inhibition ≥ 1 − similarity
//      that is the region itself (the paper's IOR), lower values also clear the flanks of the
//      hill so that the next focus does not land on them. Then back to 1.
// Each focus gives an object: id = rank (0 first), label = `label`, score = peak saliency,
// box = the region's bounding box, flag SACCADE_OBJECT_HAS_BOX, attributes rank,
// saliency_peak, saliency_mean, semi_axis_x, semi_axis_y, area (region pixels, map units),
// peak_x, peak_y (centre of the peak pixel). Box, axes and peak position are in output pixels:
// map pixels scaled by (W / map width, H / map height), W×H the `image` input's size when it
// is connected, else `width`×`height`, else the map's size.
// Params:
//   max_foci       int [1, 64] (default 5): foci per map
//   similarity     float [0, 1] (default 0.25): region = values within this fraction of the
//                  peak (the paper gives no value)
//   inhibition     float [0, 1] (default 0.5): IOR threshold as a fraction of the peak, see 4
//   stop_fraction  float [0, 1] (default 0.1): no further focus below this fraction of the
//                  first focus's peak; 0 = only the map running out stops
//   connectivity   int 4 or 8 (default 8)
//   width, height  int px ≥ 0 (default 0 = the map's size): output size without `image`
//   label          string (default "focus")
//
//   foci:
//     plugin: saccade.attention.foa
//     inputs: { map: global_saliency.fused, image: scanner.depth }
//     params: { max_foci: 5, similarity: 0.25 }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/core/hal/intrin.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::attention {
namespace {

constexpr int64_t kMaxFoci = 64;

class Foa : public Node {
 public:
  static Description describe() {
    return Description("saccade.attention.foa")
        .name("Focus of attention")
        .version("1.0.0")
        .summary("Foci of attention in turn: global maximum, region growing, elliptic focus, "
                 "inhibition of return")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Frintrop, Rome, Nüchter, Surmann 2005, A bimodal laser-based attention system, "
               "§4.3, Fig. 4")
        .tags({"attention", "saliency", "detection"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("map", {SACCADE_PIXEL_GRAY32F}).doc("Saliency map."))
        .input(Port::image("image")
                   .optional()
                   .doc("Image the foci are scaled to (only its size is used)."))
        .output(Port::of("objects", SACCADE_TYPE_OBJECTS)
                    .doc("One object per focus in the order attended: id = rank, score = peak "
                         "saliency, box = the region's bounding box; attributes rank, "
                         "saliency_peak, saliency_mean, semi_axis_x, semi_axis_y, area (map "
                         "px), peak_x, peak_y."))
        .output(Port::image("foci_map", {SACCADE_PIXEL_GRAY8})
                    .doc("The map's size: k in the region of focus k (1, 2, ...), 0 elsewhere."))
        .param(Param::Int("max_foci", 5).range(1, kMaxFoci).doc("Foci per map."))
        .param(Param::Float("similarity", 0.25)
                   .range(0.0, 1.0)
                   .step(0.05)
                   .doc("Region growing takes the connected pixels within this fraction of the "
                        "peak: value >= (1 - similarity) * peak."))
        .param(Param::Float("inhibition", 0.5)
                   .range(0.0, 1.0)
                   .step(0.05)
                   .doc("Inhibition of return clears the connected pixels >= min(inhibition, 1 "
                        "- similarity) * peak; >= 1 - similarity clears the region only."))
        .param(Param::Float("stop_fraction", 0.1)
                   .range(0.0, 1.0)
                   .step(0.05)
                   .doc("No further focus once the maximum falls below this fraction of the "
                        "first focus's peak; 0 = only an exhausted map stops."))
        .param(Param::Int("connectivity", 8)
                   .range(4, 8)
                   .doc("Pixel connectivity of a region: 4 or 8."))
        .param(Param::Int("width", 0)
                   .range(0, 65536)
                   .unit("px")
                   .doc("Width the foci are scaled to when `image` is not connected; 0 = the "
                        "map's width."))
        .param(Param::Int("height", 0)
                   .range(0, 65536)
                   .unit("px")
                   .doc("Height the foci are scaled to when `image` is not connected; 0 = the "
                        "map's height."))
        .param(Param::String("label", "focus").doc("Label of every object."));
  }

  explicit Foa(const Params& p)
      : max_foci_(static_cast<int>(p.get_int("max_foci"))),
        similarity_(static_cast<float>(p.get_float("similarity"))),
        inhibition_(static_cast<float>(p.get_float("inhibition"))),
        stop_fraction_(static_cast<float>(p.get_float("stop_fraction"))),
        connectivity_(static_cast<int>(p.get_int("connectivity"))),
        width_(p.get_int("width")),
        height_(p.get_int("height")),
        label_(p.get_string("label")) {
    if (connectivity_ != 4 && connectivity_ != 8)
      throw std::invalid_argument("param 'connectivity' = " + std::to_string(connectivity_) +
                                  ": must be 4 or 8");
    if (label_.size() >= SACCADE_NAME_SIZE)
      throw std::invalid_argument("param 'label' = \"" + label_ + "\": at most " +
                                  std::to_string(SACCADE_NAME_SIZE - 1) + " characters");
    if ((width_ == 0) != (height_ == 0))
      throw std::invalid_argument("params 'width' = " + std::to_string(width_) +
                                  " and 'height' = " + std::to_string(height_) +
                                  ": give both or neither");
    foci_.reserve(kMaxFoci);
    stack_.reserve(4096);
  }

  void process(Context& ctx) {
    const ImageView in = ctx.image("map");
    double out_w = in.width(), out_h = in.height();
    if (ctx.has("image")) {
      const ImageView image = ctx.image("image");
      out_w = image.width();
      out_h = image.height();
    } else if (width_ > 0) {
      out_w = static_cast<double>(width_);
      out_h = static_cast<double>(height_);
    }

    OutputImage labels_out = ctx.alloc_image("foci_map", in.width(), in.height(),
                                             SACCADE_PIXEL_GRAY8);
    cv::Mat labels = cv_view(labels_out);
    // Row by row: cv::Mat::setTo allocates a scalar buffer on each call.
    for (int y = 0; y < labels.rows; ++y) std::memset(labels.ptr(y), 0, size_t(labels.cols));
    copy_clean(in);
    find_foci(labels);

    Output<saccade_objects_t> out = ctx.alloc_objects("objects", static_cast<uint32_t>(kMaxFoci));
    const double sx = out_w / in.width(), sy = out_h / in.height();
    auto* base = reinterpret_cast<uint8_t*>(out->items);
    for (size_t rank = 0; rank < foci_.size(); ++rank) {
      const Focus& f = foci_[rank];
      auto& o = *reinterpret_cast<saccade_object_t*>(base + rank * out->item_size);
      std::memset(&o, 0, sizeof o);  // no stale bytes from a pooled packet (position, padding)
      const double w = f.x1 - f.x0 + 1, h = f.y1 - f.y0 + 1;
      o.id = static_cast<int64_t>(rank);
      std::memcpy(o.label, label_.c_str(), label_.size() + 1);
      o.score = f.peak;
      o.flags = SACCADE_OBJECT_HAS_BOX;
      o.box[0] = static_cast<float>(f.x0 * sx);
      o.box[1] = static_cast<float>(f.y0 * sy);
      o.box[2] = static_cast<float>(w * sx);
      o.box[3] = static_cast<float>(h * sy);
      o.attribute_count = 0;
      set_attribute(o, "rank", static_cast<float>(rank));
      set_attribute(o, "saliency_peak", f.peak);
      set_attribute(o, "saliency_mean", static_cast<float>(f.sum / double(f.area)));
      set_attribute(o, "semi_axis_x", static_cast<float>(0.5 * w * sx));
      set_attribute(o, "semi_axis_y", static_cast<float>(0.5 * h * sy));
      set_attribute(o, "area", static_cast<float>(f.area));
      set_attribute(o, "peak_x", static_cast<float>((f.peak_x + 0.5) * sx));
      set_attribute(o, "peak_y", static_cast<float>((f.peak_y + 0.5) * sy));
    }
    out->count = static_cast<uint32_t>(foci_.size());
  }

 private:
  struct Focus {
    int x0, y0, x1, y1;  // inclusive bounds of the region
    int peak_x, peak_y;
    int64_t area;
    double sum;
    float peak;
  };

  // work_ = the map with NaN, ±Inf and negative values set to 0.
  void copy_clean(const ImageView& in) {
    work_.create(static_cast<int>(in.height()), static_cast<int>(in.width()), CV_32F);
    constexpr float finite_max = std::numeric_limits<float>::max();
    for (uint32_t y = 0; y < in.height(); ++y) {
      const float* s = in.row<float>(y);
      float* d = work_.ptr<float>(static_cast<int>(y));
      for (uint32_t x = 0; x < in.width(); ++x) d[x] = (s[x] > 0 && s[x] <= finite_max) ? s[x] : 0;
    }
  }

  // Largest value of row y of work_ (≥ 0). OpenCV's universal intrinsics, four accumulators:
  // the compiler does not vectorize a float max reduction by itself (NaN rules).
  float row_max(int y) const {
    const float* p = work_.ptr<float>(y);
    float top = 0;
    int x = 0;
#if CV_SIMD128
    cv::v_float32x4 m0 = cv::v_setzero_f32(), m1 = m0, m2 = m0, m3 = m0;
    for (; x + 16 <= work_.cols; x += 16) {
      m0 = cv::v_max(m0, cv::v_load(p + x));
      m1 = cv::v_max(m1, cv::v_load(p + x + 4));
      m2 = cv::v_max(m2, cv::v_load(p + x + 8));
      m3 = cv::v_max(m3, cv::v_load(p + x + 12));
    }
    top = cv::v_reduce_max(cv::v_max(cv::v_max(m0, m1), cv::v_max(m2, m3)));
#endif
    for (; x < work_.cols; ++x) top = std::max(top, p[x]);
    return top;
  }

  // The largest value of work_ and its first pixel in row-major order, from the row maxima
  // (only the rows inhibition of return changed are scanned again).
  float global_max(cv::Point& at) const {
    float best = 0;
    at = {-1, -1};
    for (int y = 0; y < work_.rows; ++y)
      if (row_max_[size_t(y)] > best) {
        best = row_max_[size_t(y)];
        at.y = y;
      }
    if (at.y >= 0) {
      const float* p = work_.ptr<float>(at.y);
      at.x = static_cast<int>(std::find(p, p + work_.cols, best) - p);
    }
    return best;
  }

  // Scanline flood fill from `seed` over the connected pixels for which `inside(x, y)` holds
  // (it must turn false once `take(x, y)` has marked a pixel). Written by hand rather than with
  // cv::floodFill, which allocates its segment buffer on every call and cannot gather the
  // region's statistics on the way.
  template <class Inside, class Take>
  void flood(cv::Point seed, Inside&& inside, Take&& take) {
    const int rows = work_.rows, cols = work_.cols;
    const int reach = connectivity_ == 8 ? 1 : 0;  // diagonal neighbours of a run's ends
    stack_.clear();
    stack_.push_back(seed);
    while (!stack_.empty()) {
      const cv::Point p = stack_.back();
      stack_.pop_back();
      if (!inside(p.x, p.y)) continue;  // taken since it was pushed
      int left = p.x, right = p.x;
      while (left > 0 && inside(left - 1, p.y)) --left;
      while (right + 1 < cols && inside(right + 1, p.y)) ++right;
      take(left, right, p.y);
      const int lo = std::max(left - reach, 0), hi = std::min(right + reach, cols - 1);
      for (const int y : {p.y - 1, p.y + 1}) {
        if (y < 0 || y >= rows) continue;
        for (int x = lo; x <= hi; ++x) {
          if (!inside(x, y)) continue;
          stack_.emplace_back(x, y);  // one seed per run of the next row
          while (x + 1 <= hi && inside(x + 1, y)) ++x;
        }
      }
    }
  }

  void find_foci(cv::Mat& labels) {
    foci_.clear();
    row_max_.resize(size_t(work_.rows));
    for (int y = 0; y < work_.rows; ++y) row_max_[size_t(y)] = row_max(y);
    float first_peak = 0;
    for (int k = 0; k < max_foci_; ++k) {
      cv::Point at;
      const float v = global_max(at);
      if (!(v > 0)) break;
      if (k == 0) first_peak = v;
      else if (v < stop_fraction_ * first_peak) break;

      Focus f{at.x, at.y, at.x, at.y, at.x, at.y, 0, 0.0, v};
      const uint8_t mark = static_cast<uint8_t>(k + 1);
      // Earlier regions are 0 in work_ and thus below t > 0: a pixel is labelled at most once.
      const float t_region = std::max((1.0f - similarity_) * v,
                                      std::numeric_limits<float>::denorm_min());
      flood(
          at,
          [&](int x, int y) {
            return work_.ptr<float>(y)[x] >= t_region && labels.ptr<uint8_t>(y)[x] != mark;
          },
          [&](int left, int right, int y) {
            const float* r = work_.ptr<float>(y);
            uint8_t* l = labels.ptr<uint8_t>(y);
            for (int x = left; x <= right; ++x) {
              l[x] = mark;
              f.sum += r[x];
            }
            f.x0 = std::min(f.x0, left);
            f.x1 = std::max(f.x1, right);
            f.y0 = std::min(f.y0, y);
            f.y1 = std::max(f.y1, y);
            f.area += right - left + 1;
          });
      foci_.push_back(f);

      // Inhibition of return: cleared pixels fall below t, which marks them as taken.
      const float t_ior = std::max(std::min(inhibition_, 1.0f - similarity_) * v,
                                   std::numeric_limits<float>::denorm_min());
      int top = at.y, bottom = at.y;
      flood(
          at, [&](int x, int y) { return work_.ptr<float>(y)[x] >= t_ior; },
          [&](int left, int right, int y) {
            float* r = work_.ptr<float>(y);
            std::fill(r + left, r + right + 1, 0.0f);
            top = std::min(top, y);
            bottom = std::max(bottom, y);
          });
      for (int y = top; y <= bottom; ++y) row_max_[size_t(y)] = row_max(y);
    }
  }

  int max_foci_;
  float similarity_, inhibition_, stop_fraction_;
  int connectivity_;
  int64_t width_, height_;
  std::string label_;
  // Reused across calls.
  cv::Mat work_;
  std::vector<Focus> foci_;
  std::vector<float> row_max_;
  std::vector<cv::Point> stack_;
};

}  // namespace

SACCADE_NODE_CLASS(foa_node, Foa)

}  // namespace saccade::attention
