// saccade.people.plan_view: cells and heights of hand-placed points, the area weighting against
// a numpy histogram of the same points, the area of a sampled wall independent of its
// distance, and its refusals.
#include <saccade/test/harness.hpp>

#include <cmath>
#include <sstream>
#include <vector>

using namespace saccade::test;

namespace {

constexpr const char* kId = "saccade.people.plan_view";

PacketRef cloud(Harness& h, const std::vector<cv::Vec3f>& points) {
  PacketRef p = h.packets->points(h.next_pool++, uint32_t(points.size()), 1, 0);
  saccade_points_t& pts = *p.points();
  for (size_t i = 0; i < points.size(); ++i)
    std::memcpy(pts.data + i * pts.point_stride, &points[i][0], 12);
  return p;
}

// A level camera at (0, 0, height) looking along +x: fx fy cx cy w h, robot_R_optical, t.
std::vector<float> level_camera(float f, float height) {
  return {f, f, 159.5f, 119.5f, 320, 240, 0, 0, 1, -1, 0, 0, 0, -1, 0, 0, 0, height};
}

}  // namespace

TEST_CASE("plan_view: points land in their cells; the height map keeps the highest") {
  Harness h;
  auto node = h.make(kId, {{"cell_size", "0.5"}, {"x_range", "[0, 2]"}, {"y_range", "[-1, 1]"},
                           {"height_band", "[0.1, 2]"}, {"weight", "count"}});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto out = h.run(*node, {cloud(h, {{1.7f, 0.8f, 1.0f},   // row 0, column 0
                                           {1.6f, 0.6f, 1.4f},   // same cell, higher
                                           {0.2f, -0.9f, 0.5f},  // row 3, column 3
                                           {1.2f, 0.1f, 0.05f},  // below the band
                                           {1.2f, 0.1f, 2.5f},   // above the band
                                           {2.1f, 0.0f, 1.0f},   // beyond x_max
                                           {nan, nan, nan}}),
                                 PacketRef()});
  const cv::Mat occupancy = mat_of(out[0]), height = mat_of(out[1]);
  REQUIRE(occupancy.size() == cv::Size(4, 4));
  CHECK(occupancy.at<float>(0, 0) == 2.0f);
  CHECK(height.at<float>(0, 0) == 1.4f);
  CHECK(occupancy.at<float>(3, 3) == 1.0f);
  CHECK(height.at<float>(3, 3) == 0.5f);
  CHECK(cv::sum(occupancy)[0] == 3.0);
  CHECK(values_of(out[2]) == std::vector<float>{0, 2, -1, 1, 0.5f, 4, 4});
  CHECK(names_of(out[2])[4] == "cell_size");
}

TEST_CASE("plan_view: area weights Z²/(fx·fy) match a numpy histogram of the same points") {
  Harness h;
  const fs::path dir = scratch_dir("plan_view_numpy");
  std::vector<cv::Vec3f> points;
  cv::RNG rng(5);
  for (int i = 0; i < 2000; ++i)
    points.push_back({float(rng.uniform(-0.5, 7.5)), float(rng.uniform(-3.0, 3.0)),
                      float(rng.uniform(0.0, 2.5))});
  // A camera 1.3 m up, 0.2 m forward, tilted 10 degrees down, panned 20 degrees left.
  const double tilt = -10 * M_PI / 180, pan = 20 * M_PI / 180;
  const cv::Matx33d rz(std::cos(pan), -std::sin(pan), 0, std::sin(pan), std::cos(pan), 0, 0, 0, 1);
  const cv::Matx33d ry(std::cos(-tilt), 0, std::sin(-tilt), 0, 1, 0, -std::sin(-tilt), 0,
                       std::cos(-tilt));
  const cv::Matx33d r = rz * ry * cv::Matx33d(0, 0, 1, -1, 0, 0, 0, -1, 0);
  std::vector<float> camera = {250, 240, 159.5f, 119.5f, 320, 240};
  for (int k = 0; k < 9; ++k) camera.push_back(float(r.val[k]));
  for (float t : {0.2f, 0.0f, 1.3f}) camera.push_back(t);

  auto node = h.make(kId, {{"cell_size", "0.1"}, {"x_range", "[0, 7]"}, {"y_range", "[-2.5, 2.5]"},
                           {"height_band", "[0.2, 2.2]"}});
  const cv::Mat occupancy = mat_of(h.run(*node, {cloud(h, points), h.vector(camera)})[0]);

  std::ostringstream script;
  script.precision(9);
  script << "import numpy as np\np = np.array([";
  for (const auto& p : points) script << "[" << p[0] << "," << p[1] << "," << p[2] << "],";
  script << "])\ncam = np.array([";
  for (float v : camera) script << v << ",";
  script << R"(])
R = cam[6:15].reshape(3, 3); t = cam[15:18]
z = (p - t) @ R[:, 2]
w = z * z / (cam[0] * cam[1])
keep = (p[:, 2] >= 0.2) & (p[:, 2] <= 2.2)
rows = np.floor((7.0 - p[:, 0]) / 0.1).astype(int); cols = np.floor((2.5 - p[:, 1]) / 0.1).astype(int)
keep &= (rows >= 0) & (rows < 70) & (cols >= 0) & (cols < 50)
m = np.zeros((70, 50)); np.add.at(m, (rows[keep], cols[keep]), w[keep])
np.savetxt('occupancy.txt', m, fmt='%.9g')
)";
  run_python(dir, script.str());
  std::ifstream in(dir / "occupancy.txt");
  cv::Mat want(70, 50, CV_32FC1);
  for (int i = 0; i < 70 * 50; ++i) in >> want.at<float>(i / 50, i % 50);
  REQUIRE(occupancy.size() == want.size());
  CHECK(cv::countNonZero(want) > 500);
  CHECK(count_differences(occupancy, want, 1e-6) == 0);
}

TEST_CASE("plan_view: a sampled 1 x 1.5 m wall has 1.5 m² of occupancy at 2 m and at 5 m") {
  Harness h;
  const float f = 246.4f, height = 1.2f;
  auto node = h.make(kId, {{"cell_size", "0.05"}});
  for (float distance : {2.0f, 5.0f}) {
    CAPTURE(distance);
    // The wall x = distance, y in [-0.5, 0.5], z in [0.3, 1.8], sampled one point per pixel of
    // the level camera (pixel rays through a plane at depth `distance`).
    std::vector<cv::Vec3f> points;
    for (int v = 0; v < 240; ++v)
      for (int u = 0; u < 320; ++u) {
        const float y = -(u - 159.5f) * distance / f, z = height - (v - 119.5f) * distance / f;
        if (std::abs(y) <= 0.5f && z >= 0.3f && z <= 1.8f) points.push_back({distance, y, z});
      }
    const cv::Mat occupancy =
        mat_of(h.run(*node, {cloud(h, points), h.vector(level_camera(f, height))})[0]);
    CHECK(cv::sum(occupancy)[0] == doctest::Approx(1.5).epsilon(0.03));
  }
}

TEST_CASE("plan_view: refusals name the param or input") {
  Harness h;
  CHECK(contains(h.create_error(kId, {{"x_range", "[3, 1]"}}), "'x_range' = [3, 1]"));
  CHECK(contains(h.create_error(kId, {{"cell_size", "0.005"}, {"x_range", "[-100, 100]"}}),
                 "at most 4096"));
  auto node = h.make(kId);
  std::string message;
  try {
    h.run(*node, {cloud(h, {{1, 0, 1}}), PacketRef()});
  } catch (const saccade::host::NodeError& e) {
    message = e.what();
  }
  CHECK(contains(message, "input 'camera' has no packet"));
  try {
    h.run(*node, {cloud(h, {{1, 0, 1}}), h.vector({1, 2, 3})});
  } catch (const saccade::host::NodeError& e) {
    message = e.what();
  }
  CHECK(contains(message, "input 'camera': expected 18 values"));
}
