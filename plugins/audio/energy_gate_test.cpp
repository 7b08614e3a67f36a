// Tests of saccade.audio.energy_gate: energies and dBFS of hand-computed buffers, the threshold,
// re-chunking of input blocks of any size (with timestamps), several buffers in one call, and
// the calibration report.
#include <saccade/test/harness.hpp>

#include <cmath>
#include <cstdlib>

using namespace saccade::test;

namespace {
const char* kEnergyGateId = "saccade.audio.energy_gate";
// 33 ms at 8 kHz = 264 frames.
constexpr uint32_t kRate = 8000, kBuffer = 264;

// A stereo buffer with constant magnitudes (alternating sign) `left` and `right`:
// energy = (left² + right²) / 2.
std::vector<float> stereo_buffer(float left, float right, uint32_t frames = kBuffer) {
  std::vector<float> v(size_t(frames) * 2);
  for (uint32_t i = 0; i < frames; ++i) {
    const float sign = i % 2 ? -1.0f : 1.0f;
    v[2 * i] = sign * left;
    v[2 * i + 1] = sign * right;
  }
  return v;
}

std::vector<float> concat(const std::vector<std::vector<float>>& parts) {
  std::vector<float> all;
  for (const auto& p : parts) all.insert(all.end(), p.begin(), p.end());
  return all;
}
}  // namespace

TEST_CASE("energy_gate: energy is the mean square over both channels, in dBFS too") {
  Harness h;
  auto node = h.make(kEnergyGateId, {{"threshold", "0.02"}});
  auto r = node->process({{h.audio(stereo_buffer(0.1f, 0.2f), kRate, 2)}}, 0);
  REQUIRE(r.status == SACCADE_OK);
  const auto v = values_of(r.outputs[1]);
  REQUIRE(v.size() == 3);
  CHECK(v[0] == 1.0f);
  CHECK(v[1] == doctest::Approx(0.025).epsilon(1e-6));  // (0.01 + 0.04) / 2
  CHECK(v[2] == doctest::Approx(-16.0206).epsilon(1e-5));  // 10 log10(0.025)
  const saccade_vector_t* named = r.outputs[1].vector();
  REQUIRE(named->names);
  CHECK(std::string(named->names) == "detected");
  CHECK(std::string(named->names + SACCADE_NAME_SIZE) == "energy");
  CHECK(std::string(named->names + 2 * SACCADE_NAME_SIZE) == "dbfs");
  // It passed: the buffer is forwarded unchanged.
  CHECK(samples_of(r.outputs[0]) == stereo_buffer(0.1f, 0.2f));

  // Below the threshold: detected 0, nothing forwarded.
  r = node->process({{h.audio(stereo_buffer(0.1f, 0.1f), kRate, 2)}}, 0);
  REQUIRE(r.status == SACCADE_OK);
  CHECK_FALSE(r.outputs[0]);
  CHECK(values_of(r.outputs[1])[0] == 0.0f);
  CHECK(values_of(r.outputs[1])[1] == doctest::Approx(0.01).epsilon(1e-6));

  // The threshold is inclusive: energy 0.02 exactly (0.2² / 2 with a silent right channel).
  r = node->process({{h.audio(stereo_buffer(0.2f, 0.0f), kRate, 2)}}, 0);
  CHECK(values_of(r.outputs[1])[1] == doctest::Approx(0.02).epsilon(1e-6));

  // Silence: floored dBFS, no -inf.
  r = node->process({{h.audio(stereo_buffer(0, 0), kRate, 2)}}, 0);
  CHECK(values_of(r.outputs[1])[1] == 0.0f);
  CHECK(values_of(r.outputs[1])[2] == -200.0f);
}

TEST_CASE("energy_gate: blocks of any size are re-chunked into 33 ms buffers with their "
          "timestamps") {
  // Ten buffers with magnitudes 0.01 ... 0.10 (energies 1e-4 · k²); threshold 2e-3 passes
  // k >= 5 (2.5e-3) and stops k <= 4 (1.6e-3).
  std::vector<std::vector<float>> buffers;
  for (int k = 1; k <= 10; ++k) buffers.push_back(stereo_buffer(0.01f * k, 0.01f * k));
  const auto signal = concat(buffers);
  std::vector<float> expected_passing;
  for (int k = 5; k <= 10; ++k)
    expected_passing.insert(expected_passing.end(), buffers[k - 1].begin(), buffers[k - 1].end());

  for (uint32_t block : {1u, 37u, 100u, 263u, 264u, 265u, 1000u}) {
    CAPTURE(block);
    Harness h;
    auto node = h.make(kEnergyGateId, {{"threshold", "0.002"}});
    std::vector<float> energies, flags, passing;
    std::vector<int64_t> stamps;
    const size_t frames = signal.size() / 2;
    for (size_t f = 0; f < frames; f += block) {
      const size_t n = std::min<size_t>(block, frames - f);
      // Block timestamps from the sample position: f / 8000 s.
      auto in = h.audio(std::vector<float>(signal.begin() + long(2 * f),
                                           signal.begin() + long(2 * (f + n))),
                        kRate, 2, int64_t(f) * 125000);
      auto r = node->process({{in}}, 0);
      if (r.status == SACCADE_NO_OUTPUT) continue;
      REQUIRE(r.status == SACCADE_OK);
      const auto v = values_of(r.outputs[1]);
      flags.push_back(v[0]);
      energies.push_back(v[1]);
      stamps.push_back(r.outputs[1]->timestamp_ns);
      if (r.outputs[0]) {
        const auto s = samples_of(r.outputs[0]);
        passing.insert(passing.end(), s.begin(), s.end());
      }
    }
    if (block <= kBuffer) {  // at most one buffer per call: every buffer reported
      REQUIRE(energies.size() == 10);
      for (int k = 1; k <= 10; ++k) {
        CHECK(energies[k - 1] == doctest::Approx(1e-4 * k * k).epsilon(1e-5));
        CHECK(flags[k - 1] == (k >= 5 ? 1.0f : 0.0f));
        CHECK(stamps[k - 1] == int64_t(k - 1) * kBuffer * 125000);  // 33 ms · (k - 1)
      }
    }
    CHECK(passing == expected_passing);
  }
}

TEST_CASE("energy_gate: one call completing several buffers reports the loudest and forwards "
          "every passing one") {
  Harness h;
  auto node = h.make(kEnergyGateId, {{"threshold", "0.002"}});
  const auto quiet = stereo_buffer(0.01f, 0.01f), loud = stereo_buffer(0.3f, 0.3f),
             medium = stereo_buffer(0.1f, 0.1f);
  // Three packets in one call (the `window` sync policy), plus 10 frames that stay carried.
  auto r = node->process({{h.audio(concat({quiet, loud}), kRate, 2, 0),
                           h.audio(concat({medium, stereo_buffer(0.5f, 0.5f, 10)}), kRate, 2,
                                   2 * kBuffer * 125000)}},
                         0);
  REQUIRE(r.status == SACCADE_OK);
  const auto v = values_of(r.outputs[1]);
  CHECK(v[0] == 1.0f);
  CHECK(v[1] == doctest::Approx(0.09).epsilon(1e-6));
  CHECK(r.outputs[1]->timestamp_ns == kBuffer * 125000);  // the loud buffer, second
  CHECK(samples_of(r.outputs[0]) == concat({loud, medium}));
  CHECK(r.outputs[0]->timestamp_ns == kBuffer * 125000);
  // The 10 carried frames start the next buffer.
  r = node->process({{h.audio(stereo_buffer(0.5f, 0.5f, kBuffer - 10), kRate, 2,
                              (3 * kBuffer + 10) * 125000)}},
                    0);
  REQUIRE(r.status == SACCADE_OK);
  CHECK(values_of(r.outputs[1])[1] == doctest::Approx(0.25).epsilon(1e-6));
  CHECK(r.outputs[1]->timestamp_ns == 3 * kBuffer * 125000);
  // reset() drops the carry.
  node->process({{h.audio(stereo_buffer(0.5f, 0.5f, 100), kRate, 2)}}, 0);
  node->reset();
  CHECK(node->process({{h.audio(stereo_buffer(0.5f, 0.5f, kBuffer - 100), kRate, 2)}}, 0)
            .status == SACCADE_NO_OUTPUT);
}

TEST_CASE("energy_gate: calibration logs each buffer and suggests the 99th percentile + margin "
          "at stop") {
  Harness h;
  auto node = h.make(kEnergyGateId, {{"calibrate", "true"}, {"margin_db", "3"}, {"buffer_ms", "2"}});
  // 2 ms at 8 kHz = 16 frames; 200 mono buffers of magnitude k / 1000: energy k² · 1e-6.
  std::vector<float> signal;
  for (int k = 1; k <= 200; ++k)
    for (int i = 0; i < 16; ++i) signal.push_back((i % 2 ? -1.0f : 1.0f) * 0.001f * float(k));
  for (size_t f = 0; f < signal.size(); f += 16)
    node->process({{h.audio(std::vector<float>(signal.begin() + long(f),
                                               signal.begin() + long(f + 16)),
                            kRate, 1)}},
                  0);
  size_t per_buffer = 0;
  for (const auto& line : h.logs) per_buffer += contains(line, "energy_gate: buffer at");
  CHECK(per_buffer == 200);
  node->stop();
  std::string report;
  for (const auto& line : h.logs)
    if (contains(line, "calibration over")) report = line;
  REQUIRE_MESSAGE(!report.empty(), "no calibration report at stop");
  CHECK(report.rfind("1:", 0) == 0);  // info level
  CHECK(contains(report, "over 200 buffers"));
  // Nearest rank: ceil(0.99 · 200) = 198th smallest = 198² · 1e-6 = 0.039204.
  CHECK(contains(report, "99th percentile 0.039204"));
  const auto at = report.find("suggested threshold: ");
  REQUIRE(at != std::string::npos);
  const double suggested = std::strtod(report.c_str() + at + 21, nullptr);
  CHECK(suggested == doctest::Approx(0.039204 * std::pow(10.0, 0.3)).epsilon(1e-5));
}

TEST_CASE("energy_gate: non-finite samples and empty audio") {
  Harness h;
  auto node = h.make(kEnergyGateId);
  auto bad = stereo_buffer(0.1f, 0.1f);
  bad[7] = std::nanf("");
  CHECK_THROWS_WITH_AS(node->process({{h.audio(bad, kRate, 2)}}, 0),
                       doctest::Contains("non-finite samples"), saccade::host::NodeError);
  CHECK(node->process({{h.audio({}, kRate, 2)}}, 0).status == SACCADE_NO_OUTPUT);
  // Still usable.
  CHECK(node->process({{h.audio(stereo_buffer(0.1f, 0.1f), kRate, 2)}}, 0).status ==
        SACCADE_OK);

  // A failed call leaves no trace: its good first buffer is not counted by the calibration.
  auto calibrating = h.make(kEnergyGateId, {{"calibrate", "true"}});
  CHECK_THROWS_AS(calibrating->process({{h.audio(concat({stereo_buffer(0.1f, 0.1f), bad}),
                                                 kRate, 2)}},
                                       0),
                  saccade::host::NodeError);
  CHECK(calibrating->process({{h.audio(stereo_buffer(0.2f, 0.2f), kRate, 2)}}, 0).status ==
        SACCADE_OK);
  calibrating->stop();
  CHECK(contains(h.logs.back(), "calibration over 1 buffers"));
}
