// saccade.stereo.reproject — 3D points of a disparity image in the robot frame: the
// reconstruction p_cam of each matched pixel (u, v) and its translation to the "robot" reference
// system (centre of the robot at ground level, heading = +x) of Aguirre et al. §2.
//
// Ports: in `disparity` (GRAY32F px, 0 or non-finite = none), `pan_tilt` (vector, optional: the
//        pan-tilt unit's state as saccade.drivers.pantilt publishes it, named `pan`, `tilt` in
//        degrees, or unnamed [pan, tilt]) → out `points` (organized, one point per disparity
//        pixel, x y z in metres in the robot frame: x forward, y left, z up; NaN where there is
//        no disparity or the depth is beyond `max_depth`), `camera` (vector, the geometry the
//        points came from, for plan_view and candidates: fx fy cx cy width height, then
//        robot_T_camera of the left rectified camera's optical frame as r00 … r22 tx ty tz).
// Reconstruction: (X, Y, Z, W)ᵀ = Q · (u, v, d, 1)ᵀ, p_cam = (X, Y, Z) / W — what
// cv::reprojectImageTo3D computes — with Q from `calibration` (the Q key of an OpenCV stereo
// calibration file, e.g. the one saccade.drivers.bumblebee writes), else
// Q = [1 0 0 −cx; 0 1 0 −cy; 0 0 0 f; 0 0 1/B 0] from `focal_length`, `principal_point`,
// `baseline` (focal length and principal point default to the disparity image's intrinsics).
// Pose: robot_T_camera = T(offset x, offset y, height) · Rz(pan) · Ry(−tilt) · mount_T_optical
// · T(origin): the camera looks along the rotated mount's +x (pan + = left, tilt + = up, as the
// PTU's state); with `origin: midpoint` the mount's reference is the middle of the baseline
// (Bumblebee: the left camera is B/2 to the mount's left), with `left` it is the left camera.
// The pan-tilt state's angles add to the `pan` and `tilt` params.
// Params:
//   calibration      path: OpenCV FileStorage YAML/XML with a 4x4 `Q` ("" = the params below)
//   focal_length     float px [0, 1e5] (0 = the disparity image's fx)
//   principal_point  float list px, 0 or 2 values ([] = the disparity image's cx, cy)
//   baseline         float m (0, 10] (0.12, the Bumblebee2's)
//   height           float m [-10, 10] (1.2): height of the mount's reference above the floor
//   offset           float list m, 2 values (0, 0): mount position x, y in the robot frame
//   pan, tilt        float deg [-180, 180], [-90, 90] (0, 0)
//   origin           enum midpoint|left (midpoint)
//   max_depth        float m [0.01, 1000] (15): farther points (along the optical axis) are dropped
//   frame_id         string (robot): the points' frame id
//
//   points:
//     plugin: saccade.stereo.reproject
//     inputs: { disparity: disparity.disparity }
//     params: { calibration: out/stereo.yml, height: 1.2, offset: [0.1, 0] }
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/core.hpp>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

namespace saccade::stereo {
namespace {

constexpr const char* kReprojectNode = "saccade.stereo.reproject";
constexpr double kDeg = 3.14159265358979323846 / 180.0;

const char* const kCameraNames[] = {"fx",  "fy",  "cx",  "cy",  "width", "height",
                                    "r00", "r01", "r02", "r10", "r11",   "r12",
                                    "r20", "r21", "r22", "tx",  "ty",    "tz"};
constexpr uint32_t kCameraCount = 18;

cv::Matx44d read_q(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw Error(SACCADE_ERROR_IO,
                std::string(kReprojectNode) + ": param 'calibration' = '" + path + "': no such file");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw Error(SACCADE_ERROR_IO, std::string(kReprojectNode) + ": param 'calibration' = '" + path +
                                      "': not an OpenCV YAML/XML file (" + e.what() + ")");
  }
  if (!fs.isOpened())
    throw Error(SACCADE_ERROR_IO,
                std::string(kReprojectNode) + ": param 'calibration' = '" + path + "': cannot open it");
  cv::Mat q;
  fs["Q"] >> q;
  if (q.rows != 4 || q.cols != 4)
    throw Error(SACCADE_ERROR_IO, std::string(kReprojectNode) + ": param 'calibration' = '" + path +
                                      "': no 4x4 matrix 'Q' (the disparity-to-depth matrix "
                                      "cv::stereoRectify returns)");
  q.convertTo(q, CV_64F);
  cv::Matx44d m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = q.at<double>(r, c);
  if (!(std::isfinite(m(2, 3)) && m(2, 3) > 0 && std::isfinite(m(3, 2)) && m(3, 2) != 0))
    throw Error(SACCADE_ERROR_IO, std::string(kReprojectNode) + ": param 'calibration' = '" + path +
                                      "': its Q has no positive focal length Q[2][3] or no "
                                      "baseline term Q[3][2]");
  return m;
}

class Reproject : public Node {
 public:
  static Description describe() {
    return Description(kReprojectNode)
        .name("Disparity to robot-frame points")
        .version("1.0.0")
        .summary("Organized 3D points of a disparity image in the robot frame (camera height, "
                 "tilt and pan-tilt state applied)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .paper("Aguirre, García-Silvente, Paúl, Muñoz-Salinas, A fuzzy system for interest "
               "visual detection based on support vector machine, §2")
        .tags({"stereo", "depth", "points", "geometry"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::image("disparity", {SACCADE_PIXEL_GRAY32F})
                   .doc("Disparity in pixels of the left rectified image; 0 = none."))
        .input(Port::of("pan_tilt", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("Pan-tilt state: named pan, tilt (deg), or [pan, tilt]; added to the "
                        "pan and tilt params."))
        .output(Port::of("points", SACCADE_TYPE_POINTS)
                    .doc("One point per pixel in the robot frame (m); NaN = no point."))
        .output(Port::of("camera", SACCADE_TYPE_VECTOR)
                    .doc("fx fy cx cy width height and robot_T_camera (r00..r22 tx ty tz)."))
        .param(Param::Path("calibration")
                   .doc("OpenCV stereo calibration (FileStorage) with the 4x4 Q; empty = "
                        "focal_length, principal_point, baseline."))
        .param(Param::Float("focal_length", 0.0)
                   .range(0.0, 1e5)
                   .unit("px")
                   .doc("Rectified focal length; 0 = the disparity image's fx."))
        .param(Param::FloatList("principal_point", {})
                   .count(0, 2)
                   .range(-1e5, 1e5)
                   .unit("px")
                   .doc("cx, cy of the rectified left camera; empty = the disparity image's."))
        .param(Param::Float("baseline", 0.12)
                   .range(1e-4, 10.0)
                   .unit("m")
                   .doc("Distance between the camera centres (Bumblebee2: 0.12 m)."))
        .param(Param::Float("height", 1.2)
                   .range(-10.0, 10.0)
                   .unit("m")
                   .doc("Height of the camera mount's reference point above the floor."))
        .param(Param::FloatList("offset", {0.0, 0.0})
                   .count(2, 2)
                   .range(-100.0, 100.0)
                   .unit("m")
                   .doc("x (forward), y (left) of the camera mount in the robot frame."))
        .param(Param::Float("pan", 0.0)
                   .range(-180.0, 180.0)
                   .unit("deg")
                   .doc("Pan of the camera about the vertical, + = left."))
        .param(Param::Float("tilt", 0.0)
                   .range(-90.0, 90.0)
                   .unit("deg")
                   .doc("Tilt of the camera, + = looking up (the pan-tilt unit's sign)."))
        .param(Param::Enum("origin", {"midpoint", "left"}, "midpoint")
                   .doc("The mount's reference point: the middle of the baseline or the left "
                        "camera."))
        .param(Param::Float("max_depth", 15.0)
                   .range(0.01, 1000.0)
                   .unit("m")
                   .doc("Points farther along the optical axis are dropped (NaN)."))
        .param(Param::String("frame_id", "robot").doc("Frame id of the points packet."));
  }

  explicit Reproject(const Params& p)
      : height_(p.get_float("height")),
        pan_(p.get_float("pan")),
        tilt_(p.get_float("tilt")),
        midpoint_(p.get_enum_label("origin") == "midpoint"),
        max_depth_(p.get_float("max_depth")),
        frame_id_(p.get_string("frame_id")) {
    const auto offset = p.get_list("offset");
    offset_x_ = offset.at(0);
    offset_y_ = offset.at(1);
    if (frame_id_.size() >= SACCADE_FRAME_ID_SIZE)
      throw std::invalid_argument(std::string(kReprojectNode) + ": param 'frame_id' = \"" + frame_id_ +
                                  "\": at most " + std::to_string(SACCADE_FRAME_ID_SIZE - 1) +
                                  " characters");
    const std::string calibration = p.get_path("calibration");
    if (!calibration.empty()) {
      q_ = read_q(calibration);
      have_q_ = true;
    } else {
      focal_ = p.get_float("focal_length");
      const auto pp = p.get_list("principal_point");
      if (pp.size() == 1)
        throw std::invalid_argument(std::string(kReprojectNode) +
                                    ": param 'principal_point' has 1 value: give cx and cy, or "
                                    "none to use the disparity image's intrinsics");
      if (pp.size() == 2) {
        cx_ = pp[0];
        cy_ = pp[1];
        have_pp_ = true;
      }
      baseline_ = p.get_float("baseline");
    }
  }

  void process(Context& ctx) {
    const ImageView disparity = ctx.image("disparity");
    const cv::Matx44d q = current_q(disparity);
    const cv::Matx33d rotation = robot_rotation(ctx);
    // Origin shift in the optical frame: the left camera sits B/2 along −x of the midpoint.
    const double baseline = 1.0 / std::abs(q(3, 2));
    const cv::Vec3d shift(midpoint_ ? -0.5 * baseline : 0.0, 0.0, 0.0);
    const cv::Vec3d mount(offset_x_, offset_y_, height_);
    // robot_T_camera (left optical frame): rotation, translation = mount + R · shift.
    const cv::Vec3d translation = mount + rotation * shift;

    const uint32_t w = disparity.width(), h = disparity.height();
    Output<saccade_points_t> out = ctx.alloc_points("points", w, h, 0);
    copy_frame_id(out.packet);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const double depth_limit = max_depth_;
    for (uint32_t v = 0; v < h; ++v) {
      const float* d = disparity.row<float>(v);
      uint8_t* row = out->data + static_cast<size_t>(v) * w * out->point_stride;
      for (uint32_t u = 0; u < w; ++u) {
        float* xyz = reinterpret_cast<float*>(row + static_cast<size_t>(u) * out->point_stride);
        const double dv = d[u];
        xyz[0] = xyz[1] = xyz[2] = nan;
        if (!(dv > 0.0) || !std::isfinite(dv)) continue;
        const cv::Vec4d p = q * cv::Vec4d(u, v, dv, 1.0);
        if (!(p[3] != 0.0)) continue;
        const cv::Vec3d cam(p[0] / p[3], p[1] / p[3], p[2] / p[3]);
        if (!(cam[2] > 0.0 && cam[2] <= depth_limit)) continue;
        const cv::Vec3d r = rotation * cam + translation;
        xyz[0] = static_cast<float>(r[0]);
        xyz[1] = static_cast<float>(r[1]);
        xyz[2] = static_cast<float>(r[2]);
      }
    }

    Output<saccade_vector_t> cam = ctx.alloc_vector("camera", kCameraCount, true);
    copy_frame_id(cam.packet);
    const double values[kCameraCount] = {
        q(2, 3), q(2, 3), -q(0, 3), -q(1, 3), double(w), double(h),
        rotation(0, 0), rotation(0, 1), rotation(0, 2), rotation(1, 0), rotation(1, 1),
        rotation(1, 2), rotation(2, 0), rotation(2, 1), rotation(2, 2), translation[0],
        translation[1], translation[2]};
    for (uint32_t k = 0; k < kCameraCount; ++k) {
      cam->data[k] = static_cast<float>(values[k]);
      std::strncpy(cam->names + k * SACCADE_NAME_SIZE, kCameraNames[k], SACCADE_NAME_SIZE - 1);
    }
  }

 private:
  void copy_frame_id(saccade_packet_t* packet) const {
    std::memcpy(packet->frame_id, frame_id_.c_str(), frame_id_.size() + 1);
  }

  cv::Matx44d current_q(const ImageView& disparity) const {
    if (have_q_) return q_;
    double f = focal_, cx = cx_, cy = cy_;
    if (f <= 0.0 || !have_pp_) {
      if (!disparity.has_intrinsics())
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    std::string(kReprojectNode) + ": input 'disparity' has no intrinsics: give param "
                                         "'calibration', or 'focal_length' and "
                                         "'principal_point'");
      const saccade_intrinsics_t& k = disparity.intrinsics();
      if (f <= 0.0) f = k.fx;
      if (!have_pp_) cx = k.cx, cy = k.cy;
    }
    if (!(f > 0.0) || !std::isfinite(f) || !std::isfinite(cx) || !std::isfinite(cy))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  std::string(kReprojectNode) + ": input 'disparity': focal length " + std::to_string(f) +
                      " px must be positive and the principal point finite");
    return cv::Matx44d(1, 0, 0, -cx, 0, 1, 0, -cy, 0, 0, 0, f, 0, 0, 1.0 / baseline_, 0);
  }

  // robot_R_optical = Rz(pan) · Ry(−tilt) · mount_R_optical.
  cv::Matx33d robot_rotation(const Context& ctx) const {
    double pan = pan_, tilt = tilt_;
    if (ctx.has("pan_tilt")) {
      const saccade_vector_t& s = ctx.input("pan_tilt").latest().vector();
      double state_pan = std::numeric_limits<double>::quiet_NaN(), state_tilt = state_pan;
      if (s.names) {
        for (uint32_t k = 0; k < s.count; ++k) {
          const char* name = s.names + k * SACCADE_NAME_SIZE;
          if (std::strncmp(name, "pan", SACCADE_NAME_SIZE) == 0) state_pan = s.data[k];
          if (std::strncmp(name, "tilt", SACCADE_NAME_SIZE) == 0) state_tilt = s.data[k];
        }
      } else if (s.count >= 2) {
        state_pan = s.data[0];
        state_tilt = s.data[1];
      }
      if (!std::isfinite(state_pan) || !std::isfinite(state_tilt))
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    std::string(kReprojectNode) + ": input 'pan_tilt': expected a vector named 'pan' "
                                         "and 'tilt' (deg) or [pan, tilt], finite; got " +
                        std::to_string(s.count) + " values" + (s.names ? " with names" : ""));
      pan += state_pan;
      tilt += state_tilt;
    }
    const double cp = std::cos(pan * kDeg), sp = std::sin(pan * kDeg);
    const double ct = std::cos(-tilt * kDeg), st = std::sin(-tilt * kDeg);
    const cv::Matx33d rz(cp, -sp, 0, sp, cp, 0, 0, 0, 1);
    const cv::Matx33d ry(ct, 0, st, 0, 1, 0, -st, 0, ct);
    // Optical x right = mount −y, optical y down = mount −z, optical z forward = mount +x.
    const cv::Matx33d mount_optical(0, 0, 1, -1, 0, 0, 0, -1, 0);
    return rz * ry * mount_optical;
  }

  double height_, pan_, tilt_;
  bool midpoint_;
  double max_depth_;
  std::string frame_id_;
  double offset_x_ = 0, offset_y_ = 0;
  bool have_q_ = false, have_pp_ = false;
  cv::Matx44d q_;
  double focal_ = 0, cx_ = 0, cy_ = 0, baseline_ = 0.12;
};

}  // namespace

SACCADE_NODE_CLASS(reproject_node, Reproject)

}  // namespace saccade::stereo
