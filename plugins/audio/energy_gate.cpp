// saccade.audio.energy_gate — cuts the audio stream into buffers of `buffer_ms`, measures each
// buffer's mean energy, and lets through only the buffers at least as loud as a threshold:
// rejection of the robot's own noise (ego-noise) before sound localization.
//
// Ports: in `audio` (float32 interleaved, any rate, channels and block size; several packets in
//        one call, as the `window` sync policy gives, are one stream)
//        → out `gated`: the buffers completed in this call whose energy >= threshold, back to
//          back (usually one buffer); nothing when none passes
//        → out `detected`: vector [detected (1/0), energy, dbfs] of the loudest buffer
//          completed in this call (detected = 1 iff some buffer passed)
// Both outputs carry the timestamp of the first sample of their (first) buffer. A call that
// completes no buffer outputs nothing (SACCADE_NO_OUTPUT); the remainder of every input is
// carried over to the next call, so input blocks of any size give the same buffers.
// Energy = mean of the squared samples over all frames and all channels of the buffer (a
// full-scale square wave has 1, a full-scale sine 0.5); dbfs = 10 log10(energy), floored at
// -200 dB (silence).
// Params:
//   buffer_ms  float in [0.1, 10000] ms (default 33: one camera frame, as in the paper);
//              buffer length = round(rate · buffer_ms / 1000) frames, at least 1
//   threshold  float >= 0 (default 1e-4 = -40 dBFS): energy a buffer needs to pass
//   calibrate  bool (default false): log (info) every buffer's energy and, at stop, the energy
//              distribution and a suggested threshold = 99th percentile of the energies seen
//              (nearest rank) raised by `margin_db`; run it on a recording of the robot's own
//              noise, with no external sound, and use the suggestion as `threshold`
//   margin_db  float in [0, 60] dB (default 3): margin of the suggested threshold
// A change of sample rate or channel count drops the carried remainder.
// Paper: Ratajczak et al. 2016, §III.C and §III.D.5 (33 ms buffers, threshold found by
// analysing energies with and without external sound).
//
//   gate:
//     plugin: saccade.audio.energy_gate
//     inputs: { audio: lowpass.filtered }
//     params: { buffer_ms: 33, threshold: 1.0e-4 }
#include "audio_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

namespace saccade::audio {
namespace {

constexpr double kFloorDb = -200.0;

double to_dbfs(double energy) {
  return energy > 0 ? std::max(kFloorDb, 10.0 * std::log10(energy)) : kFloorDb;
}

class EnergyGate : public Node {
 public:
  static Description describe() {
    return Description("saccade.audio.energy_gate")
        .name("Energy gate")
        .version("1.0.0")
        .summary("Per-buffer mean energy against a threshold (ego-noise rejection), with a "
                 "calibration mode")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"audio", "detection"})
        .paper("Ratajczak, Pellerin, Labourey, Garbay 2016, A fast audiovisual attention model "
               "for human detection and localization on a companion robot, §III.C, §III.D.5")
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(Port::of("audio", SACCADE_TYPE_AUDIO)
                   .doc("Float32 interleaved samples, blocks of any size."))
        .output(Port::of("gated", SACCADE_TYPE_AUDIO)
                    .doc("The buffers of this call at least as loud as the threshold, back to "
                         "back; nothing when none passes."))
        .output(Port::of("detected", SACCADE_TYPE_VECTOR)
                    .doc("[detected 1/0, energy (mean square), dbfs] of the loudest buffer "
                         "completed in this call."))
        .param(Param::Float("buffer_ms", 33.0)
                   .range(0.1, 10000.0)
                   .unit("ms")
                   .doc("Buffer length; 33 ms is one camera frame (the paper's)."))
        .param(Param::Float("threshold", 1e-4)
                   .min(0.0)
                   .doc("Mean energy (mean of squares, full scale = 1) a buffer needs to pass; "
                        "1e-4 is -40 dBFS."))
        .param(Param::Bool("calibrate", false)
                   .doc("Log every buffer's energy and, at stop, a suggested threshold (99th "
                        "percentile + margin_db)."))
        .param(Param::Float("margin_db", 3.0)
                   .range(0.0, 60.0)
                   .unit("dB")
                   .doc("Margin above the 99th percentile of the calibration energies."));
  }

  explicit EnergyGate(const Params& p)
      : buffer_ms_(p.get_float("buffer_ms")),
        threshold_(p.get_float("threshold")),
        calibrate_(p.get_bool("calibrate")),
        margin_db_(p.get_float("margin_db")) {
    if (calibrate_) energies_.reserve(1 << 16);
  }

  void stop() {
    if (calibrate_) report_calibration();
  }

  void reset() {
    carry_frames_ = 0;
    energies_.clear();
  }

  saccade_status_t process(Context& ctx) {
    const Input in = ctx.input("audio");
    const AudioBlocks blocks = check_audio(in);
    if (blocks.frames == 0) return SACCADE_NO_OUTPUT;
    if (blocks.sample_rate != rate_ || blocks.channels != channels_) configure(blocks);
    if (carry_frames_ == 0) carry_start_ns_ = in[0].timestamp_ns();

    const uint64_t available = carry_frames_ + blocks.frames;
    const uint64_t buffers = available / buffer_frames_;
    const size_t buffer_samples = size_t(buffer_frames_) * channels_;
    passing_count_ = 0;
    double loudest_energy = -1;
    int64_t loudest_ns = 0;
    int64_t first_passing_ns = 0;
    const size_t energies_before = energies_.size();
    if (passing_.size() < buffers * buffer_samples) passing_.resize(buffers * buffer_samples);
    for (uint64_t b = 0; b < buffers; ++b) {
      copy_frames(in, b * buffer_frames_, buffer_frames_, scratch_.data());
      double sum = 0;
      for (size_t i = 0; i < buffer_samples; ++i) sum += double(scratch_[i]) * scratch_[i];
      const double energy = sum / double(buffer_samples);
      if (!std::isfinite(energy)) {
        energies_.resize(energies_before);  // an error leaves no trace of this call
        throw Error(SACCADE_ERROR_BAD_INPUT, "input 'audio': non-finite samples (NaN or Inf)");
      }
      const int64_t start_ns = frame_time_ns(in, b * buffer_frames_);
      if (energy > loudest_energy) {
        loudest_energy = energy;
        loudest_ns = start_ns;
      }
      if (energy >= threshold_) {
        if (passing_count_ == 0) first_passing_ns = start_ns;
        std::memcpy(passing_.data() + passing_count_ * buffer_samples, scratch_.data(),
                    buffer_samples * sizeof(float));
        ++passing_count_;
      }
      if (calibrate_) {
        energies_.push_back(energy);
        info("energy_gate: buffer at " + number(double(start_ns) * 1e-9) + " s: energy " +
             number(energy) + " (" + number(to_dbfs(energy)) + " dBFS)");
      }
    }

    // What is left becomes the carry of the next call.
    const uint64_t used = buffers * buffer_frames_;
    const int64_t next_start_ns = frame_time_ns(in, used);
    copy_frames(in, used, available - used, next_carry_.data());
    std::swap(carry_, next_carry_);
    carry_frames_ = available - used;
    carry_start_ns_ = next_start_ns;

    if (buffers == 0) return SACCADE_NO_OUTPUT;
    auto detected = ctx.alloc_vector("detected", 3, true);
    detected->data[0] = passing_count_ > 0 ? 1.0f : 0.0f;
    detected->data[1] = static_cast<float>(loudest_energy);
    detected->data[2] = static_cast<float>(to_dbfs(loudest_energy));
    std::strncpy(detected->names + 0 * SACCADE_NAME_SIZE, "detected", SACCADE_NAME_SIZE - 1);
    std::strncpy(detected->names + 1 * SACCADE_NAME_SIZE, "energy", SACCADE_NAME_SIZE - 1);
    std::strncpy(detected->names + 2 * SACCADE_NAME_SIZE, "dbfs", SACCADE_NAME_SIZE - 1);
    detected.packet->timestamp_ns = loudest_ns;
    if (passing_count_ > 0) {
      auto out = ctx.alloc_audio("gated", rate_, channels_,
                                 static_cast<uint32_t>(passing_count_ * buffer_frames_));
      std::memcpy(out->data, passing_.data(), passing_count_ * buffer_samples * sizeof(float));
      out.packet->timestamp_ns = first_passing_ns;
    }
    return SACCADE_OK;
  }

 private:
  void configure(const AudioBlocks& blocks) {
    const uint64_t frames =
        std::max<uint64_t>(1, std::llround(blocks.sample_rate * buffer_ms_ / 1000.0));
    if (frames * blocks.channels > (1u << 26))
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "input 'audio': param 'buffer_ms' = " + number(buffer_ms_) + " ms at " +
                      std::to_string(blocks.sample_rate) + " Hz and " +
                      std::to_string(blocks.channels) + " channels makes buffers of more "
                      "than 2^26 samples");
    rate_ = blocks.sample_rate;
    channels_ = blocks.channels;
    buffer_frames_ = frames;
    const size_t samples = size_t(buffer_frames_) * channels_;
    scratch_.assign(samples, 0.0f);
    carry_.assign(samples, 0.0f);
    next_carry_.assign(samples, 0.0f);
    carry_frames_ = 0;
  }

  // Copies `count` frames starting at frame `first` of the stream carry + this call's packets.
  void copy_frames(const Input& in, uint64_t first, uint64_t count, float* dst) const {
    const size_t ch = channels_;
    uint64_t offset = 0;  // stream frame where the current piece starts
    auto copy_piece = [&](const float* src, uint64_t frames) {
      const uint64_t begin = std::max(first, offset), end = std::min(first + count,
                                                                     offset + frames);
      if (begin < end)
        std::memcpy(dst + (begin - first) * ch, src + (begin - offset) * ch,
                    size_t(end - begin) * ch * sizeof(float));
      offset += frames;
    };
    copy_piece(carry_.data(), carry_frames_);
    for (uint32_t k = 0; k < in.size() && offset < first + count; ++k) {
      const saccade_audio_t& a = in[k].audio();
      copy_piece(a.data, a.frames);
    }
  }

  // Timestamp of frame `frame` of the stream: from the packet holding it.
  int64_t frame_time_ns(const Input& in, uint64_t frame) const {
    auto later = [&](int64_t start, uint64_t frames) {
      return start + static_cast<int64_t>(double(frames) * 1e9 / rate_);
    };
    if (frame < carry_frames_) return later(carry_start_ns_, frame);
    uint64_t offset = carry_frames_;
    for (uint32_t k = 0; k < in.size(); ++k) {
      const saccade_audio_t& a = in[k].audio();
      if (frame < offset + a.frames || k + 1 == in.size())
        return later(in[k].timestamp_ns(), frame - offset);
      offset += a.frames;
    }
    return later(carry_start_ns_, frame);
  }

  void report_calibration() const {
    if (energies_.empty()) {
      info("energy_gate calibration: no complete buffer seen");
      return;
    }
    std::vector<double> sorted = energies_;
    std::sort(sorted.begin(), sorted.end());
    const size_t n = sorted.size();
    const double p99 = sorted[size_t(std::ceil(0.99 * double(n))) - 1];
    const double suggested = p99 * std::pow(10.0, margin_db_ / 10.0);
    info("energy_gate calibration over " + std::to_string(n) + " buffers of " +
         number(buffer_ms_) + " ms: energy min " + number(sorted.front()) + ", median " +
         number(sorted[n / 2]) + ", 99th percentile " + number(p99) + " (" +
         number(to_dbfs(p99)) + " dBFS), max " + number(sorted.back()) +
         "; suggested threshold: " + number(suggested) + " (" + number(to_dbfs(suggested)) +
         " dBFS = 99th percentile + " + number(margin_db_) + " dB)" +
         (n < 100 ? "; fewer than 100 buffers: the 99th percentile is the maximum" : ""));
  }

  double buffer_ms_, threshold_;
  bool calibrate_;
  double margin_db_;
  uint32_t rate_ = 0, channels_ = 0;
  uint64_t buffer_frames_ = 1;
  std::vector<float> scratch_, carry_, next_carry_, passing_;
  uint64_t carry_frames_ = 0;
  int64_t carry_start_ns_ = 0;
  size_t passing_count_ = 0;
  std::vector<double> energies_;
};

}  // namespace

SACCADE_NODE_CLASS(energy_gate_node, EnergyGate)

}  // namespace saccade::audio
