// saccade.detect.cascade — Viola-Jones / Lienhart boosted Haar cascade (OpenCV's
// cv::CascadeClassifier) applied only to the regions of given objects, to confirm that a
// candidate shows a face: Aguirre et al., §2 ("it is only applied on regions of the camera image
// where the head of each object should be"; a detected face confirms a person).
//
// Ports: in `image` (GRAY8, BGR8, RGB8; colour is converted to gray as cv::cvtColor does),
//        in `candidates` (optional: objects, each with a box in the image's pixels)
//        → out `objects`.
//   With `candidates` connected: every candidate gets the attribute `face` = 1 if the cascade found
//   at least one face in its region, else 0 (a candidate without a box, or whose region lies
//   outside the image, gets 0). keep = confirmed passes on only those with a face. With box =
//   face, a confirmed candidate's box becomes its face box (the largest face found).
//   With `candidates` unconnected (or no packet this call): the whole image is searched and every
//   face is one object (id = index in OpenCV's order, label "face", box, face = 1).
// Params:
//   model         path (default Debian opencv-data's haarcascade_frontalface_default.xml):
//                 an OpenCV cascade XML file
//   scale_factor  float 1.01..4 (default 1.1): detectMultiScale's scale step between window sizes
//   min_neighbors int 0..100 (default 3): detectMultiScale's minNeighbors (grouping threshold)
//   min_size      int px 0..4096 (default 0 = the cascade's window): smallest face, image pixels
//   max_size      int px 0..4096 (default 0 = no limit): largest face, image pixels
//   face_size     float list [lo, hi], each 0..1, lo < hi (default [0, 1] = no limit): face
//                 sizes searched, as fractions of the searched image's width (the widened and
//                 scaled region; the whole image without candidates), on top of min_size /
//                 max_size. The region is the expected head area, so a face is a known
//                 fraction of it: skipping the small windows, which cost the most, saves time
//   margin        float 0..2 (default 0.2): each region is widened by this fraction of its width
//                 (height) on the left and right (top and bottom) before the search, since the
//                 head region comes from noisy stereo
//   min_region    int px 0..1024 (default 64): a region whose smaller side is below this is
//                 scaled up (bilinear) until it is; min_size / max_size scale with it; 0 = never.
//                 The default cascade finds the simulator's rendered faces only when the head is
//                 about 40 px wide or more (24 px window on the inner face): with margin 0.2 the
//                 default finds them from 1 to 4 m at 320x240, without scaling only up to 1 m
//   keep          enum all|confirmed (default all)
//   box           enum region|face (default region)
//
//   faces:
//     plugin: saccade.detect.cascade
//     inputs: { image: camera.left, candidates: { from: candidates.objects, sync: exact } }
//     params: { keep: confirmed, min_neighbors: 3 }
#include "objects_support.hpp"

#include <saccade/opencv.hpp>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

namespace saccade::detect {
namespace {

using namespace saccade::objects;

constexpr uint32_t kMinCapacity = 64;
constexpr const char* kDefaultModel =
    "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";

class Cascade : public Node {
 public:
  static Description describe() {
    return Description("saccade.detect.cascade")
        .name("Haar cascade detector on regions")
        .version("1.0.0")
        .summary("OpenCV cascade (default: frontal faces) on the regions of given objects, or on "
                 "the whole image; marks each object with a `face` attribute")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Aguirre, García-Silvente, Paúl, Muñoz-Salinas, A fuzzy system for interest "
               "visual detection based on support vector machine, §2 (face confirmation of "
               "human-like objects)")
        .tags({"detect", "face", "people"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8})
                   .doc("Camera image; colour is converted to gray."))
        .input(Port::of("candidates", SACCADE_TYPE_OBJECTS)
                   .optional()
                   .doc("Candidates whose boxes (image pixels) are searched; unconnected: the "
                        "whole image is searched."))
        .output(Port::of("objects", SACCADE_TYPE_OBJECTS)
                    .doc("The candidates with attribute face = 1 or 0 (only the confirmed ones "
                         "with keep = confirmed), or one object per face found in the whole "
                         "image."))
        .param(Param::Path("model", kDefaultModel)
                   .doc("OpenCV cascade classifier XML file (default: Debian opencv-data's "
                        "frontal-face cascade)."))
        .param(Param::Float("scale_factor", 1.1)
                   .range(1.01, 4.0)
                   .step(0.01)
                   .doc("Scale step between successive window sizes (detectMultiScale)."))
        .param(Param::Int("min_neighbors", 3)
                   .range(0, 100)
                   .doc("Neighbouring detections needed to keep a face (detectMultiScale)."))
        .param(Param::Int("min_size", 0)
                   .range(0, 4096)
                   .unit("px")
                   .doc("Smallest face in image pixels; 0 = the cascade's window."))
        .param(Param::Int("max_size", 0)
                   .range(0, 4096)
                   .unit("px")
                   .doc("Largest face in image pixels; 0 = no limit."))
        .param(Param::FloatList("face_size", {0.0, 1.0})
                   .range(0.0, 1.0)
                   .count(2, 2)
                   .doc("[lo, hi]: sizes of the faces searched, as fractions of the searched "
                        "image's width (the widened, scaled region), on top of min_size and "
                        "max_size; [0, 1] = no limit."))
        .param(Param::Float("margin", 0.2)
                   .range(0.0, 2.0)
                   .step(0.05)
                   .doc("Each region is widened by this fraction of its size on every side."))
        .param(Param::Int("min_region", 64)
                   .range(0, 1024)
                   .unit("px")
                   .doc("Regions whose smaller side is below this are scaled up to it before "
                        "the search; 0 = never."))
        .param(Param::Enum("keep", {"all", "confirmed"}, "all")
                   .doc("all: every candidate with its face attribute; confirmed: only those "
                        "with a face."))
        .param(Param::Enum("box", {"region", "face"}, "region")
                   .doc("region: boxes unchanged; face: a confirmed candidate's box becomes its "
                        "largest face."));
  }

  explicit Cascade(const Params& p)
      : model_(p.get_path("model")),
        scale_factor_(p.get_float("scale_factor")),
        min_neighbors_(static_cast<int>(p.get_int("min_neighbors"))),
        min_size_(static_cast<int>(p.get_int("min_size"))),
        max_size_(static_cast<int>(p.get_int("max_size"))),
        face_size_(p.get_list("face_size")),
        margin_(p.get_float("margin")),
        min_region_(static_cast<int>(p.get_int("min_region"))),
        keep_confirmed_(p.get_enum_label("keep") == "confirmed"),
        face_box_(p.get_enum_label("box") == "face") {
    if (max_size_ > 0 && max_size_ < min_size_)
      throw std::invalid_argument("param 'max_size' = " + std::to_string(max_size_) +
                                  " is below param 'min_size' = " + std::to_string(min_size_) +
                                  " (0 = no limit)");
    if (face_size_.size() != 2 || !(face_size_[0] < face_size_[1]))
      throw std::invalid_argument("param 'face_size': expected [lo, hi] with 0 <= lo < hi <= 1 "
                                  "(fractions of the searched width), got " +
                                  list_text(face_size_));
    if (model_.empty()) throw std::invalid_argument("param 'model': empty path");
    if (!std::filesystem::is_regular_file(model_))
      throw Error(SACCADE_ERROR_IO, "param 'model': no file '" + model_ +
                                        "' (an OpenCV cascade XML file is expected; the "
                                        "default is in Debian's opencv-data package)");
    bool loaded = false;
    try {
      loaded = cascade_.load(model_);
    } catch (const cv::Exception&) {
      loaded = false;
    }
    if (!loaded || cascade_.empty())
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "param 'model': '" + model_ + "' is not an OpenCV cascade classifier file");
    faces_.reserve(64);
  }

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    to_gray(cv_view(in), in.format());

    if (!ctx.has("candidates")) {
      detect(gray_, 1.0);
      const uint32_t count = static_cast<uint32_t>(faces_.size());
      capacity_ = std::max({capacity_, count, kMinCapacity});
      Output<saccade_objects_t> out = ctx.alloc_objects("objects", capacity_);
      for (uint32_t k = 0; k < count; ++k) {
        saccade_object_t& o = item(*out, k);
        o = saccade_object_t{};
        o.id = k;
        std::memcpy(o.label, "face", 5);
        o.score = 1.0f;
        o.flags = SACCADE_OBJECT_HAS_BOX;
        set_box(o, faces_[k]);
        set_attribute(o, "face", 1.0f, "objects", k);
      }
      out->count = count;
      return;
    }

    const ObjectList candidates(ctx.input("candidates").latest().objects(), "candidates");
    capacity_ = std::max({capacity_, candidates.size(), kMinCapacity});
    Output<saccade_objects_t> out = ctx.alloc_objects("objects", capacity_);
    const size_t copy = std::min<size_t>(sizeof(saccade_object_t), out->item_size);
    uint32_t count = 0;
    for (uint32_t k = 0; k < candidates.size(); ++k) {
      const saccade_object_t& c = candidates[k];
      cv::Rect face;
      const bool found = find_face(c, face);
      if (keep_confirmed_ && !found) continue;
      saccade_object_t& o = item(*out, count++);
      std::memcpy(&o, &c, copy);
      set_attribute(o, "face", found ? 1.0f : 0.0f, "candidates", k);
      if (found && face_box_) set_box(o, face);
    }
    out->count = count;
  }

 private:
  void to_gray(const cv::Mat& image, int32_t format) {
    if (format == SACCADE_PIXEL_GRAY8) {
      gray_ = image;
      return;
    }
    cv::cvtColor(image, gray_storage_,
                 format == SACCADE_PIXEL_BGR8 ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY);
    gray_ = gray_storage_;
  }

  static std::string list_text(const std::vector<double>& v) {
    std::string text = "[";
    for (size_t k = 0; k < v.size(); ++k) text += (k ? ", " : "") + std::to_string(v[k]);
    return text + "]";
  }

  // Runs the cascade on `image`, a view scaled by `scale` from the camera image; faces_ in the
  // scaled view's pixels.
  void detect(const cv::Mat& image, double scale) {
    faces_.clear();
    int lo = static_cast<int>(std::lround(min_size_ * scale));
    int hi = max_size_ > 0 ? static_cast<int>(std::lround(max_size_ * scale)) : 0;
    // face_size on top; hi = 1 is no limit (a window never exceeds the image).
    lo = std::max(lo, static_cast<int>(std::ceil(face_size_[0] * image.cols)));
    if (face_size_[1] < 1.0) {
      const int frac_hi = std::max(1, static_cast<int>(std::floor(face_size_[1] * image.cols)));
      hi = hi > 0 ? std::min(hi, frac_hi) : frac_hi;
    }
    cascade_.detectMultiScale(image, faces_, scale_factor_, min_neighbors_, 0, cv::Size(lo, lo),
                              cv::Size(hi, hi));
  }

  // The largest face in the candidate's (widened) region, in image pixels.
  bool find_face(const saccade_object_t& c, cv::Rect& face) {
    if (!(c.flags & SACCADE_OBJECT_HAS_BOX)) return false;
    const double w = c.box[2], h = c.box[3];
    if (!std::isfinite(c.box[0]) || !std::isfinite(c.box[1]) || !(w > 0) || !(h > 0) ||
        !std::isfinite(w) || !std::isfinite(h))
      return false;
    const double x0 = c.box[0] - margin_ * w, y0 = c.box[1] - margin_ * h;
    const double x1 = c.box[0] + (1 + margin_) * w, y1 = c.box[1] + (1 + margin_) * h;
    const double cols = gray_.cols, rows = gray_.rows;
    const int ix0 = static_cast<int>(std::clamp(std::floor(x0), 0.0, cols));
    const int iy0 = static_cast<int>(std::clamp(std::floor(y0), 0.0, rows));
    const int ix1 = static_cast<int>(std::clamp(std::ceil(x1), 0.0, cols));
    const int iy1 = static_cast<int>(std::clamp(std::ceil(y1), 0.0, rows));
    if (ix1 <= ix0 || iy1 <= iy0) return false;
    const cv::Rect region(ix0, iy0, ix1 - ix0, iy1 - iy0);
    const cv::Mat roi = gray_(region);
    double scale = 1.0;
    const int side = std::min(region.width, region.height);
    if (min_region_ > 0 && side < min_region_) {
      scale = double(min_region_) / side;
      cv::resize(roi, scaled_,
                 cv::Size(static_cast<int>(std::lround(region.width * scale)),
                          static_cast<int>(std::lround(region.height * scale))),
                 0, 0, cv::INTER_LINEAR);
      detect(scaled_, scale);
    } else {
      detect(roi, 1.0);
    }
    if (faces_.empty()) return false;
    const cv::Rect* best = &faces_[0];
    for (const cv::Rect& f : faces_)
      if (f.area() > best->area()) best = &f;
    face = cv::Rect(region.x + static_cast<int>(std::lround(best->x / scale)),
                    region.y + static_cast<int>(std::lround(best->y / scale)),
                    static_cast<int>(std::lround(best->width / scale)),
                    static_cast<int>(std::lround(best->height / scale)));
    return true;
  }

  static void set_box(saccade_object_t& o, const cv::Rect& r) {
    o.flags |= SACCADE_OBJECT_HAS_BOX;
    o.box[0] = static_cast<float>(r.x);
    o.box[1] = static_cast<float>(r.y);
    o.box[2] = static_cast<float>(r.width);
    o.box[3] = static_cast<float>(r.height);
  }

  std::string model_;
  double scale_factor_;
  int min_neighbors_, min_size_, max_size_;
  std::vector<double> face_size_;  // [lo, hi], fractions of the searched width
  double margin_;
  int min_region_;
  bool keep_confirmed_, face_box_;
  cv::CascadeClassifier cascade_;
  // Reused across calls.
  cv::Mat gray_, gray_storage_, scaled_;
  std::vector<cv::Rect> faces_;
  uint32_t capacity_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(cascade_node, Cascade)

}  // namespace saccade::detect
