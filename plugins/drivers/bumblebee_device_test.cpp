// Tests of saccade.drivers.bumblebee's device path without a camera. The conversion of a
// camera frame: interleaved 16-bit frames synthesized from the sim backend's stereo pair go
// through the real dc1394_deinterlace_stereo_frames (MONO16: the sim's gray images come back
// byte for byte, the halves swapping with left_is_first), Bayer demosaicing (RAW16 mosaics of
// the sim's color images, per filter pattern: a flat color comes back exactly, the scene
// closely, and much worse with the wrong pattern), and rectification (a calibration from
// cv::stereoRectify gives what cv::remap with cv::initUndistortRectifyMap gives; the same from
// M D R T alone; the sim's own calibration is the identity). Through the plugin: with no
// camera, start fails with one clear line; bad params and calibration files are refused.
#include "device/dc1394_camera.hpp"
#include "test_scene.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <cstring>

using namespace saccade::test;
using saccade::device::BayerPattern;
using saccade::device::StereoRectifier;
using saccade::device::StereoSplitter;

namespace {

const char* kBumblebeeDeviceId = "saccade.drivers.bumblebee";

// The sim backend's first stereo pair at 320x240, noise off (BGR8), and its calibration file.
struct bb_SimPair {
  cv::Mat left, right;
  std::string calibration;
};
bb_SimPair bb_sim_pair(const fs::path& dir) {
  Harness h;
  bb_SimPair p;
  p.calibration = (dir / "sim_stereo.yml").string();
  auto node = h.make(kBumblebeeDeviceId, {{"scene", write_test_scene(dir)}, {"resolution", "320x240"},
                                          {"end", "0.03"}, {"noise", "false"},
                                          {"calibration", p.calibration}});
  const auto calls = run_all(*node);
  REQUIRE(calls.size() == 1);
  p.left = mat_of(calls[0][0]).clone();
  p.right = mat_of(calls[0][1]).clone();
  return p;
}

// The camera's 16-bit pixels: byte 2k of the buffer from `first`, byte 2k + 1 from `second`.
std::vector<uint8_t> bb_interleave(const cv::Mat& first, const cv::Mat& second) {
  REQUIRE(first.type() == CV_8UC1);
  REQUIRE(second.size() == first.size());
  std::vector<uint8_t> bytes(first.total() * 2);
  for (int y = 0; y < first.rows; ++y)
    for (int x = 0; x < first.cols; ++x) {
      const size_t k = size_t(y) * first.cols + x;
      bytes[2 * k] = first.at<uint8_t>(y, x);
      bytes[2 * k + 1] = second.at<uint8_t>(y, x);
    }
  return bytes;
}

dc1394video_frame_t bb_frame_of(std::vector<uint8_t>& bytes, int width, int height,
                             dc1394color_coding_t coding) {
  dc1394video_frame_t f;
  std::memset(&f, 0, sizeof f);
  f.image = bytes.data();
  f.size[0] = uint32_t(width);
  f.size[1] = uint32_t(height);
  f.color_coding = coding;
  f.data_depth = 16;
  f.stride = uint32_t(width) * 2;
  f.image_bytes = uint32_t(bytes.size());
  f.total_bytes = bytes.size();
  return f;
}

// A Bayer mosaic of a BGR image: pixel (y, x) keeps the channel the pattern names at
// (y mod 2, x mod 2), the pattern read row by row ("RGGB": R G on even rows, G B on odd ones).
cv::Mat bb_mosaic(const cv::Mat& bgr, const std::string& pattern) {
  cv::Mat m(bgr.size(), CV_8UC1);
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const char c = pattern[size_t((y % 2) * 2 + (x % 2))];
      const int channel = c == 'B' ? 0 : c == 'G' ? 1 : 2;
      m.at<uint8_t>(y, x) = bgr.at<cv::Vec3b>(y, x)[channel];
    }
  return m;
}

double bb_mean_abs(const cv::Mat& a, const cv::Mat& b, int border) {
  const cv::Rect inner(border, border, a.cols - 2 * border, a.rows - 2 * border);
  return cv::norm(a(inner), b(inner), cv::NORM_L1) / double(inner.area() * a.channels());
}

bool bb_same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

bool bb_one_line(const std::string& s) { return s.find('\n') == std::string::npos; }

}  // namespace

TEST_CASE("bumblebee conversion: MONO16 frames of the sim's pair deinterlace to its gray images") {
  const fs::path dir = scratch_dir("bumblebee_device_mono");
  const bb_SimPair sim = bb_sim_pair(dir);
  cv::Mat gray_left, gray_right;
  cv::cvtColor(sim.left, gray_left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(sim.right, gray_right, cv::COLOR_BGR2GRAY);
  cv::Mat expect_left, expect_right;
  cv::cvtColor(gray_left, expect_left, cv::COLOR_GRAY2BGR);
  cv::cvtColor(gray_right, expect_right, cv::COLOR_GRAY2BGR);

  // A Bumblebee2 in its default byte order: the right camera's byte first.
  std::vector<uint8_t> bytes = bb_interleave(gray_right, gray_left);
  dc1394video_frame_t frame = bb_frame_of(bytes, 320, 240, DC1394_COLOR_CODING_MONO16);
  StereoSplitter splitter;
  cv::Mat left, right;
  splitter.split(frame, /*left_is_first=*/false, BayerPattern::none, left, right);
  CHECK(bb_same(left, expect_left));
  CHECK(bb_same(right, expect_right));
  // The other byte order names the halves the other way round.
  splitter.split(frame, /*left_is_first=*/true, BayerPattern::none, left, right);
  CHECK(bb_same(left, expect_right));
  CHECK(bb_same(right, expect_left));
  // The buffer libdc1394 allocated is reused for a smaller frame.
  const cv::Mat small_left = gray_left(cv::Rect(0, 0, 64, 48)).clone();
  const cv::Mat small_right = gray_right(cv::Rect(0, 0, 64, 48)).clone();
  std::vector<uint8_t> small = bb_interleave(small_right, small_left);
  dc1394video_frame_t small_frame = bb_frame_of(small, 64, 48, DC1394_COLOR_CODING_MONO16);
  splitter.split(small_frame, false, BayerPattern::none, left, right);
  cv::Mat small_expect;
  cv::cvtColor(small_left, small_expect, cv::COLOR_GRAY2BGR);
  CHECK(bb_same(left, small_expect));
  // Not a 16-bit stereo frame: refused, naming the coding.
  dc1394video_frame_t rgb = bb_frame_of(bytes, 320, 240, DC1394_COLOR_CODING_RGB8);
  CHECK_THROWS_WITH_AS(splitter.split(rgb, false, BayerPattern::none, left, right),
                       doctest::Contains("a frame in RGB8: expected MONO16 or RAW16"), std::runtime_error);
}

TEST_CASE("bumblebee conversion: RAW16 Bayer mosaics demosaic per filter pattern") {
  const fs::path dir = scratch_dir("bumblebee_device_bayer");
  const bb_SimPair sim = bb_sim_pair(dir);
  const cv::Mat flat(48, 64, CV_8UC3, cv::Scalar(30, 120, 220));
  const std::vector<std::pair<std::string, BayerPattern>> patterns = {
      {"RGGB", BayerPattern::rggb}, {"GBRG", BayerPattern::gbrg},
      {"GRBG", BayerPattern::grbg}, {"BGGR", BayerPattern::bggr}};
  // The pattern with red and blue exchanged.
  auto swapped = [](BayerPattern p) {
    switch (p) {
      case BayerPattern::rggb: return BayerPattern::bggr;
      case BayerPattern::bggr: return BayerPattern::rggb;
      case BayerPattern::gbrg: return BayerPattern::grbg;
      default: return BayerPattern::gbrg;
    }
  };
  StereoSplitter splitter;
  cv::Mat left, right;
  for (const auto& [name, pattern] : patterns) {
    CAPTURE(name);
    CHECK(saccade::device::parse_bayer(name) == pattern);
    // A flat color: every interpolation gives it back exactly (away from the border).
    std::vector<uint8_t> flat_bytes = bb_interleave(bb_mosaic(flat, name), bb_mosaic(flat, name));
    dc1394video_frame_t flat_frame = bb_frame_of(flat_bytes, 64, 48, DC1394_COLOR_CODING_RAW16);
    splitter.split(flat_frame, false, pattern, left, right);
    CHECK(bb_mean_abs(left, flat, 3) == 0.0);
    CHECK(left.at<cv::Vec3b>(20, 20) == cv::Vec3b(30, 120, 220));

    std::vector<uint8_t> bytes = bb_interleave(bb_mosaic(sim.right, name), bb_mosaic(sim.left, name));
    dc1394video_frame_t frame = bb_frame_of(bytes, 320, 240, DC1394_COLOR_CODING_RAW16);
    splitter.split(frame, false, pattern, left, right);
    const double error_left = bb_mean_abs(left, sim.left, 3), error_right = bb_mean_abs(right, sim.right, 3);
    splitter.split(frame, false, swapped(pattern), left, right);
    const double wrong = bb_mean_abs(left, sim.left, 3);
    CAPTURE(error_left);
    CAPTURE(error_right);
    CAPTURE(wrong);
    CHECK(error_left < 6.0);
    CHECK(error_right < 6.0);
    CHECK(wrong > 3 * error_left);
  }
  CHECK(!saccade::device::parse_bayer("RGBG"));
  CHECK(saccade::device::parse_bayer("none") == BayerPattern::none);
}

TEST_CASE("bumblebee conversion: rectification from an OpenCV stereo calibration") {
  const fs::path dir = scratch_dir("bumblebee_device_rectify");
  const bb_SimPair sim = bb_sim_pair(dir);
  const cv::Size size(320, 240);
  const cv::Mat M1 = (cv::Mat_<double>(3, 3) << 262, 0, 163.5, 0, 261, 118.2, 0, 0, 1);
  const cv::Mat M2 = (cv::Mat_<double>(3, 3) << 258, 0, 157.1, 0, 259, 121.4, 0, 0, 1);
  const cv::Mat D1 = (cv::Mat_<double>(1, 5) << -0.12, 0.05, 0.001, -0.002, 0);
  const cv::Mat D2 = (cv::Mat_<double>(1, 5) << -0.09, 0.02, -0.001, 0.001, 0);
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.004), R);
  const cv::Mat T = (cv::Mat_<double>(3, 1) << -0.12, 0.002, 0.001);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(M1, D1, M2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0);
  const fs::path full = dir / "stereo.yml", short_form = dir / "stereo_rt.yml";
  {
    cv::FileStorage fs(full.string(), cv::FileStorage::WRITE);
    fs << "image_width" << size.width << "image_height" << size.height << "M1" << M1 << "D1" << D1
       << "M2" << M2 << "D2" << D2 << "R" << R << "T" << T << "R1" << R1 << "R2" << R2 << "P1" << P1
       << "P2" << P2 << "Q" << Q;
    cv::FileStorage fs2(short_form.string(), cv::FileStorage::WRITE);
    fs2 << "M1" << M1 << "D1" << D1 << "M2" << M2 << "D2" << D2 << "R" << R << "T" << T;
  }
  cv::Mat map_x, map_y, expect_left, expect_right;
  cv::initUndistortRectifyMap(M1, D1, R1, P1, size, CV_32FC1, map_x, map_y);
  cv::remap(sim.left, expect_left, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::initUndistortRectifyMap(M2, D2, R2, P2, size, CV_32FC1, map_x, map_y);
  cv::remap(sim.right, expect_right, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  REQUIRE(!bb_same(expect_left, sim.left));

  const StereoRectifier r = StereoRectifier::load(full.string(), cv::Size(), "test");
  CHECK(!r.identity());
  CHECK(r.size() == size);
  CHECK(cv::norm(r.camera_matrix(), P1(cv::Rect(0, 0, 3, 3)), cv::NORM_INF) < 1e-12);
  cv::Mat left, right;
  r.rectify(sim.left, sim.right, left, right);
  CHECK(bb_same(left, expect_left));
  CHECK(bb_same(right, expect_right));

  // R and T only (and the image size from the caller): cv::stereoRectify gives the rest.
  const StereoRectifier from_rt = StereoRectifier::load(short_form.string(), size, "test");
  from_rt.rectify(sim.left, sim.right, left, right);
  CHECK(bb_same(left, expect_left));
  CHECK(bb_same(right, expect_right));

  // The whole path: a MONO16 frame of the sim's gray pair, deinterlaced, then rectified.
  cv::Mat gray_left, gray_right, gray_expect;
  cv::cvtColor(sim.left, gray_left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(sim.right, gray_right, cv::COLOR_BGR2GRAY);
  std::vector<uint8_t> bytes = bb_interleave(gray_right, gray_left);
  dc1394video_frame_t frame = bb_frame_of(bytes, 320, 240, DC1394_COLOR_CODING_MONO16);
  StereoSplitter splitter;
  cv::Mat split_left, split_right;
  splitter.split(frame, false, BayerPattern::none, split_left, split_right);
  r.rectify(split_left, split_right, left, right);
  cv::initUndistortRectifyMap(M1, D1, R1, P1, size, CV_32FC1, map_x, map_y);
  cv::Mat gray_bgr;
  cv::cvtColor(gray_left, gray_bgr, cv::COLOR_GRAY2BGR);
  cv::remap(gray_bgr, gray_expect, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  CHECK(bb_same(left, gray_expect));

  // The sim backend's calibration (rectified already): the identity, images pass unchanged.
  const StereoRectifier identity = StereoRectifier::load(sim.calibration, cv::Size(), "test");
  CHECK(identity.identity());
  identity.rectify(sim.left, sim.right, left, right);
  CHECK(bb_same(left, sim.left));
  CHECK(bb_same(right, sim.right));

  // Images of another size than the calibration's, and files lacking keys.
  const cv::Mat big(480, 640, CV_8UC3, cv::Scalar::all(0));
  CHECK_THROWS_WITH_AS(r.rectify(big, big, left, right),
                       "images of 640x480 but the calibration is for 320x240", std::runtime_error);
  const fs::path partial = dir / "partial.yml";
  {
    cv::FileStorage fs(partial.string(), cv::FileStorage::WRITE);
    fs << "M1" << M1;
  }
  const std::string lacks = "node: calibration '" + partial.string() +
                            "': lacks M2 (3x3) D1 D2 (expected the keys of OpenCV's stereo_calib: "
                            "M1 D1 M2 D2 and R1 R2 P1 P2, or R T)";
  CHECK_THROWS_WITH_AS(StereoRectifier::load(partial.string(), size, "node"),
                       doctest::Contains(lacks.c_str()), std::runtime_error);
  const fs::path no_rt = dir / "no_rt.yml";
  {
    cv::FileStorage fs(no_rt.string(), cv::FileStorage::WRITE);
    fs << "M1" << M1 << "D1" << D1 << "M2" << M2 << "D2" << D2;
  }
  CHECK_THROWS_WITH_AS(StereoRectifier::load(no_rt.string(), size, "node"),
                       doctest::Contains("has neither R1 R2 P1 P2"), std::runtime_error);
}

TEST_CASE("bumblebee device: without a camera, start fails with one clear line; bad params") {
  const fs::path dir = scratch_dir("bumblebee_device_errors");
  Harness h;
  const std::string none = h.create_error(kBumblebeeDeviceId, {{"backend", "device"}});
  CAPTURE(none);
  CHECK(contains(none, "saccade.drivers.bumblebee: backend 'device': "));
  CHECK((contains(none, "no IEEE 1394 camera found (") ||
         contains(none, "libdc1394 finds no IEEE 1394 support (dc1394_new failed)")));
  CHECK(contains(none, "(docs/drivers.md)"));
  CHECK(bb_one_line(none));
  CHECK(contains(h.create_error(kBumblebeeDeviceId, {{"backend", "device"}, {"guid", "bumblebee"}}),
                 "guid 'bumblebee' is not a number (hex 0x00b09d01006fb1bd or decimal)"));
  CHECK(contains(h.create_error(kBumblebeeDeviceId, {{"backend", "device"}, {"calibration", (dir / "none.yml").string()}}),
                 "calibration '" + (dir / "none.yml").string() + "': cannot open it"));
  // A GUID that is a number passes the params; without a camera start fails the same way.
  CHECK(contains(h.create_error(kBumblebeeDeviceId, {{"backend", "device"}, {"guid", "0x00b09d01006fb1bd"}}),
                 "saccade.drivers.bumblebee: backend 'device': "));
}
