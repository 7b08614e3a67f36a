// Tests of saccade.attention.boxes through the plugin ABI: two blobs with hand-computed
// extents, means and peaks; ranking, scaling, min_area, connectivity, empty maps.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <limits>

using namespace saccade::test;

namespace {
const char* kId = "saccade.attention.boxes";

// 10 wide, 8 high. Blob A: x 1..3, y 1..3 (9 px), 1.0 at (1, 1), 0.8 elsewhere → mean 7.4/9.
// Blob B: x 6..7, y 4..6 (6 px), all 0.9 → mean 0.9. A ring of 0.3 (below half the maximum)
// around B stays out. Threshold 0.5 · 1.0.
cv::Mat two_blobs() {
  cv::Mat m(8, 10, CV_32F, cv::Scalar(0));
  m(cv::Rect(1, 1, 3, 3)).setTo(0.8f);
  m.at<float>(1, 1) = 1.0f;
  m(cv::Rect(5, 3, 4, 5)).setTo(0.3f);
  m(cv::Rect(6, 4, 2, 3)).setTo(0.9f);
  return m;
}

const saccade_object_t& item(const PacketRef& p, uint32_t k) {
  REQUIRE(p.objects());
  REQUIRE(k < p.objects()->count);
  return *reinterpret_cast<const saccade_object_t*>(
      reinterpret_cast<const uint8_t*>(p.objects()->items) + size_t(k) * p.objects()->item_size);
}

void check_box(const saccade_object_t& o, float x, float y, float w, float h) {
  CHECK(o.flags == SACCADE_OBJECT_HAS_BOX);
  CHECK(o.box[0] == doctest::Approx(x));
  CHECK(o.box[1] == doctest::Approx(y));
  CHECK(o.box[2] == doctest::Approx(w));
  CHECK(o.box[3] == doctest::Approx(h));
}
}  // namespace

TEST_CASE("boxes: two blobs, ranked by mean saliency, in map pixels") {
  Harness h;
  auto node = h.make(kId);
  auto out = h.run(*node, {h.map(two_blobs())});
  REQUIRE(out[0].objects()->count == 2);
  const saccade_object_t& first = item(out[0], 0);
  const saccade_object_t& second = item(out[0], 1);
  CHECK(first.id == 0);
  CHECK(std::string(first.label) == "attention");
  CHECK(first.score == doctest::Approx(0.9));
  check_box(first, 6, 4, 2, 3);
  CHECK(attribute(first, "area") == 6);
  CHECK(attribute(first, "peak") == doctest::Approx(0.9));
  CHECK(second.id == 1);
  CHECK(second.score == doctest::Approx(7.4 / 9));
  check_box(second, 1, 1, 3, 3);
  CHECK(attribute(second, "area") == 9);
  CHECK(attribute(second, "peak") == 1.0f);
}

TEST_CASE("boxes: scaled to the image input or to width x height") {
  Harness h;
  auto node = h.make(kId);
  // 10x8 → 640x480: x · 64, y · 60.
  auto out = h.run(*node, {h.map(two_blobs()), h.map(cv::Mat(480, 640, CV_32F, cv::Scalar(0)))});
  REQUIRE(out[0].objects()->count == 2);
  check_box(item(out[0], 0), 384, 240, 128, 180);
  check_box(item(out[0], 1), 64, 60, 192, 180);
  CHECK(attribute(item(out[0], 1), "area") == 9);  // stays in map pixels

  auto sized = h.make(kId, {{"width", "640"}, {"height", "480"}});
  out = h.run(*sized, {h.map(two_blobs())});
  REQUIRE(out[0].objects()->count == 2);
  check_box(item(out[0], 0), 384, 240, 128, 180);
  check_box(item(out[0], 1), 64, 60, 192, 180);
  CHECK(h.create_error(kId, {{"width", "640"}}).find("give both or neither") !=
        std::string::npos);
}

TEST_CASE("boxes: min_area, max_boxes, fraction and the threshold's edge") {
  Harness h;
  auto big = h.make(kId, {{"min_area", "7"}});
  auto out = h.run(*big, {h.map(two_blobs())});
  REQUIRE(out[0].objects()->count == 1);
  CHECK(item(out[0], 0).id == 0);
  check_box(item(out[0], 0), 1, 1, 3, 3);

  auto best = h.make(kId, {{"max_boxes", "1"}});
  out = h.run(*best, {h.map(two_blobs())});
  REQUIRE(out[0].objects()->count == 1);
  check_box(item(out[0], 0), 6, 4, 2, 3);

  // fraction 0.2: the 0.3 ring joins B: x 5..8, y 3..7, 20 px, mean (6·.9 + 14·.3) / 20.
  auto low = h.make(kId, {{"fraction", "0.2"}});
  out = h.run(*low, {h.map(two_blobs())});
  REQUIRE(out[0].objects()->count == 2);
  check_box(item(out[0], 1), 5, 3, 4, 5);
  CHECK(item(out[0], 1).score == doctest::Approx((6 * 0.9 + 14 * 0.3) / 20));
  CHECK(attribute(item(out[0], 1), "area") == 20);

  // A pixel at exactly half the maximum is kept ("at least 50 %").
  auto node = h.make(kId);
  cv::Mat edge = (cv::Mat_<float>(1, 4) << 1.0f, 0.5f, 0.0f, 0.4999f);
  out = h.run(*node, {h.map(edge)});
  REQUIRE(out[0].objects()->count == 1);
  check_box(item(out[0], 0), 0, 0, 2, 1);
  CHECK(item(out[0], 0).score == doctest::Approx(0.75));
}

TEST_CASE("boxes: connectivity 8 joins diagonal neighbours, 4 does not") {
  Harness h;
  cv::Mat diagonal = (cv::Mat_<float>(2, 2) << 1.0f, 0.0f, 0.0f, 0.6f);
  auto eight = h.make(kId);
  auto out = h.run(*eight, {h.map(diagonal)});
  REQUIRE(out[0].objects()->count == 1);
  check_box(item(out[0], 0), 0, 0, 2, 2);
  CHECK(item(out[0], 0).score == doctest::Approx(0.8));
  auto four = h.make(kId, {{"connectivity", "4"}});
  out = h.run(*four, {h.map(diagonal)});
  REQUIRE(out[0].objects()->count == 2);
  check_box(item(out[0], 0), 0, 0, 1, 1);
  check_box(item(out[0], 1), 1, 1, 1, 1);
  CHECK(h.create_error(kId, {{"connectivity", "6"}}).find("must be 4 or 8") != std::string::npos);
}

TEST_CASE("boxes: empty, all-zero and non-finite maps give no boxes") {
  Harness h;
  auto node = h.make(kId);
  auto out = h.run(*node, {h.map(cv::Mat(4, 4, CV_32F, cv::Scalar(0)))});
  REQUIRE(out[0].objects());
  CHECK(out[0].objects()->count == 0);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  out = h.run(*node, {h.map(cv::Mat(3, 3, CV_32F, cv::Scalar(nan)))});
  CHECK(out[0].objects()->count == 0);
  // NaN and Inf pixels are never part of an area; the maximum is the largest finite value.
  const float inf = std::numeric_limits<float>::infinity();
  out = h.run(*node, {h.map((cv::Mat_<float>(1, 5) << inf, 0.0f, 0.8f, nan, 0.6f))});
  REQUIRE(out[0].objects()->count == 2);
  check_box(item(out[0], 0), 2, 0, 1, 1);
  check_box(item(out[0], 1), 4, 0, 1, 1);
}

TEST_CASE("boxes: random maps match cv::connectedComponentsWithStats and cv::mean") {
  Harness h;
  auto node = h.make(kId);
  for (unsigned seed = 1; seed <= 5; ++seed) {
    CAPTURE(seed);
    cv::Mat map(37, 53, CV_32F);
    cv::RNG(seed).fill(map, cv::RNG::UNIFORM, 0.0, 1.0);
    cv::GaussianBlur(map, map, cv::Size(0, 0), 2.0);
    double hi = 0;
    cv::minMaxLoc(map, nullptr, &hi);
    cv::Mat mask, labels, stats, centroids;
    cv::compare(map, 0.5 * hi, mask, cv::CMP_GE);
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    auto out = h.run(*node, {h.map(map)});
    REQUIRE(out[0].objects()->count == uint32_t(n - 1));
    // Every expected component appears once, with OpenCV's box and area and cv::mean's mean.
    int matched = 0;
    for (int k = 1; k < n; ++k) {
      const cv::Scalar mean = cv::mean(map, labels == k);
      for (uint32_t i = 0; i < out[0].objects()->count; ++i) {
        const saccade_object_t& o = item(out[0], i);
        if (o.box[0] != stats.at<int>(k, cv::CC_STAT_LEFT) ||
            o.box[1] != stats.at<int>(k, cv::CC_STAT_TOP))
          continue;
        CHECK(o.box[2] == stats.at<int>(k, cv::CC_STAT_WIDTH));
        CHECK(o.box[3] == stats.at<int>(k, cv::CC_STAT_HEIGHT));
        CHECK(attribute(o, "area") == stats.at<int>(k, cv::CC_STAT_AREA));
        CHECK(o.score == doctest::Approx(mean[0]).epsilon(1e-5));
        ++matched;
      }
    }
    CHECK(matched == n - 1);
    for (uint32_t i = 1; i < out[0].objects()->count; ++i)
      CHECK(item(out[0], i - 1).score >= item(out[0], i).score);
  }
}
