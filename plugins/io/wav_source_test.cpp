// Tests of saccade.io.wav_source through the plugin ABI: a file written with libsndfile must
// come back sample for sample, in blocks, with timestamps from the sample position.
#include <saccade/test/harness.hpp>

#include <sndfile.h>

#include <cmath>

using namespace saccade::test;

namespace {
const char* kWavSourceId = "saccade.io.wav_source";

// Writes `frames` frames of a float WAV with `channels` channels; sample (i, c) =
// sin(0.01 i + c) / 2, which float WAV keeps exactly.
std::vector<float> write_wav(const fs::path& file, int rate, int channels, int frames) {
  std::vector<float> samples(size_t(frames) * channels);
  for (int i = 0; i < frames; ++i)
    for (int c = 0; c < channels; ++c)
      samples[size_t(i) * channels + c] = float(std::sin(0.01 * i + c) / 2);
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(file.c_str(), SFM_WRITE, &info);
  REQUIRE(f);
  REQUIRE(sf_writef_float(f, samples.data(), frames) == frames);
  sf_close(f);
  return samples;
}
}  // namespace

TEST_CASE("wav_source: blocks of N samples, a short last block, timestamps from positions") {
  const fs::path dir = scratch_dir("wav_blocks");
  const auto samples = write_wav(dir / "three.wav", 8000, 3, 1000);
  Harness h;
  auto node = h.make(kWavSourceId, {{"path", (dir / "three.wav").string()}, {"block", "300"},
                           {"frame_id", "mic"}});
  auto blocks = h.drain(*node);
  REQUIRE(blocks.size() == 4);  // 300 + 300 + 300 + 100
  size_t offset = 0;
  for (size_t k = 0; k < blocks.size(); ++k) {
    const saccade_audio_t* a = blocks[k].audio();
    REQUIRE(a);
    CHECK(a->sample_rate == 8000);
    CHECK(a->channels == 3);
    CHECK(a->frames == (k < 3 ? 300u : 100u));
    // Block k starts at sample 300 k: 300 k / 8000 s = 37.5 ms k.
    CHECK(blocks[k]->timestamp_ns == int64_t(k) * 37500000);
    CHECK(std::string(blocks[k]->frame_id) == "mic");
    for (uint32_t s = 0; s < a->frames * a->channels; ++s)
      REQUIRE(a->data[s] == samples[offset + s]);
    offset += size_t(a->frames) * a->channels;
  }
  CHECK(offset == samples.size());
}

TEST_CASE("wav_source: 16-bit PCM is scaled to [-1, 1]; loop continues the timestamps") {
  const fs::path dir = scratch_dir("wav_loop");
  const short pcm[4] = {16384, -32768, 0, 8192};
  SF_INFO info{};
  info.samplerate = 4;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open((dir / "pcm.wav").c_str(), SFM_WRITE, &info);
  REQUIRE(f);
  REQUIRE(sf_writef_short(f, pcm, 4) == 4);
  sf_close(f);
  Harness h;
  auto node = h.make(kWavSourceId, {{"path", (dir / "pcm.wav").string()}, {"block", "3"},
                           {"loop", "true"}});
  std::vector<int64_t> stamps;
  std::vector<float> values;
  for (int k = 0; k < 4; ++k) {
    auto r = node->process({}, 0);
    REQUIRE(r.status == SACCADE_OK);
    stamps.push_back(r.outputs[0]->timestamp_ns);
    const saccade_audio_t* a = r.outputs[0].audio();
    for (uint32_t s = 0; s < a->frames; ++s) values.push_back(a->data[s]);
  }
  // Blocks of 3, 1, 3, 1 samples at 4 Hz: starting at samples 0, 3, 4, 7.
  CHECK(stamps == std::vector<int64_t>{0, 750000000, 1000000000, 1750000000});
  CHECK(values == std::vector<float>{0.5f, -1.0f, 0.0f, 0.25f, 0.5f, -1.0f, 0.0f, 0.25f});
}

TEST_CASE("wav_source: a missing or non-audio file is refused at create, naming it") {
  const fs::path dir = scratch_dir("wav_bad");
  Harness h;
  const std::string missing = (dir / "none.wav").string();
  CHECK(contains(h.create_error(kWavSourceId, {{"path", missing}}), "'" + missing + "': no such file"));
  write_text(dir / "text.wav", "this is not a RIFF file");
  CHECK(contains(h.create_error(kWavSourceId, {{"path", (dir / "text.wav").string()}}),
                 (dir / "text.wav").string() + "': cannot read it as a sound file"));
}
