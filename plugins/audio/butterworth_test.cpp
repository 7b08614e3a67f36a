// Tests of saccade.audio.butterworth: the designed sections against scipy.signal.butter, the
// node's output against scipy.signal.sosfilt (both run by /usr/bin/python3), block-wise
// filtering against filtering at once, redesign on a rate change, and the Nyquist error.
#include "butterworth_design.hpp"
#include <saccade/test/harness.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

using namespace saccade::test;
using saccade::audio::Biquad;
using saccade::audio::butterworth_sections;

namespace {
const char* kButterworthId = "saccade.audio.butterworth";

struct Design {
  int order;
  double cutoff, rate;
  bool highpass;
};

// Whole-signal output of a fresh node.
std::vector<float> filter_once(Harness& h, const std::map<std::string, std::string>& params,
                               const std::vector<float>& x, uint32_t rate, uint32_t channels) {
  auto node = h.make(kButterworthId, params);
  auto r = node->process({{h.audio(x, rate, channels)}}, 0);
  REQUIRE(r.status == SACCADE_OK);
  return samples_of(r.outputs[0]);
}
}  // namespace

TEST_CASE("butterworth: sections equal scipy.signal.butter(..., output='sos') to 1e-6") {
  const std::vector<Design> designs = {{6, 4000, 44100, false}, {1, 4000, 44100, false},
                                       {2, 4000, 44100, false}, {5, 4000, 44100, false},
                                       {6, 4000, 44100, true},  {5, 300, 16000, true},
                                       {1, 1000, 8000, true},   {16, 10000, 44100, false},
                                       {3, 7000, 16000, false}};
  std::ostringstream script;
  script << "import numpy as np\nfrom scipy import signal\n";
  for (const auto& d : designs)
    script << "for row in signal.butter(" << d.order << ", " << d.cutoff << ", btype='"
           << (d.highpass ? "highpass" : "lowpass") << "', fs=" << d.rate
           << ", output='sos'):\n    print(' '.join(repr(float(v)) for v in row))\n";
  const std::string printed = run_python(scratch_dir("butter_sos"), script.str());
  std::istringstream numbers(printed);
  double worst = 0, worst_6th = 0;
  for (const auto& d : designs) {
    CAPTURE(d.order);
    CAPTURE(d.cutoff);
    CAPTURE(d.highpass);
    const auto sections = butterworth_sections(d.order, d.cutoff, d.rate, d.highpass);
    REQUIRE(sections.size() == size_t((d.order + 1) / 2));
    for (const Biquad& s : sections) {
      double ref[6];
      for (double& v : ref) REQUIRE_MESSAGE(bool(numbers >> v), "scipy printed: " << printed);
      const double mine[6] = {s.b0, s.b1, s.b2, 1.0, s.a1, s.a2};
      for (int k = 0; k < 6; ++k) {
        const double difference = std::abs(mine[k] - ref[k]);
        CHECK(difference <= 1e-6);
        worst = std::max(worst, std::abs(mine[k] - ref[k]));
        if (d.order == 6 && d.cutoff == 4000 && !d.highpass)
          worst_6th = std::max(worst_6th, std::abs(mine[k] - ref[k]));
      }
    }
  }
  double rest;
  CHECK_FALSE(bool(numbers >> rest));  // as many sections as scipy
  MESSAGE("largest coefficient difference from scipy: " << worst << " (6th order 4 kHz at 44.1 "
          "kHz: " << worst_6th << ")");
}

TEST_CASE("butterworth: a random stereo signal filtered by the node equals scipy's sosfilt") {
  const fs::path dir = scratch_dir("butter_sosfilt");
  const uint32_t rate = 44100, channels = 2;
  const auto x = noise(4096 * channels, 0.3, 7);
  write_binary(dir / "x.f32", x);
  run_python(dir, R"(
import numpy as np
from scipy import signal
x = np.fromfile('x.f32', dtype=np.float32).astype(np.float64).reshape(-1, 2)
for name, btype, order, cutoff in (('low', 'lowpass', 6, 4000), ('high', 'highpass', 5, 300)):
    sos = signal.butter(order, cutoff, btype=btype, fs=44100, output='sos')
    signal.sosfilt(sos, x, axis=0).ravel().tofile(name + '.f64')
)");
  Harness h;
  struct Case {
    std::string file;
    std::map<std::string, std::string> params;
  };
  for (const Case& c : {Case{"low.f64", {}},
                        Case{"high.f64", {{"type", "highpass"}, {"order", "5"},
                                          {"cutoff", "300"}}}}) {
    CAPTURE(c.file);
    const auto ref = read_binary<double>(dir / c.file);
    const auto y = filter_once(h, c.params, x, rate, channels);
    REQUIRE(y.size() == ref.size());
    double worst = 0, peak = 0;
    for (size_t i = 0; i < y.size(); ++i) {
      worst = std::max(worst, std::abs(double(y[i]) - ref[i]));
      peak = std::max(peak, std::abs(ref[i]));
    }
    CHECK(peak > 0.05);  // the comparison is not between two silences
    CHECK(worst <= 1e-5);
    MESSAGE(c.file << ": largest difference from scipy.signal.sosfilt " << worst
                   << " (signal peak " << peak << ")");
  }
}

TEST_CASE("butterworth: filtering in blocks (or several packets per call) equals filtering at "
          "once") {
  Harness h;
  const uint32_t rate = 16000, channels = 2;
  const auto x = noise(3000 * channels, 0.4, 3);
  const auto whole = filter_once(h, {}, x, rate, channels);

  auto node = h.make(kButterworthId);
  std::vector<float> pieces;
  const size_t sizes[] = {1, 7, 100, 1023, 2, 500};
  size_t frame = 0, k = 0;
  while (frame < 3000) {
    const size_t n = std::min(sizes[k++ % 6], 3000 - frame);
    std::vector<float> block(x.begin() + long(frame * channels),
                             x.begin() + long((frame + n) * channels));
    auto out = samples_of(node->process({{h.audio(block, rate, channels)}}, 0).outputs[0]);
    pieces.insert(pieces.end(), out.begin(), out.end());
    frame += n;
  }
  CHECK(pieces == whole);

  // Three packets in one call (the `window` sync policy) are one stream.
  auto windowed = h.make(kButterworthId);
  auto split = [&](size_t a, size_t b) {
    return h.audio(std::vector<float>(x.begin() + long(a * channels),
                                      x.begin() + long(b * channels)),
                   rate, channels, int64_t(a) * 62500);
  };
  auto r = windowed->process({{split(0, 1000), split(1000, 1001), split(1001, 3000)}}, 0);
  CHECK(samples_of(r.outputs[0]) == whole);
  CHECK(r.outputs[0]->timestamp_ns == 0);

  // reset() forgets the state: the same input again gives the same output.
  node->reset();
  CHECK(samples_of(node->process({{h.audio(x, rate, channels)}}, 0).outputs[0]) == whole);
}

TEST_CASE("butterworth: the response is that of a Butterworth: -3 dB at the cutoff, flat "
          "below, steep above") {
  // Steady-state gain of a sine = RMS out / RMS in, after the transient.
  Harness h;
  const uint32_t rate = 44100;
  auto gain_db = [&](double hz) {
    std::vector<float> x(8192);
    for (size_t i = 0; i < x.size(); ++i) x[i] = float(std::sin(2 * M_PI * hz * double(i) / rate));
    const auto y = filter_once(h, {}, x, rate, 1);
    double in = 0, out = 0;
    for (size_t i = 4096; i < x.size(); ++i) {
      in += double(x[i]) * x[i];
      out += double(y[i]) * y[i];
    }
    return 10 * std::log10(out / in);
  };
  CHECK(gain_db(4000) == doctest::Approx(-3.0103).epsilon(0.01));
  CHECK(std::abs(gain_db(500)) < 0.01);
  // |H|^2 = 1 / (1 + (w/wc)^(2N)) with prewarped w: at 8 kHz ≈ -37.7 dB for N = 6.
  const double t8 = std::tan(M_PI * 8000 / rate) / std::tan(M_PI * 4000 / rate);
  CHECK(gain_db(8000) == doctest::Approx(-10 * std::log10(1 + std::pow(t8, 12))).epsilon(0.01));
}

TEST_CASE("butterworth: a rate change redesigns the filter and clears the state") {
  Harness h;
  const auto a = noise(800 * 2, 0.2, 5), b = noise(900 * 2, 0.2, 6);
  auto node = h.make(kButterworthId);
  node->process({{h.audio(a, 16000, 2)}}, 0);
  const auto after_change = samples_of(node->process({{h.audio(b, 44100, 2)}}, 0).outputs[0]);
  CHECK(after_change == filter_once(h, {}, b, 44100, 2));
  // A channel count change also starts from silence.
  const auto mono = noise(500, 0.2, 8);
  CHECK(samples_of(node->process({{h.audio(mono, 44100, 1)}}, 0).outputs[0]) ==
        filter_once(h, {}, mono, 44100, 1));
}

TEST_CASE("butterworth: a cutoff at or above Nyquist is refused, naming the param, value and "
          "rate") {
  Harness h;
  auto node = h.make(kButterworthId, {{"cutoff", "4000"}});
  try {
    node->process({{h.audio(std::vector<float>(64, 0.1f), 8000, 1)}}, 0);
    FAIL("a 4000 Hz cutoff at 8000 Hz was accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_INVALID_ARGUMENT);
    CHECK(contains(e.what(), "param 'cutoff' = 4000 Hz must be below the Nyquist frequency "
                             "4000 Hz of the input (sample rate 8000 Hz)"));
  }
  // The instance stays usable at a rate it can serve.
  CHECK(node->process({{h.audio(std::vector<float>(64, 0.1f), 44100, 1)}}, 0).status ==
        SACCADE_OK);
  // Empty audio: nothing to say.
  CHECK(node->process({{h.audio({}, 44100, 1)}}, 0).status == SACCADE_NO_OUTPUT);
  // The design function refuses it too.
  CHECK_THROWS_AS(butterworth_sections(6, 22050, 44100, false), std::invalid_argument);
}
