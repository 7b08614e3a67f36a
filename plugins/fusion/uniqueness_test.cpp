// Tests of saccade.fusion.uniqueness through the plugin ABI: hand-computed cases of the paper's
// w() and n(0, m) (Frintrop et al. 2005 §4.2, the Fig. 5 argument), the local-maximum rule,
// and random plateau-rich maps against the same fusion written with numpy/scipy.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <sstream>

using namespace saccade::test;

namespace {
const char* kUniquenessId = "saccade.fusion.uniqueness";

// A rows×cols map of zeros with `value` at each (x, y) of `at`.
cv::Mat peaks(int rows, int cols, std::initializer_list<cv::Point> at, float value = 1.0f) {
  cv::Mat m(rows, cols, CV_32F, cv::Scalar(0));
  for (const cv::Point p : at) m.at<float>(p) = value;
  return m;
}

std::vector<float> first(const std::vector<float>& v, size_t n) {
  return std::vector<float>(v.begin(), v.begin() + long(n));
}
}  // namespace

TEST_CASE("uniqueness: two equally strong peaks keep their weight (Fig. 5)") {
  Harness h;
  auto node = h.make(kUniquenessId);
  // A: two peaks of 1; B: one peak of 1. w(A) = A / sqrt(2), w(B) = B; the sum's maximum is 1,
  // the largest input value, so n(0, 1) leaves it: the two peaks stay at 1/sqrt(2) = 0.707
  // next to the single one at 1 (N() would give them 0: itti_normalize_test.cpp).
  const cv::Mat a = peaks(5, 11, {{1, 2}, {9, 2}});
  const cv::Mat b = peaks(5, 11, {{5, 2}});
  auto out = h.run(*node, {h.map(a), h.map(b)});
  const cv::Mat expected = a / std::sqrt(2.0f) + b;
  CHECK(max_difference(mat_of(out[0]), expected) < 1e-6);
  CHECK(first(values_of(out[1]), 3) == std::vector<float>{2, 1, 0});
  CHECK(names_of(out[1])[1] == "in1");
  const auto w = values_of(out[2]);
  CHECK(w[0] == doctest::Approx(1 / std::sqrt(2.0)));
  CHECK(w[1] == doctest::Approx(1.0));
  CHECK(w[2] == 0.0f);
}

TEST_CASE("uniqueness: one peak among many favours the single-peak map") {
  Harness h;
  auto node = h.make(kUniquenessId);
  // A: one peak of 1; B: four peaks of 1 (one white object, four black ones): w(B) = B / 2.
  const cv::Mat a = peaks(6, 12, {{2, 1}});
  const cv::Mat b = peaks(6, 12, {{6, 1}, {9, 1}, {6, 4}, {9, 4}});
  auto out = h.run(*node, {h.map(a), h.map(b)});
  CHECK(max_difference(mat_of(out[0]), a + b * 0.5) < 1e-6);
  CHECK(first(values_of(out[1]), 2) == std::vector<float>{1, 4});
  CHECK(first(values_of(out[2]), 2) == std::vector<float>{1.0f, 0.5f});
}

TEST_CASE("uniqueness: n(0, m) scales the sum to the largest input value") {
  Harness h;
  // Peaks of 2 (in0) and 4 (in1) on the same pixel, one maximum each (weight 1): the sum is 6
  // there, scaled to m = 4: (a + b) · 4/6. The 3 beside b's 4 is above 0.5 · 4 but has a
  // higher neighbour: not a maximum.
  cv::Mat a = peaks(3, 6, {{1, 1}}, 2.0f);
  cv::Mat b = peaks(3, 6, {{1, 1}}, 4.0f);
  b.at<float>(1, 2) = 3.0f;
  auto paper = h.make(kUniquenessId);
  auto out = h.run(*paper, {h.map(a), h.map(b)});
  CHECK(max_difference(mat_of(out[0]), (a + b) * (4.0f / 6.0f)) < 1e-6);
  CHECK(first(values_of(out[1]), 2) == std::vector<float>{1, 1});

  auto one = h.make(kUniquenessId, {{"scale", "one"}});
  out = h.run(*one, {h.map(a), h.map(b)});
  CHECK(max_difference(mat_of(out[0]), (a + b) / 6.0f) < 1e-6);
  auto none = h.make(kUniquenessId, {{"scale", "none"}});
  out = h.run(*none, {h.map(a), h.map(b)});
  CHECK(max_difference(mat_of(out[0]), a + b) < 1e-6);
}

TEST_CASE("uniqueness: what counts as a local maximum") {
  Harness h;
  auto node = h.make(kUniquenessId);  // peak_fraction 0.5
  // Row 1: a 2×2 plateau of 1 (one maximum), a flat shoulder of 0.6 beside a 0.9 (none: the
  // 0.9 is the maximum), a corner peak of 0.7 (counts: the border is ignored), a lone 0.4
  // (below 0.5 · 1).
  cv::Mat m(6, 12, CV_32F, cv::Scalar(0));
  m(cv::Rect(1, 1, 2, 2)) = 1.0f;
  m(cv::Rect(5, 1, 3, 1)) = 0.6f;
  m.at<float>(1, 8) = 0.9f;
  m.at<float>(5, 11) = 0.7f;
  m.at<float>(4, 4) = 0.4f;
  auto out = h.run(*node, {h.map(m)});
  CHECK(values_of(out[1])[0] == 3);  // plateau, 0.9, corner
  // A single map is divided by sqrt(3) and scaled back to its own maximum: unchanged.
  CHECK(max_difference(mat_of(out[0]), m) < 1e-6);

  auto all = h.make(kUniquenessId, {{"peak_fraction", "0"}});
  CHECK(values_of(h.run(*all, {h.map(m)})[1])[0] == 4);  // + the 0.4
  auto top = h.make(kUniquenessId, {{"peak_fraction", "1"}});
  CHECK(values_of(h.run(*top, {h.map(m)})[1])[0] == 1);  // only the plateau of 1
}

TEST_CASE("uniqueness: absent, all-zero, NaN and negative maps; resizing to in0") {
  Harness h;
  auto node = h.make(kUniquenessId);
  const cv::Mat a = peaks(4, 4, {{1, 1}});
  cv::Mat bad(4, 4, CV_32F, cv::Scalar(-2));
  bad.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  bad.at<float>(0, 1) = std::numeric_limits<float>::infinity();
  // in1 absent, in2 all zero, in3 only NaN, Inf and negatives: all skipped.
  auto out = h.run(*node, {h.map(a), PacketRef(), h.map(cv::Mat::zeros(4, 4, CV_32F)),
                           h.map(bad)});
  CHECK(max_difference(mat_of(out[0]), a) < 1e-6);
  CHECK(first(values_of(out[1]), 4) == std::vector<float>{1, 0, 0, 0});

  // All-zero in0: skipped, but it sets the size; a 2×2 map of 4 everywhere (one plateau) is
  // resized (nearest) to 4×4 and is the result.
  auto nearest = h.make(kUniquenessId, {{"interpolation", "nearest"}});
  out = h.run(*nearest, {h.map(cv::Mat::zeros(4, 4, CV_32F)),
                         h.map(cv::Mat(2, 2, CV_32F, cv::Scalar(4)))});
  CHECK(max_difference(mat_of(out[0]), cv::Mat(4, 4, CV_32F, cv::Scalar(4))) < 1e-6);
  CHECK(first(values_of(out[1]), 2) == std::vector<float>{0, 1});

  // Nothing carries anything: all zeros.
  out = h.run(*node, {h.map(cv::Mat::zeros(3, 5, CV_32F))});
  CHECK(cv::countNonZero(mat_of(out[0])) == 0);
  CHECK(values_of(out[2])[0] == 0.0f);
}

TEST_CASE("uniqueness: random plateau-rich maps match numpy/scipy") {
  Harness h;
  auto node = h.make(kUniquenessId);
  const auto dir = scratch_dir(SACCADE_TEST_DIR, "uniqueness");
  // Blurred noise quantized to steps of 0.05: many maxima, many of them plateaus.
  std::vector<cv::Mat> maps;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    cv::Mat m = random_mat(23, 31, CV_32F, seed);
    cv::GaussianBlur(m, m, cv::Size(0, 0), 1.2);
    cv::Mat q;
    m.convertTo(q, CV_32F, 40.0);
    for (int y = 0; y < q.rows; ++y)
      for (int x = 0; x < q.cols; ++x) q.at<float>(y, x) = std::round(q.at<float>(y, x)) / 20;
    maps.push_back(q);
    write_binary(dir / ("map" + std::to_string(seed) + ".f32"),
                 std::vector<float>(q.begin<float>(), q.end<float>()));
  }
  const std::string script = R"(
import numpy as np
from scipy import ndimage
def maxima(m, threshold):
    # Regional maxima: 8-connected plateaus of one value whose pixels all equal the 3x3
    # maximum around them (outside the image counts as lower).
    top = ndimage.maximum_filter(m, size=3, mode='constant', cval=-np.inf)
    count = 0
    for v in np.unique(m[(m > 0) & (m >= threshold)]):
        labels, n = ndimage.label(m == v, structure=np.ones((3, 3)))
        for i in range(1, n + 1):
            if np.all(top[labels == i] == v):
                count += 1
    return count
maps = [np.fromfile('map%d.f32' % k, dtype=np.float32).reshape(23, 31) for k in (1, 2, 3)]
counts = [maxima(m, np.float32(0.5) * m.max()) for m in maps]
s = sum(m.astype(np.float64) / np.sqrt(c) for m, c in zip(maps, counts))
s *= max(m.max() for m in maps) / s.max()
print(*counts)
s.astype(np.float32).tofile('fused.f32')
)";
  std::istringstream printed(run_python(dir, script));
  std::vector<float> counts(3);
  for (float& c : counts) printed >> c;
  REQUIRE(printed);
  CHECK(counts[0] > 3);  // the case is not trivial
  auto out = h.run(*node, {h.map(maps[0]), h.map(maps[1]), h.map(maps[2])});
  CHECK(first(values_of(out[1]), 3) == counts);
  const auto fused = read_binary<float>(dir / "fused.f32");
  REQUIRE(fused.size() == 23u * 31u);
  CHECK(max_difference(mat_of(out[0]), cv::Mat(23, 31, CV_32F, (void*)fused.data())) < 1e-5);
}

TEST_CASE("uniqueness and itti_normalize: four 91×53 maps, same result every call (cost printed)") {
  // The size of scale 2 of a 361×211 scan: the four orientation maps fused into O.
  Harness h;
  std::vector<PacketRef> maps;
  for (unsigned seed = 11; seed <= 14; ++seed) {
    cv::Mat m = random_mat(53, 91, CV_32F, seed);
    cv::GaussianBlur(m, m, cv::Size(0, 0), 2.0);
    maps.push_back(h.map(m));
  }
  for (const std::string id : {kUniquenessId, "saccade.fusion.itti_normalize"}) {
    CAPTURE(id);
    auto node = h.make(id);
    const cv::Mat reference = mat_of(h.run(*node, maps)[0]);
    bool same = true;
    const double us = cpu_us_per_call([&](int) {
      same = same && max_difference(mat_of(h.run(*node, maps)[0]), reference) == 0;
    });
    CHECK(same);
    MESSAGE(id << ", four 91x53 maps: " << us << " us per call (thread CPU time)");
  }
}
