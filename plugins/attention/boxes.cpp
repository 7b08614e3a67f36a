// saccade.attention.boxes — bounding boxes of the most salient areas of a map, ranked by their
// mean saliency: Ratajczak et al. 2016 §III.F (areas of at least 50 % of the maximum; boxes
// classified by mean saliency, the first guides the gaze).
//
// Ports: in `map` (GRAY32F, required), `image` (any format, optional: its size is the size the
//        boxes are scaled to) → out `objects` (one per area, best first).
// Steps: threshold t = fraction · (largest finite value of the map); pixels with value ≥ t
// (and > 0, so that a zero background never forms an area) form the mask; connected
// components of the mask (cv::connectedComponents); components smaller than
// `min_area` map pixels are dropped; each remaining one gives an object with
//   box    its bounding box in map pixels [x, y, w, h] scaled by (W / map width, H / map height)
//          to the output size W×H: the `image` input's size, else `width`×`height`, else the
//          map's own size
//   score  mean map value over the component's pixels
//   id     rank by score, 0 = the highest (ties: larger area first, then top-most, left-most)
//   label  `label`;  attributes  area (component pixels, map units), peak (its largest value)
// An empty, all-zero or all-NaN map gives an empty objects packet.
// Params:
//   fraction      float [0, 1] (default 0.5): threshold as a fraction of the map's maximum
//   min_area      int ≥ 1 map px (default 1): smallest component kept
//   connectivity  int 4 or 8 (default 8)
//   max_boxes     int ≥ 0 (default 0 = all): keep only the best ones
//   width, height int px ≥ 0 (default 0 = the map's size): output size without `image`
//   label         string (default "attention")
//
//   attention:
//     plugin: saccade.attention.boxes
//     inputs: { map: fused.fused, image: camera.color }
//     params: { fraction: 0.5, min_area: 1 }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::attention {
namespace {

constexpr size_t kMinCapacity = 64;

class Boxes : public Node {
 public:
  static Description describe() {
    return Description("saccade.attention.boxes")
        .name("Attention boxes")
        .version("1.0.0")
        .summary("Bounding boxes of the areas above a fraction of a map's maximum, ranked by "
                 "mean saliency")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Ratajczak, Pellerin, Labourey, Garbay 2016, A fast audiovisual attention model "
               "for human detection and localization on a companion robot, §III.F")
        .tags({"attention", "saliency", "detection"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("map", {SACCADE_PIXEL_GRAY32F}).doc("Saliency map."))
        .input(Port::image("image")
                   .optional()
                   .doc("Image the boxes are scaled to (only its size is used)."))
        .output(Port::of("objects", SACCADE_TYPE_OBJECTS)
                    .doc("One object per area, best first: id = rank, score = mean saliency, "
                         "box in output pixels, attributes area (map px) and peak."))
        .param(Param::Float("fraction", 0.5)
                   .range(0.0, 1.0)
                   .step(0.05)
                   .doc("Pixels of at least this fraction of the map's maximum form the areas."))
        .param(Param::Int("min_area", 1)
                   .range(1, 1 << 30)
                   .unit("px")
                   .doc("Smallest area kept, in map pixels."))
        .param(Param::Int("connectivity", 8)
                   .range(4, 8)
                   .doc("Pixel connectivity of an area: 4 or 8."))
        .param(Param::Int("max_boxes", 0)
                   .range(0, 1 << 20)
                   .doc("Keep only this many best boxes; 0 keeps all."))
        .param(Param::Int("width", 0)
                   .range(0, 65536)
                   .unit("px")
                   .doc("Width the boxes are scaled to when `image` is not connected; 0 = the "
                        "map's width."))
        .param(Param::Int("height", 0)
                   .range(0, 65536)
                   .unit("px")
                   .doc("Height the boxes are scaled to when `image` is not connected; 0 = the "
                        "map's height."))
        .param(Param::String("label", "attention").doc("Label of every object."));
  }

  explicit Boxes(const Params& p)
      : fraction_(p.get_float("fraction")),
        min_area_(p.get_int("min_area")),
        connectivity_(static_cast<int>(p.get_int("connectivity"))),
        max_boxes_(p.get_int("max_boxes")),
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
    areas_.reserve(256);
    order_.reserve(256);
  }

  void process(Context& ctx) {
    const ImageView in = ctx.image("map");
    const cv::Mat map = cv_view(in);
    double out_w = in.width(), out_h = in.height();
    if (ctx.has("image")) {
      const ImageView image = ctx.image("image");
      out_w = image.width();
      out_h = image.height();
    } else if (width_ > 0) {
      out_w = static_cast<double>(width_);
      out_h = static_cast<double>(height_);
    }

    find_areas(map);
    const size_t kept = max_boxes_ > 0 ? std::min(order_.size(), size_t(max_boxes_))
                                       : order_.size();
    // A capacity that only grows (from 64) keeps the packet pool from reallocating every time
    // the number of areas changes.
    capacity_ = std::max({capacity_, kept, kMinCapacity});
    Output<saccade_objects_t> out = ctx.alloc_objects("objects", static_cast<uint32_t>(capacity_));
    const double sx = out_w / in.width(), sy = out_h / in.height();
    auto* base = reinterpret_cast<uint8_t*>(out->items);
    for (size_t rank = 0; rank < kept; ++rank) {
      const Area& a = areas_[order_[rank]];
      auto& o = *reinterpret_cast<saccade_object_t*>(base + rank * out->item_size);
      o.id = static_cast<int64_t>(rank);
      std::memcpy(o.label, label_.c_str(), label_.size() + 1);
      o.score = static_cast<float>(a.sum / double(a.area));
      o.flags = SACCADE_OBJECT_HAS_BOX;
      o.box[0] = static_cast<float>(a.x0 * sx);
      o.box[1] = static_cast<float>(a.y0 * sy);
      o.box[2] = static_cast<float>((a.x1 - a.x0 + 1) * sx);
      o.box[3] = static_cast<float>((a.y1 - a.y0 + 1) * sy);
      o.attribute_count = 0;
      set_attribute(o, "area", static_cast<float>(a.area));
      set_attribute(o, "peak", a.peak);
    }
    out->count = static_cast<uint32_t>(kept);
  }

 private:
  struct Area {
    int x0, y0, x1, y1;  // inclusive pixel bounds
    int64_t area;
    double sum;
    float peak;
  };

  // Fills areas_ (one per component, index = label − 1) and order_ (kept ones, best first).
  // The mask and the per-component statistics are one hand-written pass each:
  // cv::connectedComponentsWithStats costs several times cv::connectedComponents on small maps,
  // and the mean and peak need a pass over the labels anyway.
  void find_areas(const cv::Mat& map) {
    areas_.clear();
    order_.clear();
    float hi = 0;
    for (int y = 0; y < map.rows; ++y) {
      const float* s = map.ptr<float>(y);
      for (int x = 0; x < map.cols; ++x)
        if (std::isfinite(s[x]) && s[x] > hi) hi = s[x];
    }
    if (!(hi > 0)) return;
    // v ≥ t, and v > 0 when t = 0; NaN compares false and +Inf is excluded.
    const float t = std::max(static_cast<float>(fraction_ * hi),
                             std::numeric_limits<float>::denorm_min());
    const float finite_max = std::numeric_limits<float>::max();
    mask_.create(map.size(), CV_8U);
    for (int y = 0; y < map.rows; ++y) {
      const float* s = map.ptr<float>(y);
      uint8_t* m = mask_.ptr<uint8_t>(y);
      for (int x = 0; x < map.cols; ++x) m[x] = (s[x] >= t && s[x] <= finite_max) ? 255 : 0;
    }
    const int n = cv::connectedComponents(mask_, labels_, connectivity_, CV_32S);
    areas_.assign(size_t(std::max(n - 1, 0)), Area{map.cols, map.rows, -1, -1, 0, 0.0, 0.0f});
    // Run by run along each row: one update of the component per run, not per pixel.
    for (int y = 0; y < map.rows; ++y) {
      const float* s = map.ptr<float>(y);
      const int* l = labels_.ptr<int>(y);
      for (int x = 0; x < map.cols;) {
        const int label = l[x];
        if (label == 0) {
          ++x;
          continue;
        }
        const int start = x;
        double sum = 0;
        float peak = 0;
        for (; x < map.cols && l[x] == label; ++x) {
          sum += s[x];
          peak = std::max(peak, s[x]);
        }
        Area& a = areas_[size_t(label - 1)];
        a.x0 = std::min(a.x0, start);
        a.x1 = std::max(a.x1, x - 1);
        a.y0 = std::min(a.y0, y);
        a.y1 = std::max(a.y1, y);
        a.area += x - start;
        a.sum += sum;
        a.peak = std::max(a.peak, peak);
      }
    }
    for (size_t k = 0; k < areas_.size(); ++k)
      if (areas_[k].area >= min_area_) order_.push_back(k);
    std::sort(order_.begin(), order_.end(), [this](size_t i, size_t j) {
      const Area& a = areas_[i];
      const Area& b = areas_[j];
      const double ma = a.sum / double(a.area), mb = b.sum / double(b.area);
      if (ma != mb) return ma > mb;
      if (a.area != b.area) return a.area > b.area;
      if (a.y0 != b.y0) return a.y0 < b.y0;
      if (a.x0 != b.x0) return a.x0 < b.x0;
      return i < j;
    });
  }

  double fraction_;
  int64_t min_area_;
  int connectivity_;
  int64_t max_boxes_, width_, height_;
  std::string label_;
  // Reused across calls.
  cv::Mat mask_, labels_;
  std::vector<Area> areas_;
  std::vector<size_t> order_;
  size_t capacity_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(boxes_node, Boxes)

}  // namespace saccade::attention
