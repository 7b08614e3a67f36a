// Gist features (channels, patches, moments) through one integral image; see gist_features.hpp.
#include "gist_features.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace saccade::features {
namespace gist_detail {

constexpr int kPad = 4;  // half of the largest filter (9 px)
constexpr double kHalfSqrt2 = 0.70710678118654752;

// Base responses, each a weighted sum of boxes; the channels are combinations of them.
enum Base : int { I = 0, Dy3, Dx3, Dy5, Dx5, Dy7, Dx7, Dy9, C5, kBases };

struct Box {
  int dx0, dx1, dy0, dy1;  // inclusive offsets from the pixel
  double weight;
};

std::vector<Box> base_boxes(int base) {
  auto dy = [](int s) {  // mean of the s x h box above minus the one below
    const int h = (s - 1) / 2;
    const double w = 1.0 / (s * h);
    return std::vector<Box>{{-h, h, -h, -1, w}, {-h, h, 1, h, -w}};
  };
  auto dx = [](int s) {  // mean of the h x s box on the left minus the one on the right
    const int h = (s - 1) / 2;
    const double w = 1.0 / (s * h);
    return std::vector<Box>{{-h, -1, -h, h, w}, {1, h, -h, h, -w}};
  };
  switch (base) {
    case Dy3: return dy(3);
    case Dx3: return dx(3);
    case Dy5: return dy(5);
    case Dx5: return dx(5);
    case Dy7: return dy(7);
    case Dx7: return dx(7);
    case Dy9: return dy(9);
    case C5: {
      const double w = 1.0 / (4 * 2);  // quadrant means (4 px each), their difference halved
      return {{-2, -1, -2, -1, w}, {1, 2, 1, 2, w}, {1, 2, -2, -1, -w}, {-2, -1, 1, 2, -w}};
    }
    default: return {};
  }
}

struct Channel {
  const char* name;
  int base_a;
  double weight_a;
  int base_b;  // -1: none
  double weight_b;
};

// r = cos θ · Dy + sin θ · Dx for the edges.
constexpr Channel kChannels[kGistChannels] = {
    {"intensity", I, 1.0, -1, 0.0},
    {"edge3_0", Dy3, 1.0, -1, 0.0},
    {"edge3_90", Dx3, 1.0, -1, 0.0},
    {"edge5_0", Dy5, 1.0, -1, 0.0},
    {"edge5_45", Dy5, kHalfSqrt2, Dx5, kHalfSqrt2},
    {"edge5_90", Dx5, 1.0, -1, 0.0},
    {"edge5_135", Dy5, -kHalfSqrt2, Dx5, kHalfSqrt2},
    {"edge7_0", Dy7, 1.0, -1, 0.0},
    {"edge7_45", Dy7, kHalfSqrt2, Dx7, kHalfSqrt2},
    {"edge7_90", Dx7, 1.0, -1, 0.0},
    {"edge7_135", Dy7, -kHalfSqrt2, Dx7, kHalfSqrt2},
    {"edge9_0", Dy9, 1.0, -1, 0.0},
    {"corner5", C5, 1.0, -1, 0.0},
};

uint32_t bases_of(int channel) {
  const Channel& c = kChannels[channel];
  return (1u << c.base_a) | (c.base_b >= 0 ? 1u << c.base_b : 0u);
}

// Patch p as (grid n, column, row) for grids, or a strip.
struct PatchShape {
  int nx, ny, col, row;  // the patch is cell (col, row) of an nx × ny split
};

PatchShape patch_shape(int p) {
  if (p == 0) return {1, 1, 0, 0};
  if (p < 5) return {2, 2, (p - 1) % 2, (p - 1) / 2};
  if (p < 14) return {3, 3, (p - 5) % 3, (p - 5) / 3};
  if (p < 30) return {4, 4, (p - 14) % 4, (p - 14) / 4};
  if (p < 38) return {1, 8, 0, p - 30};
  return {8, 1, p - 38, 0};
}

}  // namespace gist_detail

const char* gist_channel_name(int channel) {
  using namespace gist_detail;  // function-local: the file may share a unity unit
  if (channel < 0 || channel >= kGistChannels) throw std::out_of_range("gist channel");
  return kChannels[channel].name;
}

std::string gist_patch_name(int patch) {
  using namespace gist_detail;  // function-local: the file may share a unity unit
  if (patch < 0 || patch >= kGistPatches) throw std::out_of_range("gist patch");
  const PatchShape s = patch_shape(patch);
  if (patch == 0) return "all";
  if (s.nx == s.ny)
    return "g" + std::to_string(s.nx) + " r" + std::to_string(s.row) + "c" + std::to_string(s.col);
  return s.nx == 1 ? "row" + std::to_string(s.row) : "col" + std::to_string(s.col);
}

std::string gist_feature_name(int index) {
  if (index < 0 || index >= kGistFeatures) throw std::out_of_range("gist feature");
  const int moment = index % 2, patch = (index / 2) % kGistPatches,
            channel = index / (2 * kGistPatches);
  return std::string(gist_channel_name(channel)) + " " + gist_patch_name(patch) +
         (moment ? " e4" : " e2");
}

cv::Rect gist_patch(cv::Size size, int patch) {
  using namespace gist_detail;  // function-local: the file may share a unity unit
  const PatchShape s = patch_shape(patch);
  const int x0 = s.col * size.width / s.nx, x1 = (s.col + 1) * size.width / s.nx;
  const int y0 = s.row * size.height / s.ny, y1 = (s.row + 1) * size.height / s.ny;
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

GistExtractor::GistExtractor(cv::Size size, std::vector<uint32_t> selected)
    : size_(size), selected_(std::move(selected)) {
  using namespace gist_detail;  // function-local: the file may share a unity unit
  if (size.width < kGistMinSize || size.height < kGistMinSize)
    throw std::invalid_argument("gist working size " + std::to_string(size.width) + "x" +
                                std::to_string(size.height) + " is below " +
                                std::to_string(kGistMinSize) + "x" +
                                std::to_string(kGistMinSize));
  for (size_t k = 0; k < selected_.size(); ++k)
    if (selected_[k] >= uint32_t(kGistFeatures) || (k > 0 && selected_[k] <= selected_[k - 1]))
      throw std::invalid_argument("gist features must be ascending indices below " +
                                  std::to_string(kGistFeatures));

  // Atom boundaries: the union of every patch's edges.
  for (int p = 0; p < kGistPatches; ++p) {
    const cv::Rect r = gist_patch(size, p);
    xs_.insert(xs_.end(), {r.x, r.x + r.width});
    ys_.insert(ys_.end(), {r.y, r.y + r.height});
  }
  for (auto* v : {&xs_, &ys_}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  const int nax = int(xs_.size()) - 1, nay = int(ys_.size()) - 1;
  auto at = [](const std::vector<int>& v, int x) {
    return int(std::lower_bound(v.begin(), v.end(), x) - v.begin());
  };
  for (int p = 0; p < kGistPatches; ++p) {
    const cv::Rect r = gist_patch(size, p);
    patch_atoms_.emplace_back(at(xs_, r.x), at(xs_, r.x + r.width), at(ys_, r.y),
                              at(ys_, r.y + r.height));
  }

  // Which channel needs which atom.
  std::vector<uint32_t> channels(size_t(nax) * nay, 0);
  for (uint32_t i : selected_) {
    const int channel = int(i) / (2 * kGistPatches), patch = (int(i) / 2) % kGistPatches;
    const cv::Vec4i a = patch_atoms_[patch];
    for (int ay = a[2]; ay < a[3]; ++ay)
      for (int ax = a[0]; ax < a[1]; ++ax) channels[size_t(ay) * nax + ax] |= 1u << channel;
  }
  for (int ay = 0; ay < nay; ++ay)
    for (int ax = 0; ax < nax; ++ax) {
      const int id = ay * nax + ax;
      if (!channels[id]) continue;
      uint32_t bases = 0;
      for (int c = 0; c < kGistChannels; ++c)
        if (channels[id] >> c & 1) bases |= bases_of(c);
      atoms_.push_back({id, xs_[ax], xs_[ax + 1], ys_[ay], ys_[ay + 1], channels[id], bases});
    }
  sums_.assign(size_t(kGistChannels) * nax * nay * 2, 0.0);

  const ptrdiff_t stride = size.width + 2 * kPad + 1;  // of the integral image
  box_offsets_.resize(kBases);
  box_weights_.resize(kBases);
  for (int b = 0; b < kBases; ++b)
    for (const Box& box : base_boxes(b)) {
      box_weights_[b].push_back(box.weight);
      box_offsets_[b].insert(box_offsets_[b].end(),
                             {(box.dy1 + 1) * stride + box.dx1 + 1, box.dy0 * stride + box.dx1 + 1,
                              (box.dy1 + 1) * stride + box.dx0, box.dy0 * stride + box.dx0});
    }
  rows_.assign(kBases, std::vector<double>(size_t(size.width)));
}

int GistExtractor::channels_needed() const {
  uint32_t all = 0;
  for (const Atom& a : atoms_) all |= a.channels;
  return std::popcount(all);
}

double GistExtractor::work_fraction() const {
  double work = 0;
  for (const Atom& a : atoms_)
    work += double(std::popcount(a.channels)) * (a.x1 - a.x0) * (a.y1 - a.y0);
  return work / (double(kGistChannels) * size_.area());
}

void GistExtractor::compute(const cv::Mat& gray, float* out) {
  using namespace gist_detail;  // function-local: the file may share a unity unit
  if (gray.type() != CV_32FC1 || gray.size() != size_)
    throw std::invalid_argument("gist: the image must be " + std::to_string(size_.width) + "x" +
                                std::to_string(size_.height) + " CV_32FC1");
  cv::copyMakeBorder(gray, padded_, kPad, kPad, kPad, kPad, cv::BORDER_REPLICATE);
  cv::integral(padded_, integral_, CV_64F);
  // The box offsets assume a continuous integral image.
  CV_Assert(ptrdiff_t(integral_.step1()) == size_.width + 2 * kPad + 1);
  const int atom_count = int((xs_.size() - 1) * (ys_.size() - 1));
  std::fill(sums_.begin(), sums_.end(), 0.0);

  for (const Atom& a : atoms_) {
    for (int y = a.y0; y < a.y1; ++y) {
      // The base responses this atom needs, on its part of row y.
      for (int b = 0; b < kBases; ++b) {
        if (!(a.bases >> b & 1)) continue;
        double* row = rows_[b].data();
        if (b == I) {
          const float* g = gray.ptr<float>(y);
          for (int x = a.x0; x < a.x1; ++x) row[x] = g[x];
          continue;
        }
        const std::vector<double>& weights = box_weights_[b];
        const double* q = integral_.ptr<double>(y + kPad) + kPad;  // pixel (0, y)
        const ptrdiff_t* o = box_offsets_[b].data();
        for (int x = a.x0; x < a.x1; ++x) row[x] = 0.0;
        for (size_t k = 0; k < weights.size(); ++k, o += 4) {
          const double w = weights[k];
          for (int x = a.x0; x < a.x1; ++x)
            row[x] += w * (q[x + o[0]] - q[x + o[1]] - q[x + o[2]] + q[x + o[3]]);
        }
      }
      // Each needed channel's r², r⁴ on that row part.
      for (int c = 0; c < kGistChannels; ++c) {
        if (!(a.channels >> c & 1)) continue;
        const Channel& ch = kChannels[c];
        const double* ra = rows_[ch.base_a].data();
        double s2 = 0, s4 = 0;
        if (ch.base_b < 0) {
          for (int x = a.x0; x < a.x1; ++x) {
            const double r = ch.weight_a * ra[x], r2 = r * r;
            s2 += r2;
            s4 += r2 * r2;
          }
        } else {
          const double* rb = rows_[ch.base_b].data();
          for (int x = a.x0; x < a.x1; ++x) {
            const double r = ch.weight_a * ra[x] + ch.weight_b * rb[x], r2 = r * r;
            s2 += r2;
            s4 += r2 * r2;
          }
        }
        double* sum = &sums_[(size_t(c) * atom_count + a.id) * 2];
        sum[0] += s2;
        sum[1] += s4;
      }
    }
  }

  const int nax = int(xs_.size()) - 1;
  for (size_t k = 0; k < selected_.size(); ++k) {
    const int i = int(selected_[k]);
    const int moment = i % 2, patch = (i / 2) % kGistPatches, channel = i / (2 * kGistPatches);
    const cv::Vec4i r = patch_atoms_[patch];
    double total = 0;
    for (int ay = r[2]; ay < r[3]; ++ay)
      for (int ax = r[0]; ax < r[1]; ++ax)
        total += sums_[(size_t(channel) * atom_count + ay * nax + ax) * 2 + moment];
    const cv::Rect p = gist_patch(size_, patch);
    out[k] = float(total / double(p.area()));
  }
}

}  // namespace saccade::features
