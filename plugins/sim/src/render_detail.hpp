// Internals shared by the renderer's sources (world.cpp, camera.cpp, laser.cpp): ray tests
// against unit primitives, surface coordinates and albedo of primitives in their local frame,
// image textures, the sRGB encoding table and fast table-driven normal deviates.
#pragma once

#include "random.hpp"
#include "saccade/sim/render.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

namespace saccade::sim::detail {

using V3f = Eigen::Vector3f;
using V2f = Eigen::Vector2f;
using M3f = Eigen::Matrix3f;

// --- ray tests in the primitive's scaled local frame (unit box, unit cylinder, unit sphere) --
// `o` and `d` are the ray origin and direction after dividing by the half extents; `t` is the
// ray parameter (unchanged by the scaling). Hits at t <= near are ignored; a ray starting
// inside a primitive sees nothing of it (cameras are never inside furniture).

template <typename S>
inline bool hit_unit_box(S ox, S oy, S oz, S dx, S dy, S dz, S near, S& t) {
  const S ix = S(1) / dx, iy = S(1) / dy, iz = S(1) / dz;
  const S ax = (S(-1) - ox) * ix, bx = (S(1) - ox) * ix;
  const S ay = (S(-1) - oy) * iy, by = (S(1) - oy) * iy;
  const S az = (S(-1) - oz) * iz, bz = (S(1) - oz) * iz;
  const S tmin = std::max(std::max(std::min(ax, bx), std::min(ay, by)), std::min(az, bz));
  const S tmax = std::min(std::min(std::max(ax, bx), std::max(ay, by)), std::max(az, bz));
  if (!(tmin <= tmax) || tmin <= near) return false;
  t = tmin;
  return true;
}

template <typename S>
inline bool hit_unit_cylinder(S ox, S oy, S oz, S dx, S dy, S dz, S near, S& t) {
  S best = S(INFINITY);
  const S a = dx * dx + dy * dy;
  const S c = ox * ox + oy * oy - S(1);
  if (a > S(1e-12)) {
    const S b = ox * dx + oy * dy;  // half of the linear coefficient
    const S disc = b * b - a * c;
    if (disc >= S(0)) {
      const S ts = (-b - std::sqrt(disc)) / a;
      const S z = oz + ts * dz;
      if (ts > near && z >= S(-1) && z <= S(1)) best = ts;
    }
  }
  // Caps: only the one facing the origin can be hit first from outside.
  if (dz != S(0) && std::abs(oz) > S(1)) {
    const S tc = ((oz > S(0) ? S(1) : S(-1)) - oz) / dz;
    if (tc > near && tc < best) {
      const S x = ox + tc * dx, y = oy + tc * dy;
      if (x * x + y * y <= S(1)) best = tc;
    }
  }
  if (!(best < S(INFINITY))) return false;
  t = best;
  return true;
}

template <typename S>
inline bool hit_unit_sphere(S ox, S oy, S oz, S dx, S dy, S dz, S near, S& t) {
  const S a = dx * dx + dy * dy + dz * dz;
  const S b = ox * dx + oy * dy + oz * dz;
  const S c = ox * ox + oy * oy + oz * oz - S(1);
  const S disc = b * b - a * c;
  if (disc < S(0)) return false;
  const S ts = (-b - std::sqrt(disc)) / a;
  if (ts <= near) return false;
  t = ts;
  return true;
}

// --- surfaces ---------------------------------------------------------------------------------

// Box faces: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z. Cylinders: 0 side, 4 top, 5 bottom.
// Ellipsoids: 0.
struct Surface {
  V3f normal;  // local frame, unit, outward
  V2f uv;      // metres
  int face = 0;
};
Surface primitive_surface(const Primitive& primitive, const V3f& local_point);

// A cached image texture: linear RGB float mip levels (level 0 = the file).
struct ImageTexture {
  std::vector<std::vector<float>> levels;  // rows × cols × 3 each
  std::vector<int> cols, rows;
};
// Loads (once per path, thread-safe) or throws std::runtime_error naming the path.
std::shared_ptr<const ImageTexture> image_texture(const std::string& path);

// Albedo of a material at surface coordinates (metres). `footprint` is the size of one sample
// on the surface (metres; 0 = no filtering): pattern detail finer than about two samples is
// faded to its mean, so point sampling does not alias. `salt` decorrelates surfaces.
// `image` is the material's texture image when it has one on this face (nullptr otherwise);
// `image_uv` is then in [0, 1]² (u left to right, v top to bottom) and `image_texel` the
// footprint in texels of level 0.
V3f material_albedo(const Material& material, const V2f& uv, float footprint, uint32_t salt);
V3f image_albedo(const ImageTexture& image, const V2f& image_uv, float footprint_texels);

// Albedo of a primitive at a local point with its surface (faces drawn on heads, images on box
// faces). `image` is the material's image texture if any (resolved once by the caller).
V3f primitive_albedo(const Primitive& primitive, const V3f& local_point, const Surface& surface,
                     float footprint, const ImageTexture* image);

uint32_t surface_salt(const Owner& owner, int face);

// Owner buffer value: (kind << 24) | index, 0 for none.
inline uint32_t owner_code(const Owner& owner) {
  if (owner.kind == Owner::Kind::none) return 0;
  return (uint32_t(owner.kind) << 24) | (uint32_t(owner.index) & 0xffffffu);
}

// --- sRGB and noise -----------------------------------------------------------------------------

// Linear [0, 1] → 8-bit sRGB through a table of kSrgbSteps entries.
constexpr int kSrgbSteps = 8192;
const uint8_t* srgb_table();
inline uint8_t encode_srgb(const uint8_t* table, float linear) {
  const float x = linear <= 0.f ? 0.f : (linear >= 1.f ? 1.f : linear);
  return table[int(x * float(kSrgbSteps - 1) + 0.5f)];
}

// Standard normal deviates from a Random stream, five per 64-bit draw: each 12-bit chunk
// indexes a table of normal quantiles at (i + 0.5) / 4096 (a discretized normal, ±3.5σ at the
// ends). Per-pixel noise needs millions of deviates per frame; Box-Muller costs too much.
constexpr int kNormalTableBits = 12;
const float* normal_quantiles();  // 4096 entries
class FastNormal {
 public:
  explicit FastNormal(Random& random) : random_(random), table_(normal_quantiles()) {}
  // A table index (for callers that precompute scaled tables).
  uint32_t index() {
    if (left_ == 0) {
      bits_ = random_.engine()();
      left_ = 5;
    }
    const uint32_t i = uint32_t(bits_ & ((1u << kNormalTableBits) - 1));
    bits_ >>= kNormalTableBits;
    --left_;
    return i;
  }
  float operator()() { return table_[index()]; }

 private:
  Random& random_;
  const float* table_;
  uint64_t bits_ = 0;
  int left_ = 0;
};

}  // namespace saccade::sim::detail
