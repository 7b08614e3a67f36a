// Tests of saccade.io.overlay through the plugin ABI: box and ellipse pixels have the drawing
// color where hand geometry puts them, and the heat map blend equals a hand computation with
// cv::applyColorMap's color of each normalized value; ids and bar texts equal cv::putText's
// rendering at the documented place, bar lengths equal round(value / range · bar_length).
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

#include <cmath>

using namespace saccade::test;

namespace {
const char* kOverlayId = "saccade.io.overlay";

PacketRef objects_with_box(Harness& h, float x, float y, float w, float hgt, bool ellipse) {
  PacketRef p = h.packets->objects(h.next_pool++, 2);
  saccade_objects_t& o = *p.objects();
  o.count = 1;
  saccade_object_t& a = *o.items;
  a.id = 1;
  a.flags = SACCADE_OBJECT_HAS_BOX;
  a.box[0] = x; a.box[1] = y; a.box[2] = w; a.box[3] = hgt;
  a.score = 0.9f;
  if (ellipse) {
    a.attribute_count = 1;
    std::snprintf(a.attributes[0].name, SACCADE_NAME_SIZE, "ellipse");
    a.attributes[0].value = 1;
  }
  return p;
}

cv::Vec3b colormap_color(int value, int map) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(value)), colored;
  cv::applyColorMap(one, colored, map);
  return colored.at<cv::Vec3b>(0, 0);
}
}  // namespace

TEST_CASE("overlay: a box edge has the box color, its inside keeps the image; gray → BGR") {
  Harness h;
  auto node = h.make(kOverlayId, {{"color", "[10, 20, 250]"}, {"thickness", "1"}, {"labels", "false"},
                           {"scores", "false"}});
  const cv::Mat gray(40, 50, CV_8UC1, cv::Scalar(77));
  auto out = node->process({{h.image(gray, SACCADE_PIXEL_GRAY8, 8)},
                            {objects_with_box(h, 10, 5, 20, 15, false)}, {}},
                           0).outputs[0];
  REQUIRE(out.image()->format == SACCADE_PIXEL_BGR8);
  const cv::Mat m = mat_of(out);
  const cv::Vec3b box(10, 20, 250), background(77, 77, 77);
  CHECK(m.at<cv::Vec3b>(5, 10) == box);    // top-left corner
  CHECK(m.at<cv::Vec3b>(19, 29) == box);   // bottom-right: (x + w - 1, y + h - 1)
  CHECK(m.at<cv::Vec3b>(12, 10) == box);   // left edge
  CHECK(m.at<cv::Vec3b>(5, 20) == box);    // top edge
  CHECK(m.at<cv::Vec3b>(12, 20) == background);  // inside
  CHECK(m.at<cv::Vec3b>(20, 30) == background);  // just outside
  CHECK(m.at<cv::Vec3b>(12, 9) == background);
}

TEST_CASE("overlay: an `ellipse` attribute draws the inscribed ellipse, not the box") {
  Harness h;
  auto node = h.make(kOverlayId, {{"thickness", "1"}, {"labels", "false"}, {"scores", "false"}});
  const cv::Mat bgr(40, 40, CV_8UC3, cv::Scalar(0, 0, 0));
  // Box 5..25 x 5..25: inscribed circle centred at (15, 15), radius 10.
  auto out = node->process({{h.image(bgr, SACCADE_PIXEL_BGR8, 8)},
                            {objects_with_box(h, 5, 5, 21, 21, true)}, {}},
                           0).outputs[0];
  const cv::Mat m = mat_of(out);
  const cv::Vec3b green(0, 255, 0), black(0, 0, 0);
  CHECK(m.at<cv::Vec3b>(15, 5) == green);   // leftmost point of the circle
  CHECK(m.at<cv::Vec3b>(5, 15) == green);   // topmost
  CHECK(m.at<cv::Vec3b>(5, 5) == black);    // the box corner stays empty
  CHECK(m.at<cv::Vec3b>(15, 15) == black);  // centre
}

TEST_CASE("overlay: the heat map blend matches a hand computation") {
  Harness h;
  auto node = h.make(kOverlayId, {{"alpha", "0.25"}, {"colormap", "jet"}});
  const cv::Mat image(1, 3, CV_8UC3, cv::Scalar(100, 150, 200));
  // Map values 2, 4, 6 normalize to 0, 127.5 → 128 (rounded), 255.
  const cv::Mat map = (cv::Mat_<float>(1, 3) << 2.0f, 4.0f, 6.0f);
  auto out = node->process({{h.image(image, SACCADE_PIXEL_BGR8, 8)}, {},
                            {h.image(map, SACCADE_PIXEL_GRAY32F, 8)}},
                           0).outputs[0];
  const cv::Mat m = mat_of(out);
  const int levels[3] = {0, 128, 255};
  const double pixel[3] = {100, 150, 200};
  for (int x = 0; x < 3; ++x) {
    const cv::Vec3b c = colormap_color(levels[x], cv::COLORMAP_JET);
    for (int ch = 0; ch < 3; ++ch) {
      const int expected = int(std::lround(0.75 * pixel[ch] + 0.25 * c[ch]));
      CHECK_MESSAGE(std::abs(int(m.at<cv::Vec3b>(0, x)[ch]) - expected) <= 1,
                    "x " << x << " channel " << ch);
    }
  }
}

TEST_CASE("overlay: a smaller map is resized to the image; labels are drawn in the color") {
  Harness h;
  auto node = h.make(kOverlayId, {{"alpha", "1"}, {"colormap", "hot"}});
  const cv::Mat image(20, 20, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Mat map(5, 5, CV_32FC1, cv::Scalar(3.0f));  // constant → level 0 everywhere
  auto out = node->process({{h.image(image, SACCADE_PIXEL_BGR8, 8)}, {},
                            {h.image(map, SACCADE_PIXEL_GRAY32F, 8)}},
                           0).outputs[0];
  const cv::Mat m = mat_of(out);
  REQUIRE(m.size() == cv::Size(20, 20));
  CHECK(m.at<cv::Vec3b>(19, 19) == colormap_color(0, cv::COLORMAP_HOT));

  auto labelled = h.make(kOverlayId, {{"color", "[255, 0, 0]"}});
  const cv::Mat big(60, 80, CV_8UC3, cv::Scalar(0, 0, 0));
  const cv::Mat drawn = mat_of(labelled->process({{h.image(big, SACCADE_PIXEL_BGR8, 8)},
                                                  {objects_with_box(h, 10, 30, 40, 20, false)},
                                                  {}}, 0).outputs[0]);
  // Text "#1 0.90" sits above the box (rows < 30); some of its pixels are blue.
  const cv::Mat above = drawn(cv::Rect(0, 0, 80, 28));
  std::vector<cv::Mat> channels;
  cv::split(above, channels);
  CHECK(cv::countNonZero(channels[0]) > 10);
  CHECK(cv::countNonZero(channels[2]) == 0);
}

TEST_CASE("overlay: a map that is not GRAY32F is refused naming the port") {
  Harness h;
  auto node = h.make(kOverlayId);
  try {
    node->process({{h.image(cv::Mat(2, 2, CV_8UC3, cv::Scalar(0)), SACCADE_PIXEL_BGR8, 8)}, {},
                   {h.image(cv::Mat(2, 2, CV_8UC1, cv::Scalar(0)), SACCADE_PIXEL_GRAY8, 8)}},
                  0);
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(contains(e.what(), "input 'map': pixel format GRAY8 is not accepted (GRAY32F)"));
  }
}

namespace {
struct OverlayObject {
  int64_t id = 1;
  const char* label = "";
  float box[4] = {0, 0, 0, 0};
  float score = NAN;
  std::vector<std::pair<const char*, float>> attributes;
};

PacketRef overlay_objects(Harness& h, const std::vector<OverlayObject>& objects) {
  PacketRef p = h.packets->objects(h.next_pool++, uint32_t(objects.size()));
  saccade_objects_t& o = *p.objects();
  o.count = uint32_t(objects.size());
  for (size_t k = 0; k < objects.size(); ++k) {
    saccade_object_t& a = o.items[k];
    a = saccade_object_t{};
    a.id = objects[k].id;
    std::snprintf(a.label, SACCADE_NAME_SIZE, "%s", objects[k].label);
    a.flags = SACCADE_OBJECT_HAS_BOX;
    std::copy(objects[k].box, objects[k].box + 4, a.box);
    a.score = objects[k].score;
    a.attribute_count = uint32_t(objects[k].attributes.size());
    for (size_t i = 0; i < objects[k].attributes.size(); ++i) {
      std::snprintf(a.attributes[i].name, SACCADE_NAME_SIZE, "%s", objects[k].attributes[i].first);
      a.attributes[i].value = objects[k].attributes[i].second;
    }
  }
  return p;
}

cv::Mat render_overlay(Harness& h, const std::map<std::string, std::string>& params,
                       const cv::Mat& image,
               const std::vector<OverlayObject>& objects) {
  auto node = h.make(kOverlayId, params);
  return mat_of(node->process({{h.image(image, SACCADE_PIXEL_BGR8, 8)},
                               {overlay_objects(h, objects)}, {}},
                              0).outputs[0])
      .clone();
}

// The columns of row `y` that have `color`, as [first, last] runs.
std::vector<std::pair<int, int>> color_runs_in_row(const cv::Mat& m, int y, cv::Vec3b color) {
  std::vector<std::pair<int, int>> runs;
  for (int x = 0; x < m.cols; ++x) {
    if (m.at<cv::Vec3b>(y, x) != color) continue;
    if (!runs.empty() && runs.back().second == x - 1)
      runs.back().second = x;
    else
      runs.emplace_back(x, x);
  }
  return runs;
}

// The run of `color_runs_in_row` that contains column `x`, or (-1, -1).
std::pair<int, int> color_run_at(const cv::Mat& m, int y, int x, cv::Vec3b color) {
  for (const auto& run : color_runs_in_row(m, y, color))
    if (run.first <= x && x <= run.second) return run;
  return {-1, -1};
}

// The rows of column `x` that have `color`.
std::vector<int> color_rows_in_column(const cv::Mat& m, int x, cv::Vec3b color) {
  std::vector<int> rows;
  for (int y = 0; y < m.rows; ++y)
    if (m.at<cv::Vec3b>(y, x) == color) rows.push_back(y);
  return rows;
}

const std::map<std::string, std::string> kBarsOnly = {
    {"color", "[0, 0, 255]"}, {"thickness", "1"}, {"labels", "false"}, {"scores", "false"},
    {"bars", "attention"},    {"bar_length", "40"}, {"bar_height", "4"}};
const cv::Vec3b kBarRed(0, 0, 255), kBarDarkRed(0, 0, 64), kBarGray(50, 50, 50);

// Width and row height of the bar block of one "attention 0.50" bar with kBarsOnly's params.
std::pair<int, int> attention_block() {
  int baseline = 0;
  const cv::Size text =
      cv::getTextSize("attention 0.50", cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &baseline);
  return {40 + 3 + text.width, std::max(4, text.height) + 2};
}

// One object, box (10, 10) to (29, 29), with attribute `attention` = `value`.
std::vector<OverlayObject> attention_at(float value) {
  return {{1, "", {10, 10, 20, 20}, NAN, {{"attention", value}}}};
}
}  // namespace

TEST_CASE("overlay: a bar's filled length is round(value / range · bar_length), beside the box") {
  Harness h;
  const cv::Mat gray(80, 300, CV_8UC3, cv::Scalar(50, 50, 50));
  // Box from (10, 10) to (29, 29): the bar starts at 29 + thickness 1 + 2 = 32.
  const cv::Mat m = render_overlay(h, kBarsOnly, gray, attention_at(0.25f));
  const std::vector<int> bar_rows = color_rows_in_column(m, 33, kBarRed);
  REQUIRE(bar_rows.size() == 4);  // bar_height
  CHECK(bar_rows.back() - bar_rows.front() == 3);
  CHECK(bar_rows.front() >= 10);  // starts at the box's top
  const int y = bar_rows.front() + 1;
  // 0.25 · 40 = 10 filled pixels, then 30 in a quarter of the color (255 / 4 = 63.75 -> 64).
  CHECK(color_run_at(m, y, 32, kBarRed) == std::make_pair(32, 41));
  CHECK(color_run_at(m, y, 42, kBarDarkRed) == std::make_pair(42, 71));
  CHECK(m.at<cv::Vec3b>(y, 31) == kBarGray);
  CHECK(m.at<cv::Vec3b>(y, 72) == kBarGray);

  // bar_range [0, 2]: 0.7 -> 0.35 · 40 = 14; beyond the range is clamped: full and empty.
  auto ranged = kBarsOnly;
  ranged["bar_range"] = "[0, 2]";
  const cv::Mat r = render_overlay(h, ranged, gray, attention_at(0.7f));
  CHECK(color_run_at(r, y, 32, kBarRed) == std::make_pair(32, 45));
  const cv::Mat full = render_overlay(h, kBarsOnly, gray, attention_at(1.5f));
  CHECK(color_run_at(full, y, 32, kBarRed) == std::make_pair(32, 71));
  CHECK(color_runs_in_row(full, y, kBarDarkRed).empty());
  const cv::Mat empty = render_overlay(h, kBarsOnly, gray, attention_at(-3.0f));
  CHECK(color_run_at(empty, y, 32, kBarDarkRed) == std::make_pair(32, 71));
  CHECK(m.at<cv::Vec3b>(y, 32) != empty.at<cv::Vec3b>(y, 32));
}

TEST_CASE("overlay: a bar's text is its name and value as cv::putText writes it right of the bar") {
  Harness h;
  const cv::Mat gray(80, 300, CV_8UC3, cv::Scalar(50, 50, 50));
  const cv::Mat m = render_overlay(h, kBarsOnly, gray, attention_at(0.25f));
  const int top = color_rows_in_column(m, 33, kBarRed).front();
  // Expected: the same bar and box, and the text 3 px right of the bar, its baseline centred
  // with the text height in the row (row = max(bar height, text height) + 2).
  int baseline = 0;
  const cv::Size text =
      cv::getTextSize("attention 0.25", cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &baseline);
  const int row = std::max(4, text.height) + 2;
  const int row_top = top - (row - 4) / 2;
  CHECK(row_top == 10);
  cv::Mat expected = gray.clone();
  cv::rectangle(expected, {10, 10}, {29, 29}, cv::Scalar(0, 0, 255), 1, cv::LINE_8);
  cv::rectangle(expected, {32, top}, {41, top + 3}, cv::Scalar(0, 0, 255), cv::FILLED);
  cv::rectangle(expected, {42, top}, {71, top + 3}, cv::Scalar(0, 0, 64), cv::FILLED);
  cv::putText(expected, "attention 0.25", {75, row_top + (row + text.height) / 2},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 255), 1, cv::LINE_8);
  cv::Mat diff;
  cv::absdiff(m, expected, diff);
  CHECK(cv::countNonZero(diff.reshape(1)) == 0);
  // and the text is really there: the region right of the bar is not the background
  const cv::Mat text_region = m(cv::Rect(75, 10, text.width, row));
  CHECK(cv::countNonZero(text_region.reshape(1) != 50) > 20);
}

TEST_CASE("overlay: an absent or NaN attribute gets no bar and the next bar moves up") {
  Harness h;
  const cv::Mat gray(80, 300, CV_8UC3, cv::Scalar(50, 50, 50));
  auto two = kBarsOnly;
  two["bars"] = "attention, interest";
  const cv::Mat both = render_overlay(h, two, gray, {{1, "", {10, 10, 20, 20}, NAN,
                                              {{"interest", 0.5f}, {"attention", 1.0f}}}});
  // Two rows of 4 red pixels in the bar's first column.
  const std::vector<int> rows_both = color_rows_in_column(both, 32, kBarRed);
  REQUIRE(rows_both.size() == 8);
  const int first_top = rows_both.front(), second_top = rows_both[4];
  CHECK(second_top > first_top + 4);
  // second row (interest = 0.5): 20 filled pixels
  CHECK(color_run_at(both, second_top + 1, 32, kBarRed) == std::make_pair(32, 51));

  const cv::Mat only_interest =
      render_overlay(h, two, gray, {{1, "", {10, 10, 20, 20}, NAN, {{"interest", 0.5f}}}});
  const std::vector<int> rows_one = color_rows_in_column(only_interest, 32, kBarRed);
  REQUIRE(rows_one.size() == 4);
  CHECK(rows_one.front() == first_top);  // interest takes the first row
  CHECK(color_run_at(only_interest, first_top + 1, 32, kBarRed) == std::make_pair(32, 51));

  // NaN or no attribute at all: nothing but the box, as without bars.
  auto none = kBarsOnly;
  none["bars"] = "";
  const cv::Mat plain = render_overlay(h, none, gray, {{1, "", {10, 10, 20, 20}, NAN, {}}});
  const cv::Mat nan_value =
      render_overlay(h, two, gray,
                     {{1, "", {10, 10, 20, 20}, NAN, {{"attention", NAN}, {"vx", 0.3f}}}});
  const cv::Mat no_attribute = render_overlay(h, two, gray, {{1, "", {10, 10, 20, 20}, NAN, {}}});
  cv::Mat diff;
  cv::absdiff(plain, nan_value, diff);
  CHECK(cv::countNonZero(diff.reshape(1)) == 0);
  cv::absdiff(plain, no_attribute, diff);
  CHECK(cv::countNonZero(diff.reshape(1)) == 0);
}

TEST_CASE("overlay: bars go left of a box at the right edge and stay inside the image") {
  Harness h;
  const auto [block_w, row] = attention_block();
  const cv::Mat gray(80, 300, CV_8UC3, cv::Scalar(50, 50, 50));
  // Box 240..279: no room on the right; the block ends thickness + 2 px left of the box.
  const cv::Mat left =
      render_overlay(h, kBarsOnly, gray, {{1, "", {240, 20, 40, 40}, NAN, {{"attention", 0.5f}}}});
  const int x_left = 240 - 3 - block_w;
  const std::vector<int> rows = color_rows_in_column(left, x_left, kBarRed);
  REQUIRE(rows.size() == 4);
  CHECK(color_run_at(left, rows.front(), x_left, kBarRed) == std::make_pair(x_left, x_left + 19));

  // A box at the bottom of an image too narrow for the block on either side: the block is moved
  // into the image (x = image width - block width), its rows end at the image's bottom.
  const cv::Mat narrow(60, block_w + 10, CV_8UC3, cv::Scalar(50, 50, 50));
  const cv::Mat inside =
      render_overlay(h, kBarsOnly, narrow, {{1, "", {3, 50, 10, 15}, NAN, {{"attention", 0.5f}}}});
  const int x_in = narrow.cols - block_w;
  CHECK(x_in == 10);
  // column x_in + 15 is clear of the box
  const std::vector<int> rows_in = color_rows_in_column(inside, x_in + 15, kBarRed);
  REQUIRE(rows_in.size() == 4);
  const int y_in = rows_in.front();
  CHECK(y_in == 60 - row + (row - 4) / 2);
  CHECK(inside.at<cv::Vec3b>(y_in, x_in - 1) == kBarGray);
  for (int x = x_in; x < x_in + 20; ++x) CHECK(inside.at<cv::Vec3b>(y_in, x) == kBarRed);
  CHECK(inside.at<cv::Vec3b>(y_in, x_in + 20) == kBarDarkRed);
}

TEST_CASE("overlay: a block that would cover an earlier object's goes to the other side or below") {
  Harness h;
  const auto [block_w, row] = attention_block();
  const cv::Mat gray(120, 2 * block_w + 40, CV_8UC3, cv::Scalar(50, 50, 50));
  // A: box (10, 10) 20 x 20, its block right of it at x = 32, rows 10 .. 10 + row - 1.
  // B: box at the right edge, so its block goes left, to x_b, which overlaps A's block: it
  // moves down to start where A's ends.
  const int bx = gray.cols - 25;
  const int x_b = bx - 3 - block_w;
  REQUIRE(x_b < 32 + block_w);  // the two blocks would overlap side by side
  const cv::Mat both = render_overlay(
      h, kBarsOnly, gray,
      {{1, "", {10, 10, 20, 20}, NAN, {{"attention", 0.5f}}},
       {2, "", {float(bx), 12, 20, 20}, NAN, {{"attention", 1.0f}}}});
  const std::vector<int> rows_a = color_rows_in_column(both, 33, kBarRed);
  REQUIRE(rows_a.size() == 4);
  CHECK(rows_a.front() == 10 + (row - 4) / 2);
  // B's bar is full (40 px); its column x_b + 30 lies right of A's block.
  const std::vector<int> rows_b = color_rows_in_column(both, x_b + 30, kBarRed);
  REQUIRE(rows_b.size() == 4);
  CHECK(rows_b.front() == 10 + row + (row - 4) / 2);  // just below A's block
  // Alone, B's block starts at its box's top.
  const cv::Mat alone =
      render_overlay(h, kBarsOnly, gray, {{2, "", {float(bx), 12, 20, 20}, NAN, {{"attention", 1.0f}}}});
  const std::vector<int> rows_alone = color_rows_in_column(alone, x_b + 30, kBarRed);
  REQUIRE(rows_alone.size() == 4);
  CHECK(rows_alone.front() == 12 + (row - 4) / 2);
}

TEST_CASE("overlay: ids: true writes '#id' before the label; the default writes the label only") {
  Harness h;
  const cv::Mat black(60, 160, CV_8UC3, cv::Scalar(0, 0, 0));  // wide enough for every label
  const OverlayObject person{7, "person", {10, 30, 40, 20}, 0.9f, {{"attention", 0.5f}}};
  const auto expected_with = [&](const std::string& text) {
    cv::Mat e = black.clone();
    cv::rectangle(e, {10, 30}, {49, 49}, cv::Scalar(0, 255, 0), 2, cv::LINE_8);
    cv::putText(e, text, {10, 30 - 2 - 2}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 255, 0),
                1, cv::LINE_8);
    return e;
  };
  const auto same = [](const cv::Mat& a, const cv::Mat& b) {
    cv::Mat diff;
    cv::absdiff(a, b, diff);
    return cv::countNonZero(diff.reshape(1)) == 0;
  };
  CHECK(same(render_overlay(h, {}, black, {person}), expected_with("person 0.90")));
  CHECK(same(render_overlay(h, {{"ids", "true"}}, black, {person}),
             expected_with("#7 person 0.90")));
  CHECK(same(render_overlay(h, {{"ids", "true"}, {"labels", "false"}, {"scores", "false"}}, black,
                    {person}),
             expected_with("#7")));
  // Without a label, labels alone already write the id; ids does not write it twice.
  OverlayObject unnamed = person;
  unnamed.label = "";
  CHECK(same(render_overlay(h, {{"ids", "true"}}, black, {unnamed}), expected_with("#7 0.90")));
  CHECK(same(render_overlay(h, {}, black, {unnamed}), expected_with("#7 0.90")));
  // An untracked object (id -1) has no id to write.
  OverlayObject untracked = person;
  untracked.id = -1;
  CHECK(same(render_overlay(h, {{"ids", "true"}}, black, {untracked}),
             expected_with("person 0.90")));

  // A box at the right edge: the label ends at the image's edge instead of running past it.
  OverlayObject edge = person;
  edge.box[0] = float(black.cols - 20);
  edge.box[2] = 20;
  int baseline = 0;
  const int width = cv::getTextSize("person 0.90", cv::FONT_HERSHEY_SIMPLEX, 0.5, 1, &baseline).width;
  cv::Mat e = black.clone();
  cv::rectangle(e, {black.cols - 20, 30}, {black.cols - 1, 49}, cv::Scalar(0, 255, 0), 2,
                cv::LINE_8);
  cv::putText(e, "person 0.90", {black.cols - width, 30 - 2 - 2}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 255, 0), 1, cv::LINE_8);
  REQUIRE(black.cols - width < black.cols - 20);
  CHECK(same(render_overlay(h, {}, black, {edge}), e));
}

TEST_CASE("overlay: bad bars and bar_range params are refused at create, naming them") {
  Harness h;
  CHECK(contains(h.create_error(kOverlayId, {{"bars", "attention,,interest"}}),
                 "param 'bars': entry 2 of 'attention,,interest' is empty"));
  CHECK(contains(h.create_error(kOverlayId, {{"bars", "attention,"}}),
                 "param 'bars': 'attention,' ends with an empty entry"));
  CHECK(contains(h.create_error(kOverlayId, {{"bars", "interest, interest"}}),
                 "param 'bars': attribute 'interest' twice"));
  CHECK(contains(h.create_error(kOverlayId, {{"bars", std::string(32, 'a')}}),
                 "is longer than 31 bytes, so no attribute can match it"));
  CHECK(contains(h.create_error(kOverlayId, {{"bars", "a, b, c, d, e, f, g, h, i"}}),
                 "param 'bars': 9 attributes, at most 8"));
  CHECK(contains(h.create_error(kOverlayId, {{"bar_range", "[1, 0]"}}),
                 "param 'bar_range': [1, 0] must be two finite values lo < hi"));
  CHECK(contains(h.create_error(kOverlayId, {{"bar_range", "[0.5, 0.5]"}}),
                 "param 'bar_range': [0.5, 0.5] must be"));
  CHECK(h.create_error(kOverlayId, {{"bars", " attention , interest "}}).empty());
}

namespace {
// A vector packet with element names (`names` empty = unnamed).
PacketRef named_values(Harness& h, const std::vector<std::pair<const char*, float>>& elements,
                       bool with_names = true) {
  PacketRef p = h.packets->vector(h.next_pool++, uint32_t(elements.size()), with_names);
  saccade_vector_t& v = *p.vector();
  for (size_t i = 0; i < elements.size(); ++i) {
    v.data[i] = elements[i].second;
    if (with_names) std::snprintf(v.names + i * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                                  elements[i].first);
  }
  return p;
}

// The caption layout written independently: each line on a black band, next line below it.
void expected_caption_line(cv::Mat& e, const std::string& line, cv::Scalar color, int& y,
                           double scale = 0.5, int thickness = 1) {
  int baseline = 0;
  const cv::Size s = cv::getTextSize(line, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  cv::rectangle(e, {0, y}, {s.width + 3, y + s.height + baseline + 3}, cv::Scalar(0, 0, 0),
                cv::FILLED, cv::LINE_8);
  cv::putText(e, line, {2, y + 2 + s.height}, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness,
              cv::LINE_8);
  y += s.height + baseline + 4;
}

bool same_pixels(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return cv::countNonZero(diff.reshape(1)) == 0;
}

// Inputs: image, objects, map, caption, caption2, values, values2, values3.
cv::Mat render_caption(Harness& h, const std::map<std::string, std::string>& params,
                       const cv::Mat& image, std::vector<std::vector<PacketRef>> rest) {
  auto node = h.make(kOverlayId, params);
  std::vector<std::vector<PacketRef>> inputs = {{h.image(image, SACCADE_PIXEL_BGR8, 8)}, {}, {}};
  for (auto& r : rest) inputs.push_back(std::move(r));
  return mat_of(node->process(inputs, 0).outputs[0]).clone();
}
}  // namespace

TEST_CASE("overlay: caption lines are cv::putText's text on black bands, top-left, in order") {
  Harness h;
  const cv::Mat gray(120, 200, CV_8UC3, cv::Scalar(90, 90, 90));
  const cv::Mat m = render_caption(
      h, {{"caption_prefix", "room: "}, {"caption2_prefix", "frame: "}}, gray,
      {{h.packets->text(h.next_pool++, "kitchen\r\n\nhall")},
       {h.packets->text(h.next_pool++, "office")}});
  cv::Mat e = gray.clone();
  int y = 0;
  const cv::Scalar white(255, 255, 255);
  for (const char* line : {"room: kitchen", "room: hall", "frame: office"})
    expected_caption_line(e, line, white, y);
  CHECK(same_pixels(m, e));
  // Numbers of cv2.getTextSize (Hershey simplex 0.5, thickness 1: height 12, baseline 5):
  // bands 12 + 5 + 4 = 21 px apart, the third ends at row 62.
  CHECK(y == 63);
  CHECK(m.at<cv::Vec3b>(62, 0) == cv::Vec3b(0, 0, 0));
  CHECK(m.at<cv::Vec3b>(63, 0) == cv::Vec3b(90, 90, 90));
  // white text pixels in each band
  for (int band = 0; band < 3; ++band) {
    const cv::Mat rows = m(cv::Rect(0, band * 21, 200, 21));
    CHECK(cv::countNonZero(rows.reshape(1) == 255) > 20);
  }
}

TEST_CASE("overlay: values are 'name value' lines; a raised alert is its name in capitals") {
  Harness h;
  const cv::Mat gray(120, 300, CV_8UC3, cv::Scalar(90, 90, 90));
  const std::map<std::string, std::string> params = {
      {"value_names", "confidence, c, pan"}, {"alerts", "rejected"}, {"caption_scale", "0.4"}};
  const auto render = [&](float rejected) {
    return render_caption(
        h, params, gray,
        {{}, {},
         {named_values(h, {{"confidence", 0.8531f}, {"rejected", rejected}, {"c", -0.25f}})},
         {named_values(h, {{"state", 2}, {"pan", -30}})},
         {named_values(h, {{"", 1.5f}, {"", 2}}, false)}});
  };
  const cv::Scalar white(255, 255, 255), red(0, 0, 255);
  cv::Mat e = gray.clone();
  int y = 0;
  expected_caption_line(e, "confidence 0.853  c -0.25", white, y, 0.4);
  expected_caption_line(e, "REJECTED", red, y, 0.4);
  expected_caption_line(e, "pan -30", white, y, 0.4);
  // an unnamed element matches no value_names entry: the third vector writes nothing
  CHECK(same_pixels(render(1.0f), e));

  cv::Mat accepted = gray.clone();
  y = 0;
  expected_caption_line(accepted, "confidence 0.853  c -0.25", white, y, 0.4);
  expected_caption_line(accepted, "pan -30", white, y, 0.4);
  CHECK(same_pixels(render(0.0f), accepted));
  CHECK(same_pixels(render(NAN), accepted));

  // Without value_names every element is written, an unnamed one as its value alone.
  const cv::Mat all = render_caption(h, {}, gray,
                                     {{}, {}, {named_values(h, {{"", 1.5f}, {"", 2}}, false)},
                                      {named_values(h, {{"state", 2}, {"attempt", 1}})}});
  cv::Mat e_all = gray.clone();
  y = 0;
  expected_caption_line(e_all, "1.5  2", white, y);
  expected_caption_line(e_all, "state 2  attempt 1", white, y);
  CHECK(same_pixels(all, e_all));
}

TEST_CASE("overlay: without caption or values packets nothing is written") {
  Harness h;
  const cv::Mat gray(60, 120, CV_8UC3, cv::Scalar(90, 90, 90));
  const std::vector<OverlayObject> box = {{3, "chair", {20, 20, 30, 20}, 0.5f, {}}};
  const std::map<std::string, std::string> params = {
      {"caption_prefix", "room: "}, {"alerts", "rejected"}, {"value_names", "pan"}};
  const cv::Mat plain = render_overlay(h, params, gray, box);
  auto node = h.make(kOverlayId, params);
  const cv::Mat empty_inputs =
      mat_of(node->process({{h.image(gray, SACCADE_PIXEL_BGR8, 8)}, {overlay_objects(h, box)}, {},
                            {}, {}, {}, {}, {}},
                           0).outputs[0]);
  CHECK(same_pixels(plain, empty_inputs));
  // an empty text and an all-zero alert vector write no band either
  const cv::Mat blank = render_caption(h, params, gray,
                                       {{h.packets->text(h.next_pool++, "")}, {},
                                        {named_values(h, {{"rejected", 0}})}});
  CHECK(same_pixels(blank, gray));
}

TEST_CASE("overlay: bad value_names and alerts are refused at create, naming them") {
  Harness h;
  CHECK(contains(h.create_error(kOverlayId, {{"value_names", "pan,,tilt"}}),
                 "param 'value_names': entry 2 of 'pan,,tilt' is empty"));
  CHECK(contains(h.create_error(kOverlayId, {{"alerts", "rejected, rejected"}}),
                 "param 'alerts': element 'rejected' twice"));
  CHECK(h.create_error(kOverlayId, {{"value_names", "pan, tilt"}, {"alerts", "rejected"}})
            .empty());
}
