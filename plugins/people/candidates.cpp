// saccade.people.candidates — "human-like objects" of a plan-view occupancy map (Aguirre et al.
// §2): the map is processed with a closing to link discontinuities from stereo errors, objects
// are groups of connected cells, and those whose area is similar to a person's and whose
// occupancy (sum of their cells) is above θ_occ are human-like; the upper part of each must
// have a head's dimensions, and the image region where its head should be is given for the face
// detector.
//
// Ports: in `occupancy`, `height` (GRAY32F, the maps of saccade.people.plan_view), `grid`
//        (vector x_min x_max y_min y_max cell_size rows cols), `camera` (vector, optional: the
//        geometry of saccade.stereo.reproject, for the head regions) → out `objects`, nearest
//        first: id −1, label `label`, score = occupancy, position = (x, y, height) in the robot
//        frame (x, y: occupancy-weighted centroid of the object's cells; height: its highest
//        point), box = the head region in the camera image (pixel-edge coordinates, clipped;
//        only when `camera` is connected and the head is in view), attributes occupancy (m²),
//        area (m²), height (m), head_width (m), distance (m, from the robot's centre), angle
//        (deg, + = left of the heading).
// Steps: cells with occupancy > `cell_threshold` → closing with a `closing`×`closing` square
// (cv::morphologyEx) → 8-connected components (cv::connectedComponentsWithStats) → kept if area
// (cells · cell²) in `area_range`, occupancy ≥ `min_occupancy` (θ_occ, summed over the
// object's cells of the unclosed map), highest point in `height_range`, and head test: the
// cells at most `head_depth` below the highest point span a width across the line of sight
// (from the camera, else from the robot's centre) inside `head_width_range` (cell centres'
// extent + one cell). Head region: a `head_size` (width × height) rectangle facing the camera,
// its top at the object's height, projected with the camera geometry.
// Params:
//   cell_threshold    float m² [0, 100] (0.005): least occupancy of a cell that is part of an object
//   closing           int cells [1, 31] (3), odd; 1 = no closing
//   area_range        float list m², 2 values ([0.015, 1.0])
//   min_occupancy     float m² [0, 100] (0.15): θ_occ
//   height_range      float list m, 2 values ([1.0, 2.2])
//   head_depth        float m [0.05, 1] (0.2): the slice below the top examined by the head test
//   head_width_range  float list m, 2 values ([0.1, 0.7])
//   head_size         float list m, 2 values ([0.2, 0.25]): width, height of the head region
//   max_objects       int [1, 1024] (32)
//   label             string (person)
//
//   candidates:
//     plugin: saccade.people.candidates
//     inputs: { occupancy: plan.occupancy, height: plan.height, grid: plan.grid,
//               camera: reproject.camera }
//     params: { min_occupancy: 0.15, area_range: [0.015, 1.0] }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace saccade::people {
namespace {

constexpr const char* kNode = "saccade.people.candidates";
constexpr double kPi = 3.14159265358979323846;

std::pair<double, double> range_param(const Params& p, const char* name) {
  const auto v = p.get_list(name);
  if (v.size() != 2 || !(v[0] <= v[1]))
    throw std::invalid_argument(std::string(kNode) + ": param '" + name + "' = [" +
                                std::to_string(v.at(0)) + ", " + std::to_string(v.at(1)) +
                                "] must be [min, max] with min <= max");
  return {v[0], v[1]};
}

struct Camera {
  double fx, fy, cx, cy, width, height;
  double r[9], t[3];  // robot_T_camera
};

class Candidates : public Node {
 public:
  static Description describe() {
    return Description(kNode)
        .name("Human-like objects of a plan-view map")
        .version("1.0.0")
        .summary("Closing, connected cells, person-sized objects with a head-sized top, and the "
                 "image region of each head")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Aguirre, García-Silvente, Paúl, Muñoz-Salinas, A fuzzy system for interest "
               "visual detection based on support vector machine, §2")
        .tags({"people", "detection", "plan-view"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("occupancy", {SACCADE_PIXEL_GRAY32F}).doc("Plan-view occupancy map."))
        .input(Port::image("height", {SACCADE_PIXEL_GRAY32F}).doc("Plan-view height map (m)."))
        .input(Port::of("grid", SACCADE_TYPE_VECTOR)
                   .doc("x_min x_max y_min y_max cell_size rows cols, as plan_view gives it."))
        .input(Port::of("camera", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("Camera geometry from saccade.stereo.reproject: head regions in its image."))
        .output(Port::of("objects", SACCADE_TYPE_OBJECTS)
                    .doc("Human-like objects, nearest first: position (x, y, height), box = head "
                         "region, attributes occupancy area height head_width distance angle."))
        .param(Param::Float("cell_threshold", 0.005)
                   .range(0.0, 100.0)
                   .unit("m2")
                   .doc("Cells with more occupancy than this are part of an object."))
        .param(Param::Int("closing", 3)
                   .range(1, 31)
                   .step(2)
                   .unit("cells")
                   .doc("Side of the closing's square, odd; 1 = no closing."))
        .param(Param::FloatList("area_range", {0.015, 1.0})
                   .count(2, 2)
                   .range(0.0, 100.0)
                   .unit("m2")
                   .doc("Area of a human-like object's cells [min, max]."))
        .param(Param::Float("min_occupancy", 0.15)
                   .range(0.0, 100.0)
                   .unit("m2")
                   .doc("θ_occ: least occupancy (sum over the object's cells)."))
        .param(Param::FloatList("height_range", {1.0, 2.2})
                   .count(2, 2)
                   .range(0.0, 10.0)
                   .unit("m")
                   .doc("Height of a person's highest point [min, max]."))
        .param(Param::Float("head_depth", 0.2)
                   .range(0.05, 1.0)
                   .unit("m")
                   .doc("The head test looks at the cells at most this far below the top."))
        .param(Param::FloatList("head_width_range", {0.1, 0.7})
                   .count(2, 2)
                   .range(0.0, 10.0)
                   .unit("m")
                   .doc("Width of the top slice across the line of sight [min, max]."))
        .param(Param::FloatList("head_size", {0.2, 0.25})
                   .count(2, 2)
                   .range(0.01, 2.0)
                   .unit("m")
                   .doc("Width, height of the head region projected into the image."))
        .param(Param::Int("max_objects", 32)
                   .range(1, 1024)
                   .doc("At most this many objects (the nearest)."))
        .param(Param::String("label", "person").doc("Label of every object."));
  }

  explicit Candidates(const Params& p)
      : cell_threshold_(p.get_float("cell_threshold")),
        closing_(static_cast<int>(p.get_int("closing"))),
        area_(range_param(p, "area_range")),
        min_occupancy_(p.get_float("min_occupancy")),
        height_(range_param(p, "height_range")),
        head_depth_(p.get_float("head_depth")),
        head_width_(range_param(p, "head_width_range")),
        head_size_(p.get_list("head_size").at(0), p.get_list("head_size").at(1)),
        max_objects_(static_cast<uint32_t>(p.get_int("max_objects"))),
        label_(p.get_string("label")) {
    if (closing_ % 2 == 0)
      throw std::invalid_argument(std::string(kNode) + ": param 'closing' = " +
                                  std::to_string(closing_) + ": must be odd");
    if (label_.size() >= SACCADE_NAME_SIZE)
      throw std::invalid_argument(std::string(kNode) + ": param 'label' = \"" + label_ +
                                  "\": at most " + std::to_string(SACCADE_NAME_SIZE - 1) +
                                  " characters");
    kernel_ = cv::Mat::ones(closing_, closing_, CV_8U);
    found_.reserve(1024);
    sums_.reserve(1024);
  }

  void process(Context& ctx) {
    const ImageView occ_view = ctx.image("occupancy"), height_view = ctx.image("height");
    const saccade_vector_t& grid = ctx.input("grid").latest().vector();
    if (grid.count < 7 || !(grid.data[4] > 0.0f))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  std::string(kNode) + ": input 'grid': expected 7 values (x_min x_max y_min "
                                       "y_max cell_size rows cols) with cell_size > 0; got " +
                      std::to_string(grid.count) + " values" +
                      (grid.count >= 5 ? ", cell_size " + std::to_string(grid.data[4]) : ""));
    const double x_max = grid.data[1], y_max = grid.data[3], cell = grid.data[4];
    if (occ_view.width() != height_view.width() || occ_view.height() != height_view.height() ||
        grid.data[5] != float(occ_view.height()) || grid.data[6] != float(occ_view.width()))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  std::string(kNode) + ": inputs 'occupancy' (" + size_of(occ_view) +
                      "), 'height' (" + size_of(height_view) + ") and 'grid' (" +
                      std::to_string(int(grid.data[6])) + "x" + std::to_string(int(grid.data[5])) +
                      " cells) must agree in size");
    bool have_camera = false;
    Camera cam{};
    if (ctx.has("camera")) {
      const saccade_vector_t& c = ctx.input("camera").latest().vector();
      if (c.count < 18 || !(c.data[0] > 0.0f) || !(c.data[1] > 0.0f))
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    std::string(kNode) + ": input 'camera': expected 18 values (fx fy cx cy "
                                         "width height r00..r22 tx ty tz) with fx, fy > 0; got " +
                        std::to_string(c.count) + " values" +
                        (c.count >= 2 ? ", fx " + std::to_string(c.data[0]) + ", fy " +
                                            std::to_string(c.data[1])
                                      : ""));
      cam = Camera{c.data[0], c.data[1], c.data[2], c.data[3], c.data[4], c.data[5], {}, {}};
      for (int k = 0; k < 9; ++k) cam.r[k] = c.data[6 + k];
      for (int k = 0; k < 3; ++k) cam.t[k] = c.data[15 + k];
      have_camera = true;
    }
    const cv::Mat occupancy = cv_view(occ_view), heights = cv_view(height_view);

    cv::compare(occupancy, cell_threshold_, mask_, cv::CMP_GT);
    if (closing_ > 1)
      cv::morphologyEx(mask_, closed_, cv::MORPH_CLOSE, kernel_, cv::Point(-1, -1), 1,
                       cv::BORDER_CONSTANT, cv::Scalar(0));
    else
      mask_.copyTo(closed_);
    const int n = cv::connectedComponentsWithStats(closed_, labels_, stats_, centroids_, 8, CV_32S);

    // Per object: occupancy, weighted centroid, top.
    sums_.assign(size_t(n), Sums{});
    for (int r = 0; r < labels_.rows; ++r) {
      const int32_t* label = labels_.ptr<int32_t>(r);
      const float* o = occupancy.ptr<float>(r);
      const float* z = heights.ptr<float>(r);
      for (int c = 0; c < labels_.cols; ++c) {
        if (label[c] == 0) continue;
        Sums& s = sums_[size_t(label[c])];
        const double w = std::isfinite(o[c]) ? std::max(0.0f, o[c]) : 0.0;
        s.occupancy += w;
        s.x += w * (x_max - (r + 0.5) * cell);
        s.y += w * (y_max - (c + 0.5) * cell);
        // The top and the head test use only cells occupied before the closing: the cells the
        // closing added hold no points of their own.
        if (o[c] > cell_threshold_ && std::isfinite(z[c])) s.top = std::max(s.top, double(z[c]));
      }
    }
    // Line of sight to each object (horizontal), for the head test's width.
    const double eye_x = have_camera ? cam.t[0] : 0.0, eye_y = have_camera ? cam.t[1] : 0.0;
    for (int k = 1; k < n; ++k) {
      Sums& s = sums_[size_t(k)];
      if (s.occupancy > 0) {
        s.x /= s.occupancy;
        s.y /= s.occupancy;
      } else {
        s.x = centroids_.at<double>(k, 0);  // unreachable for cells above a threshold >= 0
        s.y = centroids_.at<double>(k, 1);
      }
      const double dx = s.x - eye_x, dy = s.y - eye_y, len = std::hypot(dx, dy);
      s.lateral_x = len > 0 ? -dy / len : 0.0;
      s.lateral_y = len > 0 ? dx / len : 1.0;
    }
    for (int r = 0; r < labels_.rows; ++r) {
      const int32_t* label = labels_.ptr<int32_t>(r);
      const float* o = occupancy.ptr<float>(r);
      const float* z = heights.ptr<float>(r);
      for (int c = 0; c < labels_.cols; ++c) {
        if (label[c] == 0 || !(o[c] > cell_threshold_)) continue;
        Sums& s = sums_[size_t(label[c])];
        if (!(z[c] >= s.top - head_depth_) || z[c] <= 0.0f) continue;
        const double along = (x_max - (r + 0.5) * cell) * s.lateral_x +
                             (y_max - (c + 0.5) * cell) * s.lateral_y;
        s.head_min = std::min(s.head_min, along);
        s.head_max = std::max(s.head_max, along);
      }
    }

    found_.clear();
    for (int k = 1; k < n; ++k) {
      const Sums& s = sums_[size_t(k)];
      const double area = stats_.at<int32_t>(k, cv::CC_STAT_AREA) * cell * cell;
      const double head_width = s.head_max >= s.head_min ? s.head_max - s.head_min + cell : 0.0;
      if (area < area_.first || area > area_.second) continue;
      if (s.occupancy < min_occupancy_) continue;
      if (s.top < height_.first || s.top > height_.second) continue;
      if (head_width < head_width_.first || head_width > head_width_.second) continue;
      found_.push_back({k, area, head_width, std::hypot(s.x, s.y)});
    }
    std::sort(found_.begin(), found_.end(), [](const Found& a, const Found& b) {
      return a.distance != b.distance ? a.distance < b.distance : a.label < b.label;
    });
    if (found_.size() > max_objects_) found_.resize(max_objects_);

    Output<saccade_objects_t> out = ctx.alloc_objects("objects", max_objects_);
    out->count = 0;
    for (const Found& f : found_) {
      const Sums& s = sums_[size_t(f.label)];
      auto* o = reinterpret_cast<saccade_object_t*>(reinterpret_cast<uint8_t*>(out->items) +
                                                    size_t(out->count) * out->item_size);
      std::memset(o, 0, sizeof *o);
      o->id = -1;
      std::memcpy(o->label, label_.c_str(), label_.size() + 1);
      o->score = static_cast<float>(s.occupancy);
      o->flags = SACCADE_OBJECT_HAS_POSITION;
      o->position[0] = static_cast<float>(s.x);
      o->position[1] = static_cast<float>(s.y);
      o->position[2] = static_cast<float>(s.top);
      if (have_camera && head_box(cam, s, o->box)) o->flags |= SACCADE_OBJECT_HAS_BOX;
      set_attribute(*o, "occupancy", static_cast<float>(s.occupancy));
      set_attribute(*o, "area", static_cast<float>(f.area));
      set_attribute(*o, "height", static_cast<float>(s.top));
      set_attribute(*o, "head_width", static_cast<float>(f.head_width));
      set_attribute(*o, "distance", static_cast<float>(f.distance));
      set_attribute(*o, "angle", static_cast<float>(std::atan2(s.y, s.x) * 180.0 / kPi));
      ++out->count;
    }
  }

 private:
  struct Sums {
    double occupancy = 0, x = 0, y = 0, top = 0;
    double lateral_x = 0, lateral_y = 1;
    double head_min = std::numeric_limits<double>::infinity();
    double head_max = -std::numeric_limits<double>::infinity();
  };
  struct Found {
    int label;
    double area, head_width, distance;
  };

  static std::string size_of(const ImageView& im) {
    return std::to_string(im.width()) + "x" + std::to_string(im.height());
  }

  // The head rectangle facing the camera, projected; false if a corner is behind the camera or
  // the region lies outside the image.
  bool head_box(const Camera& cam, const Sums& s, float box[4]) const {
    const double half_w = 0.5 * head_size_.first;
    const double los_x = s.x - cam.t[0], los_y = s.y - cam.t[1], len = std::hypot(los_x, los_y);
    const double lx = len > 0 ? -los_y / len : 0.0, ly = len > 0 ? los_x / len : 1.0;
    double u_min = std::numeric_limits<double>::infinity(), u_max = -u_min, v_min = u_min,
           v_max = -u_min;
    for (int corner = 0; corner < 4; ++corner) {
      const double side = corner & 1 ? half_w : -half_w;
      const double z = corner & 2 ? s.top : s.top - head_size_.second;
      const double p[3] = {s.x + side * lx - cam.t[0], s.y + side * ly - cam.t[1], z - cam.t[2]};
      // camera = Rᵀ (p − t)
      const double X = cam.r[0] * p[0] + cam.r[3] * p[1] + cam.r[6] * p[2];
      const double Y = cam.r[1] * p[0] + cam.r[4] * p[1] + cam.r[7] * p[2];
      const double Z = cam.r[2] * p[0] + cam.r[5] * p[1] + cam.r[8] * p[2];
      if (!(Z > 1e-6)) return false;
      // Pixel-edge coordinates: pixel i covers [i, i + 1), its centre projects to i.
      const double u = cam.fx * X / Z + cam.cx + 0.5, v = cam.fy * Y / Z + cam.cy + 0.5;
      u_min = std::min(u_min, u), u_max = std::max(u_max, u);
      v_min = std::min(v_min, v), v_max = std::max(v_max, v);
    }
    u_min = std::clamp(u_min, 0.0, cam.width), u_max = std::clamp(u_max, 0.0, cam.width);
    v_min = std::clamp(v_min, 0.0, cam.height), v_max = std::clamp(v_max, 0.0, cam.height);
    if (!(u_max > u_min && v_max > v_min)) return false;
    box[0] = static_cast<float>(u_min);
    box[1] = static_cast<float>(v_min);
    box[2] = static_cast<float>(u_max - u_min);
    box[3] = static_cast<float>(v_max - v_min);
    return true;
  }

  double cell_threshold_;
  int closing_;
  std::pair<double, double> area_;
  double min_occupancy_;
  std::pair<double, double> height_;
  double head_depth_;
  std::pair<double, double> head_width_, head_size_;
  uint32_t max_objects_;
  std::string label_;
  cv::Mat kernel_, mask_, closed_, labels_, stats_, centroids_;
  std::vector<Sums> sums_;
  std::vector<Found> found_;
};

}  // namespace

SACCADE_NODE_CLASS(candidates_node, Candidates)

}  // namespace saccade::people
