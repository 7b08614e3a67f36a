// Tests of the gist features and of saccade.features.gist through the plugin ABI: all 1196
// features of several images against gist_reference.py (explicit kernels with cv2.filter2D,
// numpy means; run by /usr/bin/python3), hand-computed values (a flat image, a horizontal step,
// one corner), the pixel formats, the model's selection equal to the matching subset of the
// full vector, and the errors.
#include "gist_features.hpp"

#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <sstream>

using namespace saccade::test;
using saccade::features::gist_feature_name;
using saccade::features::gist_index;
using saccade::features::gist_patch;
using saccade::features::kGistFeatures;
using saccade::features::kGistPatches;

namespace gist_test_detail {
const char* kGistId = "saccade.features.gist";

// The reference's features of `image` (GRAY32F, GRAY8 or BGR8 pixels) at width x height.
std::vector<float> reference_gist(const std::string& name, const cv::Mat& image, int width,
                                  int height) {
  const fs::path dir = scratch_dir(name);
  const char* format = image.type() == CV_32FC1 ? "gray32f"
                       : image.type() == CV_8UC1 ? "gray8"
                                                 : "bgr8";
  REQUIRE(image.isContinuous());
  const size_t bytes = image.total() * image.elemSize();
  write_binary(dir / "image.raw", std::vector<uint8_t>(image.data, image.data + bytes));
  std::ostringstream script;
  script << "import runpy, sys\nsys.argv = ['gist_reference.py', 'image.raw', '" << image.rows
         << "', '" << image.cols << "', '" << format << "', '" << width << "', '" << height
         << "', 'features.f32']\nrunpy.run_path('" << SACCADE_GIST_REFERENCE
         << "', run_name='__main__')\n";
  run_python(dir, script.str());
  return read_binary<float>(dir / "features.f32");
}

// Largest |a − b| / (|b| + floor) over all elements.
double worst_relative(const std::vector<float>& a, const std::vector<float>& b, double floor) {
  REQUIRE(a.size() == b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::abs(double(a[i]) - b[i]) / (std::abs(double(b[i])) + floor));
  return worst;
}

// A synthetic room-like scene: a gradient wall, a window, shelves, a slanted line, noise.
cv::Mat scene(int rows, int cols, uint64_t seed) {
  cv::Mat img(rows, cols, CV_32FC1);
  for (int y = 0; y < rows; ++y)
    for (int x = 0; x < cols; ++x) img.at<float>(y, x) = 0.3f + 0.3f * float(x) / float(cols);
  cv::rectangle(img, cv::Rect(cols / 5, rows / 6, cols / 3, rows / 3), cv::Scalar(0.9), -1);
  for (int k = 0; k < 4; ++k)
    cv::line(img, cv::Point(cols * 3 / 5, rows / 3 + k * rows / 10),
             cv::Point(cols - 5, rows / 3 + k * rows / 10), cv::Scalar(0.1), 2);
  cv::line(img, cv::Point(0, rows - 1), cv::Point(cols / 2, rows / 2), cv::Scalar(0.05), 3);
  cv::Mat noise = random_mat(rows, cols, CV_32FC1, seed);
  cv::GaussianBlur(noise, noise, cv::Size(3, 3), 0.8);
  return img + 0.1f * noise;
}
}  // namespace gist_test_detail

using namespace gist_test_detail;

TEST_CASE("gist: layout, names and index order") {
  CHECK(kGistFeatures == 1196);
  CHECK(gist_feature_name(0) == "intensity all e2");
  CHECK(gist_feature_name(1) == "intensity all e4");
  CHECK(gist_feature_name(gist_index(4, 8, 1)) == "edge5_45 g3 r1c0 e4");
  CHECK(gist_feature_name(gist_index(12, 45, 0)) == "corner5 col7 e2");
  CHECK(gist_feature_name(gist_index(11, 30, 0)) == "edge9_0 row0 e2");
  CHECK(gist_feature_name(kGistFeatures - 1) == "corner5 col7 e4");
  for (int i = 0; i < kGistFeatures; ++i) CHECK(gist_feature_name(i).size() < 32);
  // 160 x 120: the grids' cells, the strips.
  const cv::Size s(160, 120);
  CHECK(gist_patch(s, 0) == cv::Rect(0, 0, 160, 120));
  CHECK(gist_patch(s, 4) == cv::Rect(80, 60, 80, 60));   // 2x2, bottom right
  CHECK(gist_patch(s, 6) == cv::Rect(53, 0, 53, 40));    // 3x3, row 0 col 1: x 53..106
  CHECK(gist_patch(s, 29) == cv::Rect(120, 90, 40, 30)); // 4x4, last
  CHECK(gist_patch(s, 33) == cv::Rect(0, 45, 160, 15));  // strip row 3
  CHECK(gist_patch(s, 38) == cv::Rect(0, 0, 20, 120));   // strip col 0
  int area = 0;
  for (int p = 14; p < 30; ++p) area += gist_patch(s, p).area();
  CHECK(area == 160 * 120);
}

TEST_CASE("gist: all 1196 features equal the filter2D/numpy reference") {
  Harness h;
  struct Case {
    std::string name;
    cv::Mat image;
    int32_t format;
    int width, height;
    double tolerance;  // relative
  };
  cv::Mat bgr = random_mat(240, 320, CV_8UC3, 21);
  cv::GaussianBlur(bgr, bgr, cv::Size(5, 5), 1.5);
  cv::rectangle(bgr, cv::Rect(40, 30, 120, 60), cv::Scalar(200, 180, 20), -1);
  cv::line(bgr, cv::Point(200, 10), cv::Point(300, 200), cv::Scalar(10, 10, 10), 4);
  cv::Mat gray8;
  cv::cvtColor(bgr, gray8, cv::COLOR_BGR2GRAY);
  Case cases[] = {
      {"gist_ref_scene", scene(120, 160, 3), SACCADE_PIXEL_GRAY32F, 160, 120, 1e-5},
      {"gist_ref_odd", scene(61, 97, 5), SACCADE_PIXEL_GRAY32F, 97, 61, 1e-5},
      // Resized to the default working size on both sides; 8-bit / 255 may round differently.
      {"gist_ref_bgr", bgr, SACCADE_PIXEL_BGR8, 160, 120, 1e-4},
      {"gist_ref_gray8", gray8, SACCADE_PIXEL_GRAY8, 64, 48, 1e-4},
  };
  for (const Case& c : cases) {
    CAPTURE(c.name);
    auto node = h.make(kGistId, {{"width", std::to_string(c.width)},
                                 {"height", std::to_string(c.height)}});
    const std::vector<float> got = values_of(h.run(*node, h.image(c.image, c.format, 16))[0]);
    const std::vector<float> ref = reference_gist(c.name, c.image, c.width, c.height);
    REQUIRE(ref.size() == size_t(kGistFeatures));
    REQUIRE(got.size() == ref.size());
    const double worst = worst_relative(got, ref, 1e-12);
    MESSAGE(c.name << ": max relative |node - reference| = " << worst);
    CHECK(worst < c.tolerance);
    // The reference is not trivially zero: every edge and the corner channel respond.
    for (int channel = 1; channel < 13; ++channel) CHECK(ref[gist_index(channel, 0, 0)] > 1e-6f);
  }
}

TEST_CASE("gist: hand-computed values") {
  Harness h;
  auto node = h.make(kGistId, {{"names", "true"}});
  auto at = [](const std::vector<float>& v, int c, int p, int m) {
    return double(v[gist_index(c, p, m)]);
  };

  // Flat gray 102 = 0.4: intensity energy 0.4², kurtosis 0.4⁴ on every patch, filters 0.
  const auto flat = values_of(h.run(*node, h.image(cv::Mat(240, 320, CV_8UC1, cv::Scalar(102)),
                                                   SACCADE_PIXEL_GRAY8))[0]);
  REQUIRE(flat.size() == size_t(kGistFeatures));
  for (int p = 0; p < kGistPatches; ++p) {
    CHECK(at(flat, 0, p, 0) == doctest::Approx(0.16).epsilon(1e-6));
    CHECK(at(flat, 0, p, 1) == doctest::Approx(0.0256).epsilon(1e-6));
    for (int c = 1; c < 13; ++c)
      for (int m = 0; m < 2; ++m) CHECK(std::abs(at(flat, c, p, m)) < 1e-12);
  }

  // A horizontal step at 160 x 120: rows 0-59 = 0, rows 60-119 = 1.
  cv::Mat step(120, 160, CV_32FC1, cv::Scalar(0));
  step.rowRange(60, 120).setTo(1.0f);
  const auto v = values_of(h.run(*node, h.image(step, SACCADE_PIXEL_GRAY32F))[0]);
  // edge3_0: r = -1 on rows 59 and 60 only: whole-image e2 = e4 = 2 * 160 / 19200.
  CHECK(at(v, 1, 0, 0) == doctest::Approx(1.0 / 60));
  CHECK(at(v, 1, 0, 1) == doctest::Approx(1.0 / 60));
  // Strip row3 (y 45-59) holds row 59: 160 / (160 * 15).
  CHECK(at(v, 1, 33, 0) == doctest::Approx(1.0 / 15));
  CHECK(at(v, 1, 34, 0) == doctest::Approx(1.0 / 15));  // row4 (y 60-74) holds row 60
  CHECK(at(v, 1, 30, 0) == doctest::Approx(0.0));
  // edge5_0: r = -1/2, -1, -1, -1/2 on rows 58-61: e2 = 2.5 / 120, e4 = 2.125 / 120.
  CHECK(at(v, 3, 0, 0) == doctest::Approx(2.5 / 120));
  CHECK(at(v, 3, 0, 1) == doctest::Approx(2.125 / 120));
  // 45° and 135° see cos 45° of it: half the energy, a quarter of the kurtosis; 90° nothing.
  CHECK(at(v, 4, 0, 0) == doctest::Approx(2.5 / 240));
  CHECK(at(v, 6, 0, 1) == doctest::Approx(2.125 / 480));
  CHECK(at(v, 5, 0, 0) == doctest::Approx(0.0));
  CHECK(at(v, 2, 0, 0) == doctest::Approx(0.0));
  // edge9_0: r = -1/4, -1/2, -3/4, -1, -1, -3/4, -1/2, -1/4 on rows 56-63.
  CHECK(at(v, 11, 0, 0) == doctest::Approx(2 * (1 + 4 + 9 + 16) / 16.0 / 120));
  CHECK(at(v, 12, 0, 0) == doctest::Approx(0.0));  // no corner on a straight edge
  CHECK(at(v, 0, 0, 0) == doctest::Approx(0.5));   // half the pixels are 1

  // One bright quadrant x >= 80, y >= 60: corner5 r = u(x) u(y) / 2 with u = -1/2, -1, -1,
  // -1/2 on 78-81 (58-61): whole-image sum of r² = 2.5² / 4, of r⁴ = 2.125² / 16.
  cv::Mat quad(120, 160, CV_32FC1, cv::Scalar(0));
  quad(cv::Rect(80, 60, 80, 60)).setTo(1.0f);
  const auto q = values_of(h.run(*node, h.image(quad, SACCADE_PIXEL_GRAY32F))[0]);
  CHECK(at(q, 12, 0, 0) == doctest::Approx(6.25 / 4 / 19200));
  CHECK(at(q, 12, 0, 1) == doctest::Approx(2.125 * 2.125 / 16 / 19200));
  CHECK(at(q, 12, 14, 0) == doctest::Approx(0.0));  // 4x4 top-left cell: far from the corner
}

TEST_CASE("gist: GRAY16 and RGB8 give the features of the same intensities as GRAY8 and BGR8") {
  Harness h;
  auto node = h.make(kGistId);
  cv::Mat bgr = random_mat(120, 160, CV_8UC3, 31), rgb, gray8, gray16;
  cv::GaussianBlur(bgr, bgr, cv::Size(3, 3), 1.0);
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::cvtColor(bgr, gray8, cv::COLOR_BGR2GRAY);
  gray8.convertTo(gray16, CV_16U, 257);  // v / 255 == 257 v / 65535
  const auto from_bgr = values_of(h.run(*node, h.image(bgr, SACCADE_PIXEL_BGR8))[0]);
  const auto from_rgb = values_of(h.run(*node, h.image(rgb, SACCADE_PIXEL_RGB8))[0]);
  const auto from_gray8 = values_of(h.run(*node, h.image(gray8, SACCADE_PIXEL_GRAY8))[0]);
  const auto from_gray16 = values_of(h.run(*node, h.image(gray16, SACCADE_PIXEL_GRAY16))[0]);
  CHECK(from_bgr == from_rgb);
  CHECK(from_bgr == from_gray8);
  CHECK(worst_relative(from_gray16, from_gray8, 1e-12) < 1e-5);
}

TEST_CASE("gist: a model's selection is the matching subset of all features") {
  Harness h;
  const fs::path dir = scratch_dir("gist_model");
  // Spread over channels and patches, incl. the first and the last feature.
  std::vector<int> used = {0, 1, gist_index(3, 14, 0), gist_index(4, 8, 1), gist_index(7, 33, 0),
                           gist_index(12, 29, 1), kGistFeatures - 1};
  std::ostringstream model;
  model << "# test model\nsaccade_adaboost 1\nfeature_count 1196\nused " << used.size();
  for (int i : used) model << ' ' << i;
  model << "\nclasses 2\nclass kitchen\nclass hallway\n";
  write_text(dir / "model.txt", model.str());
  auto all = h.make(kGistId, {{"names", "true"}});
  auto some = h.make(kGistId, {{"model", (dir / "model.txt").string()}, {"names", "true"}});
  const cv::Mat img = scene(240, 320, 9);
  const PacketRef in = h.image(img, SACCADE_PIXEL_GRAY32F);
  const PacketRef full = h.run(*all, in)[0], part = h.run(*some, in)[0];
  const auto v = values_of(full), u = values_of(part);
  const auto nv = names_of(full), nu = names_of(part);
  REQUIRE(u.size() == used.size());
  for (size_t k = 0; k < used.size(); ++k) {
    CHECK(u[k] == v[size_t(used[k])]);
    CHECK(nu[k] == nv[size_t(used[k])]);
  }
  CHECK(nu[3] == "edge5_45 g3 r1c0 e4");

  // A selection only needing few patches computes on their pixels alone.
  saccade::features::GistExtractor few(
      cv::Size(160, 120), {uint32_t(gist_index(1, 14, 0)), uint32_t(gist_index(1, 14, 1))});
  CHECK(few.channels_needed() == 1);
  CHECK(few.work_fraction() == doctest::Approx(1.0 / 16 / 13));
  saccade::features::GistExtractor whole(cv::Size(160, 120), {0, 1195});
  CHECK(whole.channels_needed() == 2);
  // Intensity on the whole image, corner5 on the last vertical strip (1/8 of it).
  CHECK(whole.work_fraction() == doctest::Approx((1 + 1.0 / 8) / 13));
}

TEST_CASE("gist: bad params, models and images are refused with what was wrong") {
  Harness h;
  const fs::path dir = scratch_dir("gist_errors");
  write_text(dir / "haar.txt", "saccade_adaboost 1\nfeature_count 10344\nused 1 5\n");
  CHECK(contains(h.create_error(kGistId, {{"model", (dir / "haar.txt").string()}}),
                 "trained on 10344 features, but the gist feature set has 1196"));
  write_text(dir / "big.txt", "saccade_adaboost 1\nfeature_count 1196\nused 2 5 1196\n");
  CHECK(contains(h.create_error(kGistId, {{"model", (dir / "big.txt").string()}}),
                 "line 3: 'used' needs 2 ascending feature indices below 1196"));
  CHECK(contains(h.create_error(kGistId, {{"model", (dir / "missing.txt").string()}}),
                 "param 'model': cannot read"));
  saccade::host::ParamValues params(*h.registry.find(kGistId)->descriptor);
  CHECK(params.set("width", "8") == "param 'width' = 8 is out of range [16, 4096]");
  CHECK(params.set("height", "5000") == "param 'height' = 5000 is out of range [16, 4096]");

  auto node = h.make(kGistId);
  cv::Mat img(120, 160, CV_32FC1, cv::Scalar(0.5));
  img.at<float>(7, 9) = std::nanf("");
  try {
    h.run(*node, h.image(img, SACCADE_PIXEL_GRAY32F));
    FAIL("a NaN pixel was accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "input 'image': a pixel is not finite"));
  }
}
