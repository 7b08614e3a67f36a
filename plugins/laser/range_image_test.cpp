// Tests of saccade.laser.range_image through the plugin ABI: Eq. 1 of Frintrop et al. §3.1
// worked by hand (p = I − sqrt(d/max)·I), no reading and beyond max_range = 0, the three input
// formats, both output formats, padded strides, and a random scan against Eq. 1 in double.
#include <saccade/test/harness.hpp>

#include <cmath>
#include <limits>

using namespace saccade::test;

namespace {
const char* kId = "saccade.laser.range_image";
const float kNaN = std::numeric_limits<float>::quiet_NaN();
const float kInf = std::numeric_limits<float>::infinity();
}  // namespace

TEST_CASE("range_image: Eq. 1 by hand at max 10 m, GRAY32F") {
  Harness h;
  auto node = h.make(kId);  // defaults: max_range 10, gray32f
  // d/max = 0.04, 0.25, 0.64, 0.9 -> sqrt 0.2, 0.5, 0.8, 0.948683 -> p = 0.8, 0.5, 0.2, 0.051317.
  // 10 m is max itself (p = 0); 10.01 m, 0 (no reading), NaN, -1 and Inf give 0.
  const cv::Mat range = (cv::Mat_<float>(2, 6) << 0.4f, 2.5f, 6.4f, 9.0f, 10.0f, 10.01f,  //
                         0.0f, kNaN, -1.0f, kInf, 0.001f, 1.0f);
  const cv::Mat expected = (cv::Mat_<float>(2, 6) << 0.8f, 0.5f, 0.2f, 0.0513167f, 0.0f, 0.0f,  //
                            0.0f, 0.0f, 0.0f, 0.0f, 0.99f, 0.6837722f);
  PacketRef out = h.run(*node, h.image(range, SACCADE_PIXEL_GRAY32F))[0];
  REQUIRE(out.image()->format == SACCADE_PIXEL_GRAY32F);
  CHECK(out.image()->width == 6);
  CHECK(out.image()->height == 2);
  const cv::Mat got = mat_of(out);
  CHECK(count_differences(got, expected, 1e-6) == 0);
  CHECK(got.at<float>(0, 4) == 0.0f);  // not a tiny negative from rounding at d = max
}

TEST_CASE("range_image: GRAY8 rounds 255 * (1 - sqrt(d/max)) to the nearest level") {
  Harness h;
  auto node = h.make(kId, {{"format", "gray8"}});
  // 204, 51, 255 * 0.0513167 = 13.09 -> 13, 255 * 0.99 = 252.45 -> 252, 255 * 0.683772 = 174.36
  // -> 174; no reading and beyond 0.
  const cv::Mat range = (cv::Mat_<float>(1, 8) << 0.4f, 6.4f, 9.0f, 0.001f, 1.0f, 0.0f, kNaN,
                         12.0f);
  const cv::Mat expected = (cv::Mat_<uint8_t>(1, 8) << 204, 51, 13, 252, 174, 0, 0, 0);
  PacketRef out = h.run(*node, h.image(range, SACCADE_PIXEL_GRAY32F))[0];
  REQUIRE(out.image()->format == SACCADE_PIXEL_GRAY8);
  CHECK(count_differences(mat_of(out), expected) == 0);
}

TEST_CASE("range_image: max_range moves the cut-off; DEPTH16 in mm and DEPTH32F in m agree") {
  Harness h;
  auto node = h.make(kId, {{"max_range", "20"}});
  // At 20 m: 5 m -> 1 - sqrt(0.25) = 0.5; 12.8 m -> 1 - 0.8 = 0.2; 15 m (beyond 10 m, within
  // 20 m) -> 1 - sqrt(0.75) = 0.133975; 25 m -> 0.
  const cv::Mat metres = (cv::Mat_<float>(1, 5) << 5.0f, 12.8f, 15.0f, 25.0f, kNaN);
  const cv::Mat expected = (cv::Mat_<float>(1, 5) << 0.5f, 0.2f, 0.1339746f, 0.0f, 0.0f);
  CHECK(count_differences(mat_of(h.run(*node, h.image(metres, SACCADE_PIXEL_DEPTH32F))[0]),
                          expected, 1e-6) == 0);
  const cv::Mat mm = (cv::Mat_<uint16_t>(1, 5) << 5000, 12800, 15000, 25000, 0);
  CHECK(count_differences(mat_of(h.run(*node, h.image(mm, SACCADE_PIXEL_DEPTH16))[0]), expected,
                          1e-6) == 0);
}

TEST_CASE("range_image: a random 211 x 361 scan with holes equals Eq. 1 in double precision") {
  Harness h;
  auto node = h.make(kId, {{"max_range", "10"}}, 64);  // padded output rows
  cv::Mat range(211, 361, CV_32FC1);
  cv::RNG rng(7);
  rng.fill(range, cv::RNG::UNIFORM, -1.0, 14.0);  // negatives = no reading, > 10 m = beyond
  for (int k = 0; k < 500; ++k) range.at<float>(rng.uniform(0, 211), rng.uniform(0, 361)) = kNaN;
  cv::Mat expected(range.size(), CV_32FC1);
  for (int y = 0; y < range.rows; ++y)
    for (int x = 0; x < range.cols; ++x) {
      const double d = range.at<float>(y, x);
      expected.at<float>(y, x) = d > 0 && d <= 10.0 ? float(1.0 - std::sqrt(d / 10.0)) : 0.0f;
    }
  PacketRef out = h.run(*node, h.image(range, SACCADE_PIXEL_GRAY32F, 32))[0];  // padded input
  CHECK(out.image()->stride % 64 == 0);
  CHECK(count_differences(mat_of(out), expected, 2e-7) == 0);
}

TEST_CASE("range_image: near ranges get a finer gray scale than far ones (the point of sqrt)") {
  Harness h;
  auto node = h.make(kId);
  const cv::Mat range = (cv::Mat_<float>(1, 4) << 1.0f, 2.0f, 8.0f, 9.0f);
  const cv::Mat p = mat_of(h.run(*node, h.image(range, SACCADE_PIXEL_GRAY32F))[0]);
  // A linear coding would give 0.1 for both steps of 1 m.
  CHECK(p.at<float>(0, 0) - p.at<float>(0, 1) == doctest::Approx(0.1309858).epsilon(1e-5));
  CHECK(p.at<float>(0, 2) - p.at<float>(0, 3) == doctest::Approx(0.0542561).epsilon(1e-5));
}

TEST_CASE("range_image: an out-of-range max_range is refused naming the param and its range") {
  Harness h;
  auto info = h.registry.find(kId);
  REQUIRE(info);
  saccade::host::ParamValues values(*info->descriptor);
  const std::string problem = values.set("max_range", "0");
  INFO(problem);
  CHECK(contains(problem, "max_range"));
  CHECK(contains(problem, "0.01"));
}

TEST_CASE("range_image: time per call (informative, not asserted)") {
  Harness h;
  for (const char* format : {"gray32f", "gray8"}) {
    auto node = h.make(kId, {{"format", format}});
    for (const cv::Size size : {cv::Size(361, 211), cv::Size(721, 420)}) {
      cv::Mat range(size, CV_32FC1);
      cv::RNG(4).fill(range, cv::RNG::UNIFORM, 0.0, 14.0);
      PacketRef in = h.image(range, SACCADE_PIXEL_GRAY32F);
      const double us = cpu_us_per_call([&](int) { h.run(*node, in); });
      MESSAGE("GRAY32F " << size.width << "x" << size.height << " -> " << std::string(format)
                         << ": " << us << " us per call");
    }
  }
}
