// Rendered stereo pairs (Bumblebee: 12 cm baseline, rectified, ~66° horizontal field of view)
// through OpenCV's StereoSGBM, against the true disparity f·B/z from the left depth image: the
// median error is below 1 px on textured, unoccluded pixels, and a texture-less surface gives
// few correct disparities (the real difficulty is kept).
#include "render_test_support.hpp"

#include <doctest/doctest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <string>

using namespace saccade::sim;
using namespace saccade::sim::test;

namespace {

constexpr double kBaseline = 0.12;

// Textured boxes at 1.6, 2.4 and 3.4 m before a textured wall at 5 m, on a textured floor. With
// `plain`: only a texture-less wall at 3 m over the textured floor.
Scene stereo_scene(bool plain) {
  Scene scene = empty_scene();
  scene.rooms.push_back(room(Vec2(-1, -4), Vec2(5, 4), noisy(0.55, 0.45, 0.35, 0.06)));
  if (plain) {
    scene.solids.push_back(box("plain", Vec3(3.05, 0, 0), Vec3(0.1, 8, 2.6), flat(0.85, 0.85, 0.85)));
    return scene;
  }
  scene.solids.push_back(box("wall", Vec3(5.05, 0, 0), Vec3(0.1, 8, 2.6), noisy(0.8, 0.75, 0.7, 0.05)));
  scene.solids.push_back(box("near", Vec3(1.6, 0.45, 0.6), Vec3(0.3, 0.4, 0.5), noisy(0.8, 0.3, 0.2, 0.03)));
  scene.solids.push_back(box("mid", Vec3(2.4, -0.5, 0.9), Vec3(0.3, 0.5, 0.6), noisy(0.3, 0.7, 0.3, 0.04)));
  scene.solids.push_back(box("far", Vec3(3.4, 0.1, 1.1), Vec3(0.3, 0.6, 0.7), noisy(0.3, 0.4, 0.8, 0.05)));
  return scene;
}

struct Result {
  double median_error = 1e9;
  double valid_fraction = 0;      // of the selected textured pixels
  double correct = 0;             // fraction of the selected pixels within 1 px
  int selected = 0;
};

Result run(int width, int height, bool plain) {
  const Scene scene = stereo_scene(plain);
  const World world = world_at(scene, 0.0);
  const double hfov = 66.0;
  PinholeCamera left = camera_at(width, height, hfov, camera_pose(Vec3(0, 0, 1.2), 0.0));
  PinholeCamera right = left;
  right.world_T_camera = left.world_T_camera * Eigen::Translation3d(kBaseline, 0, 0);
  CameraImages l, r;
  render_camera(world, left, CameraNoise{}, 1, l);
  render_camera(world, right, CameraNoise{}, 2, r);

  const int max_disparity = int(std::ceil(left.fx * kBaseline / 1.4));
  const int num_disparities = (max_disparity + 15) / 16 * 16;
  const int block = 5;
  auto sgbm = cv::StereoSGBM::create(0, num_disparities, block, 8 * block * block,
                                     32 * block * block, 1, 0, 10, 100, 2);
  cv::Mat gl, gr, disparity16;
  cv::cvtColor(l.color, gl, cv::COLOR_BGR2GRAY);
  cv::cvtColor(r.color, gr, cv::COLOR_BGR2GRAY);
  sgbm->compute(gl, gr, disparity16);

  // Pixels for the comparison: (1) a surface was hit; (2) left of them the matcher has its full
  // disparity range (u >= num_disparities); (3) not within the block radius + 1 of a depth
  // discontinuity (> 3 %); (4) unoccluded: the right camera sees the same point (its depth at
  // u - d_true equals z within 1 %); (5) on a wall or box, not the floor.
  const cv::Mat& depth = l.depth;
  const int margin = block / 2 + 1;
  cv::Mat edge = cv::Mat::zeros(depth.size(), CV_8U);
  for (int v = 1; v + 1 < height; ++v)
    for (int u = 1; u + 1 < width; ++u) {
      const float z = depth.at<float>(v, u);
      for (auto [du, dv] : {std::pair{1, 0}, {0, 1}}) {
        const float e = depth.at<float>(v + dv, u + du);
        if (z == 0.f || e == 0.f || std::abs(e - z) > 0.03f * z) edge.at<uint8_t>(v, u) = 255;
      }
    }
  cv::dilate(edge, edge, cv::Mat::ones(2 * margin + 1, 2 * margin + 1, CV_8U));

  Result out;
  std::vector<double> errors;
  int correct = 0;
  for (int v = margin; v < height - margin; ++v)
    for (int u = num_disparities; u < width - margin; ++u) {
      const float z = depth.at<float>(v, u);
      if (z <= 0.f || edge.at<uint8_t>(v, u)) continue;
      if ((uint32_t(l.owner.at<int32_t>(v, u)) >> 24) != uint32_t(Owner::Kind::solid)) continue;
      const double truth = left.fx * kBaseline / z;
      const int ur = int(std::lround(u - truth));
      if (ur < 0 || std::abs(r.depth.at<float>(v, ur) - z) > 0.01f * z) continue;
      const short raw = disparity16.at<short>(v, u);
      ++out.selected;
      if (raw < 0) continue;  // SGBM: no disparity
      const double error = std::abs(raw / 16.0 - truth);
      errors.push_back(error);
      correct += error < 1.0;
    }
  REQUIRE(out.selected > width * height / 5);
  out.valid_fraction = double(errors.size()) / out.selected;
  out.correct = double(correct) / out.selected;
  if (!errors.empty()) {
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    out.median_error = errors[errors.size() / 2];
  }
  MESSAGE(width << "x" << height << std::string(plain ? " texture-less wall: " : " textured: ") << out.selected
                << " unoccluded pixels, SGBM valid " << out.valid_fraction << ", median |error| "
                << out.median_error << " px, within 1 px " << out.correct);
  return out;
}

}  // namespace

TEST_CASE("stereo: SGBM disparities on rendered pairs have median error below 1 px") {
  for (auto [w, h] : {std::pair{640, 480}, std::pair{320, 240}}) {
    CAPTURE(w);
    const Result res = run(w, h, false);
    CHECK(res.median_error < 1.0);
    CHECK(res.valid_fraction > 0.6);
  }
}

TEST_CASE("stereo: a texture-less wall gives few correct disparities") {
  for (auto [w, h] : {std::pair{640, 480}, std::pair{320, 240}}) {
    CAPTURE(w);
    const Result textured = run(w, h, false), plain = run(w, h, true);
    CHECK(plain.correct < 0.5 * textured.correct);
  }
}
