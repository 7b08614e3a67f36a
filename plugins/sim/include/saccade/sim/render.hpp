// Ray-cast rendering of a scene at a time t: the world as primitives, pinhole cameras (color,
// depth, owner ids) and a tilting 2D laser scanner (range, reflectance, owner ids), plus the
// sensor noise models. Used by the driver plugins' `sim` backends.
//
// Rendering is per primitive over its projected bounding rectangle (a z-buffered ray cast), so
// the cost is the covered area, not pixels × primitives.
#pragma once

#include "saccade/sim/scene.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace saccade::sim {

// What a primitive belongs to, for truth: kind and index into Scene::people / Scene::solids.
struct Owner {
  enum class Kind : uint8_t { none, room, solid, person_body, person_head } kind = Kind::none;
  int32_t index = -1;
};

struct Primitive {
  enum class Shape : uint8_t { box, cylinder, ellipsoid, face_head } shape = Shape::box;
  // Local frame: the primitive is centred at the origin; box half extents / ellipsoid radii /
  // cylinder radii (x, y) and half height (z) in `half`.
  Iso3 world_T_local = Iso3::Identity();
  Vec3 half{0.5, 0.5, 0.5};
  const Material* material = nullptr;
  Owner owner;
  // face_head only: skin and hair colors (the face is drawn on local +x).
  Vec3 skin, hair;
  std::string image_face;  // box faces that show texture.image ("+x", "-x", "+y", "-y")
};

// Everything visible at time t. Floor and ceiling are planes whose material is the room's at
// the hit point (black outside every room).
struct World {
  const Scene* scene = nullptr;
  double t = 0.0;
  double light_gain = 1.0;
  std::vector<Primitive> primitives;
  // Materials made by world_at that primitives point to (skin); shared so copies stay valid.
  std::vector<std::shared_ptr<const Material>> owned_materials;
};

World world_at(const Scene& scene, double t);

struct Hit {
  double distance = 0.0;  // along the (unit) ray
  Vec3 point, normal;
  const Material* material = nullptr;
  const Primitive* primitive = nullptr;  // nullptr for floor / ceiling
  Owner owner;
  Vec2 uv;  // surface coordinates in metres for the texture
  // Size of one sample on the surface (metres) for texture filtering: albedo() fades pattern
  // detail finer than about two samples. 0 = unfiltered.
  double footprint = 0.0;
};

// Nearest hit along a ray (unit direction) within (0, max_distance]; false when none.
bool cast_ray(const World& world, const Vec3& origin, const Vec3& direction, double max_distance,
              Hit& hit);
// Albedo (linear RGB) of the hit surface including its texture.
Vec3 albedo(const World& world, const Hit& hit);

// --- cameras ---------------------------------------------------------------------------------

struct PinholeCamera {
  int width = 640, height = 480;
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
  Iso3 world_T_camera = Iso3::Identity();  // optical frame: x right, y down, z forward
  double max_distance = 20.0;

  // From a horizontal and vertical field of view (rad) with the principal point centred.
  static PinholeCamera from_fov(int width, int height, double hfov, double vfov);
};

// Optical frame of a camera looking along the mount's +x (x forward, y left, z up).
Iso3 optical_from_mount(const Iso3& world_T_mount);

struct CameraImages {
  cv::Mat color;   // CV_8UC3 BGR, sRGB-encoded, with sensor noise when requested
  cv::Mat depth;   // CV_32F, z along the optical axis in metres; 0 where nothing was hit
  cv::Mat owner;   // CV_32S: (kind << 24) | index, 0 = none
};

struct CameraNoise {
  double color_sigma = 2.0;  // per-pixel Gaussian noise on 8-bit values
  bool enabled = true;
};

// Renders into `out` (buffers reused when their size matches).
void render_camera(const World& world, const PinholeCamera& camera, const CameraNoise& noise,
                   uint64_t noise_seed, CameraImages& out);

// Depth sensor model (structured light, like the Xtion): z noise sigma = k·z² (Khoshelham &
// Elberink 2012: k ≈ 1.4e-3 /m), quantized to mm, random small holes (clusters of a few pixels)
// and dropouts at depth discontinuities, 0 outside [min_range, max_range].
struct DepthNoise {
  double k = 1.4e-3;
  double min_range = 0.5, max_range = 6.0;
  double hole_rate = 0.002;  // fraction of pixels that seed a hole
  int hole_radius = 2;       // pixels
  double edge_dropout = 0.5; // probability of losing a pixel at a > 5 cm discontinuity
  bool enabled = true;
};
// depth (CV_32F metres) → DEPTH16 (CV_16U millimetres).
void depth_to_mm(const cv::Mat& depth, const DepthNoise& noise, uint64_t noise_seed,
                 cv::Mat& depth_mm);

// --- laser scanner ---------------------------------------------------------------------------

// A 2D scanner (SICK LMS) whose scan plane is tilted by a nodding mount: `points` readings over
// `fov_h` per slice, `slices` slices over `fov_v` of tilt, one slice every `scan_time / slices`
// seconds (so moving people smear across slices, as on the real device).
struct LaserScanner {
  int points = 181;
  int slices = 210;
  double fov_h = 3.14159265358979323846;        // 180°
  double fov_v = 2.09439510239319549229;        // 120°, centred on the horizontal
  double scan_time = 1.2;                       // seconds per full scan
  double max_range = 30.0;                      // metres; beyond: no reading
  double range_sigma = 0.01;                    // metres
  bool noise = true;
};

struct LaserScan {
  cv::Mat range;        // CV_32F slices × points, metres; 0 = no reading
  cv::Mat reflectance;  // CV_32F, [0, 1] (retroreflectors clip at 1); 0 = no reading
  cv::Mat owner;        // CV_32S as for cameras
  // Per point, in the scanner's frame at the scan start (x forward, y left, z up); NaN where no
  // reading. slices × points × 3 floats (CV_32FC3).
  cv::Mat points;
};

// Row r (slice) has tilt = fov_v/2 − r·fov_v/(slices−1) (top row looks up); column c has
// azimuth = fov_h/2 − c·fov_h/(points−1) (column 0 is the scanner's left). The scan plane is
// the mount's x-y plane tilted about its y axis, so the ray of (tilt, azimuth) in the mount frame
// is (cos az·cos tilt, sin az, cos az·sin tilt). Reflectance = material reflectance ×
// (0.8 + 0.2·cos incidence), clipped to 1.
void scan_laser(const Scene& scene, const std::string& mount, double t_start,
                const LaserScanner& scanner, uint64_t noise_seed, LaserScan& out);

}  // namespace saccade::sim
