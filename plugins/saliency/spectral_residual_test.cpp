// Tests of saccade.saliency.spectral_residual through the plugin ABI: against a plain numpy
// implementation (spectral_residual_reference.py, run by /usr/bin/python3), against OpenCV
// contrib's StaticSaliencySpectralResidual, and hand-built cases (flat image, bright square).
#include <saccade/test/harness.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#ifdef SACCADE_HAVE_OPENCV_SALIENCY
#include <opencv2/saliency.hpp>
#endif

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

using namespace saccade::test;

namespace {
const char* kSpectralResidualId = "saccade.saliency.spectral_residual";
const std::string kScene = std::string(SACCADE_SOURCE_DIR) + "/configs/data/scene.png";
const char* kVideo = "/usr/share/doc/opencv-doc/examples/data/vtest.avi";

// The numpy reference's map for a square float image.
cv::Mat numpy_reference(const cv::Mat& gray, int mean_size = 3, int blur_size = 7,
                        const std::string& magnitude = "power") {
  REQUIRE(gray.type() == CV_32FC1);
  REQUIRE(gray.isContinuous());
  const auto dir = std::filesystem::temp_directory_path() /
                   ("saccade_sr_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto in = dir / "in.f32", out = dir / "out.f32";
  {
    std::ofstream f(in, std::ios::binary);
    f.write(reinterpret_cast<const char*>(gray.data), std::streamsize(gray.total() * 4));
  }
  const std::string cmd = std::string("/usr/bin/python3 ") + SACCADE_SALIENCY_SOURCE_DIR +
                          "/spectral_residual_reference.py " + in.string() + " " +
                          std::to_string(gray.rows) + " " + out.string() + " " +
                          std::to_string(mean_size) + " " + std::to_string(blur_size) + " " +
                          magnitude;
  REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0, "failed: " << cmd);
  cv::Mat ref(gray.size(), CV_32FC1);
  std::ifstream f(out, std::ios::binary);
  f.read(reinterpret_cast<char*>(ref.data), std::streamsize(ref.total() * 4));
  REQUIRE(f.gcount() == std::streamsize(ref.total() * 4));
  std::filesystem::remove_all(dir);
  return ref;
}

cv::Mat scene_gray64() {
  const cv::Mat bgr = cv::imread(kScene, cv::IMREAD_COLOR);
  REQUIRE_MESSAGE(!bgr.empty(), "cannot read " << kScene);
  cv::Mat gray, small, f;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  cv::resize(gray, small, cv::Size(64, 64), 0, 0, cv::INTER_LINEAR);
  small.convertTo(f, CV_32F);
  return f;
}

double max_abs_difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  double m = 0;
  cv::minMaxLoc(d, nullptr, &m);
  return m;
}
}  // namespace

TEST_CASE("spectral_residual: equals the numpy reference on a 64x64 input") {
  Harness h;
  cv::Mat smooth_noise = random_mat(64, 64, CV_32FC1, 3) * 255.0;
  cv::GaussianBlur(smooth_noise, smooth_noise, cv::Size(5, 5), 1.5);
  struct Case {
    const char* name;
    cv::Mat gray;
    int mean_size, blur_size;
    const char* magnitude;
  } cases[] = {{"scene", scene_gray64(), 3, 7, "power"},
               {"smooth noise", smooth_noise, 3, 7, "power"},
               {"scene, mean 5, blur 5", scene_gray64(), 5, 5, "power"},
               {"scene, amplitude", scene_gray64(), 3, 7, "amplitude"},
               {"smooth noise, amplitude", smooth_noise, 3, 7, "amplitude"}};
  for (const auto& c : cases) {
    const std::string name = c.name;
    CAPTURE(name);
    auto node = h.make(kSpectralResidualId, {{"mean_size", std::to_string(c.mean_size)},
                                             {"blur_size", std::to_string(c.blur_size)},
                                             {"magnitude", c.magnitude}});
    const cv::Mat map = mat_of(h.run(*node, h.image(c.gray, SACCADE_PIXEL_GRAY32F, 16))[0]);
    const cv::Mat ref = numpy_reference(c.gray, c.mean_size, c.blur_size, c.magnitude);
    const double r = correlation(map, ref), err = max_abs_difference(map, ref);
    MESSAGE(std::string(c.name) << ": correlation with numpy " << r << ", max abs error " << err);
    CHECK(r > 0.99);
    CHECK(err < 0.02);
  }
}

#ifdef SACCADE_HAVE_OPENCV_SALIENCY
namespace {
// OpenCV contrib's map (computed at 64x64 and returned at the input's size) back at 64x64.
cv::Mat opencv_saliency64(const cv::Mat& bgr) {
  auto sr = cv::saliency::StaticSaliencySpectralResidual::create();
  cv::Mat map, small;
  REQUIRE(sr->computeSaliency(bgr, map));
  cv::resize(map, small, cv::Size(64, 64), 0, 0, cv::INTER_AREA);
  return small;
}

void compare_with_opencv(Harness& h, const cv::Mat& bgr, const char* name) {
  auto node = h.make(kSpectralResidualId);
  const cv::Mat map = mat_of(h.run(*node, h.image(bgr, SACCADE_PIXEL_BGR8))[0]);
  REQUIRE(map.size() == cv::Size(64, 64));
  const double r = correlation(map, opencv_saliency64(bgr));
  MESSAGE(std::string(name) << " (" << bgr.cols << "x" << bgr.rows
               << "): correlation with cv::saliency::StaticSaliencySpectralResidual " << r);
  CHECK(r >= 0.9);
}
}  // namespace

TEST_CASE("spectral_residual: correlates with OpenCV contrib's spectral residual") {
  Harness h;
  const cv::Mat scene = cv::imread(kScene, cv::IMREAD_COLOR);
  REQUIRE_MESSAGE(!scene.empty(), "cannot read " << kScene);
  compare_with_opencv(h, scene, "scene.png");

  if (!std::filesystem::exists(kVideo)) {
    MESSAGE("skipped the video frame: " << kVideo << " is absent (Debian package opencv-doc)");
    return;
  }
  cv::VideoCapture video(kVideo, cv::CAP_FFMPEG);
  REQUIRE(video.isOpened());
  cv::Mat frame;
  for (int i = 0; i < 10; ++i) REQUIRE(video.read(frame));
  compare_with_opencv(h, frame, "vtest.avi frame 10");
}
#else
TEST_CASE("spectral_residual: correlates with OpenCV contrib's spectral residual") {
  MESSAGE("skipped: OpenCV's saliency module (opencv_contrib) was not found at build time");
}
#endif

TEST_CASE("spectral_residual: a flat image gives an all-zero map") {
  Harness h;
  auto node = h.make(kSpectralResidualId);
  const cv::Mat flat(80, 100, CV_8UC1, cv::Scalar(128));
  PacketRef out = h.run(*node, h.image(flat, SACCADE_PIXEL_GRAY8))[0];
  CHECK(out.image()->format == SACCADE_PIXEL_GRAY32F);
  CHECK(cv::countNonZero(mat_of(out)) == 0);

  // Nearly flat: standard deviation 0.005 against flat_epsilon 0.01, then 0.001.
  cv::Mat nearly(64, 64, CV_32FC1, cv::Scalar(0.5));
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) nearly.at<float>(y, x) += ((x + y) % 2 ? 0.005f : -0.005f);
  CHECK(cv::countNonZero(mat_of(h.run(*node, h.image(nearly, SACCADE_PIXEL_GRAY32F))[0])) == 0);
  auto sensitive = h.make(kSpectralResidualId, {{"flat_epsilon", "0.001"}});
  double max = 0;
  cv::minMaxLoc(mat_of(h.run(*sensitive, h.image(nearly, SACCADE_PIXEL_GRAY32F))[0]), nullptr,
                &max);
  CHECK(max == doctest::Approx(1.0));

  // A 1x1 image is flat too (the validator's smallest input).
  CHECK(cv::countNonZero(mat_of(h.run(
            *node, h.image(cv::Mat(1, 1, CV_8UC1, cv::Scalar(7)), SACCADE_PIXEL_GRAY8))[0])) ==
        0);
}

TEST_CASE("spectral_residual: a bright square on a uniform background is the salient spot") {
  Harness h;
  auto node = h.make(kSpectralResidualId);
  const cv::Rect squares[] = {{30, 20, 13, 13}, {5, 40, 9, 9}, {44, 6, 15, 11}};
  for (const cv::Rect& sq : squares) {
    CAPTURE(sq);
    cv::Mat img(64, 64, CV_8UC1, cv::Scalar(60));
    img(sq).setTo(200);
    const cv::Mat map = mat_of(h.run(*node, h.image(img, SACCADE_PIXEL_GRAY8))[0]);
    cv::Point peak;
    cv::minMaxLoc(map, nullptr, nullptr, nullptr, &peak);
    // The 7x7 post-filter may move the peak onto the square's outline: allow 2 px around it.
    const cv::Rect around(sq.x - 2, sq.y - 2, sq.width + 4, sq.height + 4);
    CHECK(around.contains(peak));
    cv::Mat outside(64, 64, CV_8UC1, cv::Scalar(255));
    outside(around).setTo(0);
    CHECK(cv::mean(map(sq))[0] > 2.0 * cv::mean(map, outside)[0]);
  }
}

TEST_CASE("spectral_residual: output size, range and normalization modes") {
  Harness h;
  const cv::Mat bgr = cv::imread(kScene, cv::IMREAD_COLOR);
  REQUIRE(!bgr.empty());
  auto minmax = h.make(kSpectralResidualId, {{"size", "32"}});
  auto by_max = h.make(kSpectralResidualId, {{"size", "32"}, {"normalize", "max"}});
  auto area = h.make(kSpectralResidualId, {{"size", "32"}, {"interpolation", "area"}});
  for (auto* node : {minmax.get(), by_max.get(), area.get()}) {
    const cv::Mat map = mat_of(h.run(*node, h.image(bgr, SACCADE_PIXEL_BGR8, 8))[0]);
    REQUIRE(map.size() == cv::Size(32, 32));
    double lo = 0, hi = 0;
    cv::minMaxLoc(map, &lo, &hi);
    CHECK(hi == doctest::Approx(1.0));
    CHECK(lo >= 0.0);
    if (node == minmax.get()) CHECK(lo == 0.0);
    if (node == by_max.get()) CHECK(lo > 0.0);  // |IDFT|^2 blurred is positive everywhere
  }
  // Gray and color paths agree: BGR is resized, then converted (same as converting first up
  // to rounding).
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  const cv::Mat from_gray = mat_of(h.run(*minmax, h.image(gray, SACCADE_PIXEL_GRAY8))[0]);
  const cv::Mat from_bgr = mat_of(h.run(*minmax, h.image(bgr, SACCADE_PIXEL_BGR8))[0]);
  CHECK(correlation(from_gray, from_bgr) > 0.98);
}

TEST_CASE("spectral_residual: even filter sizes are refused with the param's name") {
  Harness h;
  for (const char* param : {"mean_size", "blur_size"}) {
    try {
      h.make(kSpectralResidualId, {{param, "4"}});
      FAIL("expected an error for " << param);
    } catch (const saccade::host::NodeError& e) {
      CHECK(std::string(e.what()).find(std::string("param '") + param + "' = 4 must be odd") !=
            std::string::npos);
    }
  }
}

TEST_CASE("spectral_residual: time per call (informative, not asserted)") {
  Harness h;
  auto node = h.make(kSpectralResidualId);
  cv::Mat vga;
  cv::resize(cv::imread(kScene, cv::IMREAD_GRAYSCALE), vga, cv::Size(640, 480));
  cv::Mat small;
  cv::resize(vga, small, cv::Size(64, 64));
  for (const cv::Mat* img : {&small, &vga}) {
    PacketRef in = h.image(*img, SACCADE_PIXEL_GRAY8);
    const double us = cpu_us_per_call([&](int) { h.run(*node, in); });
    MESSAGE("GRAY8 " << img->cols << "x" << img->rows << ": " << us << " us per call");
  }
}
