// Tests of the Haar-like feature set and of saccade.features.haar through the plugin ABI: the
// feature count of Viola–Jones's 24×24 set, hand-computed feature values, every feature of
// several regions against a plain numpy implementation (direct pixel means, no integral image)
// run by /usr/bin/python3, the model's feature selection, and the errors.
#include "haar_features.hpp"

#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <sstream>

using namespace saccade::test;
using saccade::features::HaarFeatureSet;
using saccade::features::HaarGeometry;
using saccade::features::HaarType;

namespace {
const char* kId = "saccade.features.haar";

size_t index_of(const HaarFeatureSet& set, HaarType type, int x, int y, int cw, int ch) {
  for (size_t i = 0; i < set.size(); ++i) {
    const auto& f = set[i];
    if (f.type == type && f.x == x && f.y == y && f.cw == cw && f.ch == ch) return i;
  }
  FAIL("feature not in the set");
  return 0;
}

// The numpy reference: features of each region, each region resized to the window by block
// means (regions are whole multiples of the window here, where INTER_AREA is exactly that).
const char* kNumpyHaar = R"PY(
import numpy as np
w, pstep, sstep = WINDOW, PSTEP, SSTEP
img = np.fromfile("image.f32", dtype=np.float32).astype(np.float64).reshape(ROWS, COLS)
boxes = np.fromfile("boxes.i32", dtype=np.int32).reshape(-1, 4)
cells = [(2, 1, [[1, -1]]), (1, 2, [[1], [-1]]), (3, 1, [[1, -1, 1]]), (1, 3, [[1], [-1], [1]]),
         (2, 2, [[1, -1], [-1, 1]])]
rows = []
for x0, y0, bw, bh in boxes:
    region = img[y0:y0 + bh, x0:x0 + bw]
    win = region.reshape(w, bh // w, w, bw // w).mean(axis=(1, 3))
    sigma = win.std()
    out = []
    for nx, ny, sign in cells:
        sign = np.array(sign)
        for cw in range(sstep, w // nx + 1, sstep):
            for ch in range(sstep, w // ny + 1, sstep):
                for y in range(0, w - ny * ch + 1, pstep):
                    for x in range(0, w - nx * cw + 1, pstep):
                        means = win[y:y + ny * ch, x:x + nx * cw].reshape(ny, ch, nx, cw).mean(axis=(1, 3))
                        white = means[sign > 0].mean()
                        black = means[sign < 0].mean()
                        out.append((white - black) / sigma if sigma > 1e-6 else 0.0)
    rows.append(out)
np.array(rows, dtype=np.float32).tofile("features.f32")
)PY";

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

std::vector<float> numpy_features(const std::string& name, const cv::Mat& image,
                                  const std::vector<cv::Rect>& boxes, int window, int pstep,
                                  int sstep) {
  const fs::path dir = scratch_dir(name);
  REQUIRE(image.type() == CV_32FC1);
  write_binary(dir / "image.f32", std::vector<float>(image.begin<float>(), image.end<float>()));
  std::vector<int32_t> b;
  for (const auto& r : boxes) b.insert(b.end(), {r.x, r.y, r.width, r.height});
  write_binary(dir / "boxes.i32", b);
  std::string script = kNumpyHaar;
  script = replace_all(script, "WINDOW", std::to_string(window));
  script = replace_all(script, "PSTEP", std::to_string(pstep));
  script = replace_all(script, "SSTEP", std::to_string(sstep));
  script = replace_all(script, "ROWS", std::to_string(image.rows));
  script = replace_all(script, "COLS", std::to_string(image.cols));
  run_python(dir, script);
  return read_binary<float>(dir / "features.f32");
}
}  // namespace

TEST_CASE("haar: the 24x24 set has Viola and Jones's 162,336 features; the default subset 10,344") {
  CHECK(HaarFeatureSet(HaarGeometry{24, 1, 1}).size() == 162336);
  CHECK(HaarFeatureSet(HaarGeometry{24, 2, 2}).size() == 10344);
  // Hand count for a 4x4 window, steps 1: edge_h 2x1 cells: cw 1..2, ch 1..4 ->
  // positions (4-2cw+1)(4-ch+1) = (3+1)(4+3+2+1) = 40; edge_v the same; line_h cw 1: 2*10 =
  // 20, line_v 20; diagonal cw, ch 1..2: (3+1)(3+1) = 16. Total 136.
  CHECK(HaarFeatureSet(HaarGeometry{4, 1, 1}).size() == 136);
  CHECK_THROWS_AS(HaarFeatureSet(HaarGeometry{24, 0, 1}), std::invalid_argument);
}

TEST_CASE("haar: hand-computed values of each type") {
  Harness h;
  const HaarFeatureSet set(HaarGeometry{24, 1, 1});
  auto node = h.make(kId, {{"position_step", "1"}, {"size_step", "1"}});
  // Left half 0, right half 100: mean 50, sigma 50.
  cv::Mat halves(24, 24, CV_8UC1, cv::Scalar(0));
  halves(cv::Rect(12, 0, 12, 24)).setTo(100);
  std::vector<float> v = values_of(h.run(*node, h.image(halves, SACCADE_PIXEL_GRAY8))[0]);
  REQUIRE(v.size() == set.size());
  // White = left 12 columns (0), black = right (100): (0 - 100) / 50.
  CHECK(v[index_of(set, HaarType::edge_h, 0, 0, 12, 24)] == doctest::Approx(-2.0));
  // Cells 6 wide at x 6: white [6,12) = 0, black [12,18) = 100.
  CHECK(v[index_of(set, HaarType::edge_h, 6, 3, 6, 5)] == doctest::Approx(-2.0));
  // Vertical edge across the uniform direction: 0.
  CHECK(v[index_of(set, HaarType::edge_v, 0, 0, 24, 12)] == doctest::Approx(0.0));
  // line_h with cells 4 wide at x 8: white [8,12) 0 and [16,20) 100 -> mean 50; black [12,16)
  // 100: (50 - 100) / 50 = -1.
  CHECK(v[index_of(set, HaarType::line_h, 8, 0, 4, 24)] == doctest::Approx(-1.0));
  // Diagonal cells 12x12 at 0: white = top-left (0) + bottom-right (100), black = top-right
  // (100) + bottom-left (0): means equal, 0.
  CHECK(v[index_of(set, HaarType::diagonal, 0, 0, 12, 12)] == doctest::Approx(0.0));

  // A checkerboard of 12x12 quadrants, 0 and 200 (top-left 200): sigma 100.
  cv::Mat quads(24, 24, CV_8UC1, cv::Scalar(0));
  quads(cv::Rect(0, 0, 12, 12)).setTo(200);
  quads(cv::Rect(12, 12, 12, 12)).setTo(200);
  v = values_of(h.run(*node, h.image(quads, SACCADE_PIXEL_GRAY8))[0]);
  CHECK(v[index_of(set, HaarType::diagonal, 0, 0, 12, 12)] == doctest::Approx(2.0));
  // line_v 24 wide, cells 8 tall: white rows [0,8) mean 100, [16,24) mean 100; black [8,16):
  // rows 8-11 mean 100, rows 12-15 mean 100 -> 0.
  CHECK(v[index_of(set, HaarType::line_v, 0, 0, 24, 8)] == doctest::Approx(0.0));
  // edge_v 12 wide at x 0, cells 12 tall: white 200, black 0 -> 2.
  CHECK(v[index_of(set, HaarType::edge_v, 0, 0, 12, 12)] == doctest::Approx(2.0));
}

TEST_CASE("haar: every feature of several regions equals the numpy reference") {
  Harness h;
  cv::Mat image = random_mat(90, 130, CV_32FC1, 7);
  cv::GaussianBlur(image, image, cv::Size(5, 5), 1.2);
  image(cv::Rect(60, 10, 20, 30)) += 0.8f;  // some structure
  const std::vector<cv::Rect> boxes = {{0, 0, 24, 24}, {10, 20, 48, 48}, {70, 4, 48, 72},
                                       {100, 60, 24, 24}};
  std::vector<Harness::Box> objects;
  for (const auto& r : boxes)
    objects.push_back({"focus", float(r.x), float(r.y), float(r.width), float(r.height)});
  struct Case {
    int window, pstep, sstep;
  } cases[] = {{24, 2, 2}, {12, 1, 1}};
  for (const Case& c : cases) {
    CAPTURE(c.window);
    auto node = h.make(kId, {{"window", std::to_string(c.window)},
                             {"position_step", std::to_string(c.pstep)},
                             {"size_step", std::to_string(c.sstep)}});
    const std::vector<float> got = values_of(
        h.run(*node, {h.image(image, SACCADE_PIXEL_GRAY32F, 16), h.objects(objects)})[0]);
    const std::vector<float> ref = numpy_features("haar_numpy_" + std::to_string(c.window), image,
                                                  boxes, c.window, c.pstep, c.sstep);
    const size_t f = HaarFeatureSet(HaarGeometry{c.window, c.pstep, c.sstep}).size();
    REQUIRE(ref.size() == boxes.size() * f);
    REQUIRE(got.size() == ref.size());
    double worst = 0;
    for (size_t i = 0; i < got.size(); ++i) worst = std::max(worst, double(std::abs(got[i] - ref[i])));
    MESSAGE("window " << c.window << ": " << f << " features x " << boxes.size()
                      << " regions, max |node - numpy| = " << worst);
    CHECK(worst < 1e-4);
  }
}

TEST_CASE("haar: flat regions, regions outside the image, color input") {
  Harness h;
  auto node = h.make(kId);
  cv::Mat img(40, 40, CV_8UC1, cv::Scalar(90));
  img(cv::Rect(20, 0, 20, 40)).setTo(10);
  const auto out = values_of(h.run(*node, {h.image(img, SACCADE_PIXEL_GRAY8),
                                           h.objects({{"flat", 0, 0, 18, 18},
                                                      {"outside", 60, 60, 10, 10},
                                                      {"edge", 10, 0, 20, 40}})})[0]);
  const size_t f = out.size() / 3;
  REQUIRE(f == 10344);
  CHECK(std::all_of(out.begin(), out.begin() + long(2 * f), [](float x) { return x == 0.0f; }));
  CHECK(std::any_of(out.begin() + long(2 * f), out.end(), [](float x) { return x != 0.0f; }));

  // BGR gives the features of its BT.601 gray (up to the rounding of the 8-bit gray).
  cv::Mat bgr = random_mat(48, 48, CV_8UC3, 11), gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  const auto from_bgr = values_of(h.run(*node, h.image(bgr, SACCADE_PIXEL_BGR8))[0]);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  const auto from_rgb = values_of(h.run(*node, h.image(rgb, SACCADE_PIXEL_RGB8))[0]);
  const auto from_gray = values_of(h.run(*node, h.image(gray, SACCADE_PIXEL_GRAY8))[0]);
  double worst = 0;
  for (size_t i = 0; i < from_bgr.size(); ++i) {
    CHECK(from_bgr[i] == from_rgb[i]);
    worst = std::max(worst, double(std::abs(from_bgr[i] - from_gray[i])));
  }
  CHECK(worst < 0.05);
}

TEST_CASE("haar: a model restricts the output to its used features, in ascending order") {
  Harness h;
  const fs::path dir = scratch_dir("haar_model");
  write_text(dir / "model.txt",
             "# test model\nsaccade_adaboost 1\nfeature_count 10344\nused 3 7 512 10343\n"
             "classes 2\nclass a\nclass b\n");
  auto all = h.make(kId, {{"names", "true"}});
  auto selected = h.make(kId, {{"model", (dir / "model.txt").string()}, {"names", "true"}});
  const cv::Mat img = random_mat(30, 50, CV_8UC1, 5);
  const std::vector<Harness::Box> boxes = {{"a", 0, 0, 30, 30}, {"b", 20, 5, 30, 25}};
  const PacketRef full = h.run(*all, {h.image(img, SACCADE_PIXEL_GRAY8), h.objects(boxes)})[0];
  const PacketRef part =
      h.run(*selected, {h.image(img, SACCADE_PIXEL_GRAY8), h.objects(boxes)})[0];
  const auto v = values_of(full), u = values_of(part);
  REQUIRE(u.size() == 6);
  const size_t idx[] = {7, 512, 10343};
  for (size_t r = 0; r < 2; ++r)
    for (size_t k = 0; k < 3; ++k) CHECK(u[r * 3 + k] == v[r * 10344 + idx[k]]);
  const auto names = names_of(part);
  CHECK(names[0] == names_of(full)[7]);
  CHECK(names[3] == names[0]);
  CHECK(names_of(full)[0] == "edge_h x0 y0 2x2");

  write_text(dir / "wrong.txt", "saccade_adaboost 1\nfeature_count 162336\nused 1 5\n");
  CHECK(contains(h.create_error(kId, {{"model", (dir / "wrong.txt").string()}}),
                 "trained on 162336 features, but this Haar set"));
  write_text(dir / "bad.txt", "saccade_adaboost 1\nfeature_count 10344\nused 2 9 4\n");
  CHECK(contains(h.create_error(kId, {{"model", (dir / "bad.txt").string()}}),
                 "line 3: 'used' needs 2 ascending feature indices"));
  CHECK(contains(h.create_error(kId, {{"model", (dir / "missing.txt").string()}}),
                 "param 'model': cannot read"));
  write_text(dir / "other.txt", "P2\n");
  CHECK(contains(h.create_error(kId, {{"model", (dir / "other.txt").string()}}),
                 "expected 'saccade_adaboost 1'"));
}

TEST_CASE("haar: margin grows every box on each side by a fraction of its size, then clips") {
  Harness h;
  auto plain = h.make(kId);
  auto grown = h.make(kId, {{"margin", "0.5"}});
  const cv::Mat img = random_mat(60, 80, CV_8UC1, 17);
  // 20 x 10 at (30, 20) grown by 10 and 5 px a side is 40 x 20 at (20, 15); one near the
  // corner, 10 x 10 at (2, 3), grows to (-3, -2)-(17, 18) and is clipped to 17 x 18 at (0, 0).
  const auto with_margin = values_of(h.run(
      *grown, {h.image(img, SACCADE_PIXEL_GRAY8),
               h.objects({{"mid", 30, 20, 20, 10}, {"corner", 2, 3, 10, 10}})})[0]);
  const auto by_hand = values_of(h.run(
      *plain, {h.image(img, SACCADE_PIXEL_GRAY8),
               h.objects({{"mid", 20, 15, 40, 20}, {"corner", 0, 0, 17, 18}})})[0]);
  const auto unchanged = values_of(
      h.run(*plain, {h.image(img, SACCADE_PIXEL_GRAY8),
                     h.objects({{"mid", 30, 20, 20, 10}, {"corner", 2, 3, 10, 10}})})[0]);
  REQUIRE(with_margin.size() == 2 * 10344);
  CHECK(with_margin == by_hand);
  CHECK(with_margin != unchanged);
}

TEST_CASE("haar: bad regions and params are refused with what was wrong") {
  Harness h;
  auto node = h.make(kId);
  const PacketRef img = h.image(cv::Mat(20, 20, CV_8UC1, cv::Scalar(3)), SACCADE_PIXEL_GRAY8);
  PacketRef nan_box = h.objects({{"x", 0, 0, 5, 5}, {"y", std::nanf(""), 0, 5, 5}});
  try {
    h.run(*node, {img, nan_box});
    FAIL("a NaN box was accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "input 'regions': object 1 has an invalid box"));
  }
  PacketRef no_box = h.objects({{"x", 0, 0, 5, 5}});
  no_box.objects()->items[0].flags = 0;
  try {
    h.run(*node, {img, no_box});
    FAIL("an object without a box was accepted");
  } catch (const saccade::host::NodeError& e) {
    CHECK(contains(e.what(), "input 'regions': object 0 has no box"));
  }
  CHECK(contains(h.create_error(kId, {{"window", "8"}, {"size_step", "5"}}),
                 "param 'size_step' = 5 leaves no feature"));
  // No objects: an empty vector.
  CHECK(values_of(h.run(*node, {img, h.objects({})})[0]).empty());
}

TEST_CASE("haar: time for 5 regions with a 50-feature model (informative, not asserted)") {
  Harness h;
  const fs::path dir = scratch_dir("haar_speed");
  std::ostringstream used;
  used << "saccade_adaboost 1\nfeature_count 10344\nused 50";
  for (int k = 0; k < 50; ++k) used << ' ' << k * 200 + 3;
  write_text(dir / "model.txt", used.str() + "\n");
  auto node = h.make(kId, {{"model", (dir / "model.txt").string()}});
  cv::Mat scan = random_mat(211, 361, CV_8UC1, 2);
  const PacketRef img = h.image(scan, SACCADE_PIXEL_GRAY8);
  const PacketRef boxes = h.objects({{"", 10, 10, 40, 60}, {"", 100, 50, 30, 30},
                                     {"", 200, 100, 80, 50}, {"", 300, 20, 40, 40},
                                     {"", 150, 150, 50, 50}});
  const double us = cpu_us_per_call([&](int) { h.run(*node, {img, boxes}); }, 200);
  MESSAGE("5 regions of a 361x211 GRAY8 scan, 50 features each: " << us << " us per call");
}
