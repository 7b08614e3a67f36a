// saccade.audio.itd_localizer — horizontal sound localization from the interaural time
// difference (ITD) of two microphones, and the 1D sound bias map: a vertical Gaussian band at
// the image column of the sound's azimuth.
//
// Ports: in `audio` (float32 interleaved, >= 2 channels; the packets of one call, e.g. the
//        33 ms a `window` sync policy gathers for a video frame, are one buffer)
//        in `gate` (optional vector, e.g. saccade.audio.energy_gate's `detected`): element 0
//        < 0.5 means "no sound" and gives a zero bias map
//        → out `azimuth`: vector [azimuth_deg, confidence, itd_us] (named)
//        → out `bias`: GRAY32F width × height map
// Method: each channel minus its mean over the buffer (removes a DC offset); cross-correlation
// R(k) = Σ_n left[n] · right[n + k] over lags |k| <= L = ceil(spacing / speed_of_sound · rate)
// (19 at 44.1 kHz for the Xtion's 147.5 mm); the largest R(k) refined by a parabola through
// R(k-1), R(k), R(k+1) gives the lag; ITD = lag / rate; azimuth = asin(clamp(ITD · c /
// spacing, -1, 1)) (far field). confidence = R(peak) / sqrt(Σ left² · Σ right²), clamped to
// [0, 1]: 1 for a pure delay, 0 for silence (then the lag and azimuth are 0).
// Reading of the paper's "cross correlation ... using a moving window of 20 samples": the
// window is the range of shifts one channel slides along the other, not the length of the
// correlated segment (the whole 33 ms buffer is correlated; 20 samples = 0.45 ms would hold
// no usable speech). 20 samples is the largest physical delay, 147.5 mm / 343 m/s · 44.1 kHz =
// 18.97 samples, rounded up: L = 19 here, derived from the params so it follows the geometry.
// Sign: channel `left_channel` is the left microphone (seen from the robot, looking where the
// camera looks). A sound on the left reaches the left microphone first, the right channel is
// a delayed copy, the lag is positive, and so is the azimuth: + = left, - = right.
// Bias: a pinhole camera with horizontal field of view hfov sees azimuth a at column
// x = (width - 1) / 2 - f · tan(a), f = (width / 2) / tan(hfov / 2) (pixel centres at integer
// x; left of the image = left of the robot); bias(x, y) = exp(-(x - x_a)² / (2 sigma²)) on
// every row. All zero when |a| >= hfov / 2, when confidence <= min_confidence, or when `gate`
// says no sound.
// Parabolic refinement is accurate (< 0.03 sample) for signals band-limited well below the
// Nyquist frequency, such as the 4 kHz low-passed microphone signals of the paper; for white
// noise up to Nyquist its bias reaches about 0.12 sample.
// Params:
//   spacing         float in [0.001, 10] m (default 0.1475, the Xtion Pro Live's)
//   speed_of_sound  float in [1, 10000] m/s (default 343)
//   left_channel    int in [0, 255] (default 0)
//   right_channel   int in [0, 255] (default 1); must differ from left_channel
//   width, height   int in [1, 4096] px (default 64 × 64, the paper's map size)
//   hfov_deg        float in [1, 179] deg (default 58, the Xtion's horizontal field of view)
//   sigma           float in [0.1, 4096] px (default 4): standard deviation of the Gaussian
//                   across columns (the paper gives none)
//   min_confidence  float in [0, 1] (default 0): the map stays zero unless confidence exceeds
//                   it
// Paper: Ratajczak et al. 2016, §III.D.5.
//
//   sound:
//     plugin: saccade.audio.itd_localizer
//     inputs:
//       audio: { from: gate.gated, sync: window, span_ms: 33 }
//       gate: { from: gate.detected, sync: latest, max_age_ms: 100 }
//     params: { spacing: 0.1475, speed_of_sound: 343, hfov_deg: 58, width: 64, height: 64 }
#include "audio_support.hpp"

#include <opencv2/core.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

namespace saccade::audio {
namespace {

class ItdLocalizer : public Node {
 public:
  static Description describe() {
    return Description("saccade.audio.itd_localizer")
        .name("ITD sound localizer")
        .version("1.0.0")
        .summary("Azimuth of a sound from the interaural time difference of two microphones, "
                 "and its vertical-Gaussian bias map")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"audio", "localization", "saliency"})
        .paper("Ratajczak, Pellerin, Labourey, Garbay 2016, A fast audiovisual attention model "
               "for human detection and localization on a companion robot, §III.D.5")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("audio", SACCADE_TYPE_AUDIO)
                   .doc("Float32 interleaved, at least 2 channels; the packets of one call are "
                        "one buffer."))
        .input(Port::of("gate", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("Element 0 < 0.5 means no sound: the bias map is zero (energy_gate's "
                        "`detected`)."))
        .output(Port::of("azimuth", SACCADE_TYPE_VECTOR)
                    .doc("[azimuth_deg (+ = left), confidence 0..1, itd_us (+ = left first)]."))
        .output(Port::image("bias", {SACCADE_PIXEL_GRAY32F})
                    .doc("Vertical Gaussian band at the azimuth's column, peak 1; zero when "
                         "out of view, unsure or gated."))
        .param(Param::Float("spacing", 0.1475)
                   .range(0.001, 10.0)
                   .unit("m")
                   .doc("Distance between the two microphones."))
        .param(Param::Float("speed_of_sound", 343.0)
                   .range(1.0, 10000.0)
                   .unit("m/s")
                   .doc("Speed of sound in air (343 m/s at 20 °C)."))
        .param(Param::Int("left_channel", 0).range(0, 255).doc("Channel of the left "
                                                               "microphone."))
        .param(Param::Int("right_channel", 1).range(0, 255).doc("Channel of the right "
                                                                "microphone."))
        .param(Param::Int("width", 64).range(1, 4096).unit("px").doc("Bias map width."))
        .param(Param::Int("height", 64).range(1, 4096).unit("px").doc("Bias map height."))
        .param(Param::Float("hfov_deg", 58.0)
                   .range(1.0, 179.0)
                   .unit("deg")
                   .doc("Horizontal field of view of the camera the map belongs to."))
        .param(Param::Float("sigma", 4.0)
                   .range(0.1, 4096.0)
                   .unit("px")
                   .doc("Standard deviation of the Gaussian across columns of the map."))
        .param(Param::Float("min_confidence", 0.0)
                   .range(0.0, 1.0)
                   .doc("The map stays zero unless the confidence exceeds this."));
  }

  explicit ItdLocalizer(const Params& p)
      : spacing_(p.get_float("spacing")),
        speed_(p.get_float("speed_of_sound")),
        left_(static_cast<uint32_t>(p.get_int("left_channel"))),
        right_(static_cast<uint32_t>(p.get_int("right_channel"))),
        width_(static_cast<uint32_t>(p.get_int("width"))),
        height_(static_cast<uint32_t>(p.get_int("height"))),
        hfov_deg_(p.get_float("hfov_deg")),
        sigma_(p.get_float("sigma")),
        min_confidence_(p.get_float("min_confidence")) {
    if (left_ == right_)
      throw std::invalid_argument("params 'left_channel' and 'right_channel' are both " +
                                  std::to_string(left_) + "; they must differ");
    profile_.assign(width_, 0.0f);
  }

  saccade_status_t process(Context& ctx) {
    const Input in = ctx.input("audio");
    const AudioBlocks blocks = check_audio(in);
    if (blocks.frames == 0) return SACCADE_NO_OUTPUT;
    if (blocks.frames > (1u << 30))
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'audio': more than 2^30 frames in one call");
    if (blocks.channels <= std::max(left_, right_))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'audio': " + std::to_string(blocks.channels) +
                      " channel(s); the localizer reads channel " + std::to_string(left_) +
                      " (left) and " + std::to_string(right_) + " (right)");
    const bool gate_open = read_gate(ctx);
    gather(in, blocks);
    const Estimate e = estimate(blocks.sample_rate);

    auto az = ctx.alloc_vector("azimuth", 3, true);
    az->data[0] = static_cast<float>(e.azimuth_deg);
    az->data[1] = static_cast<float>(e.confidence);
    az->data[2] = static_cast<float>(e.itd_s * 1e6);
    std::strncpy(az->names + 0 * SACCADE_NAME_SIZE, "azimuth_deg", SACCADE_NAME_SIZE - 1);
    std::strncpy(az->names + 1 * SACCADE_NAME_SIZE, "confidence", SACCADE_NAME_SIZE - 1);
    std::strncpy(az->names + 2 * SACCADE_NAME_SIZE, "itd_us", SACCADE_NAME_SIZE - 1);

    OutputImage bias = ctx.alloc_image("bias", width_, height_, SACCADE_PIXEL_GRAY32F);
    const double half_fov = hfov_deg_ / 2;
    const bool shown = gate_open && e.confidence > min_confidence_ &&
                       std::abs(e.azimuth_deg) < half_fov;
    if (shown) {
      const double deg = std::numbers::pi / 180;
      const double focal = (width_ / 2.0) / std::tan(half_fov * deg);
      const double column = (width_ - 1) / 2.0 - focal * std::tan(e.azimuth_deg * deg);
      for (uint32_t x = 0; x < width_; ++x) {
        const double d = (x - column) / sigma_;
        profile_[x] = static_cast<float>(std::exp(-0.5 * d * d));
      }
    } else {
      std::fill(profile_.begin(), profile_.end(), 0.0f);
    }
    for (uint32_t y = 0; y < height_; ++y)
      std::memcpy(bias.row<float>(y), profile_.data(), width_ * sizeof(float));
    return SACCADE_OK;
  }

 private:
  struct Estimate {
    double lag = 0;  // samples, + = right lags behind left
    double itd_s = 0;
    double azimuth_deg = 0;
    double confidence = 0;
  };

  bool read_gate(const Context& ctx) const {
    const Input gate = ctx.input("gate");
    if (!gate.present()) return true;
    const saccade_vector_t& v = gate.latest().vector();
    if (v.count == 0 || !v.data)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'gate': empty vector; expected [detected, ...] as energy_gate's "
                  "`detected` gives");
    return v.data[0] >= 0.5f;  // NaN: closed
  }

  // Left and right channels of the whole call, each minus its mean.
  void gather(const Input& in, const AudioBlocks& blocks) {
    const size_t n = size_t(blocks.frames);
    if (left_signal_.size() < n) {
      left_signal_.resize(n);
      right_signal_.resize(n);
    }
    size_t i = 0;
    for (uint32_t k = 0; k < in.size(); ++k) {
      const saccade_audio_t& a = in[k].audio();
      for (uint32_t f = 0; f < a.frames; ++f, ++i) {
        left_signal_[i] = a.data[size_t(f) * a.channels + left_];
        right_signal_[i] = a.data[size_t(f) * a.channels + right_];
      }
    }
    frames_ = n;
    const cv::Mat left(1, int(n), CV_32F, left_signal_.data());
    const cv::Mat right(1, int(n), CV_32F, right_signal_.data());
    const float left_mean = static_cast<float>(cv::mean(left)[0]);
    const float right_mean = static_cast<float>(cv::mean(right)[0]);
    if (!std::isfinite(left_mean) || !std::isfinite(right_mean))
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'audio': non-finite samples (NaN or Inf)");
    for (size_t s = 0; s < n; ++s) {
      left_signal_[s] -= left_mean;
      right_signal_[s] -= right_mean;
    }
  }

  // Σ left[n] · right[n + lag] over the overlap.
  double correlation(int lag) const {
    const int n = int(frames_);
    const int overlap = n - std::abs(lag);
    if (overlap <= 0) return 0;
    const float* l = left_signal_.data() + std::max(0, -lag);
    const float* r = right_signal_.data() + std::max(0, lag);
    // OpenCV's dot product: vectorized, accumulated in double.
    return cv::Mat(1, overlap, CV_32F, const_cast<float*>(l))
        .dot(cv::Mat(1, overlap, CV_32F, const_cast<float*>(r)));
  }

  Estimate estimate(uint32_t rate) {
    Estimate e;
    const int max_lag = static_cast<int>(std::ceil(spacing_ / speed_ * rate - 1e-9));
    values_.resize(size_t(2 * max_lag + 3));  // lags -max_lag-1 .. max_lag+1
    for (int k = -max_lag - 1; k <= max_lag + 1; ++k)
      values_[size_t(k + max_lag + 1)] = correlation(k);
    auto at = [&](int k) { return values_[size_t(k + max_lag + 1)]; };

    const cv::Mat left(1, int(frames_), CV_32F, left_signal_.data());
    const cv::Mat right(1, int(frames_), CV_32F, right_signal_.data());
    const double left_energy = left.dot(left), right_energy = right.dot(right);
    int best = -max_lag;
    for (int k = -max_lag + 1; k <= max_lag; ++k)
      if (at(k) > at(best)) best = k;
    const double peak = at(best);
    const double norm = std::sqrt(left_energy * right_energy);
    if (!(norm > 0) || !(peak > 0)) return e;  // silence, or no positive correlation

    double offset = 0;
    const double below = at(best - 1), above = at(best + 1);
    const double curvature = below - 2 * peak + above;
    if (curvature < 0) offset = std::clamp(0.5 * (below - above) / curvature, -0.5, 0.5);
    e.lag = best + offset;
    e.itd_s = e.lag / rate;
    const double s = std::clamp(e.itd_s * speed_ / spacing_, -1.0, 1.0);
    e.azimuth_deg = std::asin(s) * 180 / std::numbers::pi;
    e.confidence = std::clamp(peak / norm, 0.0, 1.0);
    return e;
  }

  double spacing_, speed_;
  uint32_t left_, right_, width_, height_;
  double hfov_deg_, sigma_, min_confidence_;
  std::vector<float> left_signal_, right_signal_, profile_;
  std::vector<double> values_;
  size_t frames_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(itd_localizer_node, ItdLocalizer)

}  // namespace saccade::audio
