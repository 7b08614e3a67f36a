// saccade.people.plan_view — plan-view maps of a point cloud on the floor grid: the points are
// "orthogonally projected into a 2D plan-view map O named occupancy map" (Aguirre et al. §2,
// after Harville 2004), each weighted by the area its pixel covers at its depth Z, Z²/(fx·fy),
// so that a surface counts the same near and far; the height map holds the highest point of
// each cell (Harville's height map).
//
// Ports: in `points` (robot frame: x forward, y left, z up, m; NaN points are skipped),
//        `camera` (vector, optional; the geometry saccade.stereo.reproject publishes: fx fy cx
//        cy width height r00..r22 tx ty tz; needed by `weight: area` for each point's depth)
//        → out `occupancy` (GRAY32F rows × cols, m² of visible surface per cell, or points per
//        cell with `weight: count`), `height` (GRAY32F, m: the highest point in the band per
//        cell, 0 = empty), `grid` (vector x_min x_max y_min y_max cell_size rows cols).
// Grid: row r covers x in [x_max − (r+1)·cell, x_max − r·cell), column c covers y in
// [y_max − (c+1)·cell, y_max − c·cell): a top view with the robot's heading up and its left on
// the left; rows = ceil((x_max − x_min) / cell), the same for columns (at most 4096 each).
// Only points with z inside `height_band` count (the floor and the ceiling stay out).
// Params:
//   cell_size    float m [0.005, 2] (0.05)
//   x_range      float list m, 2 values [-100, 100] ([0, 8]): forward extent
//   y_range      float list m, 2 values [-100, 100] ([-4, 4]): lateral extent (+ = left)
//   height_band  float list m, 2 values [-10, 10] ([0.3, 2.4]): z range of the points used
//   weight       enum area|count (area)
//
//   plan:
//     plugin: saccade.people.plan_view
//     inputs: { points: reproject.points, camera: reproject.camera }
//     params: { cell_size: 0.05, x_range: [0, 8], y_range: [-4, 4] }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

namespace saccade::people {
namespace {

constexpr const char* kNode = "saccade.people.plan_view";
const char* const kGridNames[] = {"x_min", "x_max", "y_min", "y_max", "cell_size", "rows", "cols"};
constexpr uint32_t kGridCount = 7;
constexpr int kMaxCells = 4096;

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::pair<double, double> range_param(const Params& p, const char* name) {
  const auto v = p.get_list(name);
  if (v.size() != 2 || !(v[0] < v[1]))
    throw std::invalid_argument(std::string(kNode) + ": param '" + name + "' = [" +
                                fmt(v.at(0)) + ", " + fmt(v.at(1)) +
                                "] must be [min, max] with min < max");
  return {v[0], v[1]};
}

int cells_of(double span, double cell, const char* name) {
  const double n = std::ceil(span / cell - 1e-9);
  if (n > kMaxCells)
    throw std::invalid_argument(std::string(kNode) + ": param '" + name + "' spans " +
                                std::to_string(span) + " m = " + std::to_string(int64_t(n)) +
                                " cells of 'cell_size' " + std::to_string(cell) +
                                " m; at most " + std::to_string(kMaxCells));
  return static_cast<int>(n);
}

class PlanView : public Node {
 public:
  static Description describe() {
    return Description(kNode)
        .name("Plan-view occupancy and height maps")
        .version("1.0.0")
        .summary("Occupancy (area-weighted) and height maps of robot-frame points on a floor grid")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Aguirre, García-Silvente, Paúl, Muñoz-Salinas, A fuzzy system for interest "
               "visual detection based on support vector machine, §2 (plan-view maps after "
               "Harville 2004)")
        .tags({"people", "stereo", "plan-view", "points"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("points", SACCADE_TYPE_POINTS).doc("Points in the robot frame (m)."))
        .input(Port::of("camera", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("Camera geometry from saccade.stereo.reproject (needed by weight: area)."))
        .output(Port::image("occupancy", {SACCADE_PIXEL_GRAY32F})
                    .doc("Visible surface per cell (m²), or points per cell (weight: count)."))
        .output(Port::image("height", {SACCADE_PIXEL_GRAY32F})
                    .doc("Highest point per cell (m), 0 = empty."))
        .output(Port::of("grid", SACCADE_TYPE_VECTOR)
                    .doc("x_min x_max y_min y_max cell_size rows cols."))
        .param(Param::Float("cell_size", 0.05)
                   .range(0.005, 2.0)
                   .unit("m")
                   .doc("Side of a grid cell."))
        .param(Param::FloatList("x_range", {0.0, 8.0})
                   .count(2, 2)
                   .range(-100.0, 100.0)
                   .unit("m")
                   .doc("Forward extent of the grid [min, max]."))
        .param(Param::FloatList("y_range", {-4.0, 4.0})
                   .count(2, 2)
                   .range(-100.0, 100.0)
                   .unit("m")
                   .doc("Lateral extent of the grid [min, max], + = left."))
        .param(Param::FloatList("height_band", {0.3, 2.4})
                   .count(2, 2)
                   .range(-10.0, 10.0)
                   .unit("m")
                   .doc("Only points with z in [min, max] count."))
        .param(Param::Enum("weight", {"area", "count"}, "area")
                   .doc("area: each point weighs Z²/(fx·fy) m² (needs input 'camera'); count: 1."));
  }

  explicit PlanView(const Params& p)
      : cell_(p.get_float("cell_size")), area_weight_(p.get_enum_label("weight") == "area") {
    const auto x = range_param(p, "x_range"), y = range_param(p, "y_range");
    const auto band = range_param(p, "height_band");
    x_max_ = x.second;
    y_max_ = y.second;
    rows_ = cells_of(x.second - x.first, cell_, "x_range");
    cols_ = cells_of(y.second - y.first, cell_, "y_range");
    z_min_ = band.first;
    z_max_ = band.second;
  }

  void process(Context& ctx) {
    const saccade_points_t& pts = ctx.input("points").latest().points();
    if (pts.count > 0 && (!pts.data || pts.point_stride < 12))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  std::string(kNode) + ": input 'points': " + std::to_string(pts.count) +
                      " points with point stride " + std::to_string(pts.point_stride) +
                      (pts.data ? "" : " and no data") + " (x, y, z need 12 bytes)");
    double fxfy = 1.0, t[3] = {0, 0, 0}, axis[3] = {0, 0, 0};
    if (area_weight_) {
      if (!ctx.has("camera"))
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    std::string(kNode) + ": input 'camera' has no packet: param 'weight' = "
                                         "area needs each point's depth (connect it to "
                                         "saccade.stereo.reproject's camera, or use weight: count)");
      const saccade_vector_t& cam = ctx.input("camera").latest().vector();
      if (cam.count < 18 || !(cam.data[0] > 0.0f) || !(cam.data[1] > 0.0f))
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    std::string(kNode) + ": input 'camera': expected 18 values (fx fy cx cy "
                                         "width height r00..r22 tx ty tz) with fx, fy > 0; got " +
                        std::to_string(cam.count) + " values" +
                        (cam.count >= 2 ? ", fx " + std::to_string(cam.data[0]) + ", fy " +
                                              std::to_string(cam.data[1])
                                        : ""));
      fxfy = double(cam.data[0]) * cam.data[1];
      for (int k = 0; k < 3; ++k) {
        axis[k] = cam.data[6 + 3 * k + 2];  // third column of robot_R_camera: optical z
        t[k] = cam.data[15 + k];
      }
    }

    OutputImage occupancy = ctx.alloc_image("occupancy", cols_, rows_, SACCADE_PIXEL_GRAY32F);
    OutputImage height = ctx.alloc_image("height", cols_, rows_, SACCADE_PIXEL_GRAY32F);
    for (int r = 0; r < rows_; ++r) {
      std::memset(occupancy.row<float>(r), 0, sizeof(float) * cols_);
      std::memset(height.row<float>(r), 0, sizeof(float) * cols_);
    }
    const double inv_cell = 1.0 / cell_;
    for (uint32_t i = 0; i < pts.count; ++i) {
      const float* p = reinterpret_cast<const float*>(pts.data + size_t(i) * pts.point_stride);
      const double x = p[0], y = p[1], z = p[2];
      if (!(z >= z_min_ && z <= z_max_)) continue;
      // Cell (floor of the scaled distances from the grid's far corner). The range tests also
      // drop non-finite x, y (NaN fails them, ±inf lies outside), and on [0, rows) floor is
      // truncation, so no floor call per point.
      const double fr = (x_max_ - x) * inv_cell, fc = (y_max_ - y) * inv_cell;
      if (!(fr >= 0 && fr < rows_ && fc >= 0 && fc < cols_)) continue;
      const int r = static_cast<int>(fr), c = static_cast<int>(fc);
      double w = 1.0;
      if (area_weight_) {
        const double depth = (x - t[0]) * axis[0] + (y - t[1]) * axis[1] + (z - t[2]) * axis[2];
        w = depth * depth / fxfy;
      }
      occupancy.row<float>(r)[c] += static_cast<float>(w);
      float& top = height.row<float>(r)[c];
      if (z > top) top = static_cast<float>(z);
    }

    Output<saccade_vector_t> grid = ctx.alloc_vector("grid", kGridCount, true);
    const double values[kGridCount] = {x_max_ - rows_ * cell_, x_max_, y_max_ - cols_ * cell_,
                                       y_max_, cell_, double(rows_), double(cols_)};
    for (uint32_t k = 0; k < kGridCount; ++k) {
      grid->data[k] = static_cast<float>(values[k]);
      std::strncpy(grid->names + k * SACCADE_NAME_SIZE, kGridNames[k], SACCADE_NAME_SIZE - 1);
    }
  }

 private:
  double cell_;
  bool area_weight_;
  double x_max_ = 0, y_max_ = 0, z_min_ = 0, z_max_ = 0;
  int rows_ = 0, cols_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(plan_view_node, PlanView)

}  // namespace saccade::people
