// Tests of saccade.fusion.itti_normalize through the plugin ABI: hand-computed cases of Itti,
// Koch & Niebur's N() (the suppression of two equal peaks that Frintrop et al. 2005 §4.2 argue
// against), and random plateau-rich maps against N() written with numpy/scipy.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <sstream>

using namespace saccade::test;

namespace {
const char* kIttiId = "saccade.fusion.itti_normalize";

cv::Mat peaks(int rows, int cols, std::initializer_list<std::pair<cv::Point, float>> at) {
  cv::Mat m(rows, cols, CV_32F, cv::Scalar(0));
  for (const auto& [p, v] : at) m.at<float>(p) = v;
  return m;
}

std::vector<float> first_values(const std::vector<float>& v, size_t n) {
  return std::vector<float>(v.begin(), v.begin() + long(n));
}
}  // namespace

TEST_CASE("itti_normalize: two equally strong peaks are suppressed, a single one is kept") {
  Harness h;
  auto node = h.make(kIttiId);
  // The maps of uniqueness_test.cpp's Fig. 5 case. A: two peaks of 1 → m̄ = 1, (1 − 1)² = 0;
  // B: one peak → no other maximum, m̄ = 0, weight 1. The sum is B alone, where w() kept A's
  // peaks at 0.707.
  const cv::Mat a = peaks(5, 11, {{{1, 2}, 1.0f}, {{9, 2}, 1.0f}});
  const cv::Mat b = peaks(5, 11, {{{5, 2}, 1.0f}});
  auto out = h.run(*node, {h.map(a), h.map(b)});
  CHECK(max_difference(mat_of(out[0]), b) < 1e-6);
  CHECK(first_values(values_of(out[1]), 3) == std::vector<float>{2, 1, 0});
  CHECK(first_values(values_of(out[2]), 3) == std::vector<float>{0, 1, 0});
}

TEST_CASE("itti_normalize: rescaling to [0, M] and the mean of the other maxima") {
  Harness h;
  // Peaks 4, 2, 2 and 1 (min 0): rescaled to [0, 1] they are 1, .5, .5, .25; with
  // peak_fraction 0.1 all count: m̄ = (.5 + .5 + .25) / 3 = 5/12, weight (7/12)².
  const cv::Mat a = peaks(5, 12, {{{1, 1}, 4.0f}, {{5, 1}, 2.0f}, {{9, 1}, 2.0f},
                                  {{5, 3}, 1.0f}});
  auto node = h.make(kIttiId);
  auto out = h.run(*node, {h.map(a)});
  const double w = (7.0 / 12) * (7.0 / 12);
  CHECK(values_of(out[1])[0] == 4);
  CHECK(values_of(out[2])[0] == doctest::Approx(w));
  CHECK(max_difference(mat_of(out[0]), a * (w / 4)) < 1e-6);

  // peak_fraction 0.3 leaves out the .25: m̄ = .5, weight .25. M = 2: everything doubles,
  // m̄ = 1, weight (2 − 1)² = 1, the map [0, 2] · 1.
  auto strict = h.make(kIttiId, {{"peak_fraction", "0.3"}});
  out = h.run(*strict, {h.map(a)});
  CHECK(values_of(out[1])[0] == 3);
  CHECK(values_of(out[2])[0] == doctest::Approx(0.25));
  auto range2 = h.make(kIttiId, {{"peak_fraction", "0.3"}, {"range", "2"}});
  out = h.run(*range2, {h.map(a)});
  CHECK(values_of(out[2])[0] == doctest::Approx(1.0));
  CHECK(max_difference(mat_of(out[0]), a * 0.5) < 1e-6);

  // A map that does not reach 0 is rescaled from its minimum: 1 + a → a / 4 again.
  out = h.run(*node, {h.map(a + 1.0f)});
  CHECK(max_difference(mat_of(out[0]), a * (w / 4)) < 1e-6);
  // scale: one → the sum divided by its maximum.
  auto one = h.make(kIttiId, {{"scale", "one"}});
  out = h.run(*one, {h.map(a)});
  CHECK(max_difference(mat_of(out[0]), a / 4) < 1e-6);
}

TEST_CASE("itti_normalize: flat, absent and all-zero maps are skipped") {
  Harness h;
  auto node = h.make(kIttiId);
  const cv::Mat a = peaks(3, 3, {{{1, 1}, 2.0f}});
  auto out = h.run(*node, {h.map(cv::Mat(3, 3, CV_32F, cv::Scalar(5))), PacketRef(),
                           h.map(cv::Mat::zeros(3, 3, CV_32F)), h.map(a)});
  CHECK(max_difference(mat_of(out[0]), a / 2) < 1e-6);
  CHECK(first_values(values_of(out[1]), 4) == std::vector<float>{0, 0, 0, 1});
}

TEST_CASE("itti_normalize: random plateau-rich maps match numpy/scipy") {
  Harness h;
  auto node = h.make(kIttiId);
  const auto dir = scratch_dir(SACCADE_TEST_DIR, "itti_normalize");
  std::vector<cv::Mat> maps;
  for (unsigned seed = 4; seed <= 5; ++seed) {
    cv::Mat m = random_mat(19, 26, CV_32F, seed);
    cv::GaussianBlur(m, m, cv::Size(0, 0), 1.0);
    for (int y = 0; y < m.rows; ++y)
      for (int x = 0; x < m.cols; ++x)
        m.at<float>(y, x) = std::round(m.at<float>(y, x) * 40) / 20 - 0.7f;  // some negative
    maps.push_back(m);
    write_binary(dir / ("map" + std::to_string(seed) + ".f32"),
                 std::vector<float>(m.begin<float>(), m.end<float>()));
  }
  const std::string script = R"(
import numpy as np
from scipy import ndimage
def maxima(m, threshold):
    top = ndimage.maximum_filter(m, size=3, mode='constant', cval=-np.inf)
    values = []
    for v in np.unique(m[(m > 0) & (m >= threshold)]):
        labels, n = ndimage.label(m == v, structure=np.ones((3, 3)))
        values += [v for i in range(1, n + 1) if np.all(top[labels == i] == v)]
    return values
total = 0
for k in (4, 5):
    m = np.maximum(np.fromfile('map%d.f32' % k, dtype=np.float32).reshape(19, 26), 0)
    lo, hi = m.min(), m.max()
    r = np.minimum((m - lo) * (np.float32(1) / (hi - lo)), np.float32(1))
    r[m == hi] = 1
    v = maxima(r, np.float32(0.1))
    others = (sum(map(float, v)) - 1) / (len(v) - 1) if len(v) > 1 else 0.0
    total = total + r.astype(np.float64) * (1 - others) ** 2
    print(len(v), end=' ')
total.astype(np.float32).tofile('fused.f32')
)";
  std::istringstream printed(run_python(dir, script));
  std::vector<float> counts(2);
  for (float& c : counts) printed >> c;
  REQUIRE(printed);
  CHECK(counts[0] > 2);
  auto out = h.run(*node, {h.map(maps[0]), h.map(maps[1])});
  CHECK(first_values(values_of(out[1]), 2) == counts);
  const auto fused = read_binary<float>(dir / "fused.f32");
  REQUIRE(fused.size() == 19u * 26u);
  CHECK(max_difference(mat_of(out[0]), cv::Mat(19, 26, CV_32F, (void*)fused.data())) < 1e-5);
}
