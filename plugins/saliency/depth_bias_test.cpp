// Tests of saccade.saliency.depth_bias through the plugin ABI: hand-computed 4x4 -> 2x2 cases
// (holes left out of the means, out of range = 0), a one-pixel hole filled by the closing, and
// a 2x2 block mean written out in the test.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

using namespace saccade::test;

namespace {
const char* kDepthBiasId = "saccade.saliency.depth_bias";
const float kNaN = std::numeric_limits<float>::quiet_NaN();
}  // namespace

TEST_CASE("depth_bias: 4x4 -> 2x2 by hand, holes left out, beyond max_depth = 0") {
  Harness h;
  auto node = h.make(kDepthBiasId, {{"size", "2"}, {"max_depth", "4"}, {"closing", "1"}});
  // Cells: top-left mean(1, 1, 1, 3) = 1.5 m -> 1 - 1.5/4 = 0.625; top-right only 2 m read
  // -> 0.5; bottom-left no reading -> 0; bottom-right mean(5, 7, 4, 4) = 5 m > 4 m -> 0.
  const cv::Mat mm = (cv::Mat_<uint16_t>(4, 4) << 1000, 1000, 2000, 0,  //
                      1000, 3000, 0, 0,                                   //
                      0, 0, 5000, 7000,                                   //
                      0, 0, 4000, 4000);
  const cv::Mat expected = (cv::Mat_<float>(2, 2) << 0.625f, 0.5f, 0.0f, 0.0f);
  PacketRef out = h.run(*node, h.image(mm, SACCADE_PIXEL_DEPTH16, 8))[0];
  CHECK(out.image()->format == SACCADE_PIXEL_GRAY32F);
  CHECK(count_differences(mat_of(out), expected, 1e-6) == 0);

  // The same in metres, holes as NaN, 0 and a negative value; DEPTH32F and GRAY32F alike.
  const cv::Mat m = (cv::Mat_<float>(4, 4) << 1, 1, 2, kNaN,  //
                     1, 3, 0, -1,                              //
                     kNaN, 0, 5, 7,                            //
                     0, kNaN, 4, 4);
  CHECK(count_differences(mat_of(h.run(*node, h.image(m, SACCADE_PIXEL_DEPTH32F))[0]), expected,
                          1e-6) == 0);
  CHECK(count_differences(mat_of(h.run(*node, h.image(m, SACCADE_PIXEL_GRAY32F))[0]), expected,
                          1e-6) == 0);

  // A partly near cell: mean(1, 2, 3) with one hole = 2 m -> 0.5; far readings average in
  // before the clipping: mean(3, 7) = 5 m -> 0, mean(2, 4) = 3 m -> 0.25.
  const cv::Mat mixed = (cv::Mat_<float>(4, 4) << 1, 2, 3, 7,  //
                         3, kNaN, 3, 7,                         //
                         2, 4, 1, 1,                            //
                         2, 4, 1, 1);
  const cv::Mat mixed_expected = (cv::Mat_<float>(2, 2) << 0.5f, 0.0f, 0.25f, 0.75f);
  CHECK(count_differences(mat_of(h.run(*node, h.image(mixed, SACCADE_PIXEL_DEPTH32F))[0]),
                          mixed_expected, 1e-6) == 0);
}

TEST_CASE("depth_bias: nearest subsampling picks one pixel per cell") {
  Harness h;
  auto node = h.make(kDepthBiasId, {{"size", "2"}, {"max_depth", "4"}, {"closing", "1"},
                           {"interpolation", "nearest"}});
  // OpenCV's nearest takes source pixel floor(x * 2): (0, 0), (2, 0), (0, 2), (2, 2).
  const cv::Mat mm = (cv::Mat_<uint16_t>(4, 4) << 1000, 9, 0, 9,  //
                      9, 9, 9, 9,                                  //
                      3000, 9, 6000, 9,                            //
                      9, 9, 9, 9);
  const cv::Mat expected = (cv::Mat_<float>(2, 2) << 0.75f, 0.0f, 0.25f, 0.0f);
  CHECK(count_differences(mat_of(h.run(*node, h.image(mm, SACCADE_PIXEL_DEPTH16))[0]), expected,
                          1e-6) == 0);
}

TEST_CASE("depth_bias: the 3x3 closing fills a one-pixel hole") {
  Harness h;
  cv::Mat m(8, 8, CV_32FC1, cv::Scalar(2.0));
  m.at<float>(3, 4) = kNaN;
  auto open = h.make(kDepthBiasId, {{"size", "8"}, {"closing", "1"}});
  auto closed = h.make(kDepthBiasId, {{"size", "8"}});
  const cv::Mat holed = mat_of(h.run(*open, h.image(m, SACCADE_PIXEL_DEPTH32F))[0]);
  CHECK(holed.at<float>(3, 4) == 0.0f);
  CHECK(holed.at<float>(0, 0) == doctest::Approx(1.0 - 2.0 / 6.0));
  CHECK(cv::countNonZero(holed) == 63);
  const cv::Mat filled = mat_of(h.run(*closed, h.image(m, SACCADE_PIXEL_DEPTH32F))[0]);
  CHECK(count_differences(filled, cv::Mat(8, 8, CV_32FC1, cv::Scalar(1.0 - 2.0 / 6.0)), 1e-6) ==
        0);

  // A near object keeps its outline: closing = dilation then erosion, so a 4x4 near square on a
  // far background is unchanged.
  cv::Mat scene(8, 8, CV_32FC1, cv::Scalar(5.0));
  scene(cv::Rect(2, 2, 4, 4)).setTo(1.0);
  const cv::Mat bias = mat_of(h.run(*closed, h.image(scene, SACCADE_PIXEL_DEPTH32F))[0]);
  CHECK(bias.at<float>(2, 2) == doctest::Approx(1.0 - 1.0 / 6.0));
  CHECK(bias.at<float>(1, 1) == doctest::Approx(1.0 - 5.0 / 6.0));
  CHECK(bias.at<float>(6, 6) == doctest::Approx(1.0 - 5.0 / 6.0));
}

TEST_CASE("depth_bias: 128x128 -> 64x64 equals 2x2 means of the readings") {
  Harness h;
  auto node = h.make(kDepthBiasId, {{"closing", "1"}});
  cv::Mat mm = random_mat(128, 128, CV_16UC1, 5);
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      uint16_t& v = mm.at<uint16_t>(y, x);
      v = (x * 7 + y * 13) % 5 == 0 ? 0 : uint16_t(300 + v % 7000);
    }
  cv::Mat expected(64, 64, CV_32FC1);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      double sum = 0;
      int n = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx)
          if (uint16_t v = mm.at<uint16_t>(2 * y + dy, 2 * x + dx)) sum += v * 0.001, ++n;
      expected.at<float>(y, x) = n ? float(std::clamp(1.0 - sum / n / 6.0, 0.0, 1.0)) : 0.0f;
    }
  PacketRef out = h.run(*node, h.image(mm, SACCADE_PIXEL_DEPTH16, 16))[0];
  REQUIRE(out.image()->width == 64);
  REQUIRE(out.image()->height == 64);
  CHECK(count_differences(mat_of(out), expected, 1e-5) == 0);
}

TEST_CASE("depth_bias: an even closing size is refused with the param's name") {
  Harness h;
  try {
    h.make(kDepthBiasId, {{"closing", "2"}});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(std::string(e.what()).find("param 'closing' = 2 must be odd") != std::string::npos);
  }
}

TEST_CASE("depth_bias: time per call (informative, not asserted)") {
  Harness h;
  for (const char* interpolation : {"area", "nearest"}) {
    auto node = h.make(kDepthBiasId, {{"interpolation", interpolation}});
    for (const cv::Size size : {cv::Size(64, 64), cv::Size(640, 480)}) {
      PacketRef in = h.image(random_mat(size.height, size.width, CV_16UC1, 2),
                             SACCADE_PIXEL_DEPTH16);
      const double us = cpu_us_per_call([&](int) { h.run(*node, in); });
      MESSAGE("DEPTH16 " << size.width << "x" << size.height << ", "
                         << std::string(interpolation) << ": " << us << " us per call");
    }
  }
}

TEST_CASE("depth_bias: without holes, area downsampling equals cv::resize INTER_AREA") {
  Harness h;
  auto node = h.make(kDepthBiasId, {{"closing", "1"}, {"max_depth", "10"}});
  // Fractional scales (480 -> 64 is 7.5, 100 -> 64 is 1.5625, 99 -> 64 is 1.546875): the
  // overlap weights must match OpenCV's. (When enlarging, OpenCV's INTER_AREA interpolates
  // bilinearly; the node takes the overlapped input pixels instead.)
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(100, 70), cv::Size(130, 99)}) {
    CAPTURE(size);
    cv::Mat m = random_mat(size.height, size.width, CV_32FC1, 8) * 8.0 + 0.5;  // 0.5-8.5 m
    cv::Mat area;
    cv::resize(m, area, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
    cv::Mat expected = 1.0 - area / 10.0;
    CHECK(count_differences(mat_of(h.run(*node, h.image(m, SACCADE_PIXEL_DEPTH32F, 8))[0]),
                            expected, 2e-5) == 0);
  }
}

TEST_CASE("depth_bias: float depth with holes equals INTER_AREA of the readings over their mask") {
  // The weighted mean of the readings in a cell is area(v * mask) / area(mask), both with
  // OpenCV's INTER_AREA weights; holes are 0, negative, NaN and infinite values.
  Harness h;
  auto node = h.make(kDepthBiasId, {{"closing", "1"}, {"max_depth", "10"}});
  for (const cv::Size size : {cv::Size(640, 480), cv::Size(130, 99)}) {
    CAPTURE(size);
    cv::Mat m = random_mat(size.height, size.width, CV_32FC1, 21) * 8.0 + 0.5;
    const cv::Mat holes = random_mat(size.height, size.width, CV_32FC1, 22);
    cv::Mat mask(m.size(), CV_32FC1, cv::Scalar(1.0));
    const float kinds[] = {0.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::infinity()};
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x)
        if (holes.at<float>(y, x) < 0.2f) {  // a fifth of the pixels, and whole cells below
          m.at<float>(y, x) = kinds[(x + y) % 4];
          mask.at<float>(y, x) = 0;
        }
    m(cv::Rect(0, 0, size.width / 8, size.height / 8)).setTo(0.0f);
    mask(cv::Rect(0, 0, size.width / 8, size.height / 8)).setTo(0.0f);
    cv::Mat readings = m.mul(mask);
    readings.setTo(0.0f, mask == 0);  // NaN * 0 is NaN
    cv::Mat sum, weight;
    cv::resize(readings, sum, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
    cv::resize(mask, weight, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
    const cv::Mat got = mat_of(h.run(*node, h.image(m, SACCADE_PIXEL_DEPTH32F, 8))[0]);
    int empty = 0;
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const float w = weight.at<float>(y, x);
        const float expected = w > 1e-6f ? 1.0f - sum.at<float>(y, x) / w / 10.0f : 0.0f;
        empty += w <= 1e-6f;
        CHECK(got.at<float>(y, x) == doctest::Approx(expected).epsilon(1e-4));
      }
    CHECK(empty > 0);  // the corner without readings
  }
}
