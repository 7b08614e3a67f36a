// Tests of saccade.image.convert through the plugin ABI, against OpenCV's cvtColor and
// hand-computed depth and gray-level cases.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace saccade::test;
using saccade::host::NodeError;

namespace {
const char* kConvertId = "saccade.image.convert";
}

TEST_CASE("convert: color to gray matches cv::cvtColor, with padded strides and odd sizes") {
  Harness h;
  const cv::Mat rgb = random_mat(23, 37, CV_8UC3, 7);
  for (uint32_t align : {1u, 16u, 64u}) {
    CAPTURE(align);
    auto node = h.make(kConvertId, {{"to", "gray8"}}, align);
    cv::Mat expected;
    cv::cvtColor(rgb, expected, cv::COLOR_RGB2GRAY);
    cv::Mat got = mat_of(h.run(*node, h.image(rgb, SACCADE_PIXEL_RGB8, align))[0]);
    CHECK(count_differences(got, expected) == 0);

    cv::cvtColor(rgb, expected, cv::COLOR_BGR2GRAY);
    got = mat_of(h.run(*node, h.image(rgb, SACCADE_PIXEL_BGR8, align))[0]);
    CHECK(count_differences(got, expected) == 0);
  }
}

TEST_CASE("convert: RGB8 <-> BGR8 swaps channels; gray to color replicates") {
  Harness h;
  cv::Mat px(1, 2, CV_8UC3);
  px.at<cv::Vec3b>(0, 0) = {1, 2, 3};
  px.at<cv::Vec3b>(0, 1) = {250, 0, 9};
  auto to_bgr = h.make(kConvertId, {{"to", "bgr8"}});
  PacketRef out = h.run(*to_bgr, h.image(px, SACCADE_PIXEL_RGB8, 8))[0];
  CHECK(out.image()->format == SACCADE_PIXEL_BGR8);
  cv::Mat got = mat_of(out);
  CHECK(got.at<cv::Vec3b>(0, 0) == cv::Vec3b(3, 2, 1));
  CHECK(got.at<cv::Vec3b>(0, 1) == cv::Vec3b(9, 0, 250));

  const cv::Mat gray = (cv::Mat_<uint8_t>(1, 3) << 0, 77, 255);
  auto to_rgb = h.make(kConvertId, {{"to", "rgb8"}});
  got = mat_of(h.run(*to_rgb, h.image(gray, SACCADE_PIXEL_GRAY8, 4))[0]);
  CHECK(got.at<cv::Vec3b>(0, 1) == cv::Vec3b(77, 77, 77));
  CHECK(got.at<cv::Vec3b>(0, 2) == cv::Vec3b(255, 255, 255));

  // GRAY32F to color goes through GRAY8 with the automatic scale (1.0 = 255).
  const cv::Mat f = (cv::Mat_<float>(1, 2) << 0.2f, 1.0f);
  got = mat_of(h.run(*to_rgb, h.image(f, SACCADE_PIXEL_GRAY32F))[0]);
  CHECK(got.at<cv::Vec3b>(0, 0) == cv::Vec3b(51, 51, 51));
  CHECK(got.at<cv::Vec3b>(0, 1) == cv::Vec3b(255, 255, 255));
}

TEST_CASE("convert: gray sample types use the automatic full-range scale or the given one") {
  Harness h;
  const cv::Mat g8 = (cv::Mat_<uint8_t>(1, 3) << 0, 51, 255);
  auto auto_scale = h.make(kConvertId, {{"to", "gray32f"}});
  cv::Mat got = mat_of(h.run(*auto_scale, h.image(g8, SACCADE_PIXEL_GRAY8, 16))[0]);
  CHECK(got.at<float>(0, 0) == 0.0f);
  CHECK(got.at<float>(0, 1) == doctest::Approx(0.2));
  CHECK(got.at<float>(0, 2) == doctest::Approx(1.0));

  auto unit_scale = h.make(kConvertId, {{"to", "gray32f"}, {"scale", "1"}});
  got = mat_of(h.run(*unit_scale, h.image(g8, SACCADE_PIXEL_GRAY8))[0]);
  CHECK(got.at<float>(0, 1) == 51.0f);

  const cv::Mat g16 = (cv::Mat_<uint16_t>(1, 3) << 0, 25700, 65535);
  auto to8 = h.make(kConvertId, {{"to", "gray8"}});
  got = mat_of(h.run(*to8, h.image(g16, SACCADE_PIXEL_GRAY16))[0]);
  CHECK(got.at<uint8_t>(0, 1) == 100);  // 25700 / 257
  CHECK(got.at<uint8_t>(0, 2) == 255);

  // GRAY32F -> GRAY8 saturates out-of-range values.
  const cv::Mat f = (cv::Mat_<float>(1, 3) << -0.5f, 0.2f, 3.0f);
  got = mat_of(h.run(*to8, h.image(f, SACCADE_PIXEL_GRAY32F))[0]);
  CHECK(got.at<uint8_t>(0, 0) == 0);
  CHECK(got.at<uint8_t>(0, 1) == 51);
  CHECK(got.at<uint8_t>(0, 2) == 255);

  // Color to GRAY32F equals cvtColor then / 255.
  const cv::Mat bgr = random_mat(5, 9, CV_8UC3, 3);
  cv::Mat gray, expected;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  gray.convertTo(expected, CV_32F, 1.0 / 255);
  got = mat_of(h.run(*auto_scale, h.image(bgr, SACCADE_PIXEL_BGR8, 8))[0]);
  CHECK(count_differences(got, expected, 1e-6) == 0);
}

TEST_CASE("convert: DEPTH16 <-> DEPTH32F keeps no-reading pixels as no reading") {
  Harness h;
  const cv::Mat mm = (cv::Mat_<uint16_t>(1, 4) << 0, 1000, 1500, 65535);
  auto to_m = h.make(kConvertId, {{"to", "depth32f"}});
  PacketRef out = h.run(*to_m, h.image(mm, SACCADE_PIXEL_DEPTH16, 16))[0];
  CHECK(out.image()->format == SACCADE_PIXEL_DEPTH32F);
  cv::Mat m = mat_of(out);
  CHECK(std::isnan(m.at<float>(0, 0)));
  CHECK(m.at<float>(0, 1) == doctest::Approx(1.0));
  CHECK(m.at<float>(0, 2) == doctest::Approx(1.5));
  CHECK(m.at<float>(0, 3) == doctest::Approx(65.535));

  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const cv::Mat metres = (cv::Mat_<float>(1, 7) << nan, 1.0f, 0.0014f, -1.0f, 70.0f, inf, 2.5f);
  auto to_mm = h.make(kConvertId, {{"to", "depth16"}});
  cv::Mat back = mat_of(h.run(*to_mm, h.image(metres, SACCADE_PIXEL_DEPTH32F))[0]);
  const cv::Mat expected = (cv::Mat_<uint16_t>(1, 7) << 0, 1000, 1, 0, 0, 0, 2500);
  CHECK(count_differences(back, expected) == 0);
}

TEST_CASE("convert: the same format forwards the input packet; depth to gray is refused") {
  Harness h;
  auto node = h.make(kConvertId, {{"to", "gray8"}});
  PacketRef in = h.image(random_mat(3, 3, CV_8UC1), SACCADE_PIXEL_GRAY8);
  PacketRef out = h.run(*node, in)[0];
  CHECK(out.get() == in.get());  // no copy

  PacketRef depth = h.image(cv::Mat(2, 2, CV_16UC1, cv::Scalar(5)), SACCADE_PIXEL_DEPTH16);
  try {
    h.run(*node, depth);
    FAIL("expected an error");
  } catch (const NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_UNSUPPORTED);
    CHECK(std::string(e.what()).find("cannot convert DEPTH16 to GRAY8") != std::string::npos);
  }
  // The instance stays usable after the error.
  CHECK(h.run(*node, in)[0].get() == in.get());
}

TEST_CASE("convert: intrinsics are carried over") {
  Harness h;
  auto node = h.make(kConvertId, {{"to", "gray8"}});
  PacketRef in = h.image(random_mat(4, 6, CV_8UC3), SACCADE_PIXEL_RGB8);
  in.image()->has_intrinsics = 1;
  in.image()->intrinsics = {500, 510, 3, 2};
  PacketRef out = h.run(*node, in)[0];
  CHECK(out.image()->has_intrinsics == 1);
  CHECK(out.image()->intrinsics.fy == 510);
}
