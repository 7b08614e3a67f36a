// Tests of saccade.io.overlay through the plugin ABI: box and ellipse pixels have the drawing
// color where hand geometry puts them, and the heat map blend equals a hand computation with
// cv::applyColorMap's color of each normalized value.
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
