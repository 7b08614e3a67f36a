// saccade.stereo.disparity against OpenCV's own StereoSGBM / StereoBM with the same params (on
// OpenCV's aloe pair when opencv-doc is installed, else on a synthetic pair), against a
// hand-made pair with a known constant shift, and its refusals.
#include <saccade/test/harness.hpp>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <vector>

using namespace saccade::test;

namespace {

constexpr const char* kId = "saccade.stereo.disparity";

// A random texture smoothed to blobs a few pixels wide, and the same scene seen from a camera
// `shift` pixels to the right: right(x) = left(x + shift).
std::pair<cv::Mat, cv::Mat> shifted_pair(int width, int height, int shift) {
  cv::Mat wide = random_mat(height, width + shift, CV_8UC1, 7);
  cv::GaussianBlur(wide, wide, cv::Size(3, 3), 0.8);
  cv::Mat left = wide.colRange(0, width).clone();
  cv::Mat right = wide.colRange(shift, width + shift).clone();
  return {left, right};
}

// OpenCV's disparity converted as the node documents it: px, 0 where OpenCV marks none.
cv::Mat reference(const cv::Ptr<cv::StereoMatcher>& m, const cv::Mat& l, const cv::Mat& r) {
  cv::Mat raw, out;
  m->compute(l, r, raw);
  raw.convertTo(out, CV_32F, 1.0 / 16.0);
  out.setTo(0.0f, raw <= 0);
  return out;
}

std::pair<cv::Mat, cv::Mat> test_pair() {
  const std::string dir = "/usr/share/doc/opencv-doc/examples/data/";
  cv::Mat l = cv::imread(dir + "aloeL.jpg", cv::IMREAD_GRAYSCALE);
  cv::Mat r = cv::imread(dir + "aloeR.jpg", cv::IMREAD_GRAYSCALE);
  if (l.empty() || r.empty()) return shifted_pair(320, 240, 9);
  cv::resize(l, l, cv::Size(320, 278), 0, 0, cv::INTER_AREA);
  cv::resize(r, r, cv::Size(320, 278), 0, 0, cv::INTER_AREA);
  return {l, r};
}

}  // namespace

TEST_CASE("disparity: sgbm equals cv::StereoSGBM with the same params") {
  Harness h;
  auto [l, r] = test_pair();
  auto node = h.make(kId, {{"num_disparities", "32"}, {"block_size", "7"}, {"p1", "200"},
                           {"p2", "1600"}, {"uniqueness_ratio", "5"}, {"mode", "sgbm_3way"}});
  const cv::Mat got = mat_of(h.run(*node, {h.image(l, SACCADE_PIXEL_GRAY8, 64),
                                           h.image(r, SACCADE_PIXEL_GRAY8)})[0]);
  auto sgbm = cv::StereoSGBM::create(0, 32, 7, 200, 1600, 1, 31, 5, 100, 2,
                                     cv::StereoSGBM::MODE_SGBM_3WAY);
  const cv::Mat want = reference(sgbm, l, r);
  CHECK(count_differences(got, want) == 0);
  CHECK(cv::countNonZero(want) > l.total() / 2);  // the comparison is not on an empty map
}

TEST_CASE("disparity: bm equals cv::StereoBM with the same params") {
  Harness h;
  auto [l, r] = test_pair();
  auto node = h.make(kId, {{"algorithm", "bm"}, {"num_disparities", "48"}, {"block_size", "11"},
                           {"texture_threshold", "5"}, {"pre_filter_cap", "40"}});
  const cv::Mat got = mat_of(h.run(*node, {h.image(l, SACCADE_PIXEL_GRAY8),
                                           h.image(r, SACCADE_PIXEL_GRAY8)})[0]);
  auto bm = cv::StereoBM::create(48, 11);
  bm->setTextureThreshold(5);
  bm->setPreFilterCap(40);
  bm->setUniquenessRatio(10);
  bm->setSpeckleWindowSize(100);
  bm->setSpeckleRange(2);
  bm->setDisp12MaxDiff(-1);  // the node's bm runs without the left-right check
  const cv::Mat want = reference(bm, l, r);
  CHECK(count_differences(got, want) == 0);
  // Deterministic: a fresh instance on the same pair gives the same disparities.
  auto again = h.make(kId, {{"algorithm", "bm"}, {"num_disparities", "48"}, {"block_size", "11"},
                            {"texture_threshold", "5"}, {"pre_filter_cap", "40"}});
  CHECK(count_differences(mat_of(h.run(*again, {h.image(l, SACCADE_PIXEL_GRAY8),
                                               h.image(r, SACCADE_PIXEL_GRAY8)})[0]),
                          got) == 0);
  CHECK(cv::countNonZero(want) > l.total() / 4);
}

TEST_CASE("disparity: a pair shifted by 9 px gives 9 px; the left border has none") {
  Harness h;
  auto [l, r] = shifted_pair(160, 120, 9);
  for (std::string algorithm : {"sgbm", "bm"}) {
    CAPTURE(algorithm);
    auto node = h.make(kId, {{"algorithm", algorithm}, {"num_disparities", "32"}});
    const cv::Mat d = mat_of(h.run(*node, {h.image(l, SACCADE_PIXEL_GRAY8),
                                           h.image(r, SACCADE_PIXEL_GRAY8)})[0]);
    // Interior pixels with a full search range: within a quarter pixel of 9 on almost all of
    // them (the sub-pixel fit of the matching cost is not exact).
    const cv::Mat interior = d(cv::Rect(40, 10, 110, 100));
    const int good = cv::countNonZero(cv::abs(interior - 9.0f) <= 0.25f);
    CHECK(good > 0.95 * interior.total());
    // Columns left of num_disparities cannot be matched: 0 (the documented "none").
    CHECK(cv::countNonZero(d.colRange(0, 20)) == 0);
  }
}

TEST_CASE("disparity: pad_left gives the left border the disparities it can have") {
  Harness h;
  auto [l, r] = shifted_pair(160, 120, 9);
  for (std::string algorithm : {"sgbm", "bm"}) {
    CAPTURE(algorithm);
    auto plain = h.make(kId, {{"algorithm", algorithm}, {"num_disparities", "32"}});
    auto padded = h.make(kId, {{"algorithm", algorithm}, {"num_disparities", "32"},
                               {"pad_left", "true"}});
    const std::vector<PacketRef> in = {h.image(l, SACCADE_PIXEL_GRAY8),
                                       h.image(r, SACCADE_PIXEL_GRAY8)};
    const cv::Mat d = mat_of(h.run(*padded, in)[0]);
    const cv::Mat without = mat_of(h.run(*plain, in)[0]);
    REQUIRE(d.size() == l.size());
    // Columns 12..31, which the plain matcher leaves empty, now hold the true 9 px (the first
    // columns lose the block's half and the shift itself: right(x - 9) exists from x = 9 on).
    CHECK(cv::countNonZero(without.colRange(12, 32)) == 0);
    const cv::Mat border = d(cv::Rect(12, 10, 20, 100));
    CHECK(cv::countNonZero(cv::abs(border - 9.0f) <= 0.25f) > 0.9 * border.total());
    // Nothing in a column x exceeds x: such a match would lie in the padding.
    for (int x = 0; x < 32; ++x) {
      double lo = 0, hi = 0;
      cv::minMaxLoc(d.col(x), &lo, &hi);
      CHECK_MESSAGE(hi <= x, "column " << x << " has disparity " << hi);
    }
    // Away from the border the padding changes (almost) nothing.
    const cv::Mat a = d(cv::Rect(64, 10, 90, 100)), b = without(cv::Rect(64, 10, 90, 100));
    CHECK(cv::countNonZero(cv::abs(a - b) > 0.25f) < 0.01 * a.total());
  }
}

TEST_CASE("disparity: color inputs are matched as their gray conversion; intrinsics copied") {
  Harness h;
  auto [l, r] = shifted_pair(96, 64, 5);
  cv::Mat lc, rc;
  cv::cvtColor(l, lc, cv::COLOR_GRAY2BGR);
  cv::cvtColor(r, rc, cv::COLOR_GRAY2BGR);
  lc.col(50) = cv::Scalar(200, 10, 90);
  rc.col(45) = cv::Scalar(200, 10, 90);
  cv::Mat lg, rg;
  cv::cvtColor(lc, lg, cv::COLOR_BGR2GRAY);
  cv::cvtColor(rc, rg, cv::COLOR_BGR2GRAY);
  auto node = h.make(kId, {{"num_disparities", "16"}});
  auto left = h.image(lc, SACCADE_PIXEL_BGR8);
  left.image()->has_intrinsics = 1;
  left.image()->intrinsics = {100.0, 101.0, 47.5, 31.5};
  auto out = h.run(*node, {left, h.image(rc, SACCADE_PIXEL_BGR8)})[0];
  auto gray = h.make(kId, {{"num_disparities", "16"}});
  const cv::Mat want = mat_of(h.run(*gray, {h.image(lg, SACCADE_PIXEL_GRAY8),
                                            h.image(rg, SACCADE_PIXEL_GRAY8)})[0]);
  CHECK(count_differences(mat_of(out), want) == 0);
  REQUIRE(out.image()->has_intrinsics);
  CHECK(out.image()->intrinsics.fy == 101.0);
  CHECK(out.image()->intrinsics.cx == 47.5);
}

TEST_CASE("disparity: bad params and inputs are refused naming them") {
  Harness h;
  CHECK(contains(h.create_error(kId, {{"num_disparities", "40"}}),
                 "'num_disparities' = 40: must be a multiple of 16"));
  CHECK(contains(h.create_error(kId, {{"block_size", "4"}}), "'block_size' = 4: must be odd"));
  CHECK(contains(h.create_error(kId, {{"algorithm", "bm"}, {"block_size", "3"}}),
                 "at least 5 with algorithm 'bm'"));
  CHECK(contains(h.create_error(kId, {{"p1", "500"}, {"p2", "400"}}),
                 "'p2' = 400 must exceed param 'p1' = 500"));
  CHECK(contains(h.create_error(kId, {{"pre_filter_size", "8"}}), "'pre_filter_size' = 8"));

  auto node = h.make(kId);
  std::string message;
  try {
    h.run(*node, {h.image(cv::Mat(20, 30, CV_8UC1, cv::Scalar(1)), SACCADE_PIXEL_GRAY8),
                  h.image(cv::Mat(20, 31, CV_8UC1, cv::Scalar(1)), SACCADE_PIXEL_GRAY8)});
  } catch (const saccade::host::NodeError& e) {
    message = e.what();
  }
  CHECK(contains(message, "'left' (30x20 GRAY8) and 'right' (31x20 GRAY8)"));
}
