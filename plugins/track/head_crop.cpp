// saccade.people.head_crop — per tracked person, the head as an ellipse refined by the image
// gradient along its perimeter (Birchfield 1998), cut out and resized to a fixed-size GRAY8
// patch for the head-pose classifier: Aguirre et al. §2 (head location) and §3.1 ("the head
// region of each person is resized to 48x40 pixels").
//
// The initial ellipse is centred in the object's box, with vertical semi-axis b = box height / 2
// and horizontal a = b / aspect. With refine, a local search over centre offsets within
// ±search·2a pixels (at most ±48; 1 px steps) and sizes (1 − scale_step, 1, 1 + scale_step)
// keeps the ellipse maximizing Birchfield's gradient score (1/N)·Σ |n(i) · g(i)| over
// N = points samples of the perimeter (n: the unit normal, g: the 3x3 Sobel gradient of the gray
// image at the nearest pixel; samples outside the image do not count, fewer than half inside
// scores 0); ties keep the earlier candidate, the unrefined ellipse first.
// The crop: the region centred on the ellipse, height 2b·(1 + margin), width height · width /
// height of the crop (no distortion), rounded to whole pixels, replicated at the image border,
// resized with cv::resize INTER_AREA.
//
// Ports: in `people` (objects, each with a box = head region in the image's pixels), in `image`
//        (GRAY8, BGR8, RGB8; colour becomes gray as cv::cvtColor does)
//        → out `crops` (GRAY8, width x (height·N): crop k in rows [k·height, (k+1)·height); no
//          packet when N = 0), out `objects` (the N people that have a crop, in crop order,
//          box = the refined ellipse's bounding box; draw with saccade.io.overlay shape:
//          ellipse). Objects without a box (or a box that is empty, not finite or beyond
//          ±100000 px), or whose region lies wholly outside the image, are left out of both.
// Params:
//   width       int px 8..512 (default 48), height int px 8..512 (default 40): crop size, the
//               paper's 48x40 read as width x height like this project's image sizes
//   aspect      float 0.5..3 (default 1.2): ellipse height / width (Birchfield's 1.2)
//   refine      bool (default true): the gradient search
//   search      float 0..1 (default 0.25): search radius as a fraction of the head width
//   scale_step  float 0..0.5 (default 0.1): relative size step of the search
//   points      int 8..720 (default 64): perimeter samples
//   margin      float 0..2 (default 0.1): crop height beyond the ellipse, fraction of its height
//
//   heads:
//     plugin: saccade.people.head_crop
//     inputs: { people: tracker.tracks, image: { from: camera.left, sync: exact } }
//     params: { width: 48, height: 40 }
#include "../detect/objects_support.hpp"

#include <saccade/opencv.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace saccade::track {
namespace {

using namespace saccade::objects;

constexpr uint32_t kMinCapacity = 64;
constexpr double kPi = 3.14159265358979323846;
constexpr float kMaxCoordinate = 1e5f;
constexpr long kMaxSearch = 48;  // px: bounds the search's cost on huge boxes

struct Ellipse {
  double cx, cy, a, b;  // centre, horizontal and vertical semi-axes (px)
};

class HeadCrop : public Node {
 public:
  static Description describe() {
    return Description("saccade.people.head_crop")
        .name("Head crop (gradient-refined ellipse)")
        .version("1.0.0")
        .summary("Per person, the head ellipse refined by the gradient along its perimeter, "
                 "resized to a fixed-size GRAY8 crop; crops stacked vertically")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Aguirre, García-Silvente, Paúl, Muñoz-Salinas, A fuzzy system for interest "
               "visual detection based on support vector machine, §2 and §3.1; Birchfield 1998, "
               "Elliptical head tracking using intensity gradients and color histograms")
        .tags({"people", "head", "crop"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("people", SACCADE_TYPE_OBJECTS)
                   .doc("People, each with a box = head region in the image's pixels."))
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8})
                   .doc("The image the boxes refer to."))
        .output(Port::image("crops", {SACCADE_PIXEL_GRAY8})
                    .doc("Head crops stacked vertically: crop k in rows [k*height, (k+1)*height), "
                         "for object k of `objects`."))
        .output(Port::of("objects", SACCADE_TYPE_OBJECTS)
                    .doc("The objects that have a crop, in crop order; box = the head ellipse's "
                         "bounding box."))
        .param(Param::Int("width", 48).range(8, 512).unit("px").doc("Crop width."))
        .param(Param::Int("height", 40).range(8, 512).unit("px").doc("Crop height."))
        .param(Param::Float("aspect", 1.2).range(0.5, 3).doc(
            "Head ellipse height / width."))
        .param(Param::Bool("refine", true).doc(
            "Refine the ellipse by the gradient along its perimeter."))
        .param(Param::Float("search", 0.25).range(0, 1).doc(
            "Search radius of the refinement, as a fraction of the head width."))
        .param(Param::Float("scale_step", 0.1).range(0, 0.5).doc(
            "Relative size step of the refinement (sizes 1 - s, 1, 1 + s)."))
        .param(Param::Int("points", 64).range(8, 720).doc("Perimeter samples of the score."))
        .param(Param::Float("margin", 0.1).range(0, 2).doc(
            "Crop height beyond the ellipse, as a fraction of its height."));
  }

  explicit HeadCrop(const Params& p)
      : width_(static_cast<int>(p.get_int("width"))),
        height_(static_cast<int>(p.get_int("height"))),
        aspect_(p.get_float("aspect")),
        refine_(p.get_bool("refine")),
        search_(p.get_float("search")),
        scale_step_(p.get_float("scale_step")),
        points_(static_cast<int>(p.get_int("points"))),
        margin_(p.get_float("margin")) {
    cos_.resize(size_t(points_));
    sin_.resize(size_t(points_));
    for (int k = 0; k < points_; ++k) {
      cos_[size_t(k)] = std::cos(2 * kPi * k / points_);
      sin_[size_t(k)] = std::sin(2 * kPi * k / points_);
    }
    for (auto* v : {&offset_x_, &offset_y_, &normal_x_, &normal_y_}) v->resize(size_t(points_));
    kept_.reserve(64);
  }

  void process(Context& ctx) {
    const ObjectList people(ctx.input("people").latest().objects(), "people");
    const ImageView in = ctx.image("image");
    const cv::Mat image = cv_view(in);
    if (in.format() == SACCADE_PIXEL_GRAY8) {
      gray_ = image;
    } else {
      cv::cvtColor(image, gray_storage_,
                   in.format() == SACCADE_PIXEL_BGR8 ? cv::COLOR_BGR2GRAY : cv::COLOR_RGB2GRAY);
      gray_ = gray_storage_;
    }

    kept_.clear();
    for (uint32_t k = 0; k < people.size(); ++k) {
      const saccade_object_t& o = people[k];
      if (!(o.flags & SACCADE_OBJECT_HAS_BOX)) continue;
      if (!usable(o.box)) continue;
      const double b = 0.5 * o.box[3];
      Ellipse e{o.box[0] + 0.5 * o.box[2], o.box[1] + b, b / aspect_, b};
      if (refine_) e = refined(e);
      Kept kept{k, e, crop_region(e)};
      if ((kept.region & cv::Rect(0, 0, gray_.cols, gray_.rows)).empty()) continue;
      kept_.push_back(kept);
    }

    const uint32_t count = static_cast<uint32_t>(kept_.size());
    capacity_ = std::max({capacity_, count, kMinCapacity});
    Output<saccade_objects_t> objects = ctx.alloc_objects("objects", capacity_);
    const size_t copy = std::min<size_t>(sizeof(saccade_object_t), objects->item_size);
    for (uint32_t k = 0; k < count; ++k) {
      saccade_object_t& o = item(*objects, k);
      std::memcpy(&o, &people[kept_[k].index], copy);
      const Ellipse& e = kept_[k].ellipse;
      o.box[0] = static_cast<float>(e.cx - e.a);
      o.box[1] = static_cast<float>(e.cy - e.b);
      o.box[2] = static_cast<float>(2 * e.a);
      o.box[3] = static_cast<float>(2 * e.b);
    }
    objects->count = count;
    if (count == 0) return;

    OutputImage crops = ctx.alloc_image("crops", uint32_t(width_), uint32_t(height_) * count,
                                        SACCADE_PIXEL_GRAY8);
    cv::Mat all = cv_view(crops);
    for (uint32_t k = 0; k < count; ++k) {
      cv::Mat slot = all.rowRange(int(k) * height_, int(k + 1) * height_);
      cv::resize(extract(kept_[k].region), slot, slot.size(), 0, 0, cv::INTER_AREA);
    }
  }

 private:
  struct Kept {
    uint32_t index;  // in the input list
    Ellipse ellipse;
    cv::Rect region;
  };

  // Finite, non-empty and within ±kMaxCoordinate pixels (so that pixel positions fit an int).
  static bool usable(const float* box) {
    for (int k = 0; k < 4; ++k)
      if (!std::isfinite(box[k]) || std::abs(box[k]) > kMaxCoordinate) return false;
    return box[2] > 0 && box[3] > 0;
  }

  cv::Rect crop_region(const Ellipse& e) const {
    const double h = 2 * e.b * (1 + margin_);
    const double w = h * width_ / height_;
    const int rw = std::max(1, static_cast<int>(std::lround(w)));
    const int rh = std::max(1, static_cast<int>(std::lround(h)));
    return cv::Rect(static_cast<int>(std::lround(e.cx - 0.5 * w)),
                    static_cast<int>(std::lround(e.cy - 0.5 * h)), rw, rh);
  }

  // The region's pixels, replicating the image's border where it reaches outside.
  cv::Mat extract(const cv::Rect& region) {
    const cv::Rect inside = region & cv::Rect(0, 0, gray_.cols, gray_.rows);
    if (inside == region) return gray_(region);
    cv::copyMakeBorder(gray_(inside), padded_, inside.y - region.y,
                       region.br().y - inside.br().y, inside.x - region.x,
                       region.br().x - inside.br().x, cv::BORDER_REPLICATE);
    return padded_;
  }

  Ellipse refined(const Ellipse& start) {
    const int radius =
        static_cast<int>(std::min(std::lround(search_ * 2 * start.a), kMaxSearch));
    const double grow = 1 + scale_step_;
    // Gradients over everything the candidates can touch (the largest ellipse at every offset).
    const double reach_x = radius + grow * start.a, reach_y = radius + grow * start.b;
    const int x0 = std::max(0, static_cast<int>(std::floor(start.cx - reach_x)) - 1);
    const int y0 = std::max(0, static_cast<int>(std::floor(start.cy - reach_y)) - 1);
    const int x1 = std::min(gray_.cols, static_cast<int>(std::ceil(start.cx + reach_x)) + 2);
    const int y1 = std::min(gray_.rows, static_cast<int>(std::ceil(start.cy + reach_y)) + 2);
    if (x1 <= x0 || y1 <= y0) return start;
    roi_ = cv::Rect(x0, y0, x1 - x0, y1 - y0);
    cv::Sobel(gray_(roi_), gx_, CV_32F, 1, 0, 3);
    cv::Sobel(gray_(roi_), gy_, CV_32F, 0, 1, 3);

    Ellipse best = start;
    perimeter(start.a, start.b);
    double best_score = score(start.cx, start.cy);
    const double scales[] = {1.0, 1 - scale_step_, 1 + scale_step_};
    for (double s : scales) {
      if (scale_step_ == 0 && s != 1.0) continue;
      const double a = start.a * s, b = start.b * s;
      perimeter(a, b);  // the offsets below share the ellipse's size
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const double cx = start.cx + dx, cy = start.cy + dy;
          const double v = score(cx, cy);
          if (v > best_score) {
            best_score = v;
            best = Ellipse{cx, cy, a, b};
          }
        }
    }
    return best;
  }

  // The perimeter samples of an ellipse with semi-axes a, b around the origin and their unit
  // normals, (cos t / a, sin t / b) normalized: the same for every offset of the search, so
  // computed once per size (the arithmetic is the one score used per sample before).
  void perimeter(double a, double b) {
    for (size_t k = 0; k < size_t(points_); ++k) {
      const double c = cos_[k], s = sin_[k];
      offset_x_[k] = a * c;
      offset_y_[k] = b * s;
      double nx = c / a, ny = s / b;
      const double norm = std::sqrt(nx * nx + ny * ny);
      normal_x_[k] = nx / norm;
      normal_y_[k] = ny / norm;
    }
  }

  // std::lround (half away from zero) for |v| < 2^62, inline: truncation and the exact
  // remainder v - trunc(v) decide the rounding, as lround does.
  static long round_half_away(double v) {
    const long t = static_cast<long>(v);
    const double f = v - static_cast<double>(t);
    return f >= 0.5 ? t + 1 : f <= -0.5 ? t - 1 : t;
  }

  // Birchfield's gradient score of the ellipse last given to perimeter(), centred at (cx, cy):
  // mean |normal · gradient| over the perimeter samples.
  double score(double cx, double cy) const {
    double sum = 0;
    int inside = 0;
    for (size_t k = 0; k < size_t(points_); ++k) {
      const long x = round_half_away(cx + offset_x_[k]) - roi_.x;
      const long y = round_half_away(cy + offset_y_[k]) - roi_.y;
      if (x < 0 || y < 0 || x >= roi_.width || y >= roi_.height) continue;
      sum += std::abs(normal_x_[k] * gx_.at<float>(int(y), int(x)) +
                      normal_y_[k] * gy_.at<float>(int(y), int(x)));
      ++inside;
    }
    return 2 * inside < points_ ? 0.0 : sum / points_;
  }

  int width_, height_;
  double aspect_;
  bool refine_;
  double search_, scale_step_;
  int points_;
  double margin_;
  std::vector<double> cos_, sin_;
  // Perimeter offsets and unit normals of the current search size (perimeter()).
  std::vector<double> offset_x_, offset_y_, normal_x_, normal_y_;
  // Reused across calls.
  cv::Mat gray_, gray_storage_, padded_, gx_, gy_;
  cv::Rect roi_;
  std::vector<Kept> kept_;
  uint32_t capacity_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(head_crop_node, HeadCrop)

}  // namespace saccade::track
