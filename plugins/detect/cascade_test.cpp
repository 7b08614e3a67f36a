// Tests of saccade.detect.cascade through the plugin ABI, against OpenCV's own
// CascadeClassifier::detectMultiScale on the same crops and on the whole image, and on faces
// rendered by the simulator: a frontal face confirms its candidate, the back of a head does not.
#include <saccade/test/harness.hpp>

#include "render_test_support.hpp"

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <numbers>

using namespace saccade::test;
namespace sim = saccade::sim;

namespace {

const char* kId = "saccade.detect.cascade";
const char* kCascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
constexpr double kPi = std::numbers::pi;  // a yaw of pi faces the camera

const saccade_object_t& item(const PacketRef& p, uint32_t k) {
  REQUIRE(p.objects());
  REQUIRE(k < p.objects()->count);
  return *reinterpret_cast<const saccade_object_t*>(
      reinterpret_cast<const uint8_t*>(p.objects()->items) + size_t(k) * p.objects()->item_size);
}

cv::Rect box_of(const saccade_object_t& o) {
  return cv::Rect(int(o.box[0]), int(o.box[1]), int(o.box[2]), int(o.box[3]));
}

struct Render {
  cv::Mat color;  // BGR
  cv::Rect head;  // the head's pixels (owner buffer)
};

// One person at distance d facing along `yaw` (pi: towards the camera), seen by a camera of
// `width` x `height` and horizontal field of view `hfov` at head height, looking at the head.
Render render_person(double d, double yaw, int width, int height, double hfov) {
  using namespace sim::test;
  sim::Scene scene = empty_scene();
  scene.rooms.push_back(room(sim::Vec2(-1, -3), sim::Vec2(6, 3), noisy(0.5, 0.4, 0.3, 0.1, 0.4)));
  scene.solids.push_back(box("wall", sim::Vec3(6.05, 0, 0), sim::Vec3(0.1, 6, 2.6),
                             noisy(0.8, 0.8, 0.75, 0.2, 0.2)));
  sim::Person p;
  p.id = "p";
  p.shirt = flat(0.2, 0.3, 0.6);
  p.trousers = flat(0.1, 0.1, 0.1);
  sim::Waypoint w;
  w.position = sim::Vec2(d, 0);
  w.yaw = yaw;
  p.path = {w};
  scene.people.push_back(p);
  const double camera_z = 1.635;
  const double head_z = p.height - 0.5 * p.head_height;
  const double pitch = -std::atan2(head_z - camera_z, d);
  const sim::PinholeCamera cam =
      camera_at(width, height, hfov, camera_pose(sim::Vec3(0, 0, camera_z), 0.0, pitch));
  sim::CameraImages img;
  render_camera(world_at(scene, 0.0), cam, sim::CameraNoise{}, 1, img);
  Render r;
  r.color = img.color.clone();
  r.head = cv::boundingRect(img.owner == int(code(sim::Owner::Kind::person_head, 0)));
  return r;
}

cv::CascadeClassifier& reference_cascade() {
  static cv::CascadeClassifier c(kCascade);
  REQUIRE(!c.empty());
  return c;
}

bool have_cascade() {
  if (fs::exists(kCascade)) return true;
  MESSAGE("skipped: " << kCascade << " not installed (Debian package opencv-data)");
  return false;
}

}  // namespace

TEST_CASE("cascade: on regions, the face box is detectMultiScale's largest face on the crop") {
  if (!have_cascade()) return;
  const Render r = render_person(1.5, kPi, 640, 480, 58.0);
  REQUIRE(r.head.area() > 0);
  cv::Mat gray;
  cv::cvtColor(r.color, gray, cv::COLOR_BGR2GRAY);
  // The head box widened by half its size (the face fills the head's box), a wall patch and a
  // region half outside the image.
  const cv::Rect head(r.head.x - r.head.width / 2, r.head.y - r.head.height / 2,
                      r.head.width * 2, r.head.height * 2);
  const cv::Rect wall(20, 20, 120, 120);
  const cv::Rect edge(600, 400, 100, 100);

  Harness h;
  auto node = h.make(kId, {{"margin", "0"}, {"min_region", "0"}, {"box", "face"}});
  auto boxes = h.objects({{"person", float(head.x), float(head.y), float(head.width),
                           float(head.height), {{"occupancy", 3}}},
                          {"person", float(wall.x), float(wall.y), float(wall.width),
                           float(wall.height)},
                          {"person", float(edge.x), float(edge.y), float(edge.width),
                           float(edge.height)}});
  auto out = h.run(*node, {h.image(r.color, SACCADE_PIXEL_BGR8), boxes});
  REQUIRE(out[0].objects()->count == 3);

  for (int k = 0; k < 3; ++k) {
    CAPTURE(k);
    const cv::Rect region = (k == 0 ? head : k == 1 ? wall : edge) & cv::Rect(0, 0, 640, 480);
    std::vector<cv::Rect> faces;
    reference_cascade().detectMultiScale(gray(region), faces, 1.1, 3);
    const saccade_object_t& o = item(out[0], uint32_t(k));
    CHECK(o.id == k);
    if (faces.empty()) {
      CHECK(attribute(o, "face") == 0);
      CHECK(box_of(o) == (k == 1 ? wall : edge));  // unchanged
      continue;
    }
    const cv::Rect best = *std::max_element(
        faces.begin(), faces.end(), [](const cv::Rect& a, const cv::Rect& b) {
          return a.area() < b.area();
        });
    CHECK(attribute(o, "face") == 1);
    CHECK(box_of(o) == best + region.tl());
  }
  // The rendered frontal face is found on the head and nothing on the wall.
  CHECK(attribute(item(out[0], 0), "face") == 1);
  CHECK((box_of(item(out[0], 0)) & r.head).area() > 0);
  CHECK(attribute(item(out[0], 1), "face") == 0);
  // The candidate's own attributes come first and stay.
  CHECK(attribute(item(out[0], 0), "occupancy") == 3);
  CHECK(item(out[0], 0).attribute_count == 2);
}

TEST_CASE("cascade: margin and min_region: the widened region, scaled up, as detectMultiScale") {
  if (!have_cascade()) return;
  const Render r = render_person(2.0, kPi, 320, 240, 66.0);
  REQUIRE(r.head.area() > 0);
  cv::Mat gray;
  cv::cvtColor(r.color, gray, cv::COLOR_BGR2GRAY);
  Harness h;
  auto node = h.make(kId, {{"margin", "0.25"}, {"min_region", "64"}, {"box", "face"}});
  auto boxes = h.objects({{"person", float(r.head.x), float(r.head.y), float(r.head.width),
                           float(r.head.height)}});
  auto out = h.run(*node, {h.image(r.color, SACCADE_PIXEL_BGR8), boxes});
  REQUIRE(out[0].objects()->count == 1);

  // The rule as documented: widen by a quarter of the size on every side, scale the smaller
  // side to 64.
  const cv::Rect region =
      cv::Rect(cv::Point(int(std::floor(r.head.x - 0.25 * r.head.width)),
                         int(std::floor(r.head.y - 0.25 * r.head.height))),
               cv::Point(int(std::ceil(r.head.x + 1.25 * r.head.width)),
                         int(std::ceil(r.head.y + 1.25 * r.head.height)))) &
      cv::Rect(0, 0, 320, 240);
  const double s = 64.0 / std::min(region.width, region.height);
  REQUIRE(s > 1);
  cv::Mat scaled;
  cv::resize(gray(region), scaled,
             cv::Size(int(std::lround(region.width * s)), int(std::lround(region.height * s))), 0,
             0, cv::INTER_LINEAR);
  std::vector<cv::Rect> faces;
  reference_cascade().detectMultiScale(scaled, faces, 1.1, 3);
  REQUIRE(faces.size() >= 1);  // the scaled-up head holds the 24 px window
  const cv::Rect best = *std::max_element(
      faces.begin(), faces.end(),
      [](const cv::Rect& a, const cv::Rect& b) { return a.area() < b.area(); });
  const saccade_object_t& o = item(out[0], 0);
  CHECK(attribute(o, "face") == 1);
  CHECK(o.box[0] == float(region.x + std::lround(best.x / s)));
  CHECK(o.box[1] == float(region.y + std::lround(best.y / s)));
  CHECK(o.box[2] == float(std::lround(best.width / s)));
  CHECK(o.box[3] == float(std::lround(best.height / s)));
}

TEST_CASE("cascade: face_size limits detectMultiScale's sizes to fractions of the region") {
  if (!have_cascade()) return;
  const Render r = render_person(2.0, kPi, 320, 240, 66.0);
  REQUIRE(r.head.area() > 0);
  cv::Mat gray;
  cv::cvtColor(r.color, gray, cv::COLOR_BGR2GRAY);
  // The documented rule: the region widened by 20 % on every side, its smaller side scaled to
  // 96, then minSize = ceil(lo * width), maxSize = floor(hi * width) of the scaled region.
  const cv::Rect region =
      cv::Rect(cv::Point(int(std::floor(r.head.x - 0.2 * r.head.width)),
                         int(std::floor(r.head.y - 0.2 * r.head.height))),
               cv::Point(int(std::ceil(r.head.x + 1.2 * r.head.width)),
                         int(std::ceil(r.head.y + 1.2 * r.head.height)))) &
      cv::Rect(0, 0, 320, 240);
  const double s = 96.0 / std::min(region.width, region.height);
  REQUIRE(s > 1);
  cv::Mat scaled;
  cv::resize(gray(region), scaled,
             cv::Size(int(std::lround(region.width * s)), int(std::lround(region.height * s))), 0,
             0, cv::INTER_LINEAR);
  std::vector<cv::Rect> all;
  reference_cascade().detectMultiScale(scaled, all, 1.1, 3);
  REQUIRE(!all.empty());
  const auto largest = [](const std::vector<cv::Rect>& faces) {
    return *std::max_element(faces.begin(), faces.end(),
                             [](const cv::Rect& a, const cv::Rect& b) {
                               return a.area() < b.area();
                             });
  };
  const int face_width = largest(all).width;

  Harness h;
  auto boxes = [&] {
    return h.objects({{"person", float(r.head.x), float(r.head.y), float(r.head.width),
                       float(r.head.height)}});
  };
  // A band around the face's size, one that keeps only smaller windows and one of larger ones.
  const double width = scaled.cols;
  const double near_lo = 0.7 * face_width / width;
  const double near_hi = std::min(1.0, 1.3 * face_width / width);
  const double below_hi = 0.8 * face_width / width;
  const double above_lo = std::min(0.99, 1.3 * face_width / width);
  for (auto [lo, hi] : {std::pair{0.0, 1.0}, std::pair{near_lo, near_hi},
                        std::pair{0.0, below_hi}, std::pair{above_lo, 1.0}}) {
    CAPTURE(lo);
    CAPTURE(hi);
    std::vector<cv::Rect> faces;
    const int min_size = int(std::ceil(lo * width));
    const int max_size = hi < 1.0 ? int(std::floor(hi * width)) : 0;
    reference_cascade().detectMultiScale(scaled, faces, 1.1, 3, 0, cv::Size(min_size, min_size),
                                         cv::Size(max_size, max_size));
    auto node = h.make(kId, {{"margin", "0.2"}, {"min_region", "96"}, {"box", "face"},
                             {"face_size", "[" + std::to_string(lo) + ", " +
                                               std::to_string(hi) + "]"}});
    auto out = h.run(*node, {h.image(r.color, SACCADE_PIXEL_BGR8), boxes()});
    REQUIRE(out[0].objects()->count == 1);
    const saccade_object_t& o = item(out[0], 0);
    CHECK(attribute(o, "face") == (faces.empty() ? 0 : 1));
    if (faces.empty()) continue;
    const cv::Rect best = largest(faces);
    CHECK(o.box[0] == float(region.x + std::lround(best.x / s)));
    CHECK(o.box[1] == float(region.y + std::lround(best.y / s)));
    CHECK(o.box[2] == float(std::lround(best.width / s)));
    CHECK(o.box[3] == float(std::lround(best.height / s)));
  }
  // The band around the face's size still finds it.
  auto near = h.make(kId, {{"margin", "0.2"}, {"min_region", "96"},
                           {"face_size", "[" + std::to_string(near_lo) + ", " +
                                             std::to_string(near_hi) + "]"}});
  auto near_out = h.run(*near, {h.image(r.color, SACCADE_PIXEL_BGR8), boxes()});
  CHECK(attribute(item(near_out[0], 0), "face") == 1);
}

TEST_CASE("cascade: without objects, the whole image gives detectMultiScale's faces") {
  if (!have_cascade()) return;
  const Render r = render_person(1.0, kPi, 640, 480, 58.0);
  for (int32_t format : {SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8, SACCADE_PIXEL_GRAY8}) {
    CAPTURE(format);
    cv::Mat input, gray;
    cv::cvtColor(r.color, gray, cv::COLOR_BGR2GRAY);
    if (format == SACCADE_PIXEL_BGR8) input = r.color;
    if (format == SACCADE_PIXEL_RGB8) cv::cvtColor(r.color, input, cv::COLOR_BGR2RGB);
    if (format == SACCADE_PIXEL_GRAY8) input = gray;
    std::vector<cv::Rect> faces;
    reference_cascade().detectMultiScale(gray, faces, 1.2, 4, 0, cv::Size(40, 40));
    REQUIRE(faces.size() == 1);
    Harness h;
    auto node = h.make(kId, {{"scale_factor", "1.2"}, {"min_neighbors", "4"}, {"min_size", "40"}});
    auto out = h.run(*node, {h.image(input, format, 16)});
    REQUIRE(out[0].objects()->count == faces.size());
    for (uint32_t k = 0; k < faces.size(); ++k) {
      CHECK(box_of(item(out[0], k)) == faces[k]);
      CHECK(std::string(item(out[0], k).label) == "face");
      CHECK(attribute(item(out[0], k), "face") == 1);
    }
  }
}

TEST_CASE("cascade: keep = confirmed passes on a frontal face and drops the back of a head") {
  if (!have_cascade()) return;
  Harness h;
  auto node = h.make(kId, {{"keep", "confirmed"}});
  // The Bumblebee's 320x240 at 66° (the system's input) and 640x480 at 58°, 1 to 4 m.
  for (auto [width, height, hfov] : {std::tuple{320, 240, 66.0}, std::tuple{640, 480, 58.0}}) {
    for (double d : {1.0, 2.0, 3.0, 4.0}) {
      CAPTURE(width);
      CAPTURE(d);
      for (bool frontal : {true, false}) {
        CAPTURE(frontal);
        const Render r = render_person(d, frontal ? kPi : 0.0, width, height, hfov);
        REQUIRE(r.head.area() > 0);
        auto boxes = h.objects({{"person", float(r.head.x), float(r.head.y), float(r.head.width),
                                 float(r.head.height)}});
        auto out = h.run(*node, {h.image(r.color, SACCADE_PIXEL_BGR8), boxes});
        REQUIRE(out[0].objects()->count == (frontal ? 1u : 0u));
        if (frontal) {
          CHECK(attribute(item(out[0], 0), "face") == 1);
          CHECK(box_of(item(out[0], 0)) == r.head);  // box = region: unchanged
        }
      }
    }
  }
}

TEST_CASE("cascade: small heads at 320x240 need min_region") {
  if (!have_cascade()) return;
  // At 3 m the Bumblebee's 66° view at 320x240 makes the head about 17 px tall, below the
  // cascade's 24 px window: found only once the region is scaled up.
  const Render r = render_person(3.0, kPi, 320, 240, 66.0);
  REQUIRE(r.head.height < 24);
  Harness h;
  auto boxes = [&] {
    return h.objects({{"person", float(r.head.x), float(r.head.y), float(r.head.width),
                       float(r.head.height)}});
  };
  auto plain = h.make(kId, {{"min_region", "0"}});
  auto scaled = h.make(kId, {{"min_region", "64"}});
  auto out_plain = h.run(*plain, {h.image(r.color, SACCADE_PIXEL_BGR8), boxes()});
  auto out_scaled = h.run(*scaled, {h.image(r.color, SACCADE_PIXEL_BGR8), boxes()});
  CHECK(attribute(item(out_plain[0], 0), "face") == 0);
  CHECK(attribute(item(out_scaled[0], 0), "face") == 1);
}

TEST_CASE("cascade: bad models, params and inputs are refused with a message") {
  Harness h;
  CHECK(contains(h.create_error(kId, {{"model", "/nonexistent/cascade.xml"}}),
                 "param 'model': no file '/nonexistent/cascade.xml'"));
  const fs::path dir = scratch_dir("cascade_errors");
  write_text(dir / "not_a_cascade.xml", "<?xml version=\"1.0\"?>\n<opencv_storage>\n"
                                        "<x>1</x>\n</opencv_storage>\n");
  CHECK(contains(h.create_error(kId, {{"model", (dir / "not_a_cascade.xml").string()}}),
                 "is not an OpenCV cascade classifier file"));
  if (!have_cascade()) return;
  CHECK(contains(h.create_error(kId, {{"min_size", "50"}, {"max_size", "40"}}),
                 "param 'max_size' = 40 is below param 'min_size' = 50"));
  CHECK(contains(h.create_error(kId, {{"face_size", "[0.6, 0.4]"}}),
                 "param 'face_size': expected [lo, hi] with 0 <= lo < hi <= 1"));

  auto node = h.make(kId);
  auto boxes = h.objects({{"person", 0, 0, 10, 10}});
  boxes.objects()->count = 5;  // more than its capacity
  try {
    h.run(*node, {h.image(cv::Mat(8, 8, CV_8UC1, cv::Scalar(0)), SACCADE_PIXEL_GRAY8), boxes});
    FAIL("expected an error");
  } catch (const saccade::host::NodeError& e) {
    CHECK(e.status() == SACCADE_ERROR_BAD_INPUT);
    CHECK(contains(e.what(), "input 'candidates': malformed objects packet (count 5, capacity 1"));
  }
}
