// Tests of saccade.people.head_crop through the plugin ABI: the gradient refinement finds a drawn
// head ellipse from an offset box (hand-placed geometry), crops equal cv::resize (INTER_AREA) of
// the documented region of cv::cvtColor's gray image, crops are stacked in object order, and
// objects without a usable region are left out.
#include <saccade/test/harness.hpp>

#include <opencv2/imgproc.hpp>

using namespace saccade::test;

namespace {

const char* kId = "saccade.people.head_crop";

const saccade_object_t& item(const PacketRef& p, uint32_t k) {
  REQUIRE(p.objects());
  REQUIRE(k < p.objects()->count);
  return *reinterpret_cast<const saccade_object_t*>(
      reinterpret_cast<const uint8_t*>(p.objects()->items) + size_t(k) * p.objects()->item_size);
}

// A bright, lightly textured background with a dark head ellipse (semi-axes a, b) at (cx, cy).
cv::Mat head_image(double cx, double cy, double a, double b) {
  cv::Mat image = random_mat(200, 240, CV_8UC1, 3);
  image = image * 0.1 + 180;  // 180..205
  cv::ellipse(image, cv::Point2d(cx, cy), cv::Size2d(a, b), 0, 0, 360, cv::Scalar(40),
              cv::FILLED, cv::LINE_AA);
  return image;
}

}  // namespace

TEST_CASE("head_crop: the gradient search moves an offset ellipse onto the drawn head") {
  const double cx = 120, cy = 90, a = 15, b = 18;  // aspect 1.2
  const cv::Mat image = head_image(cx, cy, a, b);
  Harness h;
  for (auto [dx, dy] : {std::pair{5.0, -4.0}, std::pair{-6.0, 3.0}, std::pair{0.0, 0.0}}) {
    CAPTURE(dx);
    CAPTURE(dy);
    // The box of the ellipse, offset; 10 % too large.
    const float w = float(2 * a * 1.1), hgt = float(2 * b * 1.1);
    auto boxes = h.objects({{"person", float(cx + dx - w / 2), float(cy + dy - hgt / 2), w, hgt}});
    auto refined = h.make(kId);
    auto out = h.run(*refined, {boxes, h.image(image, SACCADE_PIXEL_GRAY8)});
    const saccade_object_t& o = item(out[1], 0);
    CHECK(std::abs(o.box[0] + o.box[2] / 2 - cx) <= 1.0);
    CHECK(std::abs(o.box[1] + o.box[3] / 2 - cy) <= 1.0);
    CHECK(o.box[3] == doctest::Approx(2 * b).epsilon(0.02));
    CHECK(o.box[2] == doctest::Approx(2 * b / 1.2).epsilon(0.02));

    auto plain = h.make(kId, {{"refine", "false"}});
    out = h.run(*plain, {boxes, h.image(image, SACCADE_PIXEL_GRAY8)});
    const saccade_object_t& p = item(out[1], 0);
    CHECK(p.box[0] + p.box[2] / 2 == doctest::Approx(cx + dx));
    CHECK(p.box[1] + p.box[3] / 2 == doctest::Approx(cy + dy));
  }
}

TEST_CASE("head_crop: crops are cv::resize (INTER_AREA) of the region, stacked in object order") {
  cv::Mat color(200, 240, CV_8UC3);
  cv::randu(color, 0, 256);
  cv::GaussianBlur(color, color, cv::Size(5, 5), 1.5);
  cv::Mat gray;
  cv::cvtColor(color, gray, cv::COLOR_BGR2GRAY);

  Harness h;
  auto node = h.make(kId, {{"refine", "false"}, {"margin", "0.25"}});
  // Object 1 has no box and object 3 lies outside the image: both are left out.
  auto boxes = h.objects({{"person", 40, 30, 30, 36},
                          {"person", 0, 0, 0, 0},
                          {"person", 150, 100, 50, 60},
                          {"person", 500, 500, 20, 20},
                          {"person", -10, 170, 30, 36}});
  boxes.objects()->items[1].flags = 0;
  boxes.objects()->items[4].id = 44;
  auto out = h.run(*node, {boxes, h.image(color, SACCADE_PIXEL_BGR8, 16)});
  REQUIRE(out[1].objects()->count == 3);
  CHECK(item(out[1], 0).id == 0);
  CHECK(item(out[1], 1).id == 2);
  CHECK(item(out[1], 2).id == 44);
  const cv::Mat crops = mat_of(out[0]);
  REQUIRE(crops.cols == 48);
  REQUIRE(crops.rows == 3 * 40);

  int k = 0;
  for (const cv::Rect2f box : {cv::Rect2f(40, 30, 30, 36), cv::Rect2f(150, 100, 50, 60),
                               cv::Rect2f(-10, 170, 30, 36)}) {
    CAPTURE(k);
    // The documented region: centred on the box, height 2b(1 + margin), width height * 48/40.
    const double ecx = box.x + box.width / 2, ecy = box.y + box.height / 2;
    const double rh = box.height * 1.25, rw = rh * 48 / 40;
    const cv::Rect region(int(std::lround(ecx - rw / 2)), int(std::lround(ecy - rh / 2)),
                          int(std::lround(rw)), int(std::lround(rh)));
    const cv::Rect inside = region & cv::Rect(0, 0, 240, 200);
    cv::Mat source;
    cv::copyMakeBorder(gray(inside), source, inside.y - region.y, region.br().y - inside.br().y,
                       inside.x - region.x, region.br().x - inside.br().x, cv::BORDER_REPLICATE);
    cv::Mat expected;
    cv::resize(source, expected, cv::Size(48, 40), 0, 0, cv::INTER_AREA);
    CHECK(max_difference(crops.rowRange(40 * k, 40 * (k + 1)), expected) == 0);
    // Unrefined: the ellipse's box is the height of the input box, width height / aspect.
    CHECK(item(out[1], uint32_t(k)).box[3] == doctest::Approx(box.height));
    CHECK(item(out[1], uint32_t(k)).box[2] == doctest::Approx(box.height / 1.2));
    ++k;
  }
}

TEST_CASE("head_crop: other crop sizes; no people gives no crops packet") {
  Harness h;
  auto node = h.make(kId, {{"width", "40"}, {"height", "48"}, {"refine", "false"}});
  const cv::Mat image = head_image(120, 90, 15, 18);
  auto out = h.run(*node, {h.objects({{"person", 105, 72, 30, 36}}),
                           h.image(image, SACCADE_PIXEL_GRAY8)});
  const cv::Mat crops = mat_of(out[0]);
  CHECK(crops.cols == 40);
  CHECK(crops.rows == 48);
  // The head is dark in the middle of the crop, the background bright at its corners.
  CHECK(crops.at<uint8_t>(24, 20) < 60);
  CHECK(crops.at<uint8_t>(0, 0) > 170);

  out = h.run(*node, {h.objects({}), h.image(image, SACCADE_PIXEL_GRAY8)});
  CHECK(!out[0]);
  CHECK(out[1].objects()->count == 0);
}

TEST_CASE("head_crop: a malformed objects packet is refused with a message") {
  Harness h;
  auto node = h.make(kId);
  auto boxes = h.objects({{"person", 10, 10, 20, 20}});
  boxes.objects()->items[0].attribute_count = 9;
  try {
    h.run(*node, {boxes, h.image(cv::Mat(32, 32, CV_8UC1, cv::Scalar(9)), SACCADE_PIXEL_GRAY8)});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(contains(e.what(), "input 'people': object 0 has attribute_count 9 > 8"));
  }
}
