// Tests of saccade.io.wav_writer through the plugin ABI: what it writes is read back with
// libsndfile (float exactly, 16-bit PCM within 1/32768), the file is complete after every block
// even before the writer closes it, and a block of another rate or channel count is refused.
#include <saccade/test/harness.hpp>

#include <sndfile.h>

#include <cmath>

using namespace saccade::test;

namespace {
const char* kWavWriterId = "saccade.io.wav_writer";

// A block of `frames` frames whose sample (i, c) of the whole stream (from `first`) is a
// deterministic value in about [-1.2, 1.2] (so that PCM clipping is exercised).
saccade::host::PacketRef block(Harness& h, uint32_t rate, uint32_t channels, uint32_t frames,
                               uint32_t first, std::vector<float>& all) {
  auto p = h.packets->audio(h.next_pool++, rate, channels, frames);
  saccade_audio_t* a = p.audio();
  REQUIRE(a);
  for (uint32_t i = 0; i < frames; ++i)
    for (uint32_t c = 0; c < channels; ++c) {
      const float v = float(1.2 * std::sin(0.37 * (first + i) + 1.1 * c) * std::cos(0.0013 * (first + i)));
      a->data[size_t(i) * channels + c] = v;
      all.push_back(v);
    }
  return p;
}

struct ReadBack {
  SF_INFO info{};
  std::vector<float> samples;
};

ReadBack read_back(const std::string& file) {
  ReadBack r;
  SNDFILE* f = sf_open(file.c_str(), SFM_READ, &r.info);
  REQUIRE_MESSAGE(f, "libsndfile cannot open " << file << ": " << sf_strerror(nullptr));
  r.samples.resize(size_t(r.info.frames) * size_t(r.info.channels));
  CHECK(sf_readf_float(f, r.samples.data(), r.info.frames) == r.info.frames);
  sf_close(f);
  return r;
}
}  // namespace

TEST_CASE("wav_writer: float samples read back exactly, and the file is valid after each block") {
  const fs::path dir = scratch_dir("wav_writer_float");
  const std::string file = (dir / "out/rec.wav").string();
  Harness h;
  auto node = h.make(kWavWriterId, {{"path", file}});
  std::vector<float> sent;
  uint32_t first = 0;
  for (uint32_t frames : {100u, 1u, 257u, 0u, 64u}) {
    node->process({{block(h, 16000, 2, frames, first, sent)}}, 0);
    first += frames;
    // Still open in the writer: another reader already sees every frame written so far.
    const ReadBack now = read_back(file);
    CHECK(now.info.frames == first);
  }
  node->stop();
  const ReadBack r = read_back(file);
  CHECK(r.info.samplerate == 16000);
  CHECK(r.info.channels == 2);
  CHECK((r.info.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_WAV);
  CHECK((r.info.format & SF_FORMAT_SUBMASK) == SF_FORMAT_FLOAT);
  REQUIRE(r.samples.size() == sent.size());
  for (size_t i = 0; i < sent.size(); ++i) REQUIRE(r.samples[i] == sent[i]);
}

TEST_CASE("wav_writer: pcm16 is within 1/32768 of the input, clipped at full scale") {
  const fs::path dir = scratch_dir("wav_writer_pcm16");
  const std::string file = (dir / "rec.wav").string();
  Harness h;
  auto node = h.make(kWavWriterId, {{"path", file}, {"format", "pcm16"}});
  std::vector<float> sent;
  node->process({{block(h, 44100, 1, 500, 0, sent)}}, 0);
  node->process({{block(h, 44100, 1, 300, 500, sent)}}, 0);
  node->stop();
  const ReadBack r = read_back(file);
  CHECK(r.info.samplerate == 44100);
  CHECK(r.info.channels == 1);
  CHECK((r.info.format & SF_FORMAT_SUBMASK) == SF_FORMAT_PCM_16);
  REQUIRE(r.samples.size() == sent.size());
  size_t clipped = 0;
  for (size_t i = 0; i < sent.size(); ++i) {
    const float expected = std::fmin(32767.0f / 32768.0f, std::fmax(-1.0f, sent[i]));
    clipped += expected != sent[i];
    REQUIRE(std::abs(r.samples[i] - expected) <= 1.0f / 32768.0f);
  }
  CHECK(clipped > 0);  // the input went beyond full scale and came back clipped, not wrapped
}

TEST_CASE("wav_writer: a block of another rate or channel count, a bad path") {
  const fs::path dir = scratch_dir("wav_writer_bad");
  const std::string file = (dir / "rec.wav").string();
  Harness h;
  auto node = h.make(kWavWriterId, {{"path", file}});
  std::vector<float> sent;
  node->process({{block(h, 16000, 2, 10, 0, sent)}}, 0);
  try {
    node->process({{block(h, 48000, 2, 10, 10, sent)}}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(contains(e.what(), "input 'audio': a block of 48000 Hz, 2 channels differs from the "
                             "file's 16000 Hz, 2 channels ('" + file + "'"));
  }
  try {
    node->process({{block(h, 16000, 1, 10, 10, sent)}}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "a block of 16000 Hz, 1 channel differs from the file's 16000 Hz, "
                             "2 channels"));
  }
  node->stop();
  CHECK(read_back(file).info.frames == 10);  // the refused blocks were not written

  CHECK(contains(h.create_error(kWavWriterId, {{"path", (dir / "rec.flac").string()}}),
                 "rec.flac' must end in .wav"));
  saccade::host::ParamValues values(*h.registry.find(kWavWriterId)->descriptor);
  const std::string problem = values.set("format", "pcm24");
  CHECK(contains(problem, "pcm24"));
  CHECK(contains(problem, "pcm16"));
  write_text(dir / "plain", "a file");
  auto blocked = h.make(kWavWriterId, {{"path", (dir / "plain/rec.wav").string()}});
  try {
    blocked->process({{block(h, 16000, 2, 10, 0, sent)}}, 0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_IO);
    CHECK(contains(e.what(), "cannot create directory '" + (dir / "plain").string() + "'"));
  }
}
