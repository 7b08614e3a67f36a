// Audio codec through libsndfile: reads anything it can (WAV, FLAC, OGG, AIFF, ...) as float32
// interleaved; writes 32-bit float WAV.
#include <saccade/host/io.hpp>

#include "io_detail.hpp"

#include <sndfile.h>

#include <cstring>
#include <memory>

namespace saccade::host {

using io_detail::fail;

namespace {

struct SndfileCloser {
  void operator()(SNDFILE* f) const { sf_close(f); }
};
using SndfileHandle = std::unique_ptr<SNDFILE, SndfileCloser>;

}  // namespace

PacketRef read_audio(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path) {
  io_detail::require_readable(path);
  SF_INFO info{};
  SndfileHandle file(sf_open(path.c_str(), SFM_READ, &info));
  if (!file)
    fail(path, std::string("not a sound file libsndfile can read (") + sf_strerror(nullptr) + ")");
  if (info.channels <= 0) fail(path, "no audio channels");
  if (info.samplerate <= 0) fail(path, "invalid sample rate " + std::to_string(info.samplerate));
  if (info.frames <= 0) fail(path, "no samples");
  if (static_cast<uint64_t>(info.frames) * static_cast<uint64_t>(info.channels) > UINT32_MAX)
    fail(path, "too long (" + std::to_string(info.frames) + " frames)");
  // Integer formats are scaled to [-1, 1] by libsndfile; floats are read unchanged.
  sf_command(file.get(), SFC_SET_NORM_FLOAT, nullptr, SF_TRUE);

  PacketRef packet = packets.audio(pool, static_cast<uint32_t>(info.samplerate),
                                   static_cast<uint32_t>(info.channels),
                                   static_cast<uint32_t>(info.frames));
  if (!packet) fail(path, "could not allocate audio of " + std::to_string(info.frames) + " frames");
  saccade_audio_t& audio = *packet.audio();
  const sf_count_t got = sf_readf_float(file.get(), audio.data, info.frames);
  if (got != info.frames)
    fail(path, "truncated: read " + std::to_string(got) + " of " + std::to_string(info.frames) +
                   " frames (" + sf_strerror(file.get()) + ")");
  return packet;
}

void write_audio(const saccade_audio_t& audio, const std::filesystem::path& path) {
  if (audio.channels == 0) fail(path, "audio has no channels");
  if (audio.sample_rate == 0) fail(path, "audio has sample rate 0");
  if (audio.frames > 0 && !audio.data) fail(path, "audio has no sample data");
  SF_INFO info{};
  info.samplerate = static_cast<int>(audio.sample_rate);
  info.channels = static_cast<int>(audio.channels);
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  if (!sf_format_check(&info))
    fail(path, "libsndfile cannot write " + std::to_string(audio.channels) + " channels at " +
                   std::to_string(audio.sample_rate) + " Hz as float WAV");
  SndfileHandle file(sf_open(path.c_str(), SFM_WRITE, &info));
  if (!file) fail(path, std::string("cannot open for writing (") + sf_strerror(nullptr) + ")");
  const sf_count_t put = sf_writef_float(file.get(), audio.data, audio.frames);
  if (put != static_cast<sf_count_t>(audio.frames))
    fail(path, std::string("write failed (") + sf_strerror(file.get()) + ")");
}

}  // namespace saccade::host
