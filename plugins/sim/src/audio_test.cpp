// Tests of the simulated microphones against geometry computed here by hand: the lag of the
// left/right cross-correlation peak equals the interaural time difference of the mouth's
// position (with and without noise), 1/r attenuation, block-order independence, seeds, the voice
// being broadband speech that stops outside its interval, arrival azimuths, and the errors for a
// missing espeak-ng and unreadable sound files.
#include "saccade/sim/audio.hpp"

#include <doctest/doctest.h>
#include <opencv2/core.hpp>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

using namespace saccade::sim;

namespace {

constexpr uint32_t kRate = 44100;
constexpr double kMicHeight = 1.2;
constexpr double kSpacing = 0.1475;
constexpr double kSound = 343.0;

// A robot at the origin facing +x with its microphones at 1.2 m, no other content.
Scene microphones_scene(uint64_t seed = 7) {
  Scene s;
  s.name = "audio test";
  s.seed = seed;
  s.duration = 3.0;
  s.robot.path = {RobotKey{0.0, Vec2(0, 0), 0.0}};
  Mount mics;
  mics.position = Vec3(0, 0, kMicHeight);
  s.robot.mounts["microphones"] = mics;
  return s;
}

// A person standing at `distance` and `azimuth` (seen from the robot), facing it, saying a
// sentence over [start, end).
Person speaker(double distance, double azimuth, double start = 0.1, double end = 2.5) {
  Person p;
  p.id = "alice";
  Waypoint w;
  w.position = Vec2(distance * std::cos(azimuth), distance * std::sin(azimuth));
  w.yaw = azimuth + std::numbers::pi;
  p.path = {w};
  Utterance u;
  u.start = start;
  u.end = end;
  u.text = "Hello robot, how are you today? Shall we look at the kitchen?";
  p.speech = {u};
  return p;
}

MicrophoneModel model(bool noise) {
  MicrophoneModel m;
  m.sample_rate = kRate;
  m.spacing = kSpacing;
  m.speed_of_sound = kSound;
  m.noise = noise;
  return m;
}

struct Stereo {
  std::vector<float> left, right, interleaved;
};

Stereo render(MicrophoneRenderer& r, uint64_t first, uint32_t frames) {
  Stereo s;
  s.interleaved.resize(2 * size_t(frames));
  r.render(first, frames, s.interleaved.data());
  for (uint32_t i = 0; i < frames; ++i) {
    s.left.push_back(s.interleaved[2 * i]);
    s.right.push_back(s.interleaved[2 * i + 1]);
  }
  return s;
}

// The lag k (samples) maximizing sum_n left[n + k] right[n]: left arriving k samples after
// right. Refined to a fraction of a sample by a parabola through the peak and its neighbours.
double correlation_peak_lag(const std::vector<float>& left, const std::vector<float>& right,
                            int max_lag) {
  std::vector<double> r;
  const int n = int(left.size());
  for (int k = -max_lag; k <= max_lag; ++k) {
    double sum = 0.0;
    for (int i = max_lag; i < n - max_lag; ++i) sum += double(left[size_t(i + k)]) * right[size_t(i)];
    r.push_back(sum);
  }
  size_t best = 0;
  for (size_t k = 1; k < r.size(); ++k)
    if (r[k] > r[best]) best = k;
  double offset = 0.0;
  if (best > 0 && best + 1 < r.size()) {
    const double a = r[best - 1], b = r[best], c = r[best + 1];
    offset = 0.5 * (a - c) / (a - 2 * b + c);
  }
  return double(int(best) - max_lag) + offset;
}

double rms(const std::vector<float>& v, size_t begin = 0, size_t end = SIZE_MAX) {
  end = std::min(end, v.size());
  double e = 0.0;
  for (size_t i = begin; i < end; ++i) e += double(v[i]) * v[i];
  return std::sqrt(e / double(end - begin));
}

// The mouth as the renderer defines it: 8 cm forward and 5 cm down from the head centre.
Vec3 mouth(const Scene& scene, const Person& p, double t) {
  const PersonState s = person_at(scene, p, t);
  return s.head_center + s.head_rotation * Vec3(0.08, 0, -0.05);
}

// Left minus right arrival time for the robot at the origin facing +x (left mic at +y).
double hand_itd(const Vec3& source) {
  const Vec3 left(0, kSpacing / 2, kMicHeight), right(0, -kSpacing / 2, kMicHeight);
  return ((source - left).norm() - (source - right).norm()) / kSound;
}

// Share of the energy of `x` between lo and hi Hz, and how many 50 Hz bands hold 90 % of that.
struct Spectrum {
  double band_share = 0.0;
  int bands_for_90 = 0;
};
Spectrum spectrum_of(const std::vector<float>& x, double lo, double hi) {
  cv::Mat in(1, int(x.size()), CV_32F, const_cast<float*>(x.data()));
  cv::Mat spec;
  cv::dft(in, spec, cv::DFT_COMPLEX_OUTPUT);
  const double hz_per_bin = double(kRate) / double(x.size());
  double total = 0.0, band = 0.0;
  std::vector<double> bands(size_t((hi - lo) / 50.0) + 1, 0.0);
  for (int k = 1; k < int(x.size()) / 2; ++k) {
    const cv::Vec2f c = spec.at<cv::Vec2f>(0, k);
    const double p = double(c[0]) * c[0] + double(c[1]) * c[1];
    total += p;
    const double f = k * hz_per_bin;
    if (f >= lo && f < hi) {
      band += p;
      bands[size_t((f - lo) / 50.0)] += p;
    }
  }
  Spectrum s;
  s.band_share = band / total;
  std::sort(bands.begin(), bands.end(), std::greater<>());
  double acc = 0.0;
  while (acc < 0.9 * band && s.bands_for_90 < int(bands.size())) acc += bands[size_t(s.bands_for_90++)];
  return s;
}

// One second at 16 kHz in a stereo float WAV: 0.5 sin(300 Hz) on the left, 0.1 sin(700 Hz) on
// the right; returns its path.
std::string tone_file(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(SACCADE_SIM_TEST_DIR) / "audio";
  fs::create_directories(dir);
  const fs::path file = dir / name;
  const int frames = 16000;
  std::vector<float> samples(2 * size_t(frames));
  for (int i = 0; i < frames; ++i) {
    samples[2 * size_t(i)] = float(0.5 * std::sin(2 * std::numbers::pi * 300 * i / 16000.0));
    samples[2 * size_t(i) + 1] = float(0.1 * std::sin(2 * std::numbers::pi * 700 * i / 16000.0));
  }
  SF_INFO info{};
  info.samplerate = 16000;
  info.channels = 2;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SNDFILE* f = sf_open(file.c_str(), SFM_WRITE, &info);
  REQUIRE(f);
  REQUIRE(sf_writef_float(f, samples.data(), frames) == frames);
  sf_close(f);
  return file.string();
}

}  // namespace

TEST_CASE("audio: the cross-correlation lag of a speaking person equals the geometric ITD") {
  for (bool noise : {false, true}) {
    for (double degrees : {-60.0, -20.0, 0.0, 30.0, 70.0}) {
      Scene scene = microphones_scene();
      scene.people.push_back(speaker(1.5, degrees * std::numbers::pi / 180));
      MicrophoneRenderer r(scene, "microphones", model(noise), scene.seed);
      const Stereo s = render(r, uint64_t(0.3 * kRate), kRate);  // 0.3 .. 1.3 s
      const double itd_samples = hand_itd(mouth(scene, scene.people[0], 0.8)) * kRate;
      const double lag = correlation_peak_lag(s.left, s.right, 40);
      MESSAGE("noise " << noise << ", azimuth " << degrees << " deg: geometric ITD "
                       << itd_samples << " samples, correlation peak at " << lag);
      CHECK(std::abs(std::round(lag) - itd_samples) <= 1.0);  // the integer peak
      CHECK(std::abs(lag - itd_samples) <= 0.2);              // refined: far below a sample
      // Left of the robot: the left microphone hears it first.
      if (degrees > 0) CHECK(itd_samples < -5);
      if (degrees < 0) CHECK(itd_samples > 5);
    }
  }
}

TEST_CASE("audio: the ITD follows a speaker walking across in front of the robot") {
  Scene scene = microphones_scene();
  Person p = speaker(1.5, 0.0, 0.0, 3.0);
  p.path[0].position = Vec2(1.5, -1.5);
  p.path[0].yaw = std::numbers::pi / 2;
  Waypoint end = p.path[0];
  end.t = 3.0;
  end.position = Vec2(1.5, 1.5);
  p.path.push_back(end);
  scene.people.push_back(p);
  MicrophoneRenderer r(scene, "microphones", model(false), 1);
  for (double t : {0.6, 1.5, 2.4}) {
    const Stereo s = render(r, uint64_t((t - 0.15) * kRate), uint32_t(0.3 * kRate));
    REQUIRE(rms(s.left) > 0.002);  // the window holds speech, not a pause
    const double itd_samples = hand_itd(mouth(scene, scene.people[0], t)) * kRate;
    const double lag = correlation_peak_lag(s.left, s.right, 40);
    MESSAGE("walking, t = " << t << " s: geometric ITD " << itd_samples << " samples, peak at "
                            << lag);
    CHECK(std::abs(lag - itd_samples) <= 1.0);
    const auto a = r.arrivals(t);
    REQUIRE(a.size() == 1);
    CHECK(a[0].itd * kRate == doctest::Approx(itd_samples).epsilon(1e-9));
  }
}

TEST_CASE("audio: amplitude falls as 1/r and matches the source level") {
  std::vector<double> levels;
  for (double distance : {1.0, 2.0}) {
    Scene scene = microphones_scene();
    SoundSource tone;
    tone.id = "beep";
    tone.kind = SoundSource::Kind::tone;
    tone.frequency = 500.0;
    tone.level_db = 60.0;
    tone.position = Vec3(distance, 0, kMicHeight);
    scene.sounds.push_back(tone);
    MicrophoneRenderer r(scene, "microphones", model(false), 1);
    const Stereo s = render(r, kRate / 10, kRate / 5);  // 20 ms-periodic: 100 whole periods
    const double to_mic = std::hypot(distance, kSpacing / 2);
    // 60 dB SPL with 100 dB full scale: RMS 0.01 at 1 m.
    CHECK(rms(s.left) == doctest::Approx(0.01 / to_mic).epsilon(0.002));
    CHECK(rms(s.right) == doctest::Approx(0.01 / to_mic).epsilon(0.002));
    levels.push_back(rms(s.left));
  }
  CHECK(levels[1] / levels[0] == doctest::Approx(std::hypot(1.0, kSpacing / 2) /
                                                 std::hypot(2.0, kSpacing / 2))
                                     .epsilon(0.002));
  CHECK(levels[1] / levels[0] == doctest::Approx(0.5).epsilon(0.01));
}

TEST_CASE("audio: blocks in any order and size give identical samples") {
  Scene scene = microphones_scene();
  Person p = speaker(2.0, 0.4);
  Waypoint far = p.path[0];
  far.t = 3.0;
  far.position = Vec2(1.0, -1.5);  // walking while speaking
  p.path.push_back(far);
  scene.people.push_back(p);
  SoundSource hiss;
  hiss.id = "radio";
  hiss.position = Vec3(-1, 2, 1);
  scene.sounds.push_back(hiss);
  const uint64_t first = 22050;  // straddles a noise chunk boundary (24576)
  MicrophoneRenderer one(scene, "microphones", model(true), 3);
  const Stereo whole = render(one, first, 4410);

  MicrophoneRenderer forward(scene, "microphones", model(true), 3);
  std::vector<float> pieces(2 * 4410);
  for (uint32_t k = 0; k < 3; ++k) forward.render(first + 1470 * k, 1470, pieces.data() + 2 * 1470 * k);
  CHECK(std::memcmp(pieces.data(), whole.interleaved.data(), pieces.size() * sizeof(float)) == 0);

  MicrophoneRenderer backward(scene, "microphones", model(true), 3);
  std::vector<float> reversed(2 * 4410);
  for (int k = 2; k >= 0; --k)
    backward.render(first + 1470 * uint64_t(k), 1470, reversed.data() + 2 * 1470 * size_t(k));
  CHECK(std::memcmp(reversed.data(), whole.interleaved.data(), reversed.size() * sizeof(float)) == 0);

  // Odd sizes after a jump elsewhere in time.
  (void)render(backward, 5 * kRate, 333);
  std::vector<float> odd(2 * 4410);
  uint32_t done = 0;
  for (uint32_t size : {1u, 31u, 997u, 4096u}) {
    const uint32_t n = std::min(size, 4410 - done);
    backward.render(first + done, n, odd.data() + 2 * done);
    done += n;
  }
  REQUIRE(done == 4410);
  CHECK(std::memcmp(odd.data(), whole.interleaved.data(), odd.size() * sizeof(float)) == 0);
  CHECK(rms(whole.left) > 0.0);
}

TEST_CASE("audio: the same seed gives identical noise, different seeds differ") {
  Scene scene = microphones_scene();
  scene.people.push_back(speaker(1.0, 0.2));
  auto take = [&](uint64_t seed, bool noise) {
    MicrophoneRenderer r(scene, "microphones", model(noise), seed);
    return render(r, 1000, 4000).interleaved;
  };
  const auto a = take(11, true), b = take(11, true), c = take(12, true);
  CHECK(std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0);
  size_t differing = 0;
  for (size_t i = 0; i < a.size(); ++i) differing += a[i] != c[i];
  CHECK(differing > a.size() * 9 / 10);
  // Without noise the seed has nothing to change.
  const auto d = take(11, false), e = take(12, false);
  CHECK(std::memcmp(d.data(), e.data(), d.size() * sizeof(float)) == 0);
}

TEST_CASE("audio: the voice is broadband speech and silent outside its interval") {
  Scene scene = microphones_scene();
  scene.people.push_back(speaker(1.0, 0.0, 0.5, 1.5));
  MicrophoneRenderer quiet(scene, "microphones", model(false), 1);
  const Stereo s = render(quiet, 0, 2 * kRate);  // 0 .. 2 s
  const std::vector<float> voiced(s.left.begin() + kRate * 6 / 10, s.left.begin() + kRate * 14 / 10);
  const Spectrum speech = spectrum_of(voiced, 100, 4000);
  MESSAGE("speech: " << speech.band_share << " of the energy in 100-4000 Hz, 90 % of it in "
                     << speech.bands_for_90 << " bands of 50 Hz");
  CHECK(speech.band_share > 0.8);
  CHECK(speech.bands_for_90 >= 15);

  // The same measure rejects a tone.
  Scene beep = microphones_scene();
  SoundSource tone;
  tone.id = "tone";
  tone.kind = SoundSource::Kind::tone;
  tone.frequency = 800;
  tone.position = Vec3(1, 0, kMicHeight);
  beep.sounds.push_back(tone);
  MicrophoneRenderer tone_renderer(beep, "microphones", model(false), 1);
  const Spectrum pure = spectrum_of(render(tone_renderer, 0, 35280).left, 100, 4000);
  CHECK(pure.bands_for_90 <= 2);

  // Silent before 0.5 s plus the travel time and after 1.5 s plus it (a few samples' margin).
  const size_t travel = size_t(std::ceil(1.01 / kSound * kRate)) + 3;
  CHECK(rms(s.left, 0, kRate / 2) == 0.0);
  CHECK(rms(s.right, 0, kRate / 2) == 0.0);
  CHECK(rms(s.left, kRate * 3 / 2 + travel) == 0.0);
  CHECK(rms(s.right, kRate * 3 / 2 + travel) == 0.0);
  CHECK(rms(s.left, kRate / 2, kRate * 3 / 2) > 0.005);

  // With noise, outside the interval only the noise remains: ego (40 dB) and room (30 dB).
  MicrophoneRenderer noisy(scene, "microphones", model(true), 1);
  const Stereo n = render(noisy, 0, 2 * kRate);
  const double noise_rms = std::hypot(std::pow(10.0, -60.0 / 20), std::pow(10.0, -70.0 / 20));
  CHECK(rms(n.left, 0, kRate * 4 / 10) == doctest::Approx(noise_rms).epsilon(0.15));
  CHECK(rms(n.left, kRate * 16 / 10) == doctest::Approx(noise_rms).epsilon(0.15));
  CHECK(rms(n.left, kRate * 6 / 10, kRate * 14 / 10) > 4 * noise_rms);
  // Ego-noise is (nearly) common to both microphones, room noise is not: the noise-only left and
  // right signals are strongly but not perfectly correlated, with their peak at lag 0.
  const std::vector<float> nl(n.left.begin(), n.left.begin() + kRate * 4 / 10);
  const std::vector<float> nr(n.right.begin(), n.right.begin() + kRate * 4 / 10);
  CHECK(std::abs(correlation_peak_lag(nl, nr, 20)) < 0.5);
  const double corr = cv::Mat(nl).dot(cv::Mat(nr)) / std::sqrt(cv::Mat(nl).dot(cv::Mat(nl)) *
                                                                cv::Mat(nr).dot(cv::Mat(nr)));
  CHECK(corr > 0.8);
  CHECK(corr < 0.99);
}

TEST_CASE("audio: arrivals give the azimuth, distance and ITD of active sources") {
  Scene scene = microphones_scene();
  scene.robot.path = {RobotKey{0.0, Vec2(1.0, 2.0), 0.5}};
  scene.robot.mounts["microphones"].yaw = 0.3;
  scene.robot.mounts["microphones"].position = Vec3(0.1, 0, kMicHeight);
  SoundSource radio;
  radio.id = "radio";
  radio.position = Vec3(-1.0, 4.0, 1.0);
  radio.active = {{1.0, 2.0}};
  scene.sounds.push_back(radio);
  Person p = speaker(1.0, 0.0, 0.0, 5.0);
  p.path[0].position = Vec2(3.0, 1.0);
  scene.people.push_back(p);
  MicrophoneRenderer r(scene, "microphones", model(false), 1);

  // The microphone centre in the world: robot at (1, 2) turned 0.5, mount 0.1 m forward, turned
  // a further 0.3.
  const Vec3 centre(1.0 + 0.1 * std::cos(0.5), 2.0 + 0.1 * std::sin(0.5), kMicHeight);
  const double heading = 0.8;
  auto expected_azimuth = [&](const Vec3& p) {
    double a = std::atan2(p.y() - centre.y(), p.x() - centre.x()) - heading;
    return std::atan2(std::sin(a), std::cos(a));
  };
  auto at_half = r.arrivals(0.5);
  REQUIRE(at_half.size() == 1);  // the radio is off
  CHECK(at_half[0].id == "alice");
  const Vec3 m = mouth(scene, scene.people[0], 0.5);
  CHECK(at_half[0].azimuth == doctest::Approx(expected_azimuth(m)).epsilon(1e-9));
  CHECK(at_half[0].distance == doctest::Approx((m - centre).norm()).epsilon(1e-9));

  auto at_one = r.arrivals(1.5);
  REQUIRE(at_one.size() == 2);
  const auto& radio_arrival = at_one[0].id == "radio" ? at_one[0] : at_one[1];
  CHECK(radio_arrival.id == "radio");
  CHECK(radio_arrival.azimuth == doctest::Approx(expected_azimuth(radio.position)).epsilon(1e-9));
  // The radio is to the left (azimuth > 0): it reaches the left microphone first.
  CHECK(radio_arrival.azimuth > 0.5);
  const Vec3 left_axis(-std::sin(heading), std::cos(heading), 0.0);
  const Vec3 left_mic = centre + left_axis * (kSpacing / 2), right_mic = centre - left_axis * (kSpacing / 2);
  CHECK(radio_arrival.itd == doctest::Approx(((radio.position - left_mic).norm() -
                                              (radio.position - right_mic).norm()) / kSound)
                                 .epsilon(1e-9));
  CHECK(radio_arrival.itd < 0);
  CHECK(r.arrivals(2.5).size() == 1);
  CHECK(r.arrivals(5.5).empty());
}

TEST_CASE("audio: a missing espeak-ng is a clear error; quotes in the text are safe") {
  const std::string expected =
      "espeak-ng not found: install it (scripts/install-deps.sh) or give the utterance a "
      "`wav:` file";
  Voice voice;
  SoundBank bank(kRate);
  bank.set_espeak_program("/nonexistent/espeak-ng");
  try {
    bank.speech("hello", voice);
    FAIL("expected an error");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(expected) != std::string::npos);
  }

  // A PATH without it: the default program name is looked up there.
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", "/nonexistent-bin", 1);
  std::string message;
  try {
    Scene scene = microphones_scene();
    scene.people.push_back(speaker(1.0, 0.0));
    MicrophoneRenderer r(scene, "microphones", model(false), 1);
  } catch (const std::runtime_error& e) {
    message = e.what();
  }
  // An utterance given as a sound file needs no espeak-ng.
  std::string wav_message;
  try {
    Scene scene = microphones_scene();
    scene.people.push_back(speaker(1.0, 0.0));
    scene.people[0].speech[0].wav = tone_file("utterance.wav");
    MicrophoneRenderer r(scene, "microphones", model(false), 1);
  } catch (const std::runtime_error& e) {
    wav_message = e.what();
  }
  setenv("PATH", old_path.c_str(), 1);
  CHECK(message.find(expected) != std::string::npos);
  CHECK(message.find("person 'alice', utterance at 0.1 s") != std::string::npos);
  CHECK(wav_message.empty());

  // Quotes and shell characters reach espeak-ng as one argument, not through a shell.
  SoundBank ok(kRate);
  const auto& clip = ok.speech("It's \"quoted\"; $(rm -rf x) `ls` & -v", voice);
  CHECK(clip.size() > kRate / 2);
  CHECK(rms(clip) == doctest::Approx(1.0).epsilon(1e-3));
  CHECK(&ok.speech("It's \"quoted\"; $(rm -rf x) `ls` & -v", voice) == &clip);  // cached

  Voice missing;
  missing.espeak_voice = "qqqq";
  try {
    ok.speech("hello", missing);
    FAIL("expected an error");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find("voice 'qqqq'") != std::string::npos);
  }
}

TEST_CASE("audio: sound files are mixed to mono, resampled and normalized") {
  const std::string file = tone_file("stereo16k.wav");
  SoundBank bank(kRate);
  const auto& clip = bank.wav(file);
  CHECK(std::abs(double(clip.size()) - kRate) <= 2);
  CHECK(rms(clip, 1000, kRate - 1000) == doctest::Approx(1.0).epsilon(0.01));
  // The mean of the channels, 0.25 sin(300 Hz) + 0.05 sin(700 Hz), scaled to RMS 1, at 44.1 kHz.
  const double scale = 1.0 / std::sqrt((0.25 * 0.25 + 0.05 * 0.05) / 2);
  double worst = 0.0;
  for (size_t i = 1000; i < kRate - 1000; i += 7) {
    const double t = double(i) / kRate;
    const double expected = scale * (0.25 * std::sin(2 * std::numbers::pi * 300 * t) + 0.05 * std::sin(2 * std::numbers::pi * 700 * t));
    worst = std::max(worst, std::abs(clip[i] - expected));
  }
  CHECK(worst < 0.01);

  try {
    bank.wav(file + ".none.wav");
    FAIL("expected an error");
  } catch (const std::runtime_error& e) {
    CHECK(std::string(e.what()).find(".none.wav': cannot read it as a sound file") !=
          std::string::npos);
  }
}
