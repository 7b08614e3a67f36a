// The world of the simulator at a time t: the scene's solids and people as primitives (boxes,
// vertical elliptic cylinders, a head ellipsoid with a face), the floor and ceiling planes of
// the rooms, nearest-hit ray casting and surface albedo. Textures are deterministic functions of
// the surface coordinates (hashed value noise, not a random stream), so both views of a stereo
// pair and every frame see the same pattern; detail finer than the sampling footprint is faded
// to its mean, so point-sampled images do not alias.
#include "render_detail.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

namespace saccade::sim {

namespace detail {
namespace {

inline float clamp01(float x) { return x < 0.f ? 0.f : (x > 1.f ? 1.f : x); }
inline float smoothstep(float a, float b, float x) {
  const float t = clamp01((x - a) / (b - a));
  return t * t * (3.f - 2.f * t);
}
inline V3f mix(const V3f& a, const V3f& b, float t) { return a + (b - a) * t; }

// floor() without the libm call (the baseline x86-64 target has no rounding instruction).
inline int32_t fast_floor(float x) {
  const int32_t i = int32_t(x);
  return i - (x < float(i));
}
inline uint32_t hash2(int32_t x, int32_t y, uint32_t salt) {
  uint32_t h = uint32_t(x) * 0x27d4eb2du ^ uint32_t(y) * 0x165667b1u ^ salt * 0x9e3779b9u;
  h = (h ^ (h >> 15)) * 0x2c1b3c6du;
  return h ^ (h >> 12);
}
inline float lattice(int32_t x, int32_t y, uint32_t salt) {
  return float(hash2(x, y, salt) >> 8) * (1.0f / 16777216.0f);
}
// Value noise in [0, 1] with one lattice cell per unit and a C1 (smoothstep) interpolant.
inline float value_noise(float x, float y, uint32_t salt) {
  const int32_t ix = fast_floor(x), iy = fast_floor(y);
  float tx = x - float(ix), ty = y - float(iy);
  tx = tx * tx * (3.f - 2.f * tx);
  ty = ty * ty * (3.f - 2.f * ty);
  const float a = lattice(ix, iy, salt), b = lattice(ix + 1, iy, salt);
  const float c = lattice(ix, iy + 1, salt), d = lattice(ix + 1, iy + 1, salt);
  const float ab = a + (b - a) * tx, cd = c + (d - c) * tx;
  return ab + (cd - ab) * ty;
}
// Weight of pattern detail of size `cell` (metres) sampled every `footprint` metres: 1 when the
// detail spans four samples or more, 0 below two.
inline float detail_weight(float cell, float footprint) {
  if (footprint <= 0.f) return 1.f;
  return clamp01((cell / footprint - 2.f) * 0.5f);
}
// A smooth periodic wave with period 1 in [-1, 1], shaped like sin(2πx) (a cubic on a
// triangle wave): cheaper than sinf for per-pixel texture rings.
inline float sine_like(float x) {
  const float tri = 4.f * std::abs(x - float(fast_floor(x + 0.75f)) + 0.25f) - 1.f;
  return tri * (1.5f - 0.5f * tri * tri);
}
// Box-filtered square wave with period 2 (value 1 on [2k+1, 2k+2)), filter width w.
inline float square_integral(float x) {
  const float k = float(fast_floor(x * 0.5f));
  return k + std::max(x - 2.f * k - 1.f, 0.f);
}
inline float filtered_square(float x, float w) {
  if (w > 4.f) return 0.5f;
  if (w < 1e-4f) return (x - 2.f * std::floor(x * 0.5f)) >= 1.f ? 1.f : 0.f;
  return (square_integral(x + 0.5f * w) - square_integral(x - 0.5f * w)) / w;
}
// Box-filtered pulse train: 1 on [kP, kP + m), filter width w (all in metres).
inline float pulse_integral(float x, float period, float m) {
  const float k = float(fast_floor(x / period));
  return k * m + std::min(x - k * period, m);
}
inline float filtered_pulse(float x, float period, float m, float w) {
  if (w > 2.f * period) return m / period;
  if (w < 1e-6f) return (x - period * std::floor(x / period)) < m ? 1.f : 0.f;
  return (pulse_integral(x + 0.5f * w, period, m) - pulse_integral(x - 0.5f * w, period, m)) / w;
}

V3f to_f(const Vec3& v) { return v.cast<float>(); }

}  // namespace

uint32_t surface_salt(const Owner& owner, int face) {
  return uint32_t(owner.kind) * 0x9e3779b9u + uint32_t(owner.index) * 0x85ebca6bu +
         uint32_t(face) * 0xc2b2ae35u;
}

V3f image_albedo(const ImageTexture& image, const V2f& image_uv, float footprint_texels) {
  int level = 0;
  float scale = 1.f;
  while (level + 1 < int(image.levels.size()) && footprint_texels * scale >= 2.f) {
    ++level;
    scale *= 0.5f;
  }
  const int cols = image.cols[level], rows = image.rows[level];
  const float* px = image.levels[level].data();
  const float x = clamp01(image_uv.x()) * float(cols) - 0.5f;
  const float y = clamp01(image_uv.y()) * float(rows) - 0.5f;
  const float fx = std::floor(x), fy = std::floor(y);
  const float tx = x - fx, ty = y - fy;
  const int x0 = std::clamp(int(fx), 0, cols - 1), x1 = std::clamp(int(fx) + 1, 0, cols - 1);
  const int y0 = std::clamp(int(fy), 0, rows - 1), y1 = std::clamp(int(fy) + 1, 0, rows - 1);
  auto at = [&](int yy, int xx) {
    const float* p = px + (size_t(yy) * cols + xx) * 3;
    return V3f(p[0], p[1], p[2]);
  };
  const V3f top = mix(at(y0, x0), at(y0, x1), tx), bottom = mix(at(y1, x0), at(y1, x1), tx);
  return mix(top, bottom, ty);
}

std::shared_ptr<const ImageTexture> image_texture(const std::string& path) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const ImageTexture>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto found = cache.find(path);
  if (found != cache.end()) return found->second;
  cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty())
    throw std::runtime_error("texture image " + path + ": cannot be read (expected an image " +
                             "file OpenCV can decode, e.g. PNG or JPEG)");
  auto texture = std::make_shared<ImageTexture>();
  // sRGB file values → linear RGB, then halvings for the mip levels.
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  rgb.convertTo(rgb, CV_32FC3, 1.0 / 255.0);
  rgb.forEach<cv::Vec3f>([](cv::Vec3f& p, const int*) {
    for (int c = 0; c < 3; ++c)
      p[c] = p[c] <= 0.04045f ? p[c] / 12.92f : std::pow((p[c] + 0.055f) / 1.055f, 2.4f);
  });
  cv::Mat level = rgb;
  for (;;) {
    cv::Mat contiguous = level.isContinuous() ? level : level.clone();
    texture->levels.emplace_back((float*)contiguous.data,
                                 (float*)contiguous.data + contiguous.total() * 3);
    texture->cols.push_back(contiguous.cols);
    texture->rows.push_back(contiguous.rows);
    if (level.cols <= 1 && level.rows <= 1) break;
    cv::Mat half;
    cv::resize(level, half, cv::Size(std::max(1, level.cols / 2), std::max(1, level.rows / 2)),
               0, 0, cv::INTER_AREA);
    level = half;
  }
  cache.emplace(path, texture);
  return texture;
}

V3f material_albedo(const Material& material, const V2f& uv, float footprint, uint32_t salt) {
  const V3f c1 = to_f(material.color);
  const Texture& tex = material.texture;
  const V3f c2 = to_f(tex.color2);
  const float scale = std::max(float(tex.scale), 1e-4f);
  const float contrast = float(tex.contrast);
  const float u = uv.x(), v = uv.y();
  switch (tex.kind) {
    case TextureKind::flat:
      return c1;
    case TextureKind::noise: {
      float sum = 0.f, norm = 0.f, cell = scale, frequency = 1.f / scale, amplitude = 1.f;
      for (int octave = 0; octave < 4; ++octave) {
        const float w = detail_weight(cell, footprint);
        norm += amplitude;
        if (w <= 0.f) {  // finer octaves are below the footprint too
          for (int rest = octave + 1; rest < 4; ++rest) norm += (amplitude *= 0.6f);
          break;
        }
        sum += w * amplitude *
               (value_noise(u * frequency, v * frequency, salt + octave * 7919u) - 0.5f);
        cell *= 0.5f;
        frequency *= 2.f;
        amplitude *= 0.6f;
      }
      const float p = clamp01(0.5f + 1.6f * sum / norm);
      return mix(c1, c2, contrast * p);
    }
    case TextureKind::stripes: {
      const float p = filtered_square(u / scale, footprint / scale);
      return mix(c1, c2, contrast * p);
    }
    case TextureKind::checker: {
      const float a = filtered_square(u / scale, footprint / scale);
      const float b = filtered_square(v / scale, footprint / scale);
      return mix(c1, c2, contrast * (a + b - 2.f * a * b));
    }
    case TextureKind::wood: {
      const float phase = v / scale + 0.8f * value_noise(u / (6.f * scale), v / (2.f * scale), salt);
      const float rings = detail_weight(0.5f * scale, footprint) * 0.5f * sine_like(phase);
      const float grain_cell = 0.25f * scale;
      const float grain = detail_weight(grain_cell, footprint) * 0.6f *
                          (value_noise(u / (8.f * grain_cell), v / grain_cell, salt + 1u) - 0.5f);
      return mix(c1, c2, contrast * clamp01(0.5f + rings + grain));
    }
    case TextureKind::brick: {
      const float row_height = 0.5f * scale, mortar = 0.08f * scale;
      const float row = std::floor(v / row_height);
      const float shifted = u + (int32_t(row) & 1 ? 0.5f * scale : 0.f);
      const float pv = filtered_pulse(v, row_height, mortar, footprint);
      const float pu = filtered_pulse(shifted, scale, mortar, footprint);
      const float m = 1.f - (1.f - pu) * (1.f - pv);
      const float variation =
          lattice(int32_t(std::floor(shifted / scale)), int32_t(row), salt) - 0.5f;
      const V3f brick = c1 * (1.f + contrast * variation);
      return mix(brick, c2, m);
    }
    case TextureKind::image: {
      // Off the image face (or on planes and curved surfaces): the image tiled every `scale`
      // metres along u, keeping its aspect ratio.
      if (tex.image.empty()) return c1;
      const auto image = image_texture(tex.image);
      const float aspect = float(image->rows[0]) / float(image->cols[0]);
      const float tile_u = scale, tile_v = scale * aspect;
      const V2f iuv(u / tile_u - std::floor(u / tile_u), 1.f - (v / tile_v - std::floor(v / tile_v)));
      return image_albedo(*image, iuv, footprint * float(image->cols[0]) / tile_u);
    }
  }
  return c1;
}

namespace {

// The face, drawn on the unit sphere of the head (s: x forward, y left, z up). Features are
// placed by the proportions of a frontal face: eyes at half the head height, brows above them,
// nose bottom about 0.38 and mouth 0.6 of the half height below; hair on the crown, the back
// and the temples. The pattern gives OpenCV's frontal-face Haar cascade its cues: dark eye band
// over lighter cheeks, a light nose bridge between the eyes, a dark mouth line.
V3f face_albedo(const V3f& s, const V3f& skin, const V3f& hair) {
  // Hairline: high on the forehead, down to the ears at the sides, low at the back.
  const float hairline = -0.45f + 0.95f * smoothstep(-0.2f, 0.6f, s.x());
  if (s.z() > hairline) return hair;
  if (s.x() < 0.2f) return s.z() > -0.55f ? hair : skin * 0.9f;  // back of the head, nape
  const float y = s.y(), z = s.z(), ay = std::abs(y);
  auto ellipse = [&](float cy, float cz, float ry, float rz) {
    const float dy = (ay - cy) / ry, dz = (z - cz) / rz;
    return 1.f - smoothstep(0.6f, 1.f, std::sqrt(dy * dy + dz * dz));  // soft edge
  };
  float shade = 1.f;
  // Eye sockets, eyes and brows.
  shade *= 1.f - 0.85f * ellipse(0.38f, 0.04f, 0.28f, 0.15f);
  shade *= 1.f - 0.50f * ellipse(0.38f, 0.02f, 0.10f, 0.06f);
  const float brow = ellipse(0.38f, 0.22f, 0.26f, 0.06f);
  // Nose: a light bridge, shaded flanks, a dark line under the tip.
  const float bridge = (1.f - smoothstep(0.05f, 0.11f, ay)) * smoothstep(-0.40f, -0.30f, z) *
                       (1.f - smoothstep(0.10f, 0.18f, z));
  shade *= 1.f + 0.40f * bridge;
  shade *= 1.f - 0.30f * (smoothstep(0.08f, 0.12f, ay) * (1.f - smoothstep(0.16f, 0.22f, ay))) *
                     smoothstep(-0.40f, -0.32f, z) * (1.f - smoothstep(-0.15f, -0.05f, z));
  shade *= 1.f - 0.45f * ellipse(0.f, -0.41f, 0.17f, 0.05f);
  // Mouth.
  shade *= 1.f - 0.60f * ellipse(0.f, -0.62f, 0.30f, 0.08f);
  // Lighter cheeks under the eye band.
  shade *= 1.f + 0.15f * (1.f - smoothstep(0.f, 0.3f, std::abs(z + 0.2f))) *
                     (1.f - smoothstep(0.5f, 0.75f, ay)) * smoothstep(0.15f, 0.3f, ay);
  const V3f face = skin * shade;
  return mix(face, hair, 0.85f * brow);
}

}  // namespace

Surface primitive_surface(const Primitive& primitive, const V3f& p) {
  const V3f h = primitive.half.cast<float>();
  Surface s;
  switch (primitive.shape) {
    case Primitive::Shape::box: {
      const float qx = std::abs(p.x()) / h.x(), qy = std::abs(p.y()) / h.y(),
                  qz = std::abs(p.z()) / h.z();
      if (qx >= qy && qx >= qz) {
        const bool plus = p.x() > 0.f;
        s.face = plus ? 0 : 1;
        s.normal = V3f(plus ? 1.f : -1.f, 0.f, 0.f);
        s.uv = V2f(plus ? p.y() + h.y() : h.y() - p.y(), p.z() + h.z());
      } else if (qy >= qz) {
        const bool plus = p.y() > 0.f;
        s.face = plus ? 2 : 3;
        s.normal = V3f(0.f, plus ? 1.f : -1.f, 0.f);
        s.uv = V2f(plus ? h.x() - p.x() : p.x() + h.x(), p.z() + h.z());
      } else {
        const bool plus = p.z() > 0.f;
        s.face = plus ? 4 : 5;
        s.normal = V3f(0.f, 0.f, plus ? 1.f : -1.f);
        s.uv = V2f(p.x() + h.x(), plus ? p.y() + h.y() : h.y() - p.y());
      }
      break;
    }
    case Primitive::Shape::cylinder: {
      const float sx = p.x() / h.x(), sy = p.y() / h.y(), sz = p.z() / h.z();
      if (std::abs(sz) > std::sqrt(sx * sx + sy * sy)) {
        s.face = sz > 0.f ? 4 : 5;
        s.normal = V3f(0.f, 0.f, sz > 0.f ? 1.f : -1.f);
        s.uv = V2f(p.x(), p.y());
      } else {
        s.face = 0;
        s.normal = V3f(sx / h.x(), sy / h.y(), 0.f).normalized();
        s.uv = V2f(std::atan2(sy, sx) * 0.5f * (h.x() + h.y()), p.z() + h.z());
      }
      break;
    }
    case Primitive::Shape::ellipsoid:
    case Primitive::Shape::face_head: {
      const V3f n(p.x() / (h.x() * h.x()), p.y() / (h.y() * h.y()), p.z() / (h.z() * h.z()));
      s.normal = n.normalized();
      s.uv = V2f(std::atan2(p.y() / h.y(), p.x() / h.x()) * 0.5f * (h.x() + h.y()), p.z());
      break;
    }
  }
  return s;
}

V3f primitive_albedo(const Primitive& primitive, const V3f& p, const Surface& surface,
                     float footprint, const ImageTexture* image) {
  if (primitive.shape == Primitive::Shape::face_head) {
    const V3f unit = p.cwiseQuotient(primitive.half.cast<float>()).normalized();
    return face_albedo(unit, to_f(primitive.skin), to_f(primitive.hair));
  }
  if (!primitive.material) return V3f::Zero();
  const Material& m = *primitive.material;
  if (m.texture.kind == TextureKind::image && primitive.shape == Primitive::Shape::box) {
    static const char* kFaces[4] = {"+x", "-x", "+y", "-y"};
    const bool shows = surface.face < 4 && (primitive.image_face.empty()
                                                ? true
                                                : primitive.image_face == kFaces[surface.face]);
    if (!shows || !image) return to_f(m.color);
    const V3f h = primitive.half.cast<float>();
    const float width = 2.f * (surface.face < 2 ? h.y() : h.x());
    const V2f iuv(surface.uv.x() / width, 1.f - surface.uv.y() / (2.f * h.z()));
    return image_albedo(*image, iuv, footprint * float(image->cols[0]) / width);
  }
  return material_albedo(m, surface.uv, footprint, surface_salt(primitive.owner, surface.face));
}

const uint8_t* srgb_table() {
  static const std::vector<uint8_t> table = [] {
    std::vector<uint8_t> t(kSrgbSteps);
    for (int i = 0; i < kSrgbSteps; ++i) {
      const double x = double(i) / (kSrgbSteps - 1);
      const double e = x <= 0.0031308 ? 12.92 * x : 1.055 * std::pow(x, 1.0 / 2.4) - 0.055;
      t[i] = uint8_t(std::lround(std::clamp(e, 0.0, 1.0) * 255.0));
    }
    return t;
  }();
  return table.data();
}

const float* normal_quantiles() {
  static const std::vector<float> table = [] {
    const int n = 1 << kNormalTableBits;
    std::vector<float> t(n);
    for (int i = 0; i < n; ++i) {
      // Bisection on the normal CDF (erfc is portable to the last bits that matter here).
      const double p = (i + 0.5) / n;
      double lo = -8.0, hi = 8.0;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      t[i] = float(0.5 * (lo + hi));
    }
    return t;
  }();
  return table.data();
}

}  // namespace detail

// --- world ------------------------------------------------------------------------------------

namespace {

Iso3 pose(const Vec3& translation, const Mat3& rotation = Mat3::Identity()) {
  Iso3 p = Iso3::Identity();
  p.linear() = rotation;
  p.translation() = translation;
  return p;
}
Mat3 rot_z(double yaw) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix(); }

// People from simple shapes, sized by their parameters. The neck and shoulders are placed from
// the head that person_at() computed, so the body follows posture and height.
void add_person(World& world, const Person& person, int index, const PersonState& ps,
                const Material* skin) {
  const Owner body{Owner::Kind::person_body, index};
  const Mat3 body_rotation = rot_z(ps.body_yaw);
  const Iso3 body_pose = pose(ps.position, body_rotation);
  auto add = [&](Primitive::Shape shape, const Iso3& world_T_local, const Vec3& half,
                 const Material* material, Owner owner) {
    Primitive p;
    p.shape = shape;
    p.world_T_local = world_T_local;
    p.half = half;
    p.material = material;
    p.owner = owner;
    world.primitives.push_back(std::move(p));
  };
  const double scale = person.shoulder_width / 0.45;
  const double head_bottom = ps.head_center.z() - 0.5 * person.head_height;
  const double shoulder_z = head_bottom - 0.06;
  const double hip_z =
      ps.sitting ? std::min(0.50, shoulder_z - 0.3) : std::min(0.52 * person.height, shoulder_z - 0.3);
  const double leg_r = 0.075 * scale, arm_r = 0.045 * scale;
  const double half_w = 0.5 * person.shoulder_width;
  const double leg_y = 0.45 * half_w;

  // Torso (shirt): an elliptic cylinder between the arms.
  const double torso_h = shoulder_z - hip_z;
  add(Primitive::Shape::cylinder, body_pose * pose(Vec3(0, 0, hip_z + 0.5 * torso_h)),
      Vec3(0.5 * person.body_depth, half_w - 2 * arm_r, 0.5 * torso_h + 0.02), &person.shirt, body);
  // A limb hanging from `pivot` (body frame), swung forward (+x) by `swing` rad about the
  // body's y axis.
  auto add_limb = [&](const Vec3& pivot, double length, double radius, double swing,
                      const Material* material) {
    const Vec3 down(std::sin(swing), 0.0, -std::cos(swing));
    add(Primitive::Shape::cylinder,
        body_pose * pose(pivot + 0.5 * length * down,
                         Eigen::AngleAxisd(-swing, Vec3::UnitY()).toRotationMatrix()),
        Vec3(radius, radius, 0.5 * length), material, body);
  };
  // Arms (shirt), hanging at the sides, swinging against the legs when walking; an idle
  // gesture raises the upper arm and bends the forearm up at the elbow (0.55 of the arm down).
  const double arm_top = shoulder_z - 0.02, arm_bottom = std::max(0.1, hip_z - 0.1 * person.height);
  const double arm_length = arm_top - arm_bottom;
  for (int arm = 0; arm < 2; ++arm) {
    const double side = arm == 0 ? 1.0 : -1.0;
    const Vec3 shoulder(0, side * (half_w - arm_r), arm_top);
    const double swing = -0.7 * side * ps.gait_swing + ps.arm_raise[arm];
    if (ps.forearm_flex[arm] == 0.0) {
      add_limb(shoulder, arm_length, arm_r, swing, &person.shirt);
      continue;
    }
    const double upper = 0.55 * arm_length;
    add_limb(shoulder, upper, arm_r, swing, &person.shirt);
    const Vec3 elbow = shoulder + upper * Vec3(std::sin(swing), 0.0, -std::cos(swing));
    add(Primitive::Shape::ellipsoid, body_pose * pose(elbow), Vec3(arm_r, arm_r, arm_r),
        &person.shirt, body);  // closes the bend's outer side
    add_limb(elbow, arm_length - upper, arm_r, swing + ps.forearm_flex[arm], &person.shirt);
  }
  // Legs (trousers).
  if (!ps.sitting) {
    // A swung leg is lengthened to still reach the floor (the stance of a stride).
    const double leg_top = hip_z + 0.05;
    for (double side : {1.0, -1.0})
      add_limb(Vec3(0, side * leg_y, leg_top), leg_top / std::cos(ps.gait_swing), leg_r,
               side * ps.gait_swing, &person.trousers);
  } else {
    // Thighs horizontal toward the facing direction, shins vertical from the knees.
    const double thigh = 0.45 * person.height / 1.75;
    const Mat3 along_x = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitY()).toRotationMatrix();
    for (double side : {1.0, -1.0}) {
      add(Primitive::Shape::cylinder,
          body_pose * pose(Vec3(0.5 * thigh - leg_r, side * leg_y, hip_z - leg_r), along_x),
          Vec3(leg_r, leg_r, 0.5 * thigh + leg_r), &person.trousers, body);
      add(Primitive::Shape::cylinder,
          body_pose * pose(Vec3(thigh - leg_r, side * leg_y, 0.5 * (hip_z - leg_r))),
          Vec3(leg_r, leg_r, 0.5 * (hip_z - leg_r)), &person.trousers, body);
    }
  }
  // Neck (skin) under the head.
  const double neck_r = 0.055 * person.head_width / 0.16;
  const double neck_bottom = shoulder_z - 0.02, neck_top = head_bottom + 0.04;
  add(Primitive::Shape::cylinder,
      pose(Vec3(ps.head_center.x(), ps.head_center.y(), 0.5 * (neck_bottom + neck_top)),
           body_rotation),
      Vec3(neck_r, neck_r, 0.5 * (neck_top - neck_bottom)), skin, body);
  // Head: the face on local +x.
  Primitive head;
  head.shape = Primitive::Shape::face_head;
  head.world_T_local = pose(ps.head_center, ps.head_rotation);
  head.half = Vec3(0.6 * person.head_width, 0.5 * person.head_width, 0.5 * person.head_height);
  head.material = skin;
  head.owner = Owner{Owner::Kind::person_head, index};
  head.skin = person.skin;
  head.hair = person.hair;
  world.primitives.push_back(std::move(head));
}

constexpr double kMinHitDistance = 1e-6;

}  // namespace

World world_at(const Scene& scene, double t) {
  World world;
  world.scene = &scene;
  world.t = t;
  world.light_gain = illumination_at(scene, t);
  world.primitives.reserve(scene.solids.size() + 10 * scene.people.size());
  for (size_t i = 0; i < scene.solids.size(); ++i) {
    const Solid& solid = scene.solids[i];
    Primitive p;
    p.shape = solid.shape == Solid::Shape::box ? Primitive::Shape::box : Primitive::Shape::cylinder;
    p.world_T_local = pose(solid.center + Vec3(0, 0, 0.5 * solid.size.z()), rot_z(solid.yaw));
    p.half = 0.5 * solid.size;
    p.material = &solid.material;
    p.owner = Owner{Owner::Kind::solid, int32_t(i)};
    p.image_face = solid.image_face;
    world.primitives.push_back(std::move(p));
  }
  for (size_t j = 0; j < scene.people.size(); ++j) {
    const Person& person = scene.people[j];
    auto skin = std::make_shared<Material>();
    skin->color = person.skin;
    skin->reflectance = 0.45;  // skin in the near infrared
    world.owned_materials.push_back(skin);
    add_person(world, person, int(j), person_at(scene, person, t), skin.get());
  }
  return world;
}

bool cast_ray(const World& world, const Vec3& origin, const Vec3& direction, double max_distance,
              Hit& hit) {
  double best = max_distance;
  const Primitive* best_primitive = nullptr;
  int best_room = -1;
  bool best_ceiling = false;
  for (const Primitive& p : world.primitives) {
    // Bounding sphere first: most primitives are far from most rays.
    const Vec3 oc = p.world_T_local.translation() - origin;
    const double b = oc.dot(direction), r2 = p.half.squaredNorm();
    if (b + std::sqrt(r2) < 0.0 || oc.squaredNorm() - b * b > r2) continue;
    const Mat3 rt = p.world_T_local.linear().transpose();
    const Vec3 o = (rt * (-oc)).cwiseQuotient(p.half), d = (rt * direction).cwiseQuotient(p.half);
    double t = 0.0;
    bool found = false;
    switch (p.shape) {
      case Primitive::Shape::box:
        found = detail::hit_unit_box(o.x(), o.y(), o.z(), d.x(), d.y(), d.z(), kMinHitDistance, t);
        break;
      case Primitive::Shape::cylinder:
        found = detail::hit_unit_cylinder(o.x(), o.y(), o.z(), d.x(), d.y(), d.z(), kMinHitDistance, t);
        break;
      case Primitive::Shape::ellipsoid:
      case Primitive::Shape::face_head:
        found = detail::hit_unit_sphere(o.x(), o.y(), o.z(), d.x(), d.y(), d.z(), kMinHitDistance, t);
        break;
    }
    if (found && t <= best) {
      best = t;
      best_primitive = &p;
    }
  }
  if (world.scene) {
    const auto& rooms = world.scene->rooms;
    auto inside = [](const Room& room, const Vec3& q) {
      return q.x() >= room.min.x() && q.x() <= room.max.x() && q.y() >= room.min.y() &&
             q.y() <= room.max.y();
    };
    if (direction.z() < 0.0 && origin.z() > 0.0) {
      const double t = -origin.z() / direction.z();
      if (t <= best) {
        const Vec3 q = origin + t * direction;
        for (size_t r = 0; r < rooms.size(); ++r)
          if (inside(rooms[r], q)) {
            best = t, best_primitive = nullptr, best_room = int(r), best_ceiling = false;
            break;
          }
      }
    }
    if (direction.z() > 0.0)
      for (size_t r = 0; r < rooms.size(); ++r) {
        if (origin.z() >= rooms[r].height) continue;
        const double t = (rooms[r].height - origin.z()) / direction.z();
        if (t <= best && inside(rooms[r], origin + t * direction))
          best = t, best_primitive = nullptr, best_room = int(r), best_ceiling = true;
      }
  }
  if (!best_primitive && best_room < 0) return false;
  hit.distance = best;
  hit.primitive = nullptr;
  hit.point = origin + best * direction;
  if (best_primitive) {
    const Primitive& p = *best_primitive;
    const Vec3 local = p.world_T_local.inverse() * hit.point;
    const detail::Surface s = detail::primitive_surface(p, local.cast<float>());
    hit.normal = p.world_T_local.linear() * s.normal.cast<double>();
    hit.uv = s.uv.cast<double>();
    hit.material = p.material;
    hit.primitive = &p;
    hit.owner = p.owner;
  } else {
    const Room& room = world.scene->rooms[best_room];
    hit.normal = Vec3(0, 0, best_ceiling ? -1.0 : 1.0);
    hit.uv = hit.point.head<2>();
    hit.material = best_ceiling ? &room.ceiling : &room.floor;
    hit.owner = Owner{Owner::Kind::room, best_room};
  }
  return true;
}

Vec3 albedo(const World& /*world*/, const Hit& hit) {
  const float footprint = float(hit.footprint);
  if (hit.primitive) {
    const Primitive& p = *hit.primitive;
    const detail::V3f local = (p.world_T_local.inverse() * hit.point).cast<float>();
    const detail::Surface s = detail::primitive_surface(p, local);
    std::shared_ptr<const detail::ImageTexture> image;
    if (p.material && p.material->texture.kind == TextureKind::image &&
        !p.material->texture.image.empty())
      image = detail::image_texture(p.material->texture.image);
    return detail::primitive_albedo(p, local, s, footprint, image.get()).cast<double>();
  }
  if (!hit.material) return Vec3::Zero();
  return detail::material_albedo(*hit.material, hit.uv.cast<float>(), footprint,
                                 detail::surface_salt(hit.owner, hit.normal.z() < 0 ? 1 : 0))
      .cast<double>();
}

}  // namespace saccade::sim
