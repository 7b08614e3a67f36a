// Pinhole cameras of the simulator: ray-cast color, depth (z in the optical frame) and owner
// images of a World, and the structured-light depth noise model (DEPTH16 in millimetres).
//
// Rendering is in two passes. The visibility pass takes each primitive in turn, projects its
// bounding box (clipped to the near plane) to per-row pixel spans and ray-casts only those pixels
// into a z-buffer, in float and in the primitive's scaled local frame, where the test is against
// a unit box, cylinder or sphere; floor and ceiling planes cover the whole frame. The shading
// pass then computes surface, albedo and Lambert shading once per pixel for the visible surface.
// Per-pixel ray directions (x, y slopes, z = 1, so the ray parameter is the depth) are built once
// per image size and intrinsics and shared.
#include "render_detail.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>

namespace saccade::sim {

using detail::M3f;
using detail::V2f;
using detail::V3f;

PinholeCamera PinholeCamera::from_fov(int width, int height, double hfov, double vfov) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("camera size " + std::to_string(width) + "x" +
                                std::to_string(height) + ": width and height must be positive");
  if (!(hfov > 0 && hfov < M_PI) || !(vfov > 0 && vfov < M_PI))
    throw std::invalid_argument("camera field of view " + std::to_string(hfov) + " x " +
                                std::to_string(vfov) + " rad: each must be in (0, pi)");
  PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = 0.5 * width / std::tan(0.5 * hfov);
  c.fy = 0.5 * height / std::tan(0.5 * vfov);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

Iso3 optical_from_mount(const Iso3& world_T_mount) {
  // Optical x right = mount −y, optical y down = mount −z, optical z forward = mount +x.
  Mat3 mount_R_optical;
  mount_R_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Iso3 mount_T_optical = Iso3::Identity();
  mount_T_optical.linear() = mount_R_optical;
  return world_T_mount * mount_T_optical;
}

namespace {

constexpr float kNear = 0.01f;  // metres of depth

// Ray slopes: pixel (u, v) looks along (x[u], y[v], 1) in the optical frame.
struct RayTable {
  std::vector<float> x, y;
};

std::shared_ptr<const RayTable> ray_table(const PinholeCamera& c) {
  using Key = std::tuple<int, int, double, double, double, double>;
  static std::mutex mutex;
  static std::map<Key, std::shared_ptr<const RayTable>> cache;
  const Key key{c.width, c.height, c.fx, c.fy, c.cx, c.cy};
  std::lock_guard<std::mutex> lock(mutex);
  auto found = cache.find(key);
  if (found != cache.end()) return found->second;
  auto table = std::make_shared<RayTable>();
  table->x.resize(c.width);
  table->y.resize(c.height);
  for (int u = 0; u < c.width; ++u) table->x[u] = float((u - c.cx) / c.fx);
  for (int v = 0; v < c.height; ++v) table->y[v] = float((v - c.cy) / c.fy);
  if (cache.size() >= 32) cache.clear();  // bounded: a few camera models per process
  cache.emplace(key, table);
  return table;
}

// The pixels a primitive may cover: per row r in [v0, v1) the columns [u0[r - v0], u1[r - v0]),
// from the convex hull of its bounding box projected after clipping to z >= near (with a pixel
// of margin). Walls that pass beside the camera cover a wedge of the image, not its rectangle.
struct PixelSpans {
  int v0 = 0, v1 = 0;
  std::vector<int> u0, u1;
  bool empty() const { return v0 >= v1; }
};

void projected_spans(const Iso3& camera_T_local, const Vec3& half, const PinholeCamera& c,
                     PixelSpans& spans) {
  spans.v0 = spans.v1 = 0;
  Vec3 corners[8];
  for (int k = 0; k < 8; ++k)
    corners[k] = camera_T_local * Vec3((k & 1) ? half.x() : -half.x(),
                                       (k & 2) ? half.y() : -half.y(),
                                       (k & 4) ? half.z() : -half.z());
  std::vector<cv::Point2f> points;  // float: what cv::convexHull takes
  points.reserve(20);
  auto add = [&](const Vec3& p) {
    // Clamped far outside the image so that float keeps sub-pixel precision inside it.
    const double u = std::clamp(c.fx * p.x() / p.z() + c.cx, -1e6, 1e6);
    const double v = std::clamp(c.fy * p.y() / p.z() + c.cy, -1e6, 1e6);
    points.emplace_back(float(u), float(v));
  };
  for (int k = 0; k < 8; ++k) {
    if (corners[k].z() >= kNear) add(corners[k]);
    for (int bit = 1; bit < 8; bit <<= 1) {  // the three edges from k to higher corners
      const int j = k | bit;
      if (j == k) continue;
      const Vec3 &a = corners[k], &b = corners[j];
      if ((a.z() >= kNear) != (b.z() >= kNear)) {
        const double s = (kNear - a.z()) / (b.z() - a.z());
        Vec3 q = a + s * (b - a);
        q.z() = kNear;
        add(q);
      }
    }
  }
  if (points.empty()) return;
  double vmin = INFINITY, vmax = -INFINITY;
  for (const auto& p : points) vmin = std::min(vmin, double(p.y)), vmax = std::max(vmax, double(p.y));
  spans.v0 = int(std::clamp(std::floor(vmin) - 1.0, 0.0, double(c.height)));
  spans.v1 = int(std::clamp(std::ceil(vmax) + 2.0, 0.0, double(c.height)));
  if (spans.empty()) return;
  std::vector<cv::Point2f> hull;
  cv::convexHull(points, hull);
  const int rows = spans.v1 - spans.v0;
  spans.u0.assign(rows, c.width);
  spans.u1.assign(rows, 0);
  const size_t n = hull.size();
  for (int r = 0; r < rows; ++r) {
    // x extent of the hull within the band of rows v ± 1.5 (its boundary there is made of
    // clipped hull edges, the hull being convex).
    const double y0 = spans.v0 + r - 1.5, y1 = spans.v0 + r + 1.5;
    double xmin = INFINITY, xmax = -INFINITY;
    for (size_t e = 0; e < n; ++e) {
      const cv::Point2d a = hull[e], b = hull[(e + 1) % n];
      double ta = 0.0, tb = 1.0;  // clip a→b to y0 <= y <= y1
      const double dy = b.y - a.y;
      if (std::abs(dy) < 1e-12) {
        if (a.y < y0 || a.y > y1) continue;
      } else {
        double s0 = (y0 - a.y) / dy, s1 = (y1 - a.y) / dy;
        if (s0 > s1) std::swap(s0, s1);
        ta = std::max(ta, s0), tb = std::min(tb, s1);
        if (ta > tb) continue;
      }
      const double xa = a.x + ta * (b.x - a.x), xb = a.x + tb * (b.x - a.x);
      xmin = std::min({xmin, xa, xb}), xmax = std::max({xmax, xa, xb});
    }
    if (n == 1) xmin = xmax = hull[0].x;
    if (!(xmin <= xmax)) continue;
    spans.u0[r] = int(std::clamp(std::floor(xmin) - 1.0, 0.0, double(c.width)));
    spans.u1[r] = int(std::clamp(std::ceil(xmax) + 2.0, 0.0, double(c.width)));
  }
}

// Ray casts one primitive over its spans into the z-buffer. `m` maps the optical-frame ray
// (x, y, 1) to the scaled local frame, `o` is the camera centre there.
template <typename HitTest>
void rasterize(const PixelSpans& r, const M3f& m, const V3f& o, const RayTable& rays, int index,
               cv::Mat& depth, cv::Mat& who, HitTest hit) {
  const float* xs = rays.x.data();
  for (int v = r.v0; v < r.v1; ++v) {
    const int u0 = r.u0[v - r.v0], u1 = r.u1[v - r.v0];
    float* z = depth.ptr<float>(v);
    int32_t* w = who.ptr<int32_t>(v);
    const float y = rays.y[v];
    const float bx = m(0, 1) * y + m(0, 2), by = m(1, 1) * y + m(1, 2), bz = m(2, 1) * y + m(2, 2);
    for (int u = u0; u < u1; ++u) {
      const float x = xs[u];
      const float dx = bx + m(0, 0) * x, dy = by + m(1, 0) * x, dz = bz + m(2, 0) * x;
      float t;
      if (hit(o.x(), o.y(), o.z(), dx, dy, dz, kNear, t) && t < z[u]) {
        z[u] = t;
        w[u] = index;
      }
    }
  }
}

// The ray tests as function objects, so that rasterize() inlines them.
#define SACCADE_SIM_HIT_FUNCTOR(Name, test)                                                    \
  struct Name {                                                                                \
    bool operator()(float ox, float oy, float oz, float dx, float dy, float dz, float near,     \
                    float& t) const {                                                          \
      return detail::test<float>(ox, oy, oz, dx, dy, dz, near, t);                             \
    }                                                                                          \
  };
SACCADE_SIM_HIT_FUNCTOR(HitUnitBox, hit_unit_box)
SACCADE_SIM_HIT_FUNCTOR(HitUnitCylinder, hit_unit_cylinder)
SACCADE_SIM_HIT_FUNCTOR(HitUnitSphere, hit_unit_sphere)
#undef SACCADE_SIM_HIT_FUNCTOR

// Per-primitive data for the shading pass.
struct Shading {
  M3f local_R_camera;  // unscaled local frame
  V3f camera_in_local;
  M3f world_R_local;
  const detail::ImageTexture* image = nullptr;
  std::shared_ptr<const detail::ImageTexture> image_holder;
  uint32_t owner_code = 0;
};

}  // namespace

void render_camera(const World& world, const PinholeCamera& camera, const CameraNoise& noise,
                   uint64_t noise_seed, CameraImages& out) {
  const int W = camera.width, H = camera.height;
  if (W <= 0 || H <= 0)
    throw std::invalid_argument("render_camera: image size " + std::to_string(W) + "x" +
                                std::to_string(H) + " must be positive");
  const auto rays_holder = ray_table(camera);
  const RayTable& rays = *rays_holder;
  out.color.create(H, W, CV_8UC3);
  out.depth.create(H, W, CV_32F);
  out.owner.create(H, W, CV_32S);
  out.depth.setTo(std::numeric_limits<float>::infinity());
  out.owner.setTo(-1);  // during rendering: index of the visible surface (see below)

  const Iso3 camera_T_world = camera.world_T_camera.inverse();
  const int n = int(world.primitives.size());
  std::vector<Shading> shading(n);
  PixelSpans rect;

  // Visibility: primitives.
  for (int i = 0; i < n; ++i) {
    const Primitive& p = world.primitives[i];
    const Iso3 camera_T_local = camera_T_world * p.world_T_local;
    const Iso3 local_T_camera = camera_T_local.inverse();
    Shading& s = shading[i];
    s.local_R_camera = local_T_camera.linear().cast<float>();
    s.camera_in_local = local_T_camera.translation().cast<float>();
    s.world_R_local = p.world_T_local.linear().cast<float>();
    s.owner_code = detail::owner_code(p.owner);
    if (p.material && p.material->texture.kind == TextureKind::image &&
        !p.material->texture.image.empty()) {
      s.image_holder = detail::image_texture(p.material->texture.image);
      s.image = s.image_holder.get();
    }
    projected_spans(camera_T_local, p.half, camera, rect);
    if (rect.empty()) continue;
    const V3f inv_half = p.half.cwiseInverse().cast<float>();
    const M3f m = inv_half.asDiagonal() * s.local_R_camera;
    const V3f o = inv_half.cwiseProduct(s.camera_in_local);
    switch (p.shape) {
      case Primitive::Shape::box:
        rasterize(rect, m, o, rays, i, out.depth, out.owner, HitUnitBox{});
        break;
      case Primitive::Shape::cylinder:
        rasterize(rect, m, o, rays, i, out.depth, out.owner, HitUnitCylinder{});
        break;
      case Primitive::Shape::ellipsoid:
      case Primitive::Shape::face_head:
        rasterize(rect, m, o, rays, i, out.depth, out.owner, HitUnitSphere{});
        break;
    }
  }

  // Visibility: floor (code n + 2r) and ceiling (n + 2r + 1) of room r.
  const M3f world_R_camera = camera.world_T_camera.linear().cast<float>();
  const V3f eye = camera.world_T_camera.translation().cast<float>();
  struct RoomRect {
    float x0, y0, x1, y1, height;
  };
  std::vector<RoomRect> rooms;
  if (world.scene)
    for (const Room& room : world.scene->rooms)
      rooms.push_back({float(room.min.x()), float(room.min.y()), float(room.max.x()),
                       float(room.max.y()), float(room.height)});
  const int nrooms = int(rooms.size());
  if (nrooms > 0) {
    for (int v = 0; v < H; ++v) {
      float* z = out.depth.ptr<float>(v);
      int32_t* w = out.owner.ptr<int32_t>(v);
      const float y = rays.y[v];
      const V3f base = world_R_camera.col(1) * y + world_R_camera.col(2);
      for (int u = 0; u < W; ++u) {
        const V3f d = base + world_R_camera.col(0) * rays.x[u];
        if (d.z() < 0.f && eye.z() > 0.f) {
          const float t = -eye.z() / d.z();
          if (t > kNear && t < z[u]) {
            const float px = eye.x() + t * d.x(), py = eye.y() + t * d.y();
            for (int r = 0; r < nrooms; ++r)
              if (px >= rooms[r].x0 && px <= rooms[r].x1 && py >= rooms[r].y0 &&
                  py <= rooms[r].y1) {
                z[u] = t, w[u] = n + 2 * r;
                break;
              }
          }
        } else if (d.z() > 0.f) {
          for (int r = 0; r < nrooms; ++r) {
            const float t = (rooms[r].height - eye.z()) / d.z();
            if (t > kNear && t < z[u]) {
              const float px = eye.x() + t * d.x(), py = eye.y() + t * d.y();
              if (px >= rooms[r].x0 && px <= rooms[r].x1 && py >= rooms[r].y0 && py <= rooms[r].y1)
                z[u] = t, w[u] = n + 2 * r + 1;
            }
          }
        }
      }
    }
  }

  // Shading, once per pixel.
  const Scene* scene = world.scene;
  V3f to_light = scene ? (-scene->light_direction).normalized().cast<float>() : V3f(0, 0, 1);
  const float ambient = scene ? float(scene->ambient) : 0.35f;
  const float gain = float(world.light_gain);
  const float inv_fx = float(1.0 / camera.fx), inv_fy = float(1.0 / camera.fy);
  const float max_distance = float(camera.max_distance);
  const uint8_t* srgb = detail::srgb_table();
  for (int v = 0; v < H; ++v) {
    float* z = out.depth.ptr<float>(v);
    int32_t* w = out.owner.ptr<int32_t>(v);
    uint8_t* bgr = out.color.ptr<uint8_t>(v);
    const float y = rays.y[v];
    for (int u = 0; u < W; ++u, bgr += 3) {
      const int who = w[u];
      const V3f dc(rays.x[u], y, 1.f);
      const float dnorm = dc.norm();
      if (who < 0 || z[u] * dnorm > max_distance) {
        z[u] = 0.f, w[u] = 0;
        bgr[0] = bgr[1] = bgr[2] = 0;
        continue;
      }
      const float t = z[u];
      V3f normal, albedo;
      uint32_t code;
      float footprint;
      if (who < n) {
        const Primitive& p = world.primitives[who];
        const Shading& s = shading[who];
        const V3f dl = s.local_R_camera * dc;
        const V3f local = s.camera_in_local + t * dl;
        const detail::Surface surface = detail::primitive_surface(p, local);
        normal = s.world_R_local * surface.normal;
        const float cosine = std::abs(surface.normal.dot(dl)) / dnorm;
        footprint = t * dnorm * inv_fx / std::max(cosine, 0.2f);
        if (p.shape == Primitive::Shape::face_head) {
          // Faces are small in the image and their features smaller: 2×2 supersampled albedo
          // (sub-rays that miss the head keep the centre sample).
          albedo = V3f::Zero();
          const V3f inv_half = p.half.cwiseInverse().cast<float>();
          const V3f o = inv_half.cwiseProduct(s.camera_in_local);
          for (int k = 0; k < 4; ++k) {
            const V3f sub(dc.x() + ((k & 1) ? 0.25f : -0.25f) * inv_fx,
                          dc.y() + ((k & 2) ? 0.25f : -0.25f) * inv_fy, 1.f);
            const V3f dl = s.local_R_camera * sub;
            const V3f ds = inv_half.cwiseProduct(dl);
            float ts;
            V3f sample = local;
            if (detail::hit_unit_sphere(o.x(), o.y(), o.z(), ds.x(), ds.y(), ds.z(), kNear, ts))
              sample = s.camera_in_local + ts * dl;
            albedo += detail::primitive_albedo(p, sample, surface, footprint, nullptr);
          }
          albedo *= 0.25f;
        } else {
          albedo = detail::primitive_albedo(p, local, surface, footprint, s.image);
        }
        code = s.owner_code;
      } else {
        const int room = (who - n) / 2;
        const bool ceiling = (who - n) & 1;
        const V3f d = world_R_camera * dc;
        const V3f point = eye + t * d;
        normal = V3f(0.f, 0.f, ceiling ? -1.f : 1.f);
        footprint = t * dnorm * inv_fx / std::max(std::abs(d.z()) / dnorm, 0.2f);
        const Room& r = scene->rooms[room];
        const Owner owner{Owner::Kind::room, room};
        albedo = detail::material_albedo(ceiling ? r.ceiling : r.floor, V2f(point.x(), point.y()),
                                         footprint, detail::surface_salt(owner, ceiling ? 1 : 0));
        code = detail::owner_code(owner);
      }
      const float light = (ambient + (1.f - ambient) * std::max(0.f, normal.dot(to_light))) * gain;
      bgr[0] = detail::encode_srgb(srgb, albedo.z() * light);
      bgr[1] = detail::encode_srgb(srgb, albedo.y() * light);
      bgr[2] = detail::encode_srgb(srgb, albedo.x() * light);
      w[u] = int32_t(code);
    }
  }

  if (noise.enabled && noise.color_sigma > 0.0) {
    // Integer offsets round(sigma · quantile): adding them to the 8-bit values equals rounding
    // value + sigma · deviate.
    const float* q = detail::normal_quantiles();
    std::vector<int16_t> offset(1u << detail::kNormalTableBits);
    for (size_t i = 0; i < offset.size(); ++i)
      offset[i] = int16_t(std::lround(std::clamp(noise.color_sigma * q[i], -255.0, 255.0)));
    Random random(noise_seed);
    detail::FastNormal normal(random);
    for (int v = 0; v < H; ++v) {
      uint8_t* p = out.color.ptr<uint8_t>(v);
      for (int k = 0; k < 3 * W; ++k) {
        const int value = int(p[k]) + offset[normal.index()];
        p[k] = uint8_t(value < 0 ? 0 : (value > 255 ? 255 : value));
      }
    }
  }
}

void depth_to_mm(const cv::Mat& depth, const DepthNoise& noise, uint64_t noise_seed,
                 cv::Mat& depth_mm) {
  if (depth.type() != CV_32F)
    throw std::invalid_argument("depth_to_mm: depth must be CV_32F metres, got type " +
                                std::to_string(depth.type()));
  const int W = depth.cols, H = depth.rows;
  depth_mm.create(H, W, CV_16U);
  Random random(noise_seed);
  detail::FastNormal normal(random);
  const float k = float(noise.k);
  const float lo = float(noise.min_range), hi = float(noise.max_range);
  const bool on = noise.enabled;
  for (int v = 0; v < H; ++v) {
    const float* z = depth.ptr<float>(v);
    uint16_t* mm = depth_mm.ptr<uint16_t>(v);
    for (int u = 0; u < W; ++u) {
      const float d = z[u];
      if (!(d > 0.f) || d < lo || d > hi) {
        mm[u] = 0;
        continue;
      }
      const float noisy = (on ? d + k * d * d * normal() : d) * 1000.f + 0.5f;  // rounded below
      mm[u] = uint16_t(noisy < 1.f ? 1 : (noisy >= 65535.f ? 65535 : int(noisy)));
    }
  }
  if (!on) return;
  // Dropouts at depth discontinuities (> 5 cm to a 4-neighbour, both measured).
  if (noise.edge_dropout > 0.0) {
    const uint64_t threshold = uint64_t(std::clamp(noise.edge_dropout, 0.0, 1.0) * 4294967296.0);
    for (int v = 0; v < H; ++v) {
      const float* z = depth.ptr<float>(v);
      const float* up = depth.ptr<float>(std::max(v - 1, 0));
      const float* down = depth.ptr<float>(std::min(v + 1, H - 1));
      uint16_t* mm = depth_mm.ptr<uint16_t>(v);
      for (int u = 0; u < W; ++u) {
        const float d = z[u];
        if (!(d > 0.f)) continue;
        auto jump = [d](float e) { return e > 0.f && std::abs(e - d) > 0.05f; };
        if (jump(up[u]) || jump(down[u]) || (u > 0 && jump(z[u - 1])) ||
            (u + 1 < W && jump(z[u + 1]))) {
          if ((random.engine()() >> 32) < threshold) mm[u] = 0;
        }
      }
    }
  }
  // Holes: each pixel seeds one with probability hole_rate (geometric gaps between seeds), a
  // disk of hole_radius pixels around the seed.
  const double p = std::clamp(noise.hole_rate, 0.0, 1.0);
  if (p > 0.0) {
    const int radius = std::max(0, noise.hole_radius);
    const double log_q = std::log1p(-std::min(p, 1.0 - 1e-12));
    const int64_t total = int64_t(W) * H;
    int64_t at = -1;
    for (;;) {
      double uniform = random.uniform();
      while (uniform <= 0.0) uniform = random.uniform();
      const double gap = std::floor(std::log(uniform) / log_q);
      if (!(gap < double(total))) break;
      at += 1 + int64_t(gap);
      if (at >= total) break;
      const int cu = int(at % W), cv = int(at / W);
      for (int dv = -radius; dv <= radius; ++dv)
        for (int du = -radius; du <= radius; ++du) {
          if (du * du + dv * dv > radius * radius) continue;
          const int uu = cu + du, vv = cv + dv;
          if (uu >= 0 && uu < W && vv >= 0 && vv < H) depth_mm.at<uint16_t>(vv, uu) = 0;
        }
    }
  }
}

}  // namespace saccade::sim
