// Tests of saccade.laser.reflectance_image through the plugin ABI: the fixed full scale of each
// input format worked by hand, clipping, no reading = 0, GRAY8 rounding, and the per-scan
// percentile against numpy.percentile (run by /usr/bin/python3) and a hand case.
#include <saccade/test/harness.hpp>

#include <limits>
#include <sstream>

using namespace saccade::test;

namespace {
const char* kReflectanceId = "saccade.laser.reflectance_image";
const float kReflectanceNaN = std::numeric_limits<float>::quiet_NaN();
const float kReflectanceInf = std::numeric_limits<float>::infinity();
}  // namespace

TEST_CASE("reflectance_image: fixed full scale 1 for GRAY32F, clipped, no reading = 0") {
  Harness h;
  auto node = h.make(kReflectanceId);
  const cv::Mat r = (cv::Mat_<float>(1, 8) << 0.25f, 1.0f, 1.5f, 0.0f, kReflectanceNaN, -0.1f, kReflectanceInf, 0.6f);
  const cv::Mat expected = (cv::Mat_<float>(1, 8) << 0.25f, 1.0f, 1.0f, 0, 0, 0, 0, 0.6f);
  PacketRef out = h.run(*node, h.image(r, SACCADE_PIXEL_GRAY32F, 16))[0];
  REQUIRE(out.image()->format == SACCADE_PIXEL_GRAY32F);
  CHECK(count_differences(mat_of(out), expected, 1e-7) == 0);

  auto eight = h.make(kReflectanceId, {{"format", "gray8"}});
  // 0.25 * 255 = 63.75 -> 64; 0.6 * 255 = 153.
  const cv::Mat expected8 = (cv::Mat_<uint8_t>(1, 8) << 64, 255, 255, 0, 0, 0, 0, 153);
  PacketRef out8 = h.run(*eight, h.image(r, SACCADE_PIXEL_GRAY32F))[0];
  REQUIRE(out8.image()->format == SACCADE_PIXEL_GRAY8);
  CHECK(count_differences(mat_of(out8), expected8) == 0);
}

TEST_CASE("reflectance_image: the format's full scale for GRAY8 and GRAY16; full_scale") {
  Harness h;
  auto node = h.make(kReflectanceId);
  const cv::Mat g8 = (cv::Mat_<uint8_t>(1, 3) << 51, 255, 0);
  CHECK(count_differences(mat_of(h.run(*node, h.image(g8, SACCADE_PIXEL_GRAY8))[0]),
                          cv::Mat((cv::Mat_<float>(1, 3) << 0.2f, 1.0f, 0.0f)), 1e-7) == 0);
  const cv::Mat g16 = (cv::Mat_<uint16_t>(1, 3) << 13107, 65535, 0);
  CHECK(count_differences(mat_of(h.run(*node, h.image(g16, SACCADE_PIXEL_GRAY16))[0]),
                          cv::Mat((cv::Mat_<float>(1, 3) << 0.2f, 1.0f, 0.0f)), 1e-7) == 0);
  auto two = h.make(kReflectanceId, {{"full_scale", "2"}});
  const cv::Mat r = (cv::Mat_<float>(1, 3) << 0.5f, 2.0f, 3.0f);
  CHECK(count_differences(mat_of(h.run(*two, h.image(r, SACCADE_PIXEL_GRAY32F))[0]),
                          cv::Mat((cv::Mat_<float>(1, 3) << 0.25f, 1.0f, 1.0f)), 1e-7) == 0);
}

TEST_CASE("reflectance_image: percentile white level by hand, holes left out") {
  Harness h;
  auto node = h.make(kReflectanceId, {{"normalize", "percentile"}, {"percentile", "99"}});
  // Readings 1..100 (and three holes): numpy.percentile(1..100, 99) sits at index 0.99 * 99 =
  // 98.01 between 99 and 100: 99.01. So 50 -> 50 / 99.01, 100 -> 1 (clipped).
  cv::Mat r(1, 103, CV_32FC1);
  for (int k = 0; k < 100; ++k) r.at<float>(0, k) = float(k + 1);
  r.at<float>(0, 100) = 0.0f;
  r.at<float>(0, 101) = kReflectanceNaN;
  r.at<float>(0, 102) = -5.0f;
  const cv::Mat p = mat_of(h.run(*node, h.image(r, SACCADE_PIXEL_GRAY32F))[0]);
  CHECK(p.at<float>(0, 49) == doctest::Approx(50.0 / 99.01).epsilon(1e-6));
  CHECK(p.at<float>(0, 98) == doctest::Approx(99.0 / 99.01).epsilon(1e-6));
  CHECK(p.at<float>(0, 99) == 1.0f);
  CHECK(p.at<float>(0, 100) == 0.0f);
  CHECK(p.at<float>(0, 101) == 0.0f);
  CHECK(p.at<float>(0, 102) == 0.0f);

  // A scan without a single reading stays black.
  const cv::Mat none = cv::Mat::zeros(4, 5, CV_32FC1);
  CHECK(cv::countNonZero(mat_of(h.run(*node, h.image(none, SACCADE_PIXEL_GRAY32F))[0])) == 0);
}

TEST_CASE("reflectance_image: percentile of a random GRAY16 scan equals numpy.percentile") {
  Harness h;
  const fs::path dir = scratch_dir("reflectance_percentile");
  cv::Mat raw = random_mat(211, 361, CV_16UC1, 3);
  raw(cv::Rect(0, 0, 361, 20)).setTo(0);  // holes: a band without readings
  write_binary(dir / "raw.u16",
               std::vector<uint16_t>(raw.begin<uint16_t>(), raw.end<uint16_t>()));
  for (const char* q : {"95", "99.5", "50"}) {
    CAPTURE(q);
    std::ostringstream script;
    script << "import numpy as np\n"
           << "r = np.fromfile('raw.u16', dtype=np.uint16).astype(np.float64)\n"
           << "white = np.percentile(r[r > 0], " << q << ")\n"
           << "np.minimum(r / white, 1.0).astype(np.float32).tofile('expected.f32')\n";
    run_python(dir, script.str());
    const std::vector<float> expected = read_binary<float>(dir / "expected.f32");
    REQUIRE(expected.size() == raw.total());
    auto node = h.make(kReflectanceId, {{"normalize", "percentile"}, {"percentile", q}});
    const cv::Mat got = mat_of(h.run(*node, h.image(raw, SACCADE_PIXEL_GRAY16, 16))[0]);
    CHECK(count_differences(got, cv::Mat(expected, true).reshape(1, 211), 1e-6) == 0);
  }
}

TEST_CASE("reflectance_image: time per call (informative, not asserted)") {
  Harness h;
  for (const char* normalize : {"fixed", "percentile"}) {
    auto node = h.make(kReflectanceId, {{"normalize", normalize}});
    for (const cv::Size size : {cv::Size(361, 211), cv::Size(721, 420)}) {
      PacketRef in = h.image(random_mat(size.height, size.width, CV_32FC1, 4),
                             SACCADE_PIXEL_GRAY32F);
      const double us = cpu_us_per_call([&](int) { h.run(*node, in); });
      MESSAGE("GRAY32F " << size.width << "x" << size.height << ", " << std::string(normalize)
                         << ": " << us << " us per call");
    }
  }
}
