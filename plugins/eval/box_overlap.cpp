// saccade.eval.box_overlap — pixel-area precision, recall and F-measure of detected boxes
// against truth boxes, per frame and summarized over a run: the measure of Ratajczak et al.
// 2016 §IV ("precision, recall and F-measure between the bounding box areas obtained by the
// model and the ground truth").
//
// Ports: in `detected` (objects, required; triggers), `truth` (objects, required),
//        `image` (any format, optional: only its size, the frame the boxes are clipped to)
//        → out `scores` (vector [precision, recall, f, tp_area, det_area, truth_area, counted],
//          named).
// Per frame, with D = union of the detected boxes and T = union of the truth boxes (objects
// with a box of positive size whose label passes the filters, truth objects with a
// `visibility` attribute below `min_visibility` left out), all clipped to the frame when its
// size is known (the `image` input, else `width`×`height`; with neither, no clipping):
//   tp_area = |D ∩ T|, det_area = |D|, truth_area = |T|  (px²)
//   precision = tp/det, recall = tp/truth, f = 2·p·r/(p + r) (0 when p + r = 0)
// Areas are exact: the union is cut along every box edge (coordinate compression), which for
// integer boxes equals counting the pixels of the rasterized unions, without a frame-sized
// mask per call.
// Conventions for frames where a ratio is 0/0 (the paper does not state them; these keep a
// false alarm and a miss from looking good):
//   detections but no truth (false alarm)  precision 0, recall 0, f 0; counted
//   truth but no detection (miss)          precision 0, recall 0, f 0; counted
//   neither (correct rejection)            precision 1, recall 1, f 1; counted only with
//                                          empty_frames: perfect (default skip: left out of
//                                          the means, counted as `frames_empty`)
// `counted` is 1 when the frame enters the macro means, else 0.
// Summary, logged and written as JSON to `summary` on stop (when set): frame counts (all,
// counted, empty, false alarm, missed, both), micro averages (Σtp/Σdet, Σtp/Σtruth, their F;
// null when a sum is 0) and the sums of the areas, macro averages (mean over counted frames
// of the per-frame precision, recall and f — the paper's "mean precision" — and f_of_means,
// the F of the mean precision and recall, which is how the paper's F column reads), and the
// params.
// The sums run from start (or reset) to stop.
// Params:
//   truth_label     string (default "person"): truth objects kept; "" = every label
//   detected_label  string (default ""): detected objects kept; "" = every label
//   min_visibility  float [0, 1] (default 0): truth objects whose `visibility` attribute is
//                   lower are left out (objects without it are kept)
//   width, height   int px ≥ 0 (default 0 = unknown): frame size when `image` is not connected
//   empty_frames    enum skip|perfect (default skip), see above
//   summary         path (default "" = no file): where the summary JSON is written on stop
//
//   score:
//     plugin: saccade.eval.box_overlap
//     inputs: { detected: decision.objects, truth: camera.truth_objects, image: camera.color }
//     params: { truth_label: person, min_visibility: 0.1, summary: results/summary.json }
#include <saccade/plugin.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::eval {
namespace {

struct Rect {
  double x0, y0, x1, y1;
};

// Area of D, T and D ∩ T for two sets of rectangles, exactly. Buffers are kept between calls.
// The F-measure of a precision and a recall: their harmonic mean, 0 when both are 0.
double f_measure(double p, double r) { return p + r > 0 ? 2 * p * r / (p + r) : 0.0; }

class UnionAreas {
 public:
  struct Result {
    double det = 0, truth = 0, both = 0;
  };

  Result measure(const std::vector<Rect>& det, const std::vector<Rect>& truth) {
    Result r;
    xs_.clear();
    ys_.clear();
    for (const auto* set : {&det, &truth})
      for (const Rect& b : *set) {
        xs_.push_back(b.x0);
        xs_.push_back(b.x1);
        ys_.push_back(b.y0);
        ys_.push_back(b.y1);
      }
    if (xs_.empty()) return r;
    std::sort(xs_.begin(), xs_.end());
    xs_.erase(std::unique(xs_.begin(), xs_.end()), xs_.end());
    std::sort(ys_.begin(), ys_.end());
    ys_.erase(std::unique(ys_.begin(), ys_.end()), ys_.end());
    const size_t ny = ys_.size();
    // For each vertical slab between consecutive x edges, coverage counts along y from
    // +1/−1 marks at the boxes' y edges.
    for (size_t i = 0; i + 1 < xs_.size(); ++i) {
      const double xa = xs_[i], xb = xs_[i + 1];
      cover_det_.assign(ny, 0);
      cover_truth_.assign(ny, 0);
      mark(det, xa, xb, cover_det_);
      mark(truth, xa, xb, cover_truth_);
      int in_det = 0, in_truth = 0;
      for (size_t j = 0; j + 1 < ny; ++j) {
        in_det += cover_det_[j];
        in_truth += cover_truth_[j];
        const double cell = (xb - xa) * (ys_[j + 1] - ys_[j]);
        if (in_det > 0) r.det += cell;
        if (in_truth > 0) r.truth += cell;
        if (in_det > 0 && in_truth > 0) r.both += cell;
      }
    }
    return r;
  }

 private:
  void mark(const std::vector<Rect>& boxes, double xa, double xb, std::vector<int>& cover) const {
    for (const Rect& b : boxes) {
      if (b.x0 > xa || b.x1 < xb) continue;
      cover[index(b.y0)] += 1;
      cover[index(b.y1)] -= 1;
    }
  }
  size_t index(double y) const {
    return size_t(std::lower_bound(ys_.begin(), ys_.end(), y) - ys_.begin());
  }

  std::vector<double> xs_, ys_;
  std::vector<int> cover_det_, cover_truth_;
};

const char* const kScoreNames[] = {"precision", "recall",     "f",      "tp_area",
                                   "det_area",  "truth_area", "counted"};
constexpr uint32_t kScoreCount = 7;

class BoxOverlap : public Node {
 public:
  static Description describe() {
    return Description("saccade.eval.box_overlap")
        .name("Box overlap evaluation")
        .version("1.0.0")
        .summary("Pixel-area precision, recall and F-measure of detected boxes against truth "
                 "boxes, per frame and summarized as JSON")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Ratajczak, Pellerin, Labourey, Garbay 2016, A fast audiovisual attention model "
               "for human detection and localization on a companion robot, §IV")
        .tags({"evaluation", "detection"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("detected", SACCADE_TYPE_OBJECTS).doc("Detected boxes of one frame."))
        .input(Port::of("truth", SACCADE_TYPE_OBJECTS).doc("Truth boxes of the same frame."))
        .input(Port::image("image")
                   .optional()
                   .doc("The frame (only its size is used: boxes are clipped to it)."))
        .output(Port::of("scores", SACCADE_TYPE_VECTOR)
                    .doc("[precision, recall, f, tp_area, det_area, truth_area, counted] of this "
                         "frame; areas in px²."))
        .param(Param::String("truth_label", "person")
                   .doc("Label of the truth objects scored; empty = every label."))
        .param(Param::String("detected_label", "")
                   .doc("Label of the detected objects scored; empty = every label."))
        .param(Param::Float("min_visibility", 0.0)
                   .range(0.0, 1.0)
                   .doc("Truth objects whose `visibility` attribute is below this are left "
                        "out."))
        .param(Param::Int("width", 0)
                   .range(0, 65536)
                   .unit("px")
                   .doc("Frame width for clipping when `image` is not connected; 0 = unknown."))
        .param(Param::Int("height", 0)
                   .range(0, 65536)
                   .unit("px")
                   .doc("Frame height for clipping when `image` is not connected; 0 = "
                        "unknown."))
        .param(Param::Enum("empty_frames", {"skip", "perfect"}, "skip")
                   .doc("Frames with neither truth nor detection: skip leaves them out of the "
                        "means; perfect counts them as precision = recall = f = 1."))
        .param(Param::Path("summary", "")
                   .doc("JSON file written on stop with the run's summary; empty = none."));
  }

  explicit BoxOverlap(const Params& p)
      : truth_label_(p.get_string("truth_label")),
        detected_label_(p.get_string("detected_label")),
        min_visibility_(p.get_float("min_visibility")),
        width_(p.get_int("width")),
        height_(p.get_int("height")),
        count_empty_(p.get_enum_label("empty_frames") == "perfect"),
        summary_path_(p.get_path("summary")) {
    if ((width_ == 0) != (height_ == 0))
      throw std::invalid_argument("params 'width' = " + std::to_string(width_) +
                                  " and 'height' = " + std::to_string(height_) +
                                  ": give both or neither");
  }

  void process(Context& ctx) {
    const saccade_objects_t& detected = ctx.input("detected").latest().objects();
    const saccade_objects_t& truth = ctx.input("truth").latest().objects();
    double frame_w = static_cast<double>(width_), frame_h = static_cast<double>(height_);
    if (ctx.has("image")) {
      const ImageView image = ctx.image("image");
      frame_w = image.width();
      frame_h = image.height();
    }
    collect(detected, "detected", detected_label_, 0.0, frame_w, frame_h, det_boxes_);
    collect(truth, "truth", truth_label_, min_visibility_, frame_w, frame_h, truth_boxes_);
    const UnionAreas::Result a = areas_.measure(det_boxes_, truth_boxes_);

    double precision = 0, recall = 0, f = 0;
    bool counted = true;
    ++frames_;
    if (a.det > 0 && a.truth > 0) {
      precision = a.both / a.det;
      recall = a.both / a.truth;
      f = f_measure(precision, recall);
      ++frames_both_;
    } else if (a.det > 0) {
      ++frames_false_alarm_;
    } else if (a.truth > 0) {
      ++frames_missed_;
    } else {
      precision = recall = f = 1;
      counted = count_empty_;
      ++frames_empty_;
    }
    if (counted) {
      ++frames_counted_;
      sum_precision_ += precision;
      sum_recall_ += recall;
      sum_f_ += f;
    }
    sum_tp_ += a.both;
    sum_det_ += a.det;
    sum_truth_ += a.truth;

    Output<saccade_vector_t> out = ctx.alloc_vector("scores", kScoreCount, true);
    const double values[kScoreCount] = {precision, recall, f, a.both, a.det, a.truth,
                                        counted ? 1.0 : 0.0};
    for (uint32_t k = 0; k < kScoreCount; ++k) {
      out->data[k] = static_cast<float>(values[k]);
      std::strncpy(out->names + size_t(k) * SACCADE_NAME_SIZE, kScoreNames[k],
                   SACCADE_NAME_SIZE - 1);
    }
  }

  void stop() {
    const nlohmann::ordered_json s = summary();
    info("box_overlap summary: " + s.dump());
    if (summary_path_.empty()) return;
    std::ofstream file(summary_path_, std::ios::trunc);
    if (file) file << s.dump(2) << "\n";
    if (!file)
      throw Error(SACCADE_ERROR_IO, "param 'summary': cannot write the summary JSON to '" +
                                        summary_path_ + "': " + std::strerror(errno));
  }

  void reset() {
    frames_ = frames_counted_ = frames_empty_ = frames_false_alarm_ = frames_missed_ =
        frames_both_ = 0;
    sum_precision_ = sum_recall_ = sum_f_ = sum_tp_ = sum_det_ = sum_truth_ = 0;
  }

 private:
  // Boxes of `objects` passing the label and visibility filters, clipped to the frame.
  static void collect(const saccade_objects_t& objects, const char* port, const std::string& label,
                      double min_visibility, double frame_w, double frame_h,
                      std::vector<Rect>& boxes) {
    boxes.clear();
    if (objects.count == 0) return;
    if (!objects.items || objects.item_size == 0 || objects.count > objects.capacity)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  std::string("input '") + port + "': malformed objects packet (count " +
                      std::to_string(objects.count) + ", capacity " +
                      std::to_string(objects.capacity) + ", item size " +
                      std::to_string(objects.item_size) + ")");
    const auto* base = reinterpret_cast<const uint8_t*>(objects.items);
    for (uint32_t k = 0; k < objects.count; ++k) {
      const auto& o = *reinterpret_cast<const saccade_object_t*>(base + size_t(k) *
                                                                  objects.item_size);
      if (!(o.flags & SACCADE_OBJECT_HAS_BOX)) continue;
      if (!label.empty() && std::strncmp(o.label, label.c_str(), SACCADE_NAME_SIZE) != 0)
        continue;
      if (min_visibility > 0 && below_visibility(o, min_visibility)) continue;
      Rect r{o.box[0], o.box[1], double(o.box[0]) + o.box[2], double(o.box[1]) + o.box[3]};
      if (!(std::isfinite(r.x0) && std::isfinite(r.y0) && std::isfinite(r.x1) &&
            std::isfinite(r.y1)))
        continue;
      if (frame_w > 0) {
        r.x0 = std::clamp(r.x0, 0.0, frame_w);
        r.x1 = std::clamp(r.x1, 0.0, frame_w);
        r.y0 = std::clamp(r.y0, 0.0, frame_h);
        r.y1 = std::clamp(r.y1, 0.0, frame_h);
      }
      if (r.x1 > r.x0 && r.y1 > r.y0) boxes.push_back(r);
    }
  }

  static bool below_visibility(const saccade_object_t& o, double min_visibility) {
    const uint32_t n = std::min<uint32_t>(o.attribute_count, SACCADE_OBJECT_MAX_ATTRIBUTES);
    for (uint32_t a = 0; a < n; ++a)
      if (std::strncmp(o.attributes[a].name, "visibility", SACCADE_NAME_SIZE) == 0)
        return o.attributes[a].value < min_visibility;
    return false;
  }

  static nlohmann::ordered_json ratio(double num, double den) {
    return den > 0 ? nlohmann::ordered_json(num / den) : nlohmann::ordered_json(nullptr);
  }

  nlohmann::ordered_json summary() const {
    using json = nlohmann::ordered_json;
    json micro;
    micro["precision"] = ratio(sum_tp_, sum_det_);
    micro["recall"] = ratio(sum_tp_, sum_truth_);
    if (sum_det_ > 0 && sum_truth_ > 0) {
      const double p = sum_tp_ / sum_det_, r = sum_tp_ / sum_truth_;
      micro["f"] = f_measure(p, r);
    } else {
      micro["f"] = nullptr;
    }
    micro["tp_area"] = sum_tp_;
    micro["det_area"] = sum_det_;
    micro["truth_area"] = sum_truth_;
    json macro;
    macro["precision"] = ratio(sum_precision_, double(frames_counted_));
    macro["recall"] = ratio(sum_recall_, double(frames_counted_));
    macro["f"] = ratio(sum_f_, double(frames_counted_));
    // Ratajczak et al.'s Table II gives F as the F of its mean precision and recall (it exceeds
    // a mean of per-frame F-measures, which concavity bounds), so both are reported.
    if (frames_counted_ > 0) {
      macro["f_of_means"] =
          f_measure(sum_precision_ / frames_counted_, sum_recall_ / frames_counted_);
    } else {
      macro["f_of_means"] = nullptr;
    }
    json s;
    s["node"] = "saccade.eval.box_overlap";
    s["frames"] = frames_;
    s["frames_counted"] = frames_counted_;
    s["frames_both"] = frames_both_;
    s["frames_false_alarm"] = frames_false_alarm_;
    s["frames_missed"] = frames_missed_;
    s["frames_empty"] = frames_empty_;
    s["micro"] = micro;
    s["macro"] = macro;
    s["truth_label"] = truth_label_;
    s["detected_label"] = detected_label_;
    s["min_visibility"] = min_visibility_;
    s["empty_frames"] = count_empty_ ? "perfect" : "skip";
    return s;
  }

  std::string truth_label_, detected_label_;
  double min_visibility_;
  int64_t width_, height_;
  bool count_empty_;
  std::string summary_path_;
  std::vector<Rect> det_boxes_, truth_boxes_;
  UnionAreas areas_;
  uint64_t frames_ = 0, frames_counted_ = 0, frames_empty_ = 0, frames_false_alarm_ = 0,
           frames_missed_ = 0, frames_both_ = 0;
  double sum_precision_ = 0, sum_recall_ = 0, sum_f_ = 0, sum_tp_ = 0, sum_det_ = 0,
         sum_truth_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(box_overlap_node, BoxOverlap)

}  // namespace saccade::eval
