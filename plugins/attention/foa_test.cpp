// Tests of saccade.attention.foa through the plugin ABI: the order of foci on Gaussians of known
// heights and what inhibition of return does to it (hand-computed), region size and ellipse
// axes from known plateaus, scaling to an image, the region against cv::floodFill, bad params.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace saccade::test;

namespace {
const char* kFoaId = "saccade.attention.foa";

// Gaussian bumps exp(-d² / (2σ²)), σ = 3, of the given heights centred on pixels.
cv::Mat gaussians(cv::Size size, std::initializer_list<std::pair<cv::Point, float>> bumps) {
  cv::Mat m(size, CV_32F, cv::Scalar(0));
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      for (const auto& [c, height] : bumps) {
        const double d2 = (x - c.x) * (x - c.x) + (y - c.y) * (y - c.y);
        m.at<float>(y, x) += static_cast<float>(height * std::exp(-d2 / 18.0));
      }
  return m;
}

std::vector<saccade_object_t> objects_of(const PacketRef& p) {
  REQUIRE(p);
  const saccade_objects_t* o = p.objects();
  REQUIRE(o);
  std::vector<saccade_object_t> items;
  for (uint32_t k = 0; k < o->count; ++k)
    items.push_back(*reinterpret_cast<const saccade_object_t*>(
        reinterpret_cast<const uint8_t*>(o->items) + size_t(k) * o->item_size));
  return items;
}

cv::Point2f peak_of(const saccade_object_t& o) {
  return {attribute(o, "peak_x"), attribute(o, "peak_y")};
}
}  // namespace

TEST_CASE("foa: three Gaussians are attended in the order of their heights") {
  Harness h;
  // Heights 0.6, 1, 0.8 at x = 15, 40, 65 (25 px = 8σ apart).
  const cv::Mat map = gaussians({80, 31}, {{{15, 15}, 0.6f}, {{40, 15}, 1.0f},
                                           {{65, 15}, 0.8f}});
  auto node = h.make(kFoaId, {{"max_foci", "3"}});
  auto out = h.run(*node, {h.map(map)});
  const auto foci = objects_of(out[0]);
  REQUIRE(foci.size() == 3);
  CHECK(peak_of(foci[0]) == cv::Point2f(40.5f, 15.5f));
  CHECK(peak_of(foci[1]) == cv::Point2f(65.5f, 15.5f));  // the 2nd highest, not 1's flank
  CHECK(peak_of(foci[2]) == cv::Point2f(15.5f, 15.5f));
  for (int k = 0; k < 3; ++k) {
    CHECK(foci[size_t(k)].id == k);
    CHECK(attribute(foci[size_t(k)], "rank") == float(k));
    CHECK(std::string(foci[size_t(k)].label) == "focus");
  }
  CHECK(foci[0].score == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(attribute(foci[1], "saliency_peak") == doctest::Approx(0.8).epsilon(1e-6));
  // Region of the first focus: values ≥ 0.75, i.e. d² ≤ 18 ln(4/3) = 5.18: the 21 pixels with
  // d² ∈ {0, 1, 2, 4, 5}, a 5×5 box without its corners.
  CHECK(attribute(foci[0], "area") == 21);
  CHECK(foci[0].box[0] == 38);
  CHECK(foci[0].box[2] == 5);
  CHECK(attribute(foci[0], "semi_axis_x") == 2.5f);
  const double mean = (1 + 4 * std::exp(-1 / 18.0) + 4 * std::exp(-2 / 18.0) +
                       4 * std::exp(-4 / 18.0) + 8 * std::exp(-5 / 18.0)) / 21;
  CHECK(attribute(foci[0], "saliency_mean") == doctest::Approx(mean).epsilon(1e-6));
  // foci_map: focus k's region holds k.
  const cv::Mat labels = mat_of(out[1]);
  CHECK(labels.type() == CV_8U);
  CHECK(cv::countNonZero(labels == 1) == 21);
  CHECK(labels.at<uint8_t>(15, 65) == 2);
  CHECK(labels.at<uint8_t>(15, 15) == 3);
}

TEST_CASE("foa: inhibiting only the region lets the next focus land on the first one's flank") {
  Harness h;
  const cv::Mat map = gaussians({80, 31}, {{{15, 15}, 0.6f}, {{40, 15}, 1.0f},
                                           {{65, 15}, 0.8f}});
  // inhibition 1 → IOR clears the region (≥ 0.75) only, as the paper says. The first bump's
  // largest remaining value is at d² = 8, exp(-8/18) = 0.641 > 0.6: it is the third focus.
  auto paper = h.make(kFoaId, {{"max_foci", "3"}, {"inhibition", "1"}});
  auto foci = objects_of(h.run(*paper, {h.map(map)})[0]);
  REQUIRE(foci.size() == 3);
  CHECK(peak_of(foci[1]) == cv::Point2f(65.5f, 15.5f));
  CHECK(peak_of(foci[2]) == cv::Point2f(38.5f, 13.5f));  // (38, 13): top-most, left-most
  CHECK(foci[2].score == doctest::Approx(std::exp(-8 / 18.0)).epsilon(1e-6));

  // Default inhibition 0.5: after the three bumps, the largest value left is the first bump's
  // flank just below 0.5 (d² = 13: 0.486). stop_fraction 0.5 stops before it.
  auto stopping = h.make(kFoaId, {{"stop_fraction", "0.5"}});
  CHECK(objects_of(h.run(*stopping, {h.map(map)})[0]).size() == 3);
  auto going_on = h.make(kFoaId, {{"stop_fraction", "0.45"}});
  foci = objects_of(h.run(*going_on, {h.map(map)})[0]);
  REQUIRE(foci.size() == 4);
  CHECK(foci[3].score == doctest::Approx(std::exp(-13 / 18.0)).epsilon(1e-6));
}

TEST_CASE("foa: region and ellipse of a plateau; scaling to an image") {
  Harness h;
  // A 7×5 plateau of 0.8 at (10, 4) with a peak of 1 inside, on a background of 0.2.
  cv::Mat map(15, 30, CV_32F, cv::Scalar(0.2));
  map(cv::Rect(10, 4, 7, 5)) = 0.8f;
  map.at<float>(6, 13) = 1.0f;
  auto node = h.make(kFoaId, {{"max_foci", "1"}});
  auto foci = objects_of(h.run(*node, {h.map(map)})[0]);
  REQUIRE(foci.size() == 1);
  const saccade_object_t& f = foci[0];
  CHECK(f.flags == SACCADE_OBJECT_HAS_BOX);
  CHECK(std::vector<float>(f.box, f.box + 4) == std::vector<float>{10, 4, 7, 5});
  CHECK(attribute(f, "area") == 35);
  CHECK(attribute(f, "semi_axis_x") == 3.5f);
  CHECK(attribute(f, "semi_axis_y") == 2.5f);
  CHECK(attribute(f, "saliency_mean") == doctest::Approx((34 * 0.8 + 1) / 35).epsilon(1e-6));
  CHECK(peak_of(f) == cv::Point2f(13.5f, 6.5f));

  // With a 60×45 image the foci are in its pixels: ×2 horizontally, ×3 vertically.
  const cv::Mat image(45, 60, CV_8UC3, cv::Scalar(0, 0, 0));
  foci = objects_of(h.run(*node, {h.map(map), h.image(image, SACCADE_PIXEL_RGB8)})[0]);
  REQUIRE(foci.size() == 1);
  CHECK(std::vector<float>(foci[0].box, foci[0].box + 4) == std::vector<float>{20, 12, 14, 15});
  CHECK(attribute(foci[0], "semi_axis_x") == 7.0f);
  CHECK(attribute(foci[0], "semi_axis_y") == 7.5f);
  CHECK(peak_of(foci[0]) == cv::Point2f(27.0f, 19.5f));
  CHECK(attribute(foci[0], "area") == 35);  // map pixels
  // The same by params.
  auto sized = h.make(kFoaId, {{"max_foci", "1"}, {"width", "60"}, {"height", "45"}});
  foci = objects_of(h.run(*sized, {h.map(map)})[0]);
  CHECK(std::vector<float>(foci[0].box, foci[0].box + 4) == std::vector<float>{20, 12, 14, 15});

  // An L-shaped region: the ellipse is that of its bounding box.
  cv::Mat l(12, 12, CV_32F, cv::Scalar(0));
  l(cv::Rect(2, 2, 8, 2)) = 1.0f;
  l(cv::Rect(2, 2, 2, 7)) = 1.0f;
  foci = objects_of(h.run(*node, {h.map(l)})[0]);
  CHECK(attribute(foci[0], "area") == 16 + 10);
  CHECK(attribute(foci[0], "semi_axis_x") == 4.0f);
  CHECK(attribute(foci[0], "semi_axis_y") == 3.5f);
}

TEST_CASE("foa: connectivity; NaN, negative and empty maps") {
  Harness h;
  cv::Mat m(3, 3, CV_32F, cv::Scalar(0));
  m.at<float>(1, 1) = 1.0f;
  m.at<float>(0, 0) = 0.9f;  // diagonal neighbour
  m.at<float>(0, 2) = std::numeric_limits<float>::quiet_NaN();
  m.at<float>(2, 2) = -5.0f;
  auto eight = h.make(kFoaId, {{"max_foci", "1"}});
  CHECK(attribute(objects_of(h.run(*eight, {h.map(m)})[0])[0], "area") == 2);
  auto four = h.make(kFoaId, {{"max_foci", "1"}, {"connectivity", "4"}});
  CHECK(attribute(objects_of(h.run(*four, {h.map(m)})[0])[0], "area") == 1);

  auto node = h.make(kFoaId);
  cv::Mat nothing(4, 5, CV_32F, cv::Scalar(-1));
  nothing.at<float>(2, 2) = std::numeric_limits<float>::infinity();
  auto out = h.run(*node, {h.map(nothing)});
  CHECK(objects_of(out[0]).empty());
  CHECK(cv::countNonZero(mat_of(out[1])) == 0);
  // 1×1 map: one focus covering it.
  auto foci = objects_of(h.run(*node, {h.map(cv::Mat(1, 1, CV_32F, cv::Scalar(0.3)))})[0]);
  REQUIRE(foci.size() == 1);
  CHECK(attribute(foci[0], "area") == 1);
}

TEST_CASE("foa: the first region matches cv::floodFill on a smooth random map") {
  Harness h;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    CAPTURE(seed);
    cv::Mat map = random_mat(53, 91, CV_32F, seed);
    cv::GaussianBlur(map, map, cv::Size(0, 0), 3.0);
    double hi = 0;
    cv::Point at;
    cv::minMaxLoc(map, nullptr, &hi, nullptr, &at);
    // Fixed range: pixels ≥ seed − 0.05·seed, 8-connected.
    cv::Mat mask = cv::Mat::zeros(map.rows + 2, map.cols + 2, CV_8U);
    cv::Rect box;
    const int area = cv::floodFill(map, mask, at, cv::Scalar(), &box, cv::Scalar(0.05 * hi),
                                   cv::Scalar(1e9),
                                   8 | cv::FLOODFILL_FIXED_RANGE | cv::FLOODFILL_MASK_ONLY |
                                       (1 << 8));
    auto node = h.make(kFoaId, {{"max_foci", "1"}, {"similarity", "0.05"}});
    auto out = h.run(*node, {h.map(map)});
    const auto foci = objects_of(out[0]);
    REQUIRE(foci.size() == 1);
    CHECK(attribute(foci[0], "area") == area);
    CHECK(std::vector<float>(foci[0].box, foci[0].box + 4) ==
          std::vector<float>{float(box.x), float(box.y), float(box.width), float(box.height)});
    const cv::Mat region = mat_of(out[1]) == 1;
    CHECK(cv::countNonZero(region != (mask(cv::Rect(1, 1, map.cols, map.rows)) != 0)) == 0);
  }
}

TEST_CASE("foa: configuration mistakes are named") {
  Harness h;
  CHECK(contains(h.create_error(kFoaId, {{"width", "640"}}), "give both or neither"));
  CHECK(contains(h.create_error(kFoaId, {{"connectivity", "6"}}), "param 'connectivity' = 6"));
  CHECK(contains(h.create_error(kFoaId, {{"label", std::string(40, 'x')}}), "param 'label'"));
  CHECK(h.create_error(kFoaId, {{"connectivity", "4"}}).empty());
}

TEST_CASE("foa: a 361×211 map, 5 foci per call, the same result every call (cost printed)") {
  Harness h;
  cv::Mat map = random_mat(211, 361, CV_32F, 7);
  cv::GaussianBlur(map, map, cv::Size(0, 0), 4.0);
  cv::normalize(map, map, 0.0, 1.0, cv::NORM_MINMAX);  // many bumps of every height
  auto node = h.make(kFoaId);
  const auto packet = h.map(map);
  const auto reference = objects_of(h.run(*node, {packet})[0]);
  REQUIRE(reference.size() == 5);
  bool same = true;
  const double us = cpu_us_per_call([&](int) {
    const auto foci = objects_of(h.run(*node, {packet})[0]);
    same = same && foci.size() == 5 &&
           std::memcmp(foci.data(), reference.data(), 5 * sizeof(saccade_object_t)) == 0;
  });
  CHECK(same);
  MESSAGE("foa, 361x211 map, 5 foci: " << us << " us per call (thread CPU time)");
}
