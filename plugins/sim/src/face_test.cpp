// The face drawn on rendered heads, checked with an independent detector: OpenCV's frontal-face
// Haar cascade (Debian opencv-data) finds a frontal face at 1–3 m in a 640×480 image with a 58°
// field of view, on the head's projected box, and finds nothing on the back of the head.
#include "render_test_support.hpp"

#include <doctest/doctest.h>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include <filesystem>

using namespace saccade::sim;
using namespace saccade::sim::test;

namespace {

const char* kCascade = "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";

// One person at (d, 0) facing along `yaw`, in a room with textured floor and back wall.
Scene person_scene(double d, double yaw) {
  Scene scene = empty_scene();
  scene.rooms.push_back(room(Vec2(-1, -3), Vec2(6, 3), noisy(0.5, 0.4, 0.3, 0.1, 0.4)));
  scene.solids.push_back(box("wall", Vec3(6.05, 0, 0), Vec3(0.1, 6, 2.6), noisy(0.8, 0.8, 0.75, 0.2, 0.2)));
  Person p;
  p.id = "p";
  p.shirt = flat(0.2, 0.3, 0.6);
  p.trousers = flat(0.1, 0.1, 0.1);
  Waypoint w;
  w.position = Vec2(d, 0);
  w.yaw = yaw;
  p.path = {w};
  scene.people.push_back(p);
  return scene;
}

struct Detection {
  std::vector<cv::Rect> faces;
  cv::Rect head;  // the head's pixels in the owner buffer
};

Detection detect(const Scene& scene, double camera_z, uint64_t seed) {
  static cv::CascadeClassifier cascade(kCascade);
  REQUIRE(!cascade.empty());
  const Person& p = scene.people[0];
  const double d = p.path[0].position.x();
  const double head_z = p.height - 0.5 * p.head_height;
  const double pitch = -std::atan2(head_z - camera_z, d);  // look at the head (+ = down)
  const PinholeCamera cam = camera_at(640, 480, 58.0, camera_pose(Vec3(0, 0, camera_z), 0.0, pitch));
  CameraImages img;
  render_camera(world_at(scene, 0.0), cam, CameraNoise{}, seed, img);
  cv::Mat gray;
  cv::cvtColor(img.color, gray, cv::COLOR_BGR2GRAY);
  Detection out;
  cascade.detectMultiScale(gray, out.faces, 1.1, 3);
  out.head = cv::boundingRect(img.owner == int(code(Owner::Kind::person_head, 0)));
  return out;
}

bool on_head(const cv::Rect& face, const cv::Rect& head) {
  const cv::Point centre(face.x + face.width / 2, face.y + face.height / 2);
  return head.contains(centre) && face.width <= 1.5 * head.width;
}

}  // namespace

TEST_CASE("face: the Haar cascade finds a frontal rendered face at 1 to 3 m") {
  if (!std::filesystem::exists(kCascade)) {
    MESSAGE("skipped: " << kCascade << " not installed (Debian package opencv-data)");
    return;
  }
  struct Case {
    double distance, camera_z;
  };
  // Camera at head height, and at a robot's head height (1.2 m) looking up at 2 m.
  for (const Case c : {Case{1.0, 1.635}, Case{1.5, 1.635}, Case{2.0, 1.635}, Case{2.5, 1.635},
                       Case{3.0, 1.635}, Case{2.0, 1.2}}) {
    CAPTURE(c.distance);
    CAPTURE(c.camera_z);
    const Scene scene = person_scene(c.distance, std::numbers::pi);  // facing the camera
    const Detection found = detect(scene, c.camera_z, 1);
    REQUIRE(found.head.area() > 0);
    int on = 0;
    for (const cv::Rect& f : found.faces) on += on_head(f, found.head);
    CHECK(on == 1);
    CHECK(found.faces.size() == 1);
  }
}

TEST_CASE("face: the cascade does not fire on the back of the head") {
  if (!std::filesystem::exists(kCascade)) return;
  for (double d : {1.0, 2.0, 3.0}) {
    CAPTURE(d);
    const Scene scene = person_scene(d, 0.0);  // facing away from the camera
    const Detection found = detect(scene, 1.635, 2);
    REQUIRE(found.head.area() > 0);
    CHECK(found.faces.empty());
  }
}
