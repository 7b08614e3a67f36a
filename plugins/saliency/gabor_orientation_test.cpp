// Tests of saccade.saliency.gabor_orientation through the plugin ABI: against an independent
// numpy/scipy implementation (bilas_reference.py: kernels from the Gabor formula, pyramid with
// numpy.pad, scipy.ndimage.correlate, bilinear interpolation by hand) run by /usr/bin/python3;
// a bar at each of 0/45/90/135° answers most in its own map; uniform images give 0; sizes,
// ports and the error for an even kernel size.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using namespace saccade::test;

namespace {
const char* kGaborId = "saccade.saliency.gabor_orientation";
const std::array<const char*, 4> kMaps = {"o0", "o45", "o90", "o135"};

// The reference maps o0, o45, o90, o135 of `image` (CV_32FC1).
std::vector<cv::Mat> reference(const std::string& name, const cv::Mat& image,
                               const std::string& args, cv::Size out_size) {
  const fs::path dir = scratch_dir(name);
  write_binary(dir / "in.f32", std::vector<float>(image.begin<float>(), image.end<float>()));
  std::ostringstream script;
  script << "import runpy, sys\n"
         << "sys.argv = ['bilas_reference.py', 'gabor', 'in.f32', '" << image.rows << "', '"
         << image.cols << "', 'out_'] + '" << args << "'.split()\n"
         << "runpy.run_path('" << SACCADE_SALIENCY_SOURCE_DIR
         << "/bilas_reference.py', run_name='__main__')\n";
  run_python(dir, script.str());
  std::vector<cv::Mat> maps;
  for (const char* port : kMaps) {
    const std::vector<float> v = read_binary<float>(dir / (std::string("out_") + port + ".f32"));
    REQUIRE(v.size() == size_t(out_size.area()));
    maps.push_back(cv::Mat(v, true).reshape(1, out_size.height));
  }
  return maps;
}

cv::Mat gabor_smooth_scan(int rows, int cols, unsigned seed) {
  cv::Mat total(rows, cols, CV_32FC1, cv::Scalar(0));
  for (double sigma : {1.5, 6.0, 20.0}) {
    cv::Mat blurred;
    cv::GaussianBlur(random_mat(rows, cols, CV_32FC1, seed++), blurred, cv::Size(), sigma);
    total += blurred;
  }
  cv::normalize(total, total, 0, 1, cv::NORM_MINMAX);
  return total;
}
}  // namespace

TEST_CASE("gabor_orientation: equals the numpy/scipy reference (defaults, energy, params)") {
  Harness h;
  const cv::Mat scan = gabor_smooth_scan(211, 361, 5);
  struct Case {
    std::map<std::string, std::string> params;
    std::string args;  // SCALES WAVELENGTH SIGMA ASPECT SIZE RESPONSE (aspect 1: circular)
    cv::Size size;
  };
  const std::vector<Case> cases = {
      {{}, "2,3,4 6 2.5 1 11 even", {91, 53}},
      {{{"response", "energy"}}, "2,3,4 6 2.5 1 11 energy", {91, 53}},
      {{{"scales", "[1, 2]"}, {"wavelength", "4"}, {"sigma", "1.5"}, {"kernel_size", "7"}},
       "1,2 4 1.5 1 7 even",
       {181, 106}},
  };
  int index = 0;
  for (const Case& c : cases) {
    CAPTURE(c.args);
    auto node = h.make(kGaborId, c.params);
    const auto out = h.run(*node, h.image(scan, SACCADE_PIXEL_GRAY32F, 16));
    REQUIRE(out.size() == 4);
    const auto expected = reference("gabor_" + std::to_string(index++), scan, c.args, c.size);
    for (size_t k = 0; k < 4; ++k) {
      const std::string map_name = kMaps[k];
      CAPTURE(map_name);
      const cv::Mat got = mat_of(out[k]);
      REQUIRE(got.size() == c.size);
      double peak = 0;
      cv::minMaxLoc(expected[k], nullptr, &peak);
      CHECK(peak > 0.005);  // not trivially zero
      CHECK(max_difference(got, expected[k]) < 1e-5 * std::max(1.0, peak));
    }
  }
}

TEST_CASE("gabor_orientation: a bar at each orientation answers most in its own map") {
  Harness h;
  auto node = h.make(kGaborId);
  // A bar 12 px wide (3 px at scale 2, half the default wavelength) and 160 px long through
  // the centre of a 256 x 256 gray image, at angle a counter-clockwise from horizontal on
  // screen (rows run down, hence the minus on y).
  for (size_t k = 0; k < 4; ++k) {
    const double a = (45.0 * double(k)) * CV_PI / 180.0;
    const std::string map_name = kMaps[k];
      CAPTURE(map_name);
    cv::Mat image(256, 256, CV_32FC1, cv::Scalar(0.3));
    const cv::Point2d centre(128, 128), along(std::cos(a), -std::sin(a));
    cv::line(image, centre - 80 * along, centre + 80 * along, cv::Scalar(0.8), 12, cv::LINE_AA);
    const auto out = h.run(*node, h.image(image, SACCADE_PIXEL_GRAY32F));
    // Mean of each map over the bar's middle part at scale 2 (64 x 64): pixels within 2 px of
    // the bar's axis and 12 px of the centre.
    std::array<double, 4> mean{};
    for (size_t m = 0; m < 4; ++m) {
      const cv::Mat map = mat_of(out[m]);
      double sum = 0;
      int n = 0;
      for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
          const cv::Point2d d(x - 32.0, y - 32.0);
          const double t = d.dot(along), across = std::abs(d.x * along.y - d.y * along.x);
          if (std::abs(t) <= 12 && across <= 2) {
            sum += map.at<float>(y, x);
            ++n;
          }
        }
      REQUIRE(n > 10);
      mean[m] = sum / n;
    }
    CAPTURE(mean[0]);
    CAPTURE(mean[1]);
    CAPTURE(mean[2]);
    CAPTURE(mean[3]);
    for (size_t m = 0; m < 4; ++m)
      if (m != k) CHECK(mean[k] > 2.0 * mean[m]);
    // A bar of contrast 0.5 filling the central lobe answers about its contrast (the kernels'
    // normalization), averaged over scales that see it less well.
    CHECK(mean[k] > 0.1);
    CHECK(mean[k] < 0.6);
  }
}

TEST_CASE("gabor_orientation: uniform images give 0 in every map; sizes; 1 x 1") {
  Harness h;
  for (const char* response : {"even", "energy"}) {
    const std::string response_name = response;
    CAPTURE(response_name);
    auto node = h.make(kGaborId, {{"response", response}});
    const auto out = h.run(*node, h.image(cv::Mat(100, 150, CV_8UC1, cv::Scalar(200)),
                                          SACCADE_PIXEL_GRAY8));
    for (const PacketRef& p : out) {
      CHECK(p.image()->format == SACCADE_PIXEL_GRAY32F);
      CHECK(p.image()->width == 38);  // 150 -> 75 -> 38
      CHECK(p.image()->height == 25);
      double peak = 0;
      cv::minMaxLoc(mat_of(p), nullptr, &peak);
      CHECK(peak < 1e-6);
    }
  }
  auto node = h.make(kGaborId);
  const auto one = h.run(*node, h.image(cv::Mat(1, 1, CV_32FC1, cv::Scalar(0.7)),
                                        SACCADE_PIXEL_GRAY32F));
  for (const PacketRef& p : one) CHECK(std::abs(mat_of(p).at<float>(0, 0)) < 1e-6);
}

TEST_CASE("gabor_orientation: an even kernel_size or a bad scale list is refused") {
  Harness h;
  CHECK(contains(h.create_error(kGaborId, {{"kernel_size", "10"}}), "'kernel_size' = 10 must be odd"));
  CHECK(contains(h.create_error(kGaborId, {{"scales", "[2, 2]"}}), "lists 2 twice"));
}

TEST_CASE("gabor_orientation: time per call (informative, not asserted)") {
  Harness h;
  for (const char* response : {"even", "energy"}) {
    auto node = h.make(kGaborId, {{"response", response}});
    for (const cv::Size size : {cv::Size(361, 211), cv::Size(721, 420)}) {
      PacketRef in = h.image(gabor_smooth_scan(size.height, size.width, 2), SACCADE_PIXEL_GRAY32F);
      const double us = cpu_us_per_call([&](int) { h.run(*node, in); });
      MESSAGE("GRAY32F " << size.width << "x" << size.height << ", " << std::string(response)
                         << ": " << us << " us per call");
    }
  }
}
