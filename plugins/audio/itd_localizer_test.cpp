// Tests of saccade.audio.itd_localizer: the lag of band-limited noise delayed by a known
// fractional number of samples (built in the frequency domain with cv::dft), the azimuth by the
// far-field formula, the left/right sign, the bias column for hand-computed geometry, the gate,
// silence, and bad inputs.
#include <saccade/test/harness.hpp>

#include <opencv2/core.hpp>

#include <cmath>

using namespace saccade::test;

namespace {
const char* kItdLocalizerId = "saccade.audio.itd_localizer";
constexpr uint32_t kItdRate = 44100;
constexpr size_t kFrames = 1455;  // 33 ms at 44.1 kHz

// Stereo frames: left = noise band-limited to `band_hz`, right = left delayed by `delay`
// samples (a fractional delay is a linear phase exp(-j 2 pi f delay / rate) on the spectrum of
// a periodic signal, so it is exact). Delay > 0: the right channel lags, the sound is left.
std::vector<float> delayed_noise(double delay, double band_hz = 8000, unsigned seed = 1) {
  const int n = 4096;
  cv::Mat x(1, n, CV_64F);
  cv::RNG rng(seed);
  rng.fill(x, cv::RNG::NORMAL, 0.0, 1.0);
  cv::Mat spectrum;
  cv::dft(x, spectrum, cv::DFT_COMPLEX_OUTPUT);
  cv::Mat delayed = spectrum.clone();
  for (int m = 0; m < n; ++m) {
    const double f = (m <= n / 2 ? m : m - n) * double(kItdRate) / n;
    auto& s = spectrum.at<cv::Vec2d>(0, m);
    auto& d = delayed.at<cv::Vec2d>(0, m);
    if (std::abs(f) > band_hz || m == n / 2) {
      s = d = cv::Vec2d(0, 0);
      continue;
    }
    const double phase = -2 * M_PI * f * delay / kItdRate;
    const double c = std::cos(phase), sn = std::sin(phase);
    d = cv::Vec2d(s[0] * c - s[1] * sn, s[0] * sn + s[1] * c);
  }
  cv::Mat left, right;
  cv::idft(spectrum, left, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  cv::idft(delayed, right, cv::DFT_REAL_OUTPUT | cv::DFT_SCALE);
  const double scale = 0.3 / std::sqrt(cv::mean(left.mul(left))[0]);
  std::vector<float> v(2 * kFrames);
  for (size_t i = 0; i < kFrames; ++i) {
    v[2 * i] = float(scale * left.at<double>(0, int(1000 + i)));
    v[2 * i + 1] = float(scale * right.at<double>(0, int(1000 + i)));
  }
  return v;
}

struct Result {
  float azimuth_deg, confidence, itd_us;
  cv::Mat bias;
};

Result localize(Harness& h, NodeInstance& node, const std::vector<float>& stereo,
                std::vector<PacketRef> gate = {}) {
  auto r = node.process({{h.audio(stereo, kItdRate, 2)}, gate}, 0);
  REQUIRE(r.status == SACCADE_OK);
  const auto v = values_of(r.outputs[0]);
  REQUIRE(v.size() == 3);
  const saccade_image_t* im = r.outputs[1].image();
  REQUIRE(im);
  REQUIRE(im->format == SACCADE_PIXEL_GRAY32F);
  cv::Mat bias = cv::Mat(int(im->height), int(im->width), CV_32F, im->data, im->stride).clone();
  return {v[0], v[1], v[2], bias};
}

int peak_column(const cv::Mat& bias) {
  cv::Point at;
  double top;
  cv::minMaxLoc(bias.row(bias.rows / 2), nullptr, &top, nullptr, &at);
  return top > 0 ? at.x : -1;
}

// Far-field azimuth in degrees of a delay in samples.
double azimuth_of(double delay, double spacing = 0.1475, double c = 343) {
  return std::asin(delay / kItdRate * c / spacing) * 180 / M_PI;
}
}  // namespace

TEST_CASE("itd_localizer: a fractional delay of band-limited noise is recovered within 0.1 "
          "sample, the azimuth by asin(ITD c / d)") {
  Harness h;
  auto node = h.make(kItdLocalizerId);
  double worst = 0;
  for (double delay : {-17.6, -7.3, -2.5, 0.0, 0.25, 3.7, 12.4, 18.5}) {
    CAPTURE(delay);
    const Result r = localize(h, *node, delayed_noise(delay, 8000, unsigned(100 + delay * 10)));
    const double lag = r.itd_us * 1e-6 * kItdRate;
    CHECK(std::abs(lag - delay) < 0.1);
    worst = std::max(worst, std::abs(lag - delay));
    CHECK(r.azimuth_deg == doctest::Approx(azimuth_of(lag)).epsilon(1e-4));
    CHECK(std::abs(r.azimuth_deg - azimuth_of(delay)) < 0.5);
    CHECK(r.confidence > 0.9f);
    CHECK(r.confidence <= 1.0f);
  }
  MESSAGE("largest lag error over the delays: " << worst << " sample");
  // 18.97 samples = the largest physical delay: 18.5 samples is asin(0.97552) = 77.30 degrees.
  CHECK(azimuth_of(18.5) == doctest::Approx(77.30).epsilon(1e-4));
}

TEST_CASE("itd_localizer: left leads = positive azimuth; swapping the channel params flips it") {
  Harness h;
  // A click reaching the left microphone 5 samples before the right one.
  std::vector<float> click(2 * kFrames, 0.0f);
  for (int k = -3; k <= 3; ++k) {
    const float v = float(std::exp(-0.5 * k * k));
    click[2 * (700 + k)] = v;          // left at 700
    click[2 * (705 + k) + 1] = v;      // right at 705
  }
  auto node = h.make(kItdLocalizerId);
  const Result r = localize(h, *node, click);
  CHECK(r.itd_us == doctest::Approx(5e6 / kItdRate).epsilon(1e-3));  // 113.4 us
  CHECK(r.azimuth_deg > 0);
  CHECK(r.azimuth_deg == doctest::Approx(azimuth_of(5)).epsilon(1e-3));  // 15.29 deg
  auto swapped = h.make(kItdLocalizerId, {{"left_channel", "1"}, {"right_channel", "0"}});
  CHECK(localize(h, *swapped, click).azimuth_deg ==
        doctest::Approx(-azimuth_of(5)).epsilon(1e-3));
}

TEST_CASE("itd_localizer: the bias is a vertical Gaussian at the azimuth's column") {
  Harness h;
  SUBCASE("hfov 90 deg, 30 deg left: x = 31.5 - 32 tan 30 = 13.02") {
    // spacing chosen so that a 10-sample delay is sin(a) = 0.5: d = 2 · 10 / 44100 · 343.
    const std::string spacing = std::to_string(2 * 10.0 / kItdRate * 343);
    auto node = h.make(kItdLocalizerId, {{"hfov_deg", "90"}, {"spacing", spacing}, {"sigma", "3"}});
    const Result left = localize(h, *node, delayed_noise(10));
    CHECK(left.azimuth_deg == doctest::Approx(30).epsilon(1e-3));
    CHECK(peak_column(left.bias) == 13);
    // Value at the peak: exp(-(13 - 13.025)² / 18) ≈ 1; 3 px away: exp(-1/2)-ish.
    CHECK(left.bias.at<float>(0, 13) == doctest::Approx(1.0).epsilon(1e-3));
    CHECK(left.bias.at<float>(0, 16) == doctest::Approx(std::exp(-0.5 * std::pow(16 - 13.0250, 2) / 9))
                                             .epsilon(1e-2));
    // Every row is the same (a vertical band).
    for (int y = 1; y < left.bias.rows; ++y)
      REQUIRE(cv::norm(left.bias.row(y), left.bias.row(0), cv::NORM_INF) == 0);
    // 30 degrees right: the mirror column, 63 - 13.02 = 49.98.
    CHECK(peak_column(localize(h, *node, delayed_noise(-10)).bias) == 50);
  }
  SUBCASE("defaults (64 x 64, hfov 58 deg): 5 samples = 15.29 deg, x = 31.5 - 57.73 tan 15.29 "
          "= 15.72") {
    auto node = h.make(kItdLocalizerId);
    const Result r = localize(h, *node, delayed_noise(5));
    CHECK(r.bias.cols == 64);
    CHECK(r.bias.rows == 64);
    CHECK(peak_column(r.bias) == 16);
    // Straight ahead: the two middle columns, equal.
    const Result ahead = localize(h, *node, delayed_noise(0));
    CHECK(ahead.bias.at<float>(0, 31) == doctest::Approx(ahead.bias.at<float>(0, 32)).epsilon(1e-3));
    CHECK(ahead.bias.at<float>(0, 31) > 0.98f);
  }
  SUBCASE("outside the field of view: zero map, azimuth still reported") {
    auto node = h.make(kItdLocalizerId, {{"width", "32"}, {"height", "8"}});
    const Result r = localize(h, *node, delayed_noise(15));  // asin(0.791) = 52.3 > 29 deg
    CHECK(r.azimuth_deg == doctest::Approx(azimuth_of(15)).epsilon(1e-2));
    CHECK(r.bias.cols == 32);
    CHECK(r.bias.rows == 8);
    CHECK(cv::countNonZero(r.bias) == 0);
  }
}

TEST_CASE("itd_localizer: the gate input and min_confidence zero the map") {
  Harness h;
  auto node = h.make(kItdLocalizerId);
  const auto sound = delayed_noise(4);
  CHECK(cv::countNonZero(localize(h, *node, sound, {h.vector({1, 0.1f, -10})}).bias) > 0);
  const Result gated = localize(h, *node, sound, {h.vector({0, 1e-6f, -60})});
  CHECK(cv::countNonZero(gated.bias) == 0);
  CHECK(gated.confidence > 0.9f);  // the measurement is still reported
  CHECK_THROWS_WITH_AS(localize(h, *node, sound, {h.vector({})}),
                       doctest::Contains("input 'gate': empty vector"),
                       saccade::host::NodeError);
  auto strict = h.make(kItdLocalizerId, {{"min_confidence", "0.5"}});
  // Independent noise on the two channels: low confidence, no map.
  auto unrelated = noise(2 * kFrames, 0.3, 9);
  const Result weak = localize(h, *strict, unrelated);
  CHECK(weak.confidence < 0.5f);
  CHECK(cv::countNonZero(weak.bias) == 0);
}

TEST_CASE("itd_localizer: silence gives confidence 0, azimuth 0, a zero map and no NaN") {
  Harness h;
  auto node = h.make(kItdLocalizerId);
  for (float level : {0.0f, 0.25f}) {  // a constant (DC offset) is silence too
    const Result r = localize(h, *node, std::vector<float>(2 * kFrames, level));
    CHECK(r.confidence == 0.0f);
    CHECK(r.azimuth_deg == 0.0f);
    CHECK(r.itd_us == 0.0f);
    CHECK(cv::countNonZero(r.bias) == 0);
    CHECK(cv::checkRange(r.bias));
  }
  // One frame only: no NaN either.
  const Result tiny = localize(h, *node, {0.5f, -0.5f});
  CHECK(std::isfinite(tiny.azimuth_deg));
  CHECK(std::isfinite(tiny.confidence));
}

TEST_CASE("itd_localizer: several packets in one call are one buffer") {
  Harness h;
  auto node = h.make(kItdLocalizerId);
  const auto sound = delayed_noise(6.4);
  const Result whole = localize(h, *node, sound);
  auto r = node->process({{h.audio(std::vector<float>(sound.begin(), sound.begin() + 1000), kItdRate, 2),
                           h.audio(std::vector<float>(sound.begin() + 1000, sound.end()), kItdRate, 2)}},
                         0);
  CHECK(values_of(r.outputs[0]) == std::vector<float>{whole.azimuth_deg, whole.confidence,
                                                      whole.itd_us});
}

TEST_CASE("itd_localizer: mono input and equal channel params are refused with a message") {
  Harness h;
  auto node = h.make(kItdLocalizerId);
  CHECK_THROWS_WITH_AS(node->process({{h.audio(std::vector<float>(100, 0.1f), kItdRate, 1)}}, 0),
                       doctest::Contains("1 channel(s); the localizer reads channel 0 (left) and "
                                         "1 (right)"),
                       saccade::host::NodeError);
  CHECK(contains(h.create_error(kItdLocalizerId, {{"left_channel", "1"}, {"right_channel", "1"}}),
                 "'left_channel' and 'right_channel' are both 1"));
}

TEST_CASE("itd_localizer: deterministic: two instances give identical bytes, call after call") {
  Harness h;
  auto a = h.make(kItdLocalizerId), b = h.make(kItdLocalizerId);
  for (double delay : {3.3, -8.1, 0.6}) {
    const auto sound = delayed_noise(delay);
    const Result ra = localize(h, *a, sound), rb = localize(h, *b, sound);
    CHECK(std::memcmp(&ra, &rb, 3 * sizeof(float)) == 0);
    CHECK(cv::norm(ra.bias, rb.bias, cv::NORM_INF) == 0);
    // And a second pass over the same input gives the same again (no state across calls).
    const Result again = localize(h, *a, sound);
    CHECK(again.azimuth_deg == ra.azimuth_deg);
    CHECK(again.confidence == ra.confidence);
  }
}
