// Tests of saccade.fusion.product through the plugin ABI, on hand-computed 2x2 cases.
#include <saccade/test/harness.hpp>

#include <limits>

using namespace saccade::test;

namespace {
const char* kId = "saccade.fusion.product";

cv::Mat m22(float a, float b, float c, float d) { return (cv::Mat_<float>(2, 2) << a, b, c, d); }
}  // namespace

TEST_CASE("product: two maps, each normalized, product normalized") {
  Harness h;
  auto node = h.make(kId);
  // N(a) = [.25 .5; .75 1], N(b) = [1 .75; .5 .25] → [.25 .375; .375 .25] → /0.375.
  auto out = h.run(*node, {h.map(m22(1, 2, 3, 4)), h.map(m22(4, 3, 2, 1))});
  CHECK(out[0].image()->format == SACCADE_PIXEL_GRAY32F);
  CHECK(max_difference(mat_of(out[0]), m22(2.0f / 3, 1, 1, 2.0f / 3)) < 1e-6);
  CHECK(values_of(out[1]) == std::vector<float>{1, 1, 0, 0});
  CHECK(names_of(out[1]) == std::vector<std::string>{"a", "b", "c", "d"});

  // A third factor c: [2/3 1; 1 2/3] ⊙ [.5 .5; .5 1] = [1/3 .5; .5 2/3] → /(2/3).
  out = h.run(*node, {h.map(m22(1, 2, 3, 4)), h.map(m22(4, 3, 2, 1)), h.map(m22(1, 1, 1, 2))});
  CHECK(max_difference(mat_of(out[0]), m22(0.5f, 0.75f, 0.75f, 1)) < 1e-6);
  CHECK(values_of(out[1]) == std::vector<float>{1, 1, 1, 0});
}

TEST_CASE("product: absent and all-zero inputs are skipped, not multiplied as zero") {
  Harness h;
  auto node = h.make(kId);
  const cv::Mat expected = m22(0.25f, 0.5f, 0.75f, 1);  // N(a)
  auto out = h.run(*node, {h.map(m22(1, 2, 3, 4))});
  CHECK(max_difference(mat_of(out[0]), expected) < 1e-6);
  CHECK(values_of(out[1]) == std::vector<float>{1, 0, 0, 0});

  out = h.run(*node, {h.map(m22(1, 2, 3, 4)), h.map(m22(0, 0, 0, 0)), PacketRef(),
                      h.map(m22(0, 0, 0, 0))});
  CHECK(max_difference(mat_of(out[0]), expected) < 1e-6);
  CHECK(values_of(out[1]) == std::vector<float>{1, 0, 0, 0});

  // An all-zero first input is skipped too: the output is N(b), at the size of a.
  out = h.run(*node, {h.map(m22(0, 0, 0, 0)), h.map(m22(4, 3, 2, 1))});
  CHECK(max_difference(mat_of(out[0]), m22(1, 0.75f, 0.5f, 0.25f)) < 1e-6);
  CHECK(values_of(out[1]) == std::vector<float>{0, 1, 0, 0});

  // Nothing carries anything: all zeros. NaN and Inf count as 0.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  out = h.run(*node, {h.map(m22(0, 0, 0, 0)), h.map(m22(nan, 0, inf, 0))});
  CHECK(cv::countNonZero(mat_of(out[0])) == 0);
  CHECK(values_of(out[1]) == std::vector<float>{0, 0, 0, 0});

  // Disjoint supports give an all-zero product (no NaN from normalizing it).
  out = h.run(*node, {h.map(m22(1, 0, 0, 0)), h.map(m22(0, 1, 0, 0))});
  CHECK(cv::countNonZero(mat_of(out[0])) == 0);
}

TEST_CASE("product: inputs of another size are resized to the first input's size") {
  Harness h;
  auto node = h.make(kId, {{"interpolation", "area"}});
  // 4x4 of constant 2x2 blocks 4, 3 / 2, 1: area-resized to 2x2 it is b of the first case.
  cv::Mat big(4, 4, CV_32F);
  big(cv::Rect(0, 0, 2, 2)).setTo(4.0f);
  big(cv::Rect(2, 0, 2, 2)).setTo(3.0f);
  big(cv::Rect(0, 2, 2, 2)).setTo(2.0f);
  big(cv::Rect(2, 2, 2, 2)).setTo(1.0f);
  auto out = h.run(*node, {h.map(m22(1, 2, 3, 4)), h.map(big)});
  CHECK(out[0].image()->width == 2);
  CHECK(out[0].image()->height == 2);
  CHECK(max_difference(mat_of(out[0]), m22(2.0f / 3, 1, 1, 2.0f / 3)) < 1e-6);
}

TEST_CASE("product: minmax normalization and negative values") {
  Harness h;
  // max mode clips negatives to 0 before dividing by the maximum.
  auto max_node = h.make(kId);
  auto out = h.run(*max_node, {h.map(m22(-1, 2, 0, 4))});
  CHECK(max_difference(mat_of(out[0]), m22(0, 0.5f, 0, 1)) < 1e-6);
  // minmax: a = [0 1/3; 2/3 1], b = [1 0; 0 1] ([5 3; 3 5]) → [0 0; 0 1].
  auto mm = h.make(kId, {{"normalize", "minmax"}});
  out = h.run(*mm, {h.map(m22(1, 2, 3, 4)), h.map(m22(5, 3, 3, 5))});
  CHECK(max_difference(mat_of(out[0]), m22(0, 0, 0, 1)) < 1e-6);
  // Without input normalization only the running product is normalized, starting with a:
  // N(a) ⊙ b = [0 1/3; 2/3 1] ⊙ [5 3; 3 5] = [0 1; 2 5] → [0 .2; .4 1].
  auto raw = h.make(kId, {{"normalize", "minmax"}, {"normalize_inputs", "false"}});
  out = h.run(*raw, {h.map(m22(1, 2, 3, 4)), h.map(m22(5, 3, 3, 5))});
  CHECK(max_difference(mat_of(out[0]), m22(0, 0.2f, 0.4f, 1)) < 1e-6);
}

TEST_CASE("product: odd-sized random maps match the same steps done with OpenCV") {
  Harness h;
  auto node = h.make(kId);
  for (const cv::Size size : {cv::Size(7, 3), cv::Size(1, 5), cv::Size(13, 9), cv::Size(64, 64)}) {
    CAPTURE(size);
    cv::Mat a(size, CV_32F), b(size, CV_32F), c(size, CV_32F);
    cv::randu(a, 0.1, 2.0);
    cv::randu(b, 0.1, 3.0);
    cv::randu(c, 0.1, 1.0);
    const auto by_max = [](const cv::Mat& m) {
      double hi = 0;
      cv::minMaxLoc(m, nullptr, &hi);
      return cv::Mat(m / hi);
    };
    const cv::Mat expected = by_max(by_max(by_max(a).mul(by_max(b))).mul(by_max(c)));
    auto out = h.run(*node, {h.map(a), h.map(b), h.map(c)});
    CHECK(max_difference(mat_of(out[0]), expected) < 1e-6);
  }
}
