// Simulated microphones: every active voice (people speaking) and sound source reaches each of
// two microphones with its own propagation delay (distance / speed of sound, so the pair sees
// the geometric interaural time difference) and 1/r attenuation; robot ego-noise (fan hum and
// motor noise, nearly identical at both microphones) and diffuse room noise (independent per
// microphone) are added. Voices are synthesized once per text with espeak-ng.
#pragma once

#include "saccade/sim/scene.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace saccade::sim {

// Mono sample buffers at a fixed rate, one per distinct (text, voice) or wav file, made on
// first use. espeak-ng runs as a subprocess (`espeak-ng --stdout`); its 22.05 kHz output is
// resampled. Throws std::runtime_error naming the text and what failed (e.g. espeak-ng missing).
// Every buffer is normalized to an RMS of 1 (levels are applied by the renderer).
class SoundBank {
 public:
  explicit SoundBank(uint32_t sample_rate);
  const std::vector<float>& speech(const std::string& text, const Voice& voice);
  const std::vector<float>& wav(const std::string& path);
  uint32_t sample_rate() const { return rate_; }
  // The espeak-ng program: a path, or a name looked up in PATH. Default: $SACCADE_ESPEAK_NG
  // if set, else "espeak-ng".
  void set_espeak_program(std::string program) { espeak_ = std::move(program); }
  const std::string& espeak_program() const { return espeak_; }

 private:
  uint32_t rate_;
  std::string espeak_;
  std::map<std::string, std::vector<float>> cache_;
};

struct MicrophoneModel {
  uint32_t sample_rate = 44100;
  double spacing = 0.1475;          // metres between the two microphones (mount's y axis)
  double speed_of_sound = 343.0;    // m/s
  bool noise = true;                // ego-noise and room noise
  double full_scale_db = 100.0;     // dB SPL that maps to amplitude 1.0
};

// Renders `frames` stereo frames (interleaved left, right; left = the mount's +y side) starting
// at sample index `first_frame` of scene time (t = first_frame / rate). Blocks rendered in any
// order concatenate seamlessly: every sample is a function of its index only.
class MicrophoneRenderer {
 public:
  // Synthesizes or loads every sound of the scene up front (errors surface here).
  MicrophoneRenderer(const Scene& scene, std::string mount, MicrophoneModel model,
                     uint64_t seed);
  void render(uint64_t first_frame, uint32_t frames, float* interleaved);

  // Azimuth (rad, + = left of the mount's +x) of each sound source active at t, as heard by
  // the pair: {source id, azimuth, distance}. People speak from their mouths.
  struct Arrival {
    std::string id;
    double azimuth = 0.0;
    double distance = 0.0;
    double itd = 0.0;  // seconds, left arrival minus right arrival
  };
  std::vector<Arrival> arrivals(double t) const;

 private:
  const Scene& scene_;
  std::string mount_;
  MicrophoneModel model_;
  uint64_t seed_;
  SoundBank bank_;
  struct Impl;  // emitters and noise caches (audio.cpp)
  std::shared_ptr<Impl> impl_;
};

}  // namespace saccade::sim
