// Butterworth IIR design as second-order sections, and a Direct Form II transposed cascade that
// runs them with per-channel state. Used by saccade.audio.butterworth (butterworth.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace saccade::audio {

// One second-order section, a0 = 1:
//   H(z) = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2)
struct Biquad {
  double b0 = 1, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

// Digital Butterworth low-pass (or high-pass) of `order` >= 1 with its -3 dB point at
// `cutoff_hz` < sample_rate / 2, as (order + 1) / 2 sections in the order and with the pairing
// of scipy.signal.butter(order, cutoff_hz, btype, fs=sample_rate, output='sos'): analog
// prototype poles, frequency scaling with prewarping, bilinear transform, then poles paired
// with their nearest zeros, the poles closest to the unit circle in the last section and the
// gain in the first. Throws std::invalid_argument for a cutoff outside (0, Nyquist).
std::vector<Biquad> butterworth_sections(int order, double cutoff_hz, double sample_rate,
                                         bool highpass);

// Runs a cascade of sections over interleaved samples, each channel with its own state (two
// values per section, Direct Form II transposed, in double), kept from one call to the next:
// filtering a signal in blocks gives what filtering it at once gives.
class Cascade {
 public:
  // Sets the sections and the channel count; clears the state.
  void configure(std::vector<Biquad> sections, uint32_t channels);
  // Forgets the state (silence before the next sample).
  void clear();
  // Filters `frames` frames of `channels()` interleaved samples from `in` into `out` (which
  // may equal `in`).
  void run(const float* in, float* out, size_t frames);

  uint32_t channels() const { return channels_; }
  const std::vector<Biquad>& sections() const { return sections_; }

 private:
  std::vector<Biquad> sections_;
  uint32_t channels_ = 0;
  std::vector<double> state_;  // [channel][section][2]
};

}  // namespace saccade::audio
