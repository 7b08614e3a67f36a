// Tests of saccade.image.threshold through the plugin ABI, against cv::threshold
// (THRESH_BINARY, THRESH_TOZERO) and hand-computed cases.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace saccade::test;

namespace {
const char* kThresholdId = "saccade.image.threshold";
}

TEST_CASE("threshold: fixed value matches cv::threshold on GRAY8 and GRAY32F") {
  Harness h;
  auto binary = h.make(kThresholdId, {{"mode", "fixed"}, {"value", "100"}, {"output", "binary"}});
  auto keep = h.make(kThresholdId, {{"mode", "fixed"}, {"value", "100"}, {"output", "keep"}});
  const cv::Mat g8 = random_mat(21, 33, CV_8UC1, 9);
  cv::Mat expected;
  cv::threshold(g8, expected, 100, 255, cv::THRESH_BINARY);
  PacketRef out = h.run(*binary, h.image(g8, SACCADE_PIXEL_GRAY8, 16))[0];
  CHECK(out.image()->format == SACCADE_PIXEL_GRAY8);
  CHECK(count_differences(mat_of(out), expected) == 0);
  cv::threshold(g8, expected, 100, 255, cv::THRESH_TOZERO);
  CHECK(count_differences(mat_of(h.run(*keep, h.image(g8, SACCADE_PIXEL_GRAY8, 16))[0]),
                          expected) == 0);

  cv::Mat f;
  g8.convertTo(f, CV_32F, 1.0, 0.25);  // values x + 0.25
  cv::threshold(f, expected, 100, 0, cv::THRESH_TOZERO);
  out = h.run(*keep, h.image(f, SACCADE_PIXEL_GRAY32F, 16))[0];
  CHECK(out.image()->format == SACCADE_PIXEL_GRAY32F);
  CHECK(count_differences(mat_of(out), expected) == 0);
}

TEST_CASE("threshold: relative to the maximum") {
  Harness h;
  auto node = h.make(kThresholdId, {{"mode", "relative"}, {"fraction", "0.6"}});
  const cv::Mat f = random_mat(17, 23, CV_32FC1, 4);
  double max = 0;
  cv::minMaxLoc(f, nullptr, &max);
  cv::Mat expected;
  cv::threshold(f, expected, 0.6 * max, 255, cv::THRESH_BINARY);
  expected.convertTo(expected, CV_8U);
  CHECK(count_differences(mat_of(h.run(*node, h.image(f, SACCADE_PIXEL_GRAY32F, 8))[0]),
                          expected) == 0);

  // Hand case on GRAY16, keeping values: max 1000, t = 600, strict comparison.
  auto keep = h.make(kThresholdId, {{"mode", "relative"}, {"fraction", "0.6"}, {"output", "keep"}});
  const cv::Mat g16 = (cv::Mat_<uint16_t>(1, 4) << 1000, 600, 601, 5);
  PacketRef out = h.run(*keep, h.image(g16, SACCADE_PIXEL_GRAY16))[0];
  CHECK(out.image()->format == SACCADE_PIXEL_GRAY16);
  CHECK(count_differences(mat_of(out), (cv::Mat_<uint16_t>(1, 4) << 1000, 0, 601, 0)) == 0);

  // All zero: nothing is above the threshold. NaN pixels give 0 and do not set the maximum.
  CHECK(cv::countNonZero(mat_of(h.run(
            *node, h.image(cv::Mat(3, 3, CV_32FC1, cv::Scalar(0)), SACCADE_PIXEL_GRAY32F))[0])) ==
        0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const cv::Mat holes = (cv::Mat_<float>(1, 3) << nan, 1.0f, 0.5f);
  CHECK(count_differences(mat_of(h.run(*node, h.image(holes, SACCADE_PIXEL_GRAY32F))[0]),
                          (cv::Mat_<uint8_t>(1, 3) << 0, 255, 0)) == 0);
}

TEST_CASE("threshold: a color input is refused with the port and accepted formats") {
  Harness h;
  auto node = h.make(kThresholdId);
  try {
    h.run(*node, h.image(random_mat(2, 2, CV_8UC3), SACCADE_PIXEL_RGB8));
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(std::string(e.what()).find(
              "input 'image': pixel format RGB8 is not accepted (GRAY8, GRAY16, GRAY32F)") !=
          std::string::npos);
  }
}
