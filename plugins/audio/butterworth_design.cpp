// Butterworth design as second-order sections (following scipy.signal.butter's algorithm step
// by step, so that both give the same sections), and the cascade that runs them.
// Hand-written because no well-kept filter-design library for C++ is packaged in Debian 12.
#include "butterworth_design.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace saccade::audio {
namespace {

using Complex = std::complex<double>;

bool is_real(Complex c) { return c.imag() == 0.0; }

// Splits values that come in conjugate pairs into one member of each pair (the one with a
// positive imaginary part) followed by the real values (imaginary part set to exactly 0).
std::vector<Complex> one_of_each_pair(const std::vector<Complex>& values) {
  std::vector<Complex> complex_part, real_part;
  for (Complex v : values) {
    const double tolerance = 100 * std::numeric_limits<double>::epsilon() * std::abs(v);
    if (std::abs(v.imag()) <= tolerance)
      real_part.emplace_back(v.real(), 0.0);
    else if (v.imag() > 0)
      complex_part.push_back(v);
  }
  auto by_real = [](Complex a, Complex b) { return a.real() < b.real(); };
  std::stable_sort(complex_part.begin(), complex_part.end(), by_real);
  std::stable_sort(real_part.begin(), real_part.end(), by_real);
  complex_part.insert(complex_part.end(), real_part.begin(), real_part.end());
  return complex_part;
}

// Index of the value closest to the unit circle (a digital filter's "worst" pole).
size_t closest_to_unit_circle(const std::vector<Complex>& values,
                              bool real_only = false) {
  size_t best = values.size();
  double best_distance = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    if (real_only && !is_real(values[i])) continue;
    const double d = std::abs(1.0 - std::abs(values[i]));
    if (best == values.size() || d < best_distance) {
      best = i;
      best_distance = d;
    }
  }
  return best;
}

enum class Kind { any, real, complex };

// Index of the value of the given kind nearest to `to` (first of equals).
size_t nearest(const std::vector<Complex>& values, Complex to, Kind kind) {
  size_t best = values.size();
  double best_distance = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    if (kind == Kind::real && !is_real(values[i])) continue;
    if (kind == Kind::complex && is_real(values[i])) continue;
    const double d = std::abs(values[i] - to);
    if (best == values.size() || d < best_distance) {
      best = i;
      best_distance = d;
    }
  }
  if (best == values.size()) throw std::logic_error("butterworth: pairing found no zero");
  return best;
}

Complex take(std::vector<Complex>& values, size_t i) {
  const Complex v = values[i];
  values.erase(values.begin() + static_cast<std::ptrdiff_t>(i));
  return v;
}

// Coefficients of (1 - r1 x)(1 - r2 x) for two roots whose product and sum are real.
void quadratic(Complex r1, Complex r2, double& c0, double& c1, double& c2) {
  c0 = 1.0;
  c1 = -(r1 + r2).real();
  c2 = (r1 * r2).real();
}

Biquad section(Complex z1, Complex z2, Complex p1, Complex p2) {
  Biquad s;
  double one = 1;
  quadratic(z1, z2, s.b0, s.b1, s.b2);
  quadratic(p1, p2, one, s.a1, s.a2);
  return s;
}

// Pairs digital poles and zeros (equal counts, conjugate pairs complete) into sections, the
// poles nearest the unit circle last, each pole with its nearest zeros ("nearest" pairing).
std::vector<Biquad> pair_sections(std::vector<Complex> zeros, std::vector<Complex> poles,
                                  double gain) {
  // An odd count gets an extra pole and zero at the origin.
  if (poles.size() % 2 == 1) {
    poles.emplace_back(0.0, 0.0);
    zeros.emplace_back(0.0, 0.0);
  }
  const size_t count = poles.size() / 2;
  zeros = one_of_each_pair(zeros);
  poles = one_of_each_pair(poles);
  std::vector<Biquad> sections(count);
  for (size_t s = count; s-- > 0;) {
    const Complex p1 = take(poles, closest_to_unit_circle(poles));
    const auto real_poles_left = std::count_if(poles.begin(), poles.end(), is_real);
    const auto real_zeros_left = std::count_if(zeros.begin(), zeros.end(), is_real);
    if (is_real(p1) && real_poles_left == 0) {
      // The last real pole goes with the nearest real zero, plus a pole and a zero at 0.
      const Complex z1 = take(zeros, nearest(zeros, p1, Kind::real));
      sections[s] = section(z1, 0.0, p1, 0.0);
    } else if (poles.size() + 1 == zeros.size() && !is_real(p1) && real_poles_left == 1 &&
               real_zeros_left == 1) {
      // One real pole and one real zero must stay together: this pair takes complex zeros.
      const Complex z1 = take(zeros, nearest(zeros, p1, Kind::complex));
      sections[s] = section(z1, std::conj(z1), p1, std::conj(p1));
    } else {
      Complex p2 = std::conj(p1);
      if (is_real(p1)) p2 = take(poles, closest_to_unit_circle(poles, true));
      if (zeros.empty()) {
        sections[s] = section(0.0, 0.0, p1, p2);  // no zeros left: b = (1, 0, 0)
        continue;
      }
      const Complex z1 = take(zeros, nearest(zeros, p1, Kind::any));
      if (!is_real(z1)) {
        sections[s] = section(z1, std::conj(z1), p1, p2);
      } else if (!zeros.empty()) {
        const Complex z2 = take(zeros, nearest(zeros, p1, Kind::real));
        sections[s] = section(z1, z2, p1, p2);
      } else {
        sections[s] = section(z1, 0.0, p1, p2);
      }
    }
  }
  sections[0].b0 *= gain;
  sections[0].b1 *= gain;
  sections[0].b2 *= gain;
  return sections;
}

}  // namespace

std::vector<Biquad> butterworth_sections(int order, double cutoff_hz, double sample_rate,
                                         bool highpass) {
  if (order < 1) throw std::invalid_argument("butterworth: order must be >= 1");
  if (!(sample_rate > 0) || !(cutoff_hz > 0) || !(cutoff_hz < sample_rate / 2))
    throw std::invalid_argument("butterworth: cutoff " + std::to_string(cutoff_hz) +
                                " Hz must lie in (0, " + std::to_string(sample_rate / 2) +
                                ") Hz, below the Nyquist frequency");
  const double pi = std::numbers::pi;
  const auto n = static_cast<size_t>(order);

  // Analog prototype (cutoff 1 rad/s): poles -exp(j pi m / (2N)), m = -N+1, -N+3, ..., N-1.
  std::vector<Complex> poles;
  for (int m = -order + 1; m < order; m += 2)
    poles.push_back(-std::exp(Complex(0.0, pi * m / (2.0 * order))));

  // Work with the digital rate normalized to 2 (Nyquist = 1) and prewarp the cutoff.
  const double fs = 2.0;
  const double normalized = 2.0 * cutoff_hz / sample_rate;
  const double warped = 2.0 * fs * std::tan(pi * normalized / fs);

  std::vector<Complex> zeros;  // analog zeros
  double gain = 1.0;
  if (!highpass) {
    for (Complex& p : poles) p *= warped;
    gain = std::pow(warped, static_cast<double>(n));
  } else {
    Complex product = 1.0;
    for (Complex p : poles) product *= -p;
    gain = (1.0 / product).real();
    for (Complex& p : poles) p = warped / p;
    zeros.assign(n, Complex(0.0, 0.0));
  }

  // Bilinear transform; zeros at infinity (low-pass) map to z = -1.
  const double fs2 = 2.0 * fs;
  Complex zero_factor = 1.0, pole_factor = 1.0;
  for (Complex z : zeros) zero_factor *= fs2 - z;
  for (Complex p : poles) pole_factor *= fs2 - p;
  gain *= (zero_factor / pole_factor).real();
  for (Complex& z : zeros) z = (fs2 + z) / (fs2 - z);
  for (Complex& p : poles) p = (fs2 + p) / (fs2 - p);
  while (zeros.size() < poles.size()) zeros.emplace_back(-1.0, 0.0);

  return pair_sections(std::move(zeros), std::move(poles), gain);
}

void Cascade::configure(std::vector<Biquad> sections, uint32_t channels) {
  sections_ = std::move(sections);
  channels_ = channels;
  state_.assign(sections_.size() * 2 * channels_, 0.0);
}

void Cascade::clear() { std::fill(state_.begin(), state_.end(), 0.0); }

void Cascade::run(const float* in, float* out, size_t frames) {
  const size_t count = sections_.size();
  for (uint32_t c = 0; c < channels_; ++c) {
    double* state = state_.data() + size_t(c) * count * 2;
    for (size_t i = 0; i < frames; ++i) {
      double x = in[i * channels_ + c];
      for (size_t s = 0; s < count; ++s) {
        const Biquad& q = sections_[s];
        double* w = state + 2 * s;
        const double y = q.b0 * x + w[0];
        w[0] = q.b1 * x - q.a1 * y + w[1];
        w[1] = q.b2 * x - q.a2 * y;
        x = y;
      }
      out[i * channels_ + c] = static_cast<float>(x);
    }
  }
}

}  // namespace saccade::audio
