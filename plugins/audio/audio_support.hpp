// Shared by the audio nodes: checks the audio packets an input received in one call (several
// with the `window` sync policy) and walks them as one stream.
#pragma once

#include <saccade/plugin.hpp>

#include <cstdint>
#include <cstdio>
#include <string>

namespace saccade::audio {

// A number for messages, without trailing zeros ("4000", "0.1475", "1e-05").
inline std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

// Sample rate, channel count and total frames of the packets an input received this call.
struct AudioBlocks {
  uint32_t sample_rate = 0;
  uint32_t channels = 0;
  uint64_t frames = 0;
};

// Checks every packet of `in` (audio, a positive rate and channel count, data when it has
// frames, one rate and channel count for all) and returns their format and total length.
// Throws SACCADE_ERROR_BAD_INPUT naming the port otherwise.
inline AudioBlocks check_audio(const Input& in) {
  AudioBlocks blocks;
  for (uint32_t k = 0; k < in.size(); ++k) {
    const saccade_audio_t& a = in[k].audio();
    const std::string where = std::string("input '") + in.name() + "'";
    if (a.sample_rate == 0) throw Error(SACCADE_ERROR_BAD_INPUT, where + ": sample rate 0");
    if (a.channels == 0) throw Error(SACCADE_ERROR_BAD_INPUT, where + ": 0 channels");
    if (a.frames > 0 && !a.data) throw Error(SACCADE_ERROR_BAD_INPUT, where + ": no sample data");
    if (k == 0) {
      blocks.sample_rate = a.sample_rate;
      blocks.channels = a.channels;
    } else if (a.sample_rate != blocks.sample_rate || a.channels != blocks.channels) {
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  where + ": packets of one call differ in format (" +
                      std::to_string(blocks.sample_rate) + " Hz, " +
                      std::to_string(blocks.channels) + " channels, then " +
                      std::to_string(a.sample_rate) + " Hz, " + std::to_string(a.channels) +
                      " channels)");
    }
    blocks.frames += a.frames;
  }
  return blocks;
}

}  // namespace saccade::audio
