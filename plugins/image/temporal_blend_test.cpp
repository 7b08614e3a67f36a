// Tests of saccade.image.temporal_blend through the plugin ABI: hand-computed sequences, an
// independent running average in double precision, depth holes, reset and format changes.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace saccade::test;

namespace {
const char* kTemporalBlendId = "saccade.image.temporal_blend";
}

TEST_CASE("temporal_blend: first frame is the reference, then alpha*x + (1-alpha)*ref") {
  Harness h;
  auto node = h.make(kTemporalBlendId, {{"alpha", "0.5"}});
  const double expected[] = {100, 150, 75};
  const int frames[] = {100, 200, 0};
  for (int k = 0; k < 3; ++k) {
    PacketRef out =
        h.run(*node, h.image(cv::Mat(3, 5, CV_8UC1, cv::Scalar(frames[k])), SACCADE_PIXEL_GRAY8, 8),
              k)[0];
    CHECK(out.image()->format == SACCADE_PIXEL_GRAY32F);
    cv::Mat got = mat_of(out);
    CHECK(count_differences(got, cv::Mat(3, 5, CV_32FC1, cv::Scalar(expected[k])), 1e-4) == 0);
  }
}

TEST_CASE("temporal_blend: matches a double-precision running average over random frames") {
  Harness h;
  auto node = h.make(kTemporalBlendId, {{"alpha", "0.8"}}, 16);
  cv::Mat ref;
  for (int k = 0; k < 6; ++k) {
    const cv::Mat x = random_mat(19, 27, CV_8UC1, unsigned(k + 1));
    cv::Mat xd;
    x.convertTo(xd, CV_64F);
    ref = ref.empty() ? xd : 0.8 * xd + 0.2 * ref;
    cv::Mat expected;
    ref.convertTo(expected, CV_32F);
    cv::Mat got = mat_of(h.run(*node, h.image(x, SACCADE_PIXEL_GRAY8, 4), k)[0]);
    CHECK(count_differences(got, expected, 1e-3) == 0);
  }
}

TEST_CASE("temporal_blend: color is grayscaled with cvtColor, or blended per channel") {
  Harness h;
  const cv::Mat rgb = random_mat(7, 9, CV_8UC3, 5);
  auto gray = h.make(kTemporalBlendId, {{"alpha", "0.8"}, {"grayscale", "true"}});
  cv::Mat g, expected;
  cv::cvtColor(rgb, g, cv::COLOR_RGB2GRAY);
  g.convertTo(expected, CV_32F);
  PacketRef out = h.run(*gray, h.image(rgb, SACCADE_PIXEL_RGB8, 8))[0];
  CHECK(out.image()->format == SACCADE_PIXEL_GRAY32F);
  CHECK(count_differences(mat_of(out), expected) == 0);
  // The next frames blend the gray of each: 0.8 * gray_t + 0.2 * reference.
  for (unsigned k = 6; k < 9; ++k) {
    const cv::Mat next = random_mat(7, 9, CV_8UC3, k);
    cv::Mat g2, g2f;
    cv::cvtColor(next, g2, cv::COLOR_RGB2GRAY);
    g2.convertTo(g2f, CV_32F);
    expected = 0.8 * g2f + 0.2 * expected;
    out = h.run(*gray, h.image(next, SACCADE_PIXEL_RGB8, 8))[0];
    CHECK(count_differences(mat_of(out), expected, 1e-4) == 0);
  }

  auto color = h.make(kTemporalBlendId, {{"alpha", "0.5"}, {"grayscale", "false"}});
  const cv::Mat a(2, 3, CV_8UC3, cv::Scalar(10, 20, 30)), b(2, 3, CV_8UC3, cv::Scalar(20, 40, 60));
  out = h.run(*color, h.image(a, SACCADE_PIXEL_BGR8))[0];
  CHECK(out.image()->format == SACCADE_PIXEL_BGR8);
  CHECK(count_differences(mat_of(out), a) == 0);
  out = h.run(*color, h.image(b, SACCADE_PIXEL_BGR8))[0];
  CHECK(mat_of(out).at<cv::Vec3b>(1, 2) == cv::Vec3b(15, 30, 45));
}

TEST_CASE("temporal_blend: depth holes keep the previous reference") {
  Harness h;
  auto node = h.make(kTemporalBlendId, {{"alpha", "0.2"}});
  auto frame = [&](uint16_t a, uint16_t b) {
    const cv::Mat mm = (cv::Mat_<uint16_t>(1, 2) << a, b);
    PacketRef out = h.run(*node, h.image(mm, SACCADE_PIXEL_DEPTH16, 8))[0];
    CHECK(out.image()->format == SACCADE_PIXEL_DEPTH32F);
    return mat_of(out);
  };
  cv::Mat r = frame(0, 1000);  // pixel 0: never seen
  CHECK(std::isnan(r.at<float>(0, 0)));
  CHECK(r.at<float>(0, 1) == doctest::Approx(1.0));
  r = frame(2000, 0);  // first reading taken as is; a hole keeps the reference
  CHECK(r.at<float>(0, 0) == doctest::Approx(2.0));
  CHECK(r.at<float>(0, 1) == doctest::Approx(1.0));
  r = frame(1000, 3000);
  CHECK(r.at<float>(0, 0) == doctest::Approx(0.2 * 1.0 + 0.8 * 2.0));
  CHECK(r.at<float>(0, 1) == doctest::Approx(0.2 * 3.0 + 0.8 * 1.0));

  // DEPTH32F: NaN is the hole.
  auto f32 = h.make(kTemporalBlendId, {{"alpha", "0.5"}});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  h.run(*f32, h.image((cv::Mat_<float>(1, 2) << 1.0f, 2.0f), SACCADE_PIXEL_DEPTH32F));
  cv::Mat m = mat_of(
      h.run(*f32, h.image((cv::Mat_<float>(1, 2) << nan, 4.0f), SACCADE_PIXEL_DEPTH32F))[0]);
  CHECK(m.at<float>(0, 0) == doctest::Approx(1.0));
  CHECK(m.at<float>(0, 1) == doctest::Approx(3.0));
}

TEST_CASE("temporal_blend: reset and a size change restart from the current frame") {
  Harness h;
  auto node = h.make(kTemporalBlendId, {{"alpha", "0.5"}});
  auto run = [&](int rows, int value) {
    return mat_of(h.run(*node, h.image(cv::Mat(rows, 4, CV_8UC1, cv::Scalar(value)),
                                       SACCADE_PIXEL_GRAY8))[0])
        .at<float>(0, 0);
  };
  CHECK(run(2, 100) == doctest::Approx(100));
  CHECK(run(2, 200) == doctest::Approx(150));
  node->reset();
  CHECK(run(2, 40) == doctest::Approx(40));
  CHECK(run(3, 80) == doctest::Approx(80));  // new size: restart
  CHECK(run(3, 0) == doctest::Approx(40));
  bool logged = false;
  for (const auto& line : h.logs) logged = logged || line.find("restarting") != std::string::npos;
  CHECK(logged);
}

TEST_CASE("temporal_blend: alpha is declared in [0, 1]") {
  Harness h;
  auto info = h.registry.find(kTemporalBlendId);
  REQUIRE(info);
  saccade::host::ParamValues values(*info->descriptor);
  CHECK(values.set("alpha", "1.5").find("out of range") != std::string::npos);
  CHECK(values.set("alpha", "1").empty());
}
