// Tests of saccade.motion.mean_abs_diff through the plugin ABI: a moving square against a numpy
// box mean of |a - b| (mean_abs_diff_reference.py, run by /usr/bin/python3), the detection flag,
// first-frame and reset behaviour.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

using namespace saccade::test;

namespace {
const char* kMeanAbsDiffId = "saccade.motion.mean_abs_diff";

cv::Mat numpy_box_mean_abs_diff(const cv::Mat& a, const cv::Mat& b, int n) {
  cv::Mat fa, fb;
  a.convertTo(fa, CV_32F);
  b.convertTo(fb, CV_32F);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("saccade_mad_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [](const std::filesystem::path& p, const cv::Mat& m) {
    std::ofstream f(p, std::ios::binary);
    f.write(reinterpret_cast<const char*>(m.data), std::streamsize(m.total() * 4));
  };
  write(dir / "a.f32", fa);
  write(dir / "b.f32", fb);
  const std::string cmd = std::string("/usr/bin/python3 ") + SACCADE_MOTION_SOURCE_DIR +
                          "/mean_abs_diff_reference.py " + (dir / "a.f32").string() + " " +
                          (dir / "b.f32").string() + " " + std::to_string(a.rows) + " " +
                          std::to_string(a.cols) + " " + std::to_string(n) + " " +
                          (dir / "out.f32").string();
  REQUIRE_MESSAGE(std::system(cmd.c_str()) == 0, "failed: " << cmd);
  cv::Mat out(a.size(), CV_32FC1);
  std::ifstream f(dir / "out.f32", std::ios::binary);
  f.read(reinterpret_cast<char*>(out.data), std::streamsize(out.total() * 4));
  REQUIRE(f.gcount() == std::streamsize(out.total() * 4));
  std::filesystem::remove_all(dir);
  return out;
}

// A gray frame with a bright square at (x, y).
cv::Mat square_frame(int x, int y, int type = CV_8UC1) {
  cv::Mat m(48, 64, CV_8UC1, cv::Scalar(50));
  m(cv::Rect(x, y, 12, 12)).setTo(170);
  cv::Mat out;
  m.convertTo(out, type);
  return out;
}

double max_of(const cv::Mat& m) {
  double hi = 0;
  cv::minMaxLoc(m, nullptr, &hi);
  return hi;
}
}  // namespace

TEST_CASE("mean_abs_diff: a moving square equals numpy's box mean of |a - b|") {
  Harness h;
  struct Case {
    int type;
    int32_t format;
    int kernel;
  } cases[] = {{CV_8UC1, SACCADE_PIXEL_GRAY8, 7},
               {CV_32FC1, SACCADE_PIXEL_GRAY32F, 7},
               {CV_16UC1, SACCADE_PIXEL_GRAY16, 5}};
  for (const auto& c : cases) {
    CAPTURE(c.kernel);
    CAPTURE(c.format);
    auto node = h.make(kMeanAbsDiffId, {{"kernel", std::to_string(c.kernel)}});
    const cv::Mat a = square_frame(10, 8, c.type), b = square_frame(14, 10, c.type);
    h.run(*node, h.image(a, c.format, 16));
    auto outs = h.run(*node, h.image(b, c.format, 16));
    const cv::Mat motion = mat_of(outs[0]);
    const cv::Mat expected = numpy_box_mean_abs_diff(a, b, c.kernel);
    CHECK(count_differences(motion, expected, 1e-3) == 0);
    // Detected: the largest box mean (120 gray levels over most of a window) is above 8.
    const saccade_vector_t& v = *outs[1].vector();
    REQUIRE(v.count == 2);
    CHECK(v.data[0] == 1.0f);
    CHECK(v.data[1] == doctest::Approx(max_of(expected)).epsilon(1e-5));
    CHECK(std::string(v.names) == "detected");
    CHECK(std::string(v.names + SACCADE_NAME_SIZE) == "max");
  }
}

TEST_CASE("mean_abs_diff: float frames equal OpenCV's absdiff + boxFilter at any size") {
  // The GRAY32F path is written by hand (sliding column sums); OpenCV's filters are the peer,
  // on random frames in 0-255 with BORDER_REFLECT_101, from 1x1 up to 640x480.
  Harness h;
  for (const int kernel : {7, 3, 1}) {
    auto node = h.make(kMeanAbsDiffId, {{"kernel", std::to_string(kernel)}});
    for (const cv::Size size : {cv::Size(640, 480), cv::Size(61, 37), cv::Size(5, 3),
                                cv::Size(1, 1), cv::Size(2, 9)}) {
      CAPTURE(kernel);
      CAPTURE(size.width);
      CAPTURE(size.height);
      cv::Mat a = random_mat(size.height, size.width, CV_32FC1, 11) * 255.0;
      cv::Mat b = random_mat(size.height, size.width, CV_32FC1, 12) * 255.0;
      h.run(*node, h.image(a, SACCADE_PIXEL_GRAY32F));
      auto outs = h.run(*node, h.image(b, SACCADE_PIXEL_GRAY32F));
      cv::Mat difference, expected;
      cv::absdiff(b, a, difference);
      cv::boxFilter(difference, expected, CV_32F, cv::Size(kernel, kernel));
      CHECK(count_differences(mat_of(outs[0]), expected, 1e-3) == 0);
      double top = 0;
      cv::minMaxLoc(expected, nullptr, &top);
      CHECK(outs[1].vector()->data[1] == doctest::Approx(top).epsilon(1e-5));
      node->reset();
    }
  }
}

TEST_CASE("mean_abs_diff: the threshold decides detection") {
  Harness h;
  // A one-pixel change of 49 levels gives a box mean of exactly 1 around it.
  cv::Mat a(20, 20, CV_8UC1, cv::Scalar(100)), b = a.clone();
  b.at<uint8_t>(10, 10) = 149;
  auto low = h.make(kMeanAbsDiffId, {{"threshold", "0.99"}});
  auto high = h.make(kMeanAbsDiffId, {{"threshold", "1.0"}});  // strict: max must exceed it
  for (auto* node : {low.get(), high.get()}) {
    h.run(*node, h.image(a, SACCADE_PIXEL_GRAY8));
    auto outs = h.run(*node, h.image(b, SACCADE_PIXEL_GRAY8));
    CHECK(outs[1].vector()->data[1] == doctest::Approx(1.0));
    CHECK(outs[1].vector()->data[0] == (node == low.get() ? 1.0f : 0.0f));
    CHECK(mat_of(outs[0]).at<float>(7, 13) == doctest::Approx(1.0));
    CHECK(mat_of(outs[0]).at<float>(6, 13) == 0.0f);
  }
}

TEST_CASE("mean_abs_diff: first frame, reset and size changes give a zero map") {
  Harness h;
  auto node = h.make(kMeanAbsDiffId);
  const cv::Mat a = square_frame(10, 8), b = square_frame(20, 20);
  auto first = h.run(*node, h.image(b, SACCADE_PIXEL_GRAY8));
  REQUIRE(first.size() == 2);
  CHECK(mat_of(first[0]).size() == cv::Size(64, 48));
  CHECK(cv::countNonZero(mat_of(first[0])) == 0);
  CHECK(first[1].vector()->data[0] == 0.0f);
  CHECK(first[1].vector()->data[1] == 0.0f);

  CHECK(cv::countNonZero(mat_of(h.run(*node, h.image(a, SACCADE_PIXEL_GRAY8))[0])) > 0);
  node->reset();
  CHECK(cv::countNonZero(mat_of(h.run(*node, h.image(b, SACCADE_PIXEL_GRAY8))[0])) == 0);
  CHECK(cv::countNonZero(mat_of(h.run(*node, h.image(a, SACCADE_PIXEL_GRAY8))[0])) > 0);

  // A new size (or format) has no previous frame to compare with.
  cv::Mat bigger;
  cv::resize(a, bigger, cv::Size(128, 96));
  auto restarted = h.run(*node, h.image(bigger, SACCADE_PIXEL_GRAY8));
  CHECK(mat_of(restarted[0]).size() == cv::Size(128, 96));
  CHECK(cv::countNonZero(mat_of(restarted[0])) == 0);
  cv::Mat as_float;
  bigger.convertTo(as_float, CV_32F);
  CHECK(cv::countNonZero(mat_of(h.run(*node, h.image(as_float, SACCADE_PIXEL_GRAY32F))[0])) ==
        0);
  // Identical consecutive frames: no motion.
  auto still = h.run(*node, h.image(as_float, SACCADE_PIXEL_GRAY32F));
  CHECK(cv::countNonZero(mat_of(still[0])) == 0);
  CHECK(still[1].vector()->data[0] == 0.0f);
}

TEST_CASE("mean_abs_diff: an even kernel is refused with the param's name") {
  Harness h;
  try {
    h.make(kMeanAbsDiffId, {{"kernel", "6"}});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(std::string(e.what()).find("param 'kernel' = 6 must be odd") != std::string::npos);
  }
}

TEST_CASE("mean_abs_diff: time per call (informative, not asserted)") {
  Harness h;
  auto node = h.make(kMeanAbsDiffId);
  for (const cv::Size size : {cv::Size(64, 64), cv::Size(640, 480)}) {
    for (int type : {CV_8UC1, CV_32FC1}) {
      const int32_t format = type == CV_8UC1 ? SACCADE_PIXEL_GRAY8 : SACCADE_PIXEL_GRAY32F;
      cv::Mat a = random_mat(size.height, size.width, CV_8UC1, 1), b = random_mat(
                                                                      size.height, size.width,
                                                                      CV_8UC1, 2);
      a.convertTo(a, type);
      b.convertTo(b, type);
      PacketRef pa = h.image(a, format), pb = h.image(b, format);
      const double us = cpu_us_per_call([&](int i) { h.run(*node, i % 2 ? pa : pb); });
      MESSAGE(std::string(type == CV_8UC1 ? "GRAY8 " : "GRAY32F ")
              << size.width << "x" << size.height << ": " << us << " us per call");
    }
  }
}
