// saccade.io.overlay — renders what a pipeline found onto its camera image, for viewing and
// recording: a GRAY32F map (saliency, attention) blended as a heat map, then boxes or ellipses,
// labels and scores of objects.
//
// Ports: in `image` (GRAY8, BGR8, RGB8), in `objects` (optional), in `map` (GRAY32F, optional)
//        → out `rendered` (BGR8, the input's size).
// Params:
//   alpha       float 0..1 (default 0.5): heat map weight, out = (1-alpha)·image + alpha·color
//   colormap    enum jet|turbo|inferno|viridis|hot (default jet), cv::applyColorMap's maps
//   color       float list of 3 (B, G, R; default 0, 255, 0): shape and label color
//   thickness   int 1..20 (default 2): line thickness in pixels
//   shape       enum auto|box|ellipse (default auto): auto draws the ellipse inscribed in the
//               box for objects with an attribute `ellipse` > 0, the box otherwise
//   labels      bool (default true): write "label" (or "#id" without a label) above the shape
//   scores      bool (default true): append the score ("person 0.87")
//   font_scale  float (default 0.5)
// The heat map: the map's finite values are scaled linearly so that its minimum is 0 and its
// maximum 255 (a constant map gives 0; NaN counts as the minimum), resized bilinearly to the
// image if its size differs, colored with the map's 256-entry table, then blended. Boxes are drawn from (x, y) to
// (x + w - 1, y + h - 1), rounded to the nearest pixel. Objects without a box are not drawn.
//
//   view:
//     plugin: saccade.io.overlay
//     inputs: { image: camera.image, map: saliency.map, objects: tracker.objects }
//     params: { alpha: 0.4, colormap: jet, shape: auto }
#include "io_support.hpp"

#include <saccade/opencv.hpp>

#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>

namespace saccade::io {
namespace {

class Overlay : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.overlay")
        .name("Overlay renderer")
        .version("1.0.0")
        .summary("Draws objects and a heat map of a GRAY32F map onto an image (BGR8)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"io", "visualization"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8})
                   .doc("The picture to draw on."))
        .input(Port::of("objects", SACCADE_TYPE_OBJECTS)
                   .optional()
                   .doc("Objects with boxes in the image's pixels."))
        .input(Port::image("map", {SACCADE_PIXEL_GRAY32F})
                   .optional()
                   .doc("A map (saliency, attention) shown as a heat map; any size."))
        .output(Port::image("rendered", {SACCADE_PIXEL_BGR8}).doc("The rendered image."))
        .param(Param::Float("alpha", 0.5).range(0.0, 1.0).step(0.05).doc(
            "Heat map weight: out = (1 - alpha) * image + alpha * heat map color."))
        .param(Param::Enum("colormap", {"jet", "turbo", "inferno", "viridis", "hot"}, "jet")
                   .doc("OpenCV color map of the heat map."))
        .param(Param::FloatList("color", {0.0, 255.0, 0.0})
                   .count(3, 3)
                   .range(0.0, 255.0)
                   .doc("Shape and label color, B G R."))
        .param(Param::Int("thickness", 2).range(1, 20).unit("px").doc("Line thickness."))
        .param(Param::Enum("shape", {"auto", "box", "ellipse"}, "auto")
                   .doc("auto: the ellipse inscribed in the box when the object has an "
                        "attribute `ellipse` > 0, else the box."))
        .param(Param::Bool("labels", true).doc("Write each object's label above it."))
        .param(Param::Bool("scores", true).doc("Write each object's score after its label."))
        .param(Param::Float("font_scale", 0.5).range(0.1, 10.0).doc("Text size."));
  }

  explicit Overlay(const Params& p)
      : alpha_(p.get_float("alpha")),
        thickness_(int(p.get_int("thickness"))),
        shape_(p.get_enum_label("shape")),
        labels_(p.get_bool("labels")),
        scores_(p.get_bool("scores")),
        font_scale_(p.get_float("font_scale")) {
    const std::string map = p.get_enum_label("colormap");
    colormap_ = map == "turbo"     ? cv::COLORMAP_TURBO
                : map == "inferno" ? cv::COLORMAP_INFERNO
                : map == "viridis" ? cv::COLORMAP_VIRIDIS
                : map == "hot"     ? cv::COLORMAP_HOT
                                   : cv::COLORMAP_JET;
    cv::Mat ramp(1, 256, CV_8UC1), colored;
    for (int v = 0; v < 256; ++v) ramp.at<uint8_t>(0, v) = uint8_t(v);
    cv::applyColorMap(ramp, colored, colormap_);
    for (int v = 0; v < 256; ++v) palette_[size_t(v)] = colored.at<cv::Vec3b>(0, v);
    const auto c = p.get_list("color");
    color_ = cv::Scalar(c[0], c[1], c[2]);
    text_.reserve(96);
  }

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    OutputImage out = ctx.alloc_image("rendered", in.width(), in.height(), SACCADE_PIXEL_BGR8);
    if (in.has_intrinsics()) out.set_intrinsics(in.intrinsics());
    cv::Mat dst = cv_view(out);
    const cv::Mat src = cv_view(in);
    switch (in.format()) {
      case SACCADE_PIXEL_GRAY8: cv::cvtColor(src, dst, cv::COLOR_GRAY2BGR); break;
      case SACCADE_PIXEL_RGB8: cv::cvtColor(src, dst, cv::COLOR_RGB2BGR); break;
      default: src.copyTo(dst); break;
    }
    if (ctx.has("map")) blend_map(ctx.image("map"), dst);
    if (ctx.has("objects")) draw_objects(ctx.input("objects").latest().objects(), dst);
    if (!same_buffer(dst, out))
      throw Error(SACCADE_ERROR_INTERNAL, "overlay: drawing reallocated the output");
  }

 private:
  void blend_map(const ImageView& map_view, cv::Mat& dst) {
    const cv::Mat map = cv_view(map_view);
    double lo = INFINITY, hi = -INFINITY;
    for (int y = 0; y < map.rows; ++y) {
      const float* row = map.ptr<float>(y);
      for (int x = 0; x < map.cols; ++x)
        if (std::isfinite(row[x])) {
          lo = std::min(lo, double(row[x]));
          hi = std::max(hi, double(row[x]));
        }
    }
    const double scale = hi > lo ? 255.0 / (hi - lo) : 0.0;
    scaled_.create(map.rows, map.cols, CV_8UC1);
    for (int y = 0; y < map.rows; ++y) {
      const float* row = map.ptr<float>(y);
      uint8_t* s = scaled_.ptr<uint8_t>(y);
      for (int x = 0; x < map.cols; ++x)
        s[x] = std::isfinite(row[x]) ? cv::saturate_cast<uint8_t>((row[x] - lo) * scale) : 0;
    }
    const cv::Mat* gray = &scaled_;
    if (scaled_.size() != dst.size()) {
      cv::resize(scaled_, resized_, dst.size(), 0, 0, cv::INTER_LINEAR);
      gray = &resized_;
    }
    // Table lookup and blend by hand: applyColorMap allocates on every call.
    const float keep = float(1.0 - alpha_), add = float(alpha_);
    for (int y = 0; y < dst.rows; ++y) {
      const uint8_t* level = gray->ptr<uint8_t>(y);
      cv::Vec3b* d = dst.ptr<cv::Vec3b>(y);
      for (int x = 0; x < dst.cols; ++x) {
        const cv::Vec3b& c = palette_[level[x]];
        for (int ch = 0; ch < 3; ++ch)
          d[x][ch] = cv::saturate_cast<uint8_t>(keep * d[x][ch] + add * c[ch]);
      }
    }
  }

  void draw_objects(const saccade_objects_t& objects, cv::Mat& dst) {
    const auto* base = reinterpret_cast<const uint8_t*>(objects.items);
    for (uint32_t k = 0; k < objects.count && base; ++k) {
      const auto& o =
          *reinterpret_cast<const saccade_object_t*>(base + size_t(k) * objects.item_size);
      if (!(o.flags & SACCADE_OBJECT_HAS_BOX)) continue;
      const float bx = o.box[0], by = o.box[1], bw = o.box[2], bh = o.box[3];
      if (!std::isfinite(bx) || !std::isfinite(by) || !std::isfinite(bw) || !std::isfinite(bh) ||
          bw <= 0 || bh <= 0 || std::abs(bx) > 1e6f || std::abs(by) > 1e6f || bw > 1e6f ||
          bh > 1e6f)
        continue;
      const cv::Point p0(int(std::lround(bx)), int(std::lround(by)));
      const cv::Point p1(int(std::lround(bx + bw)) - 1, int(std::lround(by + bh)) - 1);
      if (wants_ellipse(o)) {
        const cv::Point2f center((p0.x + p1.x) / 2.0f, (p0.y + p1.y) / 2.0f);
        const cv::Size2f axes((p1.x - p0.x + 1) / 1.0f, (p1.y - p0.y + 1) / 1.0f);
        cv::ellipse(dst, cv::RotatedRect(center, axes, 0.0f), color_, thickness_, cv::LINE_8);
      } else {
        cv::rectangle(dst, p0, p1, color_, thickness_, cv::LINE_8);
      }
      if (labels_ || scores_) draw_label(o, p0, dst);
    }
  }

  bool wants_ellipse(const saccade_object_t& o) const {
    if (shape_ == "box") return false;
    if (shape_ == "ellipse") return true;
    const uint32_t n = std::min<uint32_t>(o.attribute_count, SACCADE_OBJECT_MAX_ATTRIBUTES);
    for (uint32_t a = 0; a < n; ++a)
      if (strncmp(o.attributes[a].name, "ellipse", SACCADE_NAME_SIZE) == 0)
        return o.attributes[a].value > 0;
    return false;
  }

  void draw_label(const saccade_object_t& o, cv::Point corner, cv::Mat& dst) {
    char buffer[96] = "";
    const int label_len = int(strnlen(o.label, SACCADE_NAME_SIZE));
    int n = 0;
    if (labels_) {
      if (label_len > 0)
        n = std::snprintf(buffer, sizeof buffer, "%.*s", label_len, o.label);
      else if (o.id >= 0)
        n = std::snprintf(buffer, sizeof buffer, "#%lld", static_cast<long long>(o.id));
    }
    if (scores_ && std::isfinite(o.score))
      std::snprintf(buffer + n, sizeof buffer - size_t(n), "%s%.2f", n > 0 ? " " : "", o.score);
    if (buffer[0] == '\0') return;
    text_.assign(buffer);  // reuses the reserved capacity
    const int y = corner.y - thickness_ - 2 >= 10 ? corner.y - thickness_ - 2
                                                 : corner.y + thickness_ + 12;
    cv::putText(dst, text_, cv::Point(corner.x, y), cv::FONT_HERSHEY_SIMPLEX, font_scale_,
                color_, 1, cv::LINE_8);
  }

  double alpha_;
  int thickness_;
  std::string shape_;
  bool labels_, scores_;
  double font_scale_;
  int colormap_;
  cv::Scalar color_;
  std::array<cv::Vec3b, 256> palette_;  // color of each heat level
  cv::Mat scaled_, resized_;
  std::string text_;
};

}  // namespace

SACCADE_NODE_CLASS(overlay_node, Overlay)

}  // namespace saccade::io
