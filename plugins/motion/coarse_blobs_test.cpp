// Tests of saccade.motion.coarse_blobs through the plugin ABI, on hand-computed cases: the band
// of a moving block at its centroid column with sigma = sigma_at_1m / depth, blobs below
// min_area dropped, nearer blobs wider, depth-only motion, the gate, first frame and reset
// (with `kernel: 1`, so that the differences are the hand-computed ones), and Eq. 2's 7 x 7
// mean joining the two thin edges of a block moved by one pixel into one blob.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace saccade::test;

namespace {
const char* kId = "saccade.motion.coarse_blobs";
// The hand-computed cases below: the mean difference without Eq. 2's box mean.
const std::map<std::string, std::string> kNoMean = {{"kernel", "1"}};

cv::Mat gray64() { return cv::Mat(64, 64, CV_8UC1, cv::Scalar(0)); }
cv::Mat depth64(float metres) { return cv::Mat(64, 64, CV_32FC1, cv::Scalar(metres)); }

struct Frames {
  Harness& h;
  saccade::host::NodeInstance& node;
  // Outputs for one frame; `gate` < 0 = not connected.
  std::vector<PacketRef> run(const cv::Mat& gray, const cv::Mat& depth, float gate = -1) {
    const int32_t gray_format = gray.type() == CV_8UC1 ? SACCADE_PIXEL_GRAY8
                                                       : SACCADE_PIXEL_GRAY32F;
    const int32_t depth_format = depth.type() == CV_16UC1 ? SACCADE_PIXEL_DEPTH16
                                                          : SACCADE_PIXEL_DEPTH32F;
    std::vector<std::vector<PacketRef>> in = {{h.image(gray, gray_format, 8)},
                                              {h.image(depth, depth_format, 8)},
                                              {}};
    if (gate >= 0) in[2].push_back(h.vector({gate, 3.0f}));
    return node.process(in, 0).outputs;
  }
};

// Expected band: exp(-(x - cx)^2 / (2 sigma^2)) divided by its largest value over the columns.
std::vector<float> band(double cx, double sigma) {
  std::vector<float> p(64);
  double top = 0;
  auto g = [&](int x) { return std::exp(-(x - cx) * (x - cx) / (2 * sigma * sigma)); };
  for (int x = 0; x < 64; ++x) top = std::max(top, g(x));
  for (int x = 0; x < 64; ++x) p[size_t(x)] = float(g(x) / top);
  return p;
}

// Every row of `map` equals `profile`.
void check_rows(const cv::Mat& map, const std::vector<float>& profile) {
  REQUIRE(map.size() == cv::Size(64, 64));
  for (int y = 0; y < 64; y += 9)
    for (int x = 0; x < 64; ++x) {
      CAPTURE(x);
      CHECK(map.at<float>(y, x) == doctest::Approx(profile[size_t(x)]).epsilon(1e-4));
    }
}

// Columns where the first row is at least half its maximum.
int half_width(const cv::Mat& map) {
  int n = 0;
  for (int x = 0; x < map.cols; ++x) n += map.at<float>(0, x) >= 0.5f;
  return n;
}
}  // namespace

TEST_CASE("coarse_blobs: a moving block gives a band at its centroid, sigma from its depth") {
  Harness h;
  auto node = h.make(kId, kNoMean);
  Frames f{h, *node};
  // Frame 2 lights an 8x8 block at x 20..27, y 10..17: gray difference 255/255 = 1, depth
  // unchanged, mean 0.5 in the block and 0 elsewhere -> one 64-px blob, centroid x = 23.5.
  // Depth 2 m around it: sigma = 6.5 / 2 = 3.25 px.
  cv::Mat lit = gray64();
  lit(cv::Rect(20, 10, 8, 8)).setTo(255);
  auto first = f.run(gray64(), depth64(2.0f));
  CHECK(cv::countNonZero(mat_of(first[0])) == 0);  // first frame: nothing to compare
  CHECK(first[1].vector()->data[0] == 0.0f);
  auto outs = f.run(lit, depth64(2.0f));
  check_rows(mat_of(outs[0]), band(23.5, 3.25));
  CHECK(outs[1].vector()->data[0] == 1.0f);
  CHECK(outs[1].vector()->data[1] == 1.0f);
  CHECK(std::string(outs[1].vector()->names + SACCADE_NAME_SIZE) == "blobs");

  // The same block going dark again moves nothing else: same band.
  check_rows(mat_of(f.run(gray64(), depth64(2.0f))[0]), band(23.5, 3.25));
  // Nothing changes: zero map.
  CHECK(cv::countNonZero(mat_of(f.run(gray64(), depth64(2.0f))[0])) == 0);
}

TEST_CASE("coarse_blobs: shape blob gives a 2D Gaussian at the centroid, taller than wide") {
  Harness h;
  auto params = kNoMean;
  params["shape"] = "blob";
  params["sigma_y_at_1m"] = "20";
  auto node = h.make(kId, params);
  Frames f{h, *node};
  // The block of the band case: centroid (23.5, 13.5), depth 2 m -> sigma x 3.25, sigma y 10.
  cv::Mat lit = gray64();
  lit(cv::Rect(20, 10, 8, 8)).setTo(255);
  f.run(gray64(), depth64(2.0f));
  const cv::Mat map = mat_of(f.run(lit, depth64(2.0f))[0]);
  REQUIRE(map.size() == cv::Size(64, 64));
  auto g = [](double x, double y) {
    const double u = x - 23.5, v = y - 13.5;
    return std::exp(-u * u / (2 * 3.25 * 3.25) - v * v / (2 * 10.0 * 10.0));
  };
  const double top = g(23, 13);  // the largest value on the pixel grid (a corner of the centre)
  for (int y = 0; y < 64; y += 3)
    for (int x = 0; x < 64; x += 2) {
      CAPTURE(x);
      CAPTURE(y);
      CHECK(map.at<float>(y, x) == doctest::Approx(g(x, y) / top).epsilon(1e-4));
    }
  CHECK(map.at<float>(60, 23) < 1e-3f);  // unlike a band, it fades toward the bottom
}

TEST_CASE("coarse_blobs: blobs below min_area are dropped") {
  Harness h;
  auto node = h.make(kId, kNoMean);
  Frames f{h, *node};
  cv::Mat small = gray64();
  small(cv::Rect(40, 40, 6, 6)).setTo(255);  // 36 px < 40
  f.run(gray64(), depth64(2.0f));
  auto outs = f.run(small, depth64(2.0f));
  CHECK(cv::countNonZero(mat_of(outs[0])) == 0);
  CHECK(outs[1].vector()->data[0] == 0.0f);

  // With a 64-px block too, only that one makes a band (both are above 60 % of the maximum).
  cv::Mat both = small.clone();
  both(cv::Rect(8, 30, 8, 8)).setTo(255);
  f.run(gray64(), depth64(2.0f));
  outs = f.run(both, depth64(2.0f));
  check_rows(mat_of(outs[0]), band(11.5, 3.25));
  CHECK(outs[1].vector()->data[1] == 1.0f);
  // min_area 36 keeps both: two bands summed, then divided by the maximum.
  auto lenient = h.make(kId, {{"min_area", "36"}, {"kernel", "1"}});
  Frames g{h, *lenient};
  g.run(gray64(), depth64(2.0f));
  outs = g.run(both, depth64(2.0f));
  std::vector<float> a = band(11.5, 3.25), b = band(42.5, 3.25), sum(64);
  float top = 0;
  for (size_t x = 0; x < 64; ++x) top = std::max(top, sum[x] = a[x] + b[x]);
  for (float& v : sum) v /= top;
  check_rows(mat_of(outs[0]), sum);
  CHECK(outs[1].vector()->data[1] == 2.0f);
}

TEST_CASE("coarse_blobs: a nearer blob gives a wider band") {
  Harness h;
  auto node = h.make(kId, kNoMean);
  Frames f{h, *node};
  cv::Mat lit = gray64();
  lit(cv::Rect(28, 20, 8, 8)).setTo(255);
  int widths[2];
  const float depths[2] = {1.0f, 4.0f};
  for (int k = 0; k < 2; ++k) {
    node->reset();
    f.run(gray64(), depth64(depths[k]));
    const cv::Mat map = mat_of(f.run(lit, depth64(depths[k]))[0]);
    check_rows(map, band(31.5, 6.5 / depths[k]));
    widths[k] = half_width(map);
  }
  MESSAGE("columns at half maximum: " << widths[0] << " at 1 m, " << widths[1] << " at 4 m");
  CHECK(widths[0] > 2 * widths[1]);

  // Only the centroid's 3x3 neighbourhood counts: near there, far elsewhere.
  cv::Mat mixed = depth64(4.0f);
  mixed(cv::Rect(30, 22, 3, 3)).setTo(1.0f);  // around (31.5, 23.5) -> round (32, 24)
  node->reset();
  f.run(gray64(), mixed);
  const cv::Mat map = mat_of(f.run(lit, mixed)[0]);
  // The 3x3 around (32, 24) has 4 pixels at 1 m and 5 at 4 m: mean 8/3 m.
  check_rows(map, band(31.5, 6.5 / (24.0 / 9.0)));
}

TEST_CASE("coarse_blobs: depth motion alone, and depth holes are not motion") {
  Harness h;
  auto node = h.make(kId, kNoMean);
  Frames f{h, *node};
  // A 10x10 region comes 1 m nearer (3 m -> 2 m): depth difference 1/6 there, gray unchanged.
  cv::Mat nearer = depth64(3.0f);
  nearer(cv::Rect(44, 30, 10, 10)).setTo(2.0f);
  f.run(gray64(), depth64(3.0f));
  check_rows(mat_of(f.run(gray64(), nearer)[0]), band(48.5, 6.5 / 2.0));
  // Readings vanishing (holes, 0) or appearing are not motion.
  cv::Mat holes = nearer.clone();
  holes(cv::Rect(0, 0, 20, 20)).setTo(0.0f);
  CHECK(cv::countNonZero(mat_of(f.run(gray64(), holes)[0])) == 0);
  CHECK(cv::countNonZero(mat_of(f.run(gray64(), nearer)[0])) == 0);
}

TEST_CASE("coarse_blobs: the gate") {
  Harness h;
  auto node = h.make(kId, kNoMean);
  Frames f{h, *node};
  cv::Mat lit = gray64();
  lit(cv::Rect(20, 10, 8, 8)).setTo(255);
  f.run(gray64(), depth64(2.0f), 1.0f);
  auto closed = f.run(lit, depth64(2.0f), 0.0f);
  CHECK(cv::countNonZero(mat_of(closed[0])) == 0);
  CHECK(closed[1].vector()->data[0] == 0.0f);
  // The previous frame was still taken while closed: the open gate compares with `lit`.
  f.run(gray64(), depth64(2.0f), 1.0f);  // block goes dark: band
  auto open = f.run(lit, depth64(2.0f), 1.0f);
  check_rows(mat_of(open[0]), band(23.5, 3.25));
  // Not connected (no packet) = open.
  check_rows(mat_of(f.run(gray64(), depth64(2.0f))[0]), band(23.5, 3.25));
}

TEST_CASE("coarse_blobs: reset clears the previous frames") {
  Harness h;
  auto node = h.make(kId, kNoMean);
  Frames f{h, *node};
  cv::Mat lit = gray64();
  lit(cv::Rect(20, 10, 8, 8)).setTo(255);
  f.run(gray64(), depth64(2.0f));
  node->reset();
  CHECK(cv::countNonZero(mat_of(f.run(lit, depth64(2.0f))[0])) == 0);
  check_rows(mat_of(f.run(gray64(), depth64(2.0f))[0]), band(23.5, 3.25));
}

TEST_CASE("coarse_blobs: full-resolution inputs are subsampled to 64x64") {
  Harness h;
  for (const char* interpolation : {"area", "linear"}) {
    CAPTURE(std::string(interpolation));
    auto node = h.make(kId, {{"interpolation", interpolation}, {"kernel", "1"}});
    Frames f{h, *node};
    // A block 80 px wide at x 300..379 of 640 covers map columns 30..37: centroid 33.5.
    // Depth 2000 mm with holes (0) sprinkled: area means leave them out.
    cv::Mat gray(480, 640, CV_8UC1, cv::Scalar(40)), lit = gray.clone();
    lit(cv::Rect(300, 150, 80, 150)).setTo(220);
    cv::Mat mm(480, 640, CV_16UC1, cv::Scalar(2000));
    for (int y = 0; y < 480; y += 7)
      for (int x = 0; x < 640; x += 5) mm.at<uint16_t>(y, x) = 0;
    f.run(gray, mm);
    const cv::Mat map = mat_of(f.run(lit, mm)[0]);
    cv::Point peak;
    cv::minMaxLoc(map.row(0), nullptr, nullptr, nullptr, &peak);
    CHECK(std::abs(peak.x - 33.5) <= 1.0);
    if (std::string(interpolation) == "area") check_rows(map, band(33.5, 3.25));
  }
}

TEST_CASE("coarse_blobs: Eq. 2's box mean joins the two edges of a block moved by one pixel") {
  // A 4 x 30 block at x 20..23, y 17..46 moves right by one pixel: the difference is two
  // 30-px columns, x = 20 and x = 24, each below the 40-px minimum. A 7 x 7 window holds both
  // only for centres x = 21..23 (the maximum, 14 line pixels); 60 % of it needs 9 line pixels,
  // i.e. both columns over at least 5 rows: centres y = 18..45. One blob of 3 x 28 = 84 px,
  // symmetric about x = 22, its band there.
  cv::Mat before = gray64(), after = gray64();
  before(cv::Rect(20, 17, 4, 30)).setTo(255);
  after(cv::Rect(21, 17, 4, 30)).setTo(255);
  Harness h;
  auto plain = h.make(kId, kNoMean);
  Frames p{h, *plain};
  p.run(before, depth64(2.0f));
  auto outs = p.run(after, depth64(2.0f));
  CHECK(outs[1].vector()->data[0] == 0.0f);  // two 30-px blobs, both dropped
  CHECK(cv::countNonZero(mat_of(outs[0])) == 0);

  auto averaged = h.make(kId);  // kernel 7, the default
  Frames a{h, *averaged};
  a.run(before, depth64(2.0f));
  outs = a.run(after, depth64(2.0f));
  CHECK(outs[1].vector()->data[0] == 1.0f);
  CHECK(outs[1].vector()->data[1] == 1.0f);
  check_rows(mat_of(outs[0]), band(22.0, 3.25));
}

TEST_CASE("coarse_blobs: an even kernel is refused with its value") {
  Harness h;
  try {
    h.make(kId, {{"kernel", "4"}});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(std::string(e.what()).find("param 'kernel' = 4 must be odd") != std::string::npos);
  }
}

TEST_CASE("coarse_blobs: sigma_min above sigma_max is refused with both names") {
  Harness h;
  try {
    h.make(kId, {{"sigma_min", "5"}, {"sigma_max", "4"}});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(std::string(e.what()).find("param 'sigma_min'") != std::string::npos);
    CHECK(std::string(e.what()).find("'sigma_max'") != std::string::npos);
  }
}

TEST_CASE("coarse_blobs: time per call (informative, not asserted)") {
  Harness h;
  for (const char* interpolation : {"area", "linear"}) {
    auto node = h.make(kId, {{"interpolation", interpolation}});
    for (const cv::Size size : {cv::Size(64, 64), cv::Size(640, 480)}) {
      cv::Mat g1 = random_mat(size.height, size.width, CV_32FC1, 1) * 255.0;
      cv::Mat g2 = random_mat(size.height, size.width, CV_32FC1, 2) * 255.0;
      cv::Mat d = random_mat(size.height, size.width, CV_32FC1, 3) * 5.0;
      const std::vector<std::vector<PacketRef>> in[2] = {
          {{h.image(g1, SACCADE_PIXEL_GRAY32F)}, {h.image(d, SACCADE_PIXEL_DEPTH32F)}, {}},
          {{h.image(g2, SACCADE_PIXEL_GRAY32F)}, {h.image(d, SACCADE_PIXEL_DEPTH32F)}, {}}};
      const double us = cpu_us_per_call([&](int i) { node->process(in[i % 2], 0); });
      MESSAGE(std::string(interpolation) << " " << size.width << "x" << size.height << ": " << us
                                         << " us per call");
    }
  }
}
