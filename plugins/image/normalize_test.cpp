// Tests of saccade.image.normalize through the plugin ABI, against cv::normalize and
// hand-computed cases (flat images, NaN pixels, scale mode).
#include <saccade/test/harness.hpp>

#include <cmath>

using namespace saccade::test;

namespace {
const char* kNormalizeId = "saccade.image.normalize";
}

TEST_CASE("normalize: minmax matches cv::normalize(NORM_MINMAX), padded strides") {
  Harness h;
  auto node = h.make(kNormalizeId, {{"mode", "minmax"}, {"max", "2.5"}});
  for (auto [cv_type, format] : {std::pair{CV_32FC1, SACCADE_PIXEL_GRAY32F},
                                 std::pair{CV_8UC1, SACCADE_PIXEL_GRAY8},
                                 std::pair{CV_16UC1, SACCADE_PIXEL_GRAY16}}) {
    CAPTURE(saccade::format_name(format));
    const cv::Mat src = random_mat(29, 31, cv_type, 11);
    cv::Mat expected;
    cv::normalize(src, expected, 0.0, 2.5, cv::NORM_MINMAX, CV_32F);
    PacketRef out = h.run(*node, h.image(src, format, 16))[0];
    CHECK(out.image()->format == SACCADE_PIXEL_GRAY32F);
    CHECK(count_differences(mat_of(out), expected, 1e-5) == 0);
  }
}

TEST_CASE("normalize: hand-computed minmax and scale") {
  Harness h;
  const cv::Mat g8 = (cv::Mat_<uint8_t>(1, 3) << 10, 20, 30);
  auto minmax = h.make(kNormalizeId);  // defaults: minmax to [0, 1]
  cv::Mat got = mat_of(h.run(*minmax, h.image(g8, SACCADE_PIXEL_GRAY8))[0]);
  CHECK(count_differences(got, (cv::Mat_<float>(1, 3) << 0.0f, 0.5f, 1.0f), 1e-6) == 0);

  auto scale = h.make(kNormalizeId, {{"mode", "scale"}, {"max", "10"}});
  const cv::Mat f = (cv::Mat_<float>(1, 3) << 1.0f, 2.0f, 4.0f);
  got = mat_of(h.run(*scale, h.image(f, SACCADE_PIXEL_GRAY32F))[0]);
  CHECK(count_differences(got, (cv::Mat_<float>(1, 3) << 2.5f, 5.0f, 10.0f), 1e-5) == 0);
}

TEST_CASE("normalize: flat images give zeros; NaN pixels are ignored and give 0") {
  Harness h;
  for (const char* mode : {"minmax", "scale"}) {
    CAPTURE(mode);
    auto node = h.make(kNormalizeId, {{"mode", mode}});
    const cv::Mat flat(4, 5, CV_32FC1, cv::Scalar(3.0f));
    cv::Mat got = mat_of(h.run(*node, h.image(flat, SACCADE_PIXEL_GRAY32F))[0]);
    if (std::string(mode) == "minmax") {
      CHECK(cv::countNonZero(got) == 0);
    } else {
      CHECK(count_differences(got, cv::Mat(4, 5, CV_32FC1, cv::Scalar(1.0f)), 1e-6) == 0);
    }
    const cv::Mat zeros(4, 5, CV_32FC1, cv::Scalar(0.0f));
    got = mat_of(h.run(*node, h.image(zeros, SACCADE_PIXEL_GRAY32F))[0]);
    CHECK(cv::countNonZero(got) == 0);
    CHECK(cv::checkRange(got));  // no NaN or Inf

    const float nan = std::numeric_limits<float>::quiet_NaN();
    const cv::Mat holes = (cv::Mat_<float>(1, 4) << nan, 2.0f, 4.0f, nan);
    got = mat_of(h.run(*node, h.image(holes, SACCADE_PIXEL_GRAY32F))[0]);
    CHECK(cv::checkRange(got));
    CHECK(got.at<float>(0, 0) == 0.0f);
    CHECK(got.at<float>(0, 2) == doctest::Approx(1.0));
    CHECK(got.at<float>(0, 1) == doctest::Approx(std::string(mode) == "minmax" ? 0.0 : 0.5));
  }
}
