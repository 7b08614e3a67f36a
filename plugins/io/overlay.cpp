// saccade.io.overlay — renders what a pipeline found onto its camera image, for viewing and
// recording: a GRAY32F map (saliency, attention) blended as a heat map, then boxes or ellipses,
// ids, labels and scores of objects, bars for numeric attributes (attention, interest), and
// caption lines top-left (texts and named values of the frame: a room label, a verdict, a state).
//
// Ports: in `image` (GRAY8, BGR8, RGB8), in `objects` (optional), in `map` (GRAY32F, optional),
//        in `caption`, `caption2` (text, optional), in `values`, `values2`, `values3` (vector,
//        optional) → out `rendered` (BGR8, the input's size).
// Params:
//   alpha       float 0..1 (default 0.5): heat map weight, out = (1-alpha)·image + alpha·color
//   colormap    enum jet|turbo|inferno|viridis|hot (default jet), cv::applyColorMap's maps
//   color       float list of 3 (B, G, R; default 0, 255, 0): shape and label color
//   thickness   int 1..20 (default 2): line thickness in pixels
//   shape       enum auto|box|ellipse (default auto): auto draws the ellipse inscribed in the
//               box for objects with an attribute `ellipse` > 0, the box otherwise
//   ids         bool (default false): write the object's id first ("#3 person 0.87"); objects
//               with id < 0 get none
//   labels      bool (default true): write "label" (or "#id" without a label) above the shape
//   scores      bool (default true): append the score ("person 0.87")
//   font_scale  float (default 0.5)
//   bars        string (default "" = none): "name, name, ..." attributes drawn as horizontal bars
//               (at most 8 distinct names of at most 31 bytes)
//   bar_range   float list of 2 (default 0, 1): the values of an empty and a full bar
//   bar_length  int 4..1000 px (default 40), bar_height int 1..100 px (default 4)
//   caption_prefix, caption2_prefix  string (default ""): written before each line of the text
//   value_names string (default "" = all): "name, name, ..." elements of the vectors written
//               on their value lines (alerts are checked whatever value_names says)
//   alerts      string (default ""): "name, ..." elements written as the name in capitals, in
//               alert_color, when their value is nonzero (nothing when 0 or NaN)
//   caption_scale float 0.1..10 (default 0.5), caption_thickness int 1..10 (default 1)
//   caption_color, alert_color  float lists of 3 B, G, R (default 255, 255, 255 and 0, 0, 255)
// Caption lines, top to bottom from the image's top-left corner: each '\n'-separated line of
// `caption` then of `caption2` (prefixed; empty lines skipped), then per vector `values`,
// `values2`, `values3` one line "name value  name value" (value printed %.3g, an unnamed
// element as its value alone, alerts left out) followed by one line per raised alert. Each line
// sits on a black band: text size (w, h) and baseline b of cv::getTextSize, the band is
// (0, y) to (w + 3, y + h + b + 3), the text's origin (2, y + 2 + h), the next line at
// y + h + b + 4. An input without a packet on a frame writes nothing for that frame.
// Bars: one row per name of `bars`, in that order, for each object that has the attribute with
// a finite value (an object without it gets no bar for it and the rows below move up): the
// first round(f·bar_length) pixels of the bar_length x bar_height bar are in `color`, the rest
// in a quarter of it, f = (value − lo)/(hi − lo) clamped to [0, 1]; right of the bar,
// "name value" (the value unclamped, 2 decimals). Rows are bar_height or the text's height
// apart, whichever is larger, plus 2 px. The rows' block starts thickness + 2 px right of the
// box, or as far left of it when it does not fit on the right, or is moved into the image when
// it fits neither side; its top is the box's top, moved into the image if the block would
// cross the top or bottom edge. Blocks of earlier objects are not overdrawn: where both sides
// would cover one, the block moves down, just below the blocks it would cover, as long as it
// stays in the image (else it keeps its place).
// The heat map: the map's finite values are scaled linearly so that its minimum is 0 and its
// maximum 255 (a constant map gives 0; NaN counts as the minimum), resized bilinearly to the
// image if its size differs, colored with the map's 256-entry table, then blended. Boxes are drawn from (x, y) to
// (x + w - 1, y + h - 1), rounded to the nearest pixel. Objects without a box are not drawn.
//
//   view:
//     plugin: saccade.io.overlay
//     inputs: { image: camera.image, map: saliency.map, objects: tracker.objects }
//     params: { alpha: 0.4, colormap: jet, shape: auto, ids: true, bars: "attention, interest" }
//   (a caption: inputs { caption: places.label, values: reject.rejection },
//    params { caption_prefix: "room: ", value_names: "rejected", alerts: "rejected" })
#include "io_support.hpp"

#include <saccade/opencv.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::io {
namespace overlay_detail {

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// "attention, interest" -> {"attention", "interest"}; "" -> none. Errors name `param` and call
// a name `what` ("attribute", "element"); at most `most` names.
std::vector<std::string> parse_names(const std::string& text, const char* param,
                                     const std::string& what, size_t most) {
  std::vector<std::string> names;
  if (trim(text).empty()) return names;
  std::istringstream in(text);
  int entry = 0;
  for (std::string name; std::getline(in, name, ',');) {
    ++entry;
    name = trim(name);
    if (name.empty())
      throw std::invalid_argument(std::string("param '") + param + "': entry " +
                                  std::to_string(entry) + " of '" + text + "' is empty (expected \"name, name, ...\")");
    if (name.size() >= SACCADE_NAME_SIZE)
      throw std::invalid_argument(std::string("param '") + param + "': " + what + " '" + name +
                                  "' is longer than " + std::to_string(SACCADE_NAME_SIZE - 1) +
                                  " bytes, so no " + what + " can match it");
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw std::invalid_argument(std::string("param '") + param + "': " + what + " '" + name +
                                  "' twice");
    names.push_back(name);
  }
  if (text.find_last_not_of(" \t\r\n") != std::string::npos &&
      text[text.find_last_not_of(" \t\r\n")] == ',')
    throw std::invalid_argument(std::string("param '") + param + "': '" + text +
                                "' ends with an empty entry");
  if (names.size() > most)
    throw std::invalid_argument(std::string("param '") + param + "': " +
                                std::to_string(names.size()) + " " + what + "s, at most " +
                                std::to_string(most));
  return names;
}

// Whether `name` (of at most SACCADE_NAME_SIZE bytes, maybe unterminated) is in `names`.
bool listed(const std::vector<std::string>& names, const char* name) {
  for (const std::string& n : names)
    if (strncmp(n.c_str(), name, SACCADE_NAME_SIZE) == 0) return true;
  return false;
}

}  // namespace overlay_detail

namespace {

class Overlay : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.overlay")
        .name("Overlay renderer")
        .version("1.0.0")
        .summary("Draws objects, a heat map of a GRAY32F map and caption lines (texts, named "
                 "values) onto an image (BGR8)")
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
        .input(Port::of("caption", SACCADE_TYPE_TEXT)
                   .optional()
                   .doc("Text written top-left, one band per '\\n'-separated line."))
        .input(Port::of("caption2", SACCADE_TYPE_TEXT)
                   .optional()
                   .doc("A second text, written below `caption`."))
        .input(Port::of("values", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("A vector written below the captions as one \"name value\" line."))
        .input(Port::of("values2", SACCADE_TYPE_VECTOR).optional().doc("A second vector."))
        .input(Port::of("values3", SACCADE_TYPE_VECTOR).optional().doc("A third vector."))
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
        .param(Param::Bool("ids", false).doc("Write each object's id (\"#3\") before its label."))
        .param(Param::Bool("labels", true).doc("Write each object's label above it."))
        .param(Param::Bool("scores", true).doc("Write each object's score after its label."))
        .param(Param::Float("font_scale", 0.5).range(0.1, 10.0).doc("Text size."))
        .param(Param::String("bars", "").doc(
            "Attributes drawn as labelled horizontal bars beside each object, \"name, name\"; "
            "an object without one gets no bar for it."))
        .param(Param::FloatList("bar_range", {0.0, 1.0})
                   .count(2, 2)
                   .doc("Values of an empty and a full bar (lo < hi); values beyond are clamped."))
        .param(Param::Int("bar_length", 40).range(4, 1000).unit("px").doc("Full bar length."))
        .param(Param::Int("bar_height", 4).range(1, 100).unit("px").doc("Bar thickness."))
        .param(Param::String("caption_prefix", "").doc("Written before each line of `caption`."))
        .param(Param::String("caption2_prefix", "").doc("Written before each line of `caption2`."))
        .param(Param::String("value_names", "").doc(
            "Vector elements to write, \"name, name\"; empty = all."))
        .param(Param::String("alerts", "").doc(
            "Vector elements written as their name in capitals, on a line of their own in "
            "alert_color, when nonzero; nothing when 0 or NaN."))
        .param(Param::Float("caption_scale", 0.5).range(0.1, 10.0).doc("Caption text size."))
        .param(Param::Int("caption_thickness", 1).range(1, 10).unit("px").doc(
            "Caption stroke thickness."))
        .param(Param::FloatList("caption_color", {255.0, 255.0, 255.0})
                   .count(3, 3)
                   .range(0.0, 255.0)
                   .doc("Caption text color, B G R (on black bands)."))
        .param(Param::FloatList("alert_color", {0.0, 0.0, 255.0})
                   .count(3, 3)
                   .range(0.0, 255.0)
                   .doc("Alert text color, B G R."));
  }

  explicit Overlay(const Params& p)
      : alpha_(p.get_float("alpha")),
        thickness_(int(p.get_int("thickness"))),
        shape_(p.get_enum_label("shape")),
        ids_(p.get_bool("ids")),
        labels_(p.get_bool("labels")),
        scores_(p.get_bool("scores")),
        font_scale_(p.get_float("font_scale")),
        bar_names_(overlay_detail::parse_names(p.get_string("bars"), "bars", "attribute",
                                               SACCADE_OBJECT_MAX_ATTRIBUTES)),
        bar_length_(int(p.get_int("bar_length"))),
        bar_height_(int(p.get_int("bar_height"))),
        caption_prefixes_{p.get_string("caption_prefix"), p.get_string("caption2_prefix")},
        value_names_(overlay_detail::parse_names(p.get_string("value_names"), "value_names",
                                                 "element", 64)),
        alerts_(overlay_detail::parse_names(p.get_string("alerts"), "alerts", "element", 64)),
        caption_scale_(p.get_float("caption_scale")),
        caption_thickness_(int(p.get_int("caption_thickness"))) {
    const auto range = p.get_list("bar_range");
    bar_lo_ = range[0];
    bar_hi_ = range[1];
    if (!std::isfinite(bar_lo_) || !std::isfinite(bar_hi_) || !(bar_lo_ < bar_hi_)) {
      std::ostringstream m;
      m << "param 'bar_range': [" << bar_lo_ << ", " << bar_hi_
        << "] must be two finite values lo < hi";
      throw std::invalid_argument(m.str());
    }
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
    bar_rest_color_ = color_ * 0.25;
    text_.reserve(96);
    bar_texts_.resize(bar_names_.size());
    for (auto& t : bar_texts_) t.reserve(96);
    placed_blocks_.reserve(64);
    bar_values_.resize(bar_names_.size());
    const auto cc = p.get_list("caption_color"), ac = p.get_list("alert_color");
    caption_color_ = cv::Scalar(cc[0], cc[1], cc[2]);
    alert_color_ = cv::Scalar(ac[0], ac[1], ac[2]);
    line_.reserve(256);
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
    int caption_y = 0;
    static const char* const kCaptions[2] = {"caption", "caption2"};
    for (int c = 0; c < 2; ++c)
      if (ctx.has(kCaptions[c]))
        draw_caption_text(ctx.input(kCaptions[c]).latest().text(), caption_prefixes_[c],
                          caption_y, dst);
    for (const char* port : {"values", "values2", "values3"})
      if (ctx.has(port)) draw_caption_values(ctx.input(port).latest().vector(), caption_y, dst);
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
    placed_blocks_.clear();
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
      if (ids_ || labels_ || scores_) draw_label(o, p0, dst);
      if (!bar_names_.empty()) draw_bars(o, p0, p1, dst);
    }
  }

  // Whether `o` has attribute `name` with a finite value, and that value.
  static bool attribute_value(const saccade_object_t& o, const std::string& name, double& value) {
    const uint32_t n = std::min<uint32_t>(o.attribute_count, SACCADE_OBJECT_MAX_ATTRIBUTES);
    for (uint32_t a = 0; a < n; ++a)
      if (strncmp(o.attributes[a].name, name.c_str(), SACCADE_NAME_SIZE) == 0) {
        value = o.attributes[a].value;
        return std::isfinite(value);
      }
    return false;
  }

  void draw_bars(const saccade_object_t& o, cv::Point p0, cv::Point p1, cv::Mat& dst) {
    // The present bars' texts and the block's size, then its place, then the drawing.
    size_t present = 0;
    int text_width = 0, text_height = 0;
    for (size_t b = 0; b < bar_names_.size(); ++b) {
      double value = 0;
      if (!attribute_value(o, bar_names_[b], value)) {
        bar_texts_[b].clear();
        continue;
      }
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "%s %.2f", bar_names_[b].c_str(), value);
      bar_texts_[b].assign(buffer);
      bar_values_[b] = value;
      int baseline = 0;
      const cv::Size size =
          cv::getTextSize(bar_texts_[b], cv::FONT_HERSHEY_SIMPLEX, font_scale_, 1, &baseline);
      text_width = std::max(text_width, size.width);
      text_height = std::max(text_height, size.height);
      ++present;
    }
    if (present == 0) return;
    const int gap = thickness_ + 2;
    const int row = std::max(bar_height_, text_height) + 2;
    const int block_w = bar_length_ + 3 + text_width, block_h = int(present) * row;
    const int right = p1.x + gap, left = p0.x - gap - block_w;
    const auto fits = [&](int at) { return at >= 0 && at + block_w <= dst.cols; };
    int x = fits(right)  ? right
            : fits(left) ? left
                         : std::clamp(right, 0, std::max(0, dst.cols - block_w));
    int y = std::clamp(p0.y, 0, std::max(0, dst.rows - block_h));
    // Away from the blocks already drawn: the other side, else lower down.
    const auto covers = [&](int at_x, int at_y) {
      const cv::Rect r(at_x, at_y, block_w, block_h);
      int below = -1;
      for (const cv::Rect& b : placed_blocks_)
        if ((r & b).area() > 0) below = std::max(below, b.y + b.height);
      return below;  // -1: covers none; else the lowest bottom edge of those it covers
    };
    if (covers(x, y) >= 0) {
      if (x == right && fits(left) && covers(left, y) < 0) {
        x = left;
      } else {
        int lower = y;
        for (int below = covers(x, lower); below >= 0 && lower + block_h <= dst.rows;
             below = covers(x, lower))
          lower = below;
        if (lower + block_h <= dst.rows) y = lower;
      }
    }
    placed_blocks_.emplace_back(x, y, block_w, block_h);
    for (size_t b = 0; b < bar_names_.size(); ++b) {
      if (bar_texts_[b].empty()) continue;
      const double f = std::clamp((bar_values_[b] - bar_lo_) / (bar_hi_ - bar_lo_), 0.0, 1.0);
      const int filled = int(std::lround(f * bar_length_));
      const int bar_top = y + (row - bar_height_) / 2;
      const int bar_bottom = bar_top + bar_height_ - 1;
      if (filled > 0)
        cv::rectangle(dst, cv::Point(x, bar_top), cv::Point(x + filled - 1, bar_bottom), color_,
                      cv::FILLED, cv::LINE_8);
      if (filled < bar_length_)
        cv::rectangle(dst, cv::Point(x + filled, bar_top),
                      cv::Point(x + bar_length_ - 1, bar_bottom), bar_rest_color_, cv::FILLED,
                      cv::LINE_8);
      const int baseline_y = y + (row + text_height) / 2;
      cv::putText(dst, bar_texts_[b], cv::Point(x + bar_length_ + 3, baseline_y),
                  cv::FONT_HERSHEY_SIMPLEX, font_scale_, color_, 1, cv::LINE_8);
      y += row;
    }
  }

  // One caption line on its black band at `y`, which moves below it.
  void draw_caption_line(const std::string& line, const cv::Scalar& color, int& y,
                         cv::Mat& dst) const {
    int baseline = 0;
    const cv::Size size = cv::getTextSize(line, cv::FONT_HERSHEY_SIMPLEX, caption_scale_,
                                          caption_thickness_, &baseline);
    cv::rectangle(dst, cv::Point(0, y), cv::Point(size.width + 3, y + size.height + baseline + 3),
                  cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_8);
    cv::putText(dst, line, cv::Point(2, y + 2 + size.height), cv::FONT_HERSHEY_SIMPLEX,
                caption_scale_, color, caption_thickness_, cv::LINE_8);
    y += size.height + baseline + 4;
  }

  // Each non-empty line of `text` (a trailing '\r' dropped), after `prefix`.
  void draw_caption_text(const saccade_text_t& text, const std::string& prefix, int& y,
                         cv::Mat& dst) {
    const char* data = text.data ? text.data : "";
    const size_t length = text.data ? text.length : 0;
    for (size_t begin = 0; begin < length;) {
      const void* found = std::memchr(data + begin, '\n', length - begin);
      const size_t end = found ? size_t(static_cast<const char*>(found) - data) : length;
      size_t stop = end;
      if (stop > begin && data[stop - 1] == '\r') --stop;
      if (stop > begin) {
        line_.assign(prefix);
        line_.append(data + begin, stop - begin);
        draw_caption_line(line_, caption_color_, y, dst);
      }
      begin = end + 1;
    }
  }

  // One "name value  name value" line of the selected, non-alert elements, then one line per
  // raised alert.
  void draw_caption_values(const saccade_vector_t& v, int& y, cv::Mat& dst) {
    const auto name_of = [&](uint32_t i) -> const char* {
      return v.names ? v.names + size_t(i) * SACCADE_NAME_SIZE : "";
    };
    line_.clear();
    for (uint32_t i = 0; i < v.count && v.data; ++i) {
      const char* name = name_of(i);
      if (!value_names_.empty() && !overlay_detail::listed(value_names_, name)) continue;
      if (overlay_detail::listed(alerts_, name)) continue;
      char buffer[SACCADE_NAME_SIZE + 48];
      const int name_len = int(strnlen(name, SACCADE_NAME_SIZE));
      std::snprintf(buffer, sizeof buffer, "%s%.*s%s%.3g", line_.empty() ? "" : "  ", name_len,
                    name, name_len > 0 ? " " : "", double(v.data[i]));
      line_.append(buffer);
    }
    if (!line_.empty()) draw_caption_line(line_, caption_color_, y, dst);
    for (uint32_t i = 0; i < v.count && v.data; ++i) {
      const char* name = name_of(i);
      if (!overlay_detail::listed(alerts_, name)) continue;
      if (!std::isfinite(v.data[i]) || v.data[i] == 0.0f) continue;
      line_.assign(name, strnlen(name, SACCADE_NAME_SIZE));
      for (char& ch : line_)
        if (ch >= 'a' && ch <= 'z') ch = char(ch - 'a' + 'A');
      draw_caption_line(line_, alert_color_, y, dst);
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
    if (ids_ && o.id >= 0)
      n = std::snprintf(buffer, sizeof buffer, "#%lld", static_cast<long long>(o.id));
    if (labels_) {
      if (label_len > 0)
        n += std::snprintf(buffer + n, sizeof buffer - size_t(n), "%s%.*s", n > 0 ? " " : "",
                           label_len, o.label);
      else if (o.id >= 0 && n == 0)
        n = std::snprintf(buffer, sizeof buffer, "#%lld", static_cast<long long>(o.id));
    }
    if (scores_ && std::isfinite(o.score))
      std::snprintf(buffer + n, sizeof buffer - size_t(n), "%s%.2f", n > 0 ? " " : "", o.score);
    if (buffer[0] == '\0') return;
    text_.assign(buffer);  // reuses the reserved capacity
    const int y = corner.y - thickness_ - 2 >= 10 ? corner.y - thickness_ - 2
                                                 : corner.y + thickness_ + 12;
    // Moved left, as far as needed, to end inside the image: a box at the right edge keeps a
    // whole label.
    int baseline = 0;
    const int width = cv::getTextSize(text_, cv::FONT_HERSHEY_SIMPLEX, font_scale_, 1, &baseline).width;
    const int x = std::max(0, std::min(corner.x, dst.cols - width));
    cv::putText(dst, text_, cv::Point(x, y), cv::FONT_HERSHEY_SIMPLEX, font_scale_, color_, 1,
                cv::LINE_8);
  }

  double alpha_;
  int thickness_;
  std::string shape_;
  bool ids_, labels_, scores_;
  double font_scale_;
  std::vector<std::string> bar_names_;
  int bar_length_, bar_height_;
  double bar_lo_ = 0, bar_hi_ = 1;
  cv::Scalar bar_rest_color_;
  std::vector<std::string> bar_texts_;  // this object's "name value", empty = no bar
  std::vector<double> bar_values_;
  std::vector<cv::Rect> placed_blocks_;  // this frame's bar blocks so far
  int colormap_;
  cv::Scalar color_;
  std::array<cv::Vec3b, 256> palette_;  // color of each heat level
  cv::Mat scaled_, resized_;
  std::string text_;
  std::string caption_prefixes_[2];
  std::vector<std::string> value_names_, alerts_;
  double caption_scale_;
  int caption_thickness_;
  cv::Scalar caption_color_, alert_color_;
  std::string line_;  // the caption line being drawn
};

}  // namespace

SACCADE_NODE_CLASS(overlay_node, Overlay)

}  // namespace saccade::io
