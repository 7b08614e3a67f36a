// Tests of saccade.drivers.bumblebee through the plugin ABI: both resolutions with the 66° model
// intrinsics, the calibration file checked against cv::stereoRectify of its own M/D/R/T, the
// stereo geometry (a patch of a wall at a known depth Z shifts by f·b/Z between the images,
// found by OpenCV's template matching), the file backend on image folders, and errors.
#include "test_scene.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <numbers>

using namespace saccade::test;

namespace {
const char* kId = "saccade.drivers.bumblebee";
}  // namespace

TEST_CASE("bumblebee sim: sizes, intrinsics, timestamps; the calibration agrees with OpenCV") {
  const fs::path dir = scratch_dir("bumblebee_sim");
  const std::string scene = write_test_scene(dir);
  for (auto [resolution, w, hgt] : {std::tuple{"640x480", 640, 480}, std::tuple{"320x240", 320, 240}}) {
    CAPTURE(resolution);
    Harness h;
    const fs::path calibration = dir / resolution / "stereo.yml";
    auto node = h.make(kId, {{"scene", scene}, {"resolution", resolution}, {"end", "0.07"},
                             {"calibration", calibration.string()}});
    const auto calls = run_all(*node);
    REQUIRE(calls.size() == 3);
    const double f = 0.5 * w / std::tan(33.0 * std::numbers::pi / 180);
    for (size_t i = 0; i < calls.size(); ++i)
      for (int side = 0; side < 2; ++side) {
        const saccade_image_t* im = calls[i][size_t(side)].image();
        REQUIRE(im);
        CHECK(im->width == uint32_t(w));
        CHECK(im->height == uint32_t(hgt));
        CHECK(im->format == SACCADE_PIXEL_BGR8);
        CHECK(im->intrinsics.fx == doctest::Approx(f));
        CHECK(im->intrinsics.cx == doctest::Approx(0.5 * (w - 1)));
        CHECK(calls[i][size_t(side)]->timestamp_ns == std::llround(i * 1e9 / 30));
      }
    CHECK(image_bytes(calls[0][0]) != image_bytes(calls[0][1]));

    cv::FileStorage fs(calibration.string(), cv::FileStorage::READ);
    REQUIRE(fs.isOpened());
    cv::Mat M1, D1, M2, D2, R, T, R1, R2, P1, P2, Q;
    fs["M1"] >> M1, fs["D1"] >> D1, fs["M2"] >> M2, fs["D2"] >> D2, fs["R"] >> R, fs["T"] >> T;
    fs["R1"] >> R1, fs["R2"] >> R2, fs["P1"] >> P1, fs["P2"] >> P2, fs["Q"] >> Q;
    CHECK(M1.at<double>(0, 0) == doctest::Approx(f));
    CHECK(cv::norm(T) == doctest::Approx(0.12));
    cv::Mat r1, r2, p1, p2, q;
    cv::stereoRectify(M1, D1, M2, D2, cv::Size(w, hgt), R, T, r1, r2, p1, p2, q,
                      cv::CALIB_ZERO_DISPARITY, 0);
    CHECK(cv::norm(r1, R1, cv::NORM_INF) < 1e-9);
    CHECK(cv::norm(r2, R2, cv::NORM_INF) < 1e-9);
    CHECK(cv::norm(p1, P1, cv::NORM_INF) < 1e-6);
    CHECK(cv::norm(p2, P2, cv::NORM_INF) < 1e-6);
    CHECK(cv::norm(q, Q, cv::NORM_INF) < 1e-6);
  }
}

TEST_CASE("bumblebee sim: the right image is the left one shifted by f·b/Z on a far wall") {
  const fs::path dir = scratch_dir("bumblebee_disparity");
  Harness h;
  auto node = h.make(kId, {{"scene", write_test_scene(dir)}, {"resolution", "320x240"},
                           {"end", "0.03"}, {"noise", "false"}});
  const auto calls = run_all(*node);
  REQUIRE(calls.size() == 1);
  cv::Mat left, right;
  cv::cvtColor(mat_of(calls[0][0]), left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(mat_of(calls[0][1]), right, cv::COLOR_BGR2GRAY);
  // The far wall (x = 8, robot at x = 0.5): Z = 7.5 m straight ahead, disparity f·0.12/7.5.
  const double f = 160.0 / std::tan(33.0 * std::numbers::pi / 180);
  const double expected = f * 0.12 / 7.5;
  // A patch of the wall between the crate (left) and the walker (right), below the ceiling
  // (which the camera at 1.3 m sees above row 77), matched along its rows by OpenCV.
  const cv::Rect patch(130, 85, 24, 16);
  // Search disparities 0..20 px, as a stereo matcher would.
  const int search = 20;
  const cv::Mat strip = right(cv::Rect(patch.x - search, patch.y, patch.width + search, patch.height));
  cv::Mat score;
  cv::matchTemplate(strip, left(patch), score, cv::TM_SQDIFF);
  cv::Point best;
  cv::minMaxLoc(score, nullptr, nullptr, &best, nullptr);
  CHECK(double(search - best.x) == doctest::Approx(expected).epsilon(0.5 / expected));
}

TEST_CASE("bumblebee file: image folders play back exactly; errors are clear") {
  const fs::path dir = scratch_dir("bumblebee_file");
  Harness h;
  auto sim = h.make(kId, {{"scene", write_test_scene(dir)}, {"resolution", "320x240"},
                          {"end", "0.07"}, {"calibration", (dir / "cal.yml").string()}});
  const auto calls = run_all(*sim);
  fs::create_directories(dir / "L");
  fs::create_directories(dir / "R");
  for (size_t i = 0; i < calls.size(); ++i) {
    const std::string name = std::to_string(i) + ".png";
    REQUIRE(cv::imwrite((dir / "L" / name).string(), mat_of(calls[i][0])));
    REQUIRE(cv::imwrite((dir / "R" / name).string(), mat_of(calls[i][1])));
  }
  auto file = h.make(kId, {{"backend", "file"}, {"left", (dir / "L").string()},
                           {"right", (dir / "R").string()}, {"calibration", (dir / "cal.yml").string()}});
  const auto played = run_all(*file);
  REQUIRE(played.size() == calls.size());
  for (size_t i = 0; i < played.size(); ++i) {
    CHECK(image_bytes(played[i][0]) == image_bytes(calls[i][0]));
    CHECK(image_bytes(played[i][1]) == image_bytes(calls[i][1]));
    CHECK(played[i][0].image()->intrinsics.fx == calls[i][0].image()->intrinsics.fx);
    CHECK(played[i][0]->timestamp_ns == calls[i][0]->timestamp_ns);
  }
  CHECK(contains(h.create_error(kId, {{"backend", "file"}}), "either params 'left' and 'right'"));
  write_text(dir / "bad.yml", "%YAML:1.0\n---\nfoo: 1\n");
  CHECK(contains(h.create_error(kId, {{"backend", "file"}, {"left", (dir / "L").string()},
                                      {"right", (dir / "R").string()},
                                      {"calibration", (dir / "bad.yml").string()}}),
                 "no 3x3 matrix 'M1'"));
}

TEST_CASE("bumblebee file: a side-by-side video is split into left and right halves") {
  const fs::path dir = scratch_dir("bumblebee_video");
  const fs::path video = dir / "pair.avi";
  // Left dark, right bright, each with a gradient: a swap or a misplaced split shows.
  cv::Mat left(48, 64, CV_8UC3), right(48, 64, CV_8UC3);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) {
      left.at<cv::Vec3b>(y, x) = cv::Vec3b(uchar(40 + x / 2), uchar(40 + y / 2), 40);
      right.at<cv::Vec3b>(y, x) = cv::Vec3b(200, uchar(180 + y / 3), uchar(170 + x / 3));
    }
  cv::Mat pair;
  cv::hconcat(left, right, pair);
  {
    cv::VideoWriter writer(video.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                           30, pair.size());
    REQUIRE(writer.isOpened());
    for (int k = 0; k < 3; ++k) writer.write(pair);
  }
  Harness h;
  auto node = h.make(kId, {{"backend", "file"}, {"video", video.string()}, {"fps", "15"}});
  const auto calls = run_all(*node);
  REQUIRE(calls.size() == 3);
  for (size_t i = 0; i < calls.size(); ++i) {
    const cv::Mat l = mat_of(calls[i][0]), r = mat_of(calls[i][1]);
    REQUIRE(l.size() == left.size());
    REQUIRE(r.size() == right.size());
    CHECK(cv::norm(l, left, cv::NORM_L1) / l.total() / 3 < 4.0);  // MJPG is lossy
    CHECK(cv::norm(r, right, cv::NORM_L1) / r.total() / 3 < 4.0);
    CHECK(calls[i][1]->timestamp_ns == std::llround(i * 1e9 / 15));
    // No calibration: the 66° model (at 640×480) scaled to 64 pixels wide.
    CHECK(calls[i][0].image()->intrinsics.fx == doctest::Approx(32.0 / std::tan(33.0 * std::numbers::pi / 180)));
  }
}
