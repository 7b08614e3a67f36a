// Tests of saccade.saliency.center_surround through the plugin ABI: against an independent
// numpy implementation (bilas_reference.py: binomial pyramid with numpy.pad, box means from an
// integral image, bilinear interpolation by hand, float64) run by /usr/bin/python3; a bright
// dot gives on_off > 0 and off_on == 0 on it and a dark dot the reverse; the pop-out premise
// of the paper's Fig. 5 (one white square among five black ones of equal contrast: in abs mode
// six equal peaks, with on/off apart the white one is the only peak of on_off); sizes, formats
// and the errors for bad params and non-finite input.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <limits>
#include <sstream>
#include <string>
#include <vector>

using namespace saccade::test;

namespace {
const char* kId = "saccade.saliency.center_surround";

// The reference maps (on_off, off_on) of `image` (CV_32FC1, already in [0, 1] units).
std::vector<cv::Mat> reference(const std::string& name, const cv::Mat& image,
                               const std::string& centers, const std::string& radii,
                               const std::string& mode, cv::Size out_size) {
  const fs::path dir = scratch_dir(name);
  write_binary(dir / "in.f32", std::vector<float>(image.begin<float>(), image.end<float>()));
  std::ostringstream script;
  script << "import runpy, sys\n"
         << "sys.argv = ['bilas_reference.py', 'center_surround', 'in.f32', '" << image.rows
         << "', '" << image.cols << "', 'out_', '" << centers << "', '" << radii << "', '"
         << mode << "']\n"
         << "runpy.run_path('" << SACCADE_SALIENCY_SOURCE_DIR
         << "/bilas_reference.py', run_name='__main__')\n";
  run_python(dir, script.str());
  std::vector<cv::Mat> maps;
  for (const char* port : {"on_off", "off_on"}) {
    const std::vector<float> v = read_binary<float>(dir / (std::string("out_") + port + ".f32"));
    REQUIRE(v.size() == size_t(out_size.area()));
    maps.push_back(cv::Mat(v, true).reshape(1, out_size.height));
  }
  return maps;
}

// A smooth random image with structure at every scale: noise blurred at three widths.
cv::Mat smooth_scan(int rows, int cols, unsigned seed) {
  cv::Mat total(rows, cols, CV_32FC1, cv::Scalar(0));
  for (double sigma : {1.5, 6.0, 20.0}) {
    cv::Mat blurred;
    cv::GaussianBlur(random_mat(rows, cols, CV_32FC1, seed++), blurred, cv::Size(), sigma);
    total += blurred;
  }
  cv::normalize(total, total, 0, 1, cv::NORM_MINMAX);
  return total;
}

// Local maxima of `m` (≥ its 8 neighbours) above `floor`, away from the border.
std::vector<cv::Point> peaks(const cv::Mat& m, float floor) {
  std::vector<cv::Point> found;
  for (int y = 1; y + 1 < m.rows; ++y)
    for (int x = 1; x + 1 < m.cols; ++x) {
      const float v = m.at<float>(y, x);
      if (!(v > floor)) continue;
      bool top = true;
      for (int dy = -1; dy <= 1 && top; ++dy)
        for (int dx = -1; dx <= 1 && top; ++dx) top = v >= m.at<float>(y + dy, x + dx);
      if (top) found.emplace_back(x, y);
    }
  return found;
}
}  // namespace

TEST_CASE("center_surround: equals the numpy reference (defaults, both modes, GRAY8, params)") {
  Harness h;
  const cv::Mat scan = smooth_scan(211, 361, 11);
  const cv::Size scale2(91, 53);  // 361 x 211 -> 181 x 106 -> 91 x 53
  for (const char* mode : {"on_off", "abs"}) {
    const std::string mode_name = mode;
    CAPTURE(mode_name);
    auto node = h.make(kId, {{"mode", mode}});
    const auto out = h.run(*node, h.image(scan, SACCADE_PIXEL_GRAY32F, 16));
    const auto expected = reference(std::string("cs_") + mode, scan, "2,3,4", "3,7", mode, scale2);
    for (int k = 0; k < 2; ++k) {
      CAPTURE(k);
      const cv::Mat got = mat_of(out[size_t(k)]);
      REQUIRE(got.size() == scale2);
      CHECK(max_difference(got, expected[size_t(k)]) < 2e-6);
    }
    double peak = 0;
    cv::minMaxLoc(expected[0], nullptr, &peak);
    CHECK(peak > 0.01);  // the maps are not trivially zero
    if (std::string(mode) == "abs") CHECK(cv::countNonZero(mat_of(out[1])) == 0);
  }

  // GRAY8 is taken as / 255: the reference gets the quantized image in [0, 1].
  cv::Mat scan8;
  scan.convertTo(scan8, CV_8U, 255.0);
  cv::Mat scan8_units;
  scan8.convertTo(scan8_units, CV_32F, 1.0 / 255.0);
  auto node = h.make(kId);
  const auto out8 = h.run(*node, h.image(scan8, SACCADE_PIXEL_GRAY8));
  const auto expected8 = reference("cs_gray8", scan8_units, "2,3,4", "3,7", "on_off", scale2);
  CHECK(max_difference(mat_of(out8[0]), expected8[0]) < 2e-6);
  CHECK(max_difference(mat_of(out8[1]), expected8[1]) < 2e-6);

  // Other scales and radii: centers 1 and 3 (output at scale 1, 181 x 106), radii 2 and 5.
  auto other = h.make(kId, {{"centers", "[3, 1]"}, {"radii", "[2, 5]"}});
  const auto out_other = h.run(*other, h.image(scan, SACCADE_PIXEL_GRAY32F));
  const auto expected_other = reference("cs_other", scan, "1,3", "2,5", "on_off", {181, 106});
  CHECK(max_difference(mat_of(out_other[0]), expected_other[0]) < 2e-6);
  CHECK(max_difference(mat_of(out_other[1]), expected_other[1]) < 2e-6);
}

TEST_CASE("center_surround: a bright dot gives on_off > 0, off_on == 0 on it; a dark dot the "
          "reverse") {
  Harness h;
  auto node = h.make(kId);
  // A 17 x 17 square centred on pixel (128, 96), so on pixel (32, 24) of scale 2.
  for (const bool bright : {true, false}) {
    CAPTURE(bright);
    cv::Mat image(192, 256, CV_32FC1, cv::Scalar(0.5));
    image(cv::Rect(120, 88, 17, 17)).setTo(bright ? 1.0 : 0.0);
    const auto out = h.run(*node, h.image(image, SACCADE_PIXEL_GRAY32F));
    const cv::Mat on = mat_of(out[0]), off = mat_of(out[1]);
    const cv::Mat& responds = bright ? on : off;
    const cv::Mat& silent = bright ? off : on;
    CHECK(responds.at<float>(24, 32) > 0.1f);
    CHECK(silent.at<float>(24, 32) == 0.0f);
    cv::Point at;
    cv::minMaxLoc(responds, nullptr, nullptr, nullptr, &at);
    CHECK(std::abs(at.x - 32) <= 1);
    CHECK(std::abs(at.y - 24) <= 1);
    // Equal contrast either way: the responding maps mirror each other exactly.
    if (!bright) {
      cv::Mat flipped(192, 256, CV_32FC1, cv::Scalar(0.5));
      flipped(cv::Rect(120, 88, 17, 17)).setTo(1.0);
      const auto bright_out = h.run(*node, h.image(flipped, SACCADE_PIXEL_GRAY32F));
      CHECK(max_difference(mat_of(bright_out[0]), off) < 1e-6);
      CHECK(max_difference(mat_of(bright_out[1]), on) < 1e-6);
    }
  }
}

TEST_CASE("center_surround: Fig. 5 pop-out, one white among five black squares of equal "
          "contrast") {
  Harness h;
  // Gray 0.5; squares of 17 x 17 px centred 256 px apart on a 3 x 2 grid, all at the same
  // phase of the pyramid's grid: the white one (1.0) top left, the black ones (0.0) elsewhere.
  cv::Mat image(512, 768, CV_32FC1, cv::Scalar(0.5));
  std::vector<cv::Point> centres;  // at scale 2
  for (int row = 0; row < 2; ++row)
    for (int col = 0; col < 3; ++col) {
      const cv::Point c(128 + 256 * col, 128 + 256 * row);
      image(cv::Rect(c.x - 8, c.y - 8, 17, 17)).setTo(row == 0 && col == 0 ? 1.0 : 0.0);
      centres.emplace_back(c.x / 4, c.y / 4);
    }
  auto abs_node = h.make(kId, {{"mode", "abs"}});
  const cv::Mat nvt = mat_of(h.run(*abs_node, h.image(image, SACCADE_PIXEL_GRAY32F))[0]);
  // |c - s|: six peaks, all equally strong.
  double nvt_max = 0;
  cv::minMaxLoc(nvt, nullptr, &nvt_max);
  const auto nvt_peaks = peaks(nvt, float(0.5 * nvt_max));
  CHECK(nvt_peaks.size() == 6);
  for (const cv::Point& c : centres) CHECK(nvt.at<float>(c) == doctest::Approx(nvt_max).epsilon(1e-4));

  auto node = h.make(kId);
  const auto out = h.run(*node, h.image(image, SACCADE_PIXEL_GRAY32F));
  const cv::Mat on = mat_of(out[0]), off = mat_of(out[1]);
  double on_max = 0, off_max = 0;
  cv::minMaxLoc(on, nullptr, &on_max);
  cv::minMaxLoc(off, nullptr, &off_max);
  // on_off: the white square is the only peak (the black squares' bright rims stay far below);
  // off_on: the five black squares, equally strong. Same contrast, so the same peak value.
  const auto on_peaks = peaks(on, float(0.5 * on_max));
  REQUIRE(on_peaks.size() == 1);
  CHECK(on_peaks[0] == centres[0]);
  CHECK(on_max == doctest::Approx(nvt_max).epsilon(1e-4));
  CHECK(peaks(off, float(0.5 * off_max)).size() == 5);
  CHECK(off.at<float>(centres[0]) == 0.0f);
  for (size_t k = 1; k < centres.size(); ++k) {
    CHECK(on.at<float>(centres[k]) == 0.0f);
    CHECK(off.at<float>(centres[k]) == doctest::Approx(on_max).epsilon(1e-4));
  }
}

TEST_CASE("center_surround: output size and format; a 1 x 1 image gives zeros") {
  Harness h;
  auto node = h.make(kId, {{"centers", "[3, 4]"}});
  const auto out = h.run(*node, h.image(smooth_scan(211, 361, 3), SACCADE_PIXEL_GRAY32F));
  REQUIRE(out.size() == 2);
  for (const PacketRef& p : out) {
    CHECK(p.image()->format == SACCADE_PIXEL_GRAY32F);
    CHECK(p.image()->width == 46);
    CHECK(p.image()->height == 27);
  }
  auto tiny = h.make(kId);
  const auto one = h.run(*tiny, h.image(cv::Mat(1, 1, CV_16UC1, cv::Scalar(9000)),
                                        SACCADE_PIXEL_GRAY16));
  CHECK(mat_of(one[0]).at<float>(0, 0) == 0.0f);
  CHECK(mat_of(one[1]).at<float>(0, 0) == 0.0f);
}

TEST_CASE("center_surround: bad params and non-finite input are refused with a message") {
  Harness h;
  CHECK(contains(h.create_error(kId, {{"centers", "[2.5, 3]"}}), "'centers'"));
  CHECK(contains(h.create_error(kId, {{"centers", "[2, 9]"}}), "[0, 8]"));
  CHECK(contains(h.create_error(kId, {{"radii", "[3, 3]"}}), "lists 3 twice"));
  CHECK(contains(h.create_error(kId, {{"radii", "[0]"}}), "'radii'"));
  auto node = h.make(kId);
  cv::Mat image(20, 20, CV_32FC1, cv::Scalar(0.5));
  image.at<float>(3, 4) = std::numeric_limits<float>::quiet_NaN();
  try {
    h.run(*node, h.image(image, SACCADE_PIXEL_GRAY32F));
    FAIL("a NaN pixel was accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(contains(e.what(), "input 'image'"));
    CHECK(contains(e.what(), "finite"));
  }
}

TEST_CASE("center_surround: time per call (informative, not asserted)") {
  Harness h;
  for (const char* mode : {"on_off", "abs"}) {
    auto node = h.make(kId, {{"mode", mode}});
    for (const cv::Size size : {cv::Size(361, 211), cv::Size(721, 420)}) {
      PacketRef in = h.image(smooth_scan(size.height, size.width, 2), SACCADE_PIXEL_GRAY32F);
      const double us = cpu_us_per_call([&](int) { h.run(*node, in); });
      MESSAGE("GRAY32F " << size.width << "x" << size.height << ", " << std::string(mode)
                         << ": " << us << " us per call");
    }
  }
}
