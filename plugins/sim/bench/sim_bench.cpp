// Simulator benchmark: rendering time per frame for each sensor model on one thread, from a
// scene file (default configs/scenes/living_room.yaml). Every figure is the median over
// --repetitions frames (default 30) at successive frame times, in CPU time of the thread, warm (buffers reused, one frame
// rendered before timing), so that moving people change the image as in a replay.
//
//   saccade_sim_bench [--repetitions N] [--scene FILE] [FILE]
//
// Sensors: RGB-D camera 640×480 (world, color, depth and DEPTH16 noise), stereo pairs 320×240
// and 640×480 (both views), pan-tilt camera 640×480, laser scans 181×210 and 361×420, and the
// microphones (1470 stereo frames = 1/30 s at 44.1 kHz). A sensor without a mount in the scene
// uses the xtion mount.
#include "saccade/sim/audio.hpp"
#include "saccade/sim/render.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <time.h>

using namespace saccade::sim;

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// CPU time of this thread: the figure for "one core", unaffected by other processes on a
// shared machine (wall time is printed beside it).
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

// Times `frame(i)` for i = 0..repetitions (the first call is a warm-up) and prints one line.
void measure(const std::string& name, int repetitions, const std::function<void(int)>& frame) {
  frame(0);
  std::vector<double> cpu_ms, wall_ms;
  for (int i = 1; i <= repetitions; ++i) {
    const double cpu0 = thread_cpu_ms();
    const auto wall0 = std::chrono::steady_clock::now();
    frame(i);
    cpu_ms.push_back(thread_cpu_ms() - cpu0);
    wall_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall0).count());
  }
  const double m = median(cpu_ms);
  std::printf("%-34s %8.2f ms/frame %8.1f frames/s   (wall %.2f ms)\n", name.c_str(), m,
              1000.0 / m, median(wall_ms));
  std::fflush(stdout);
}

std::string mount_or_xtion(const Scene& scene, const std::string& mount) {
  if (scene.robot.mounts.count(mount)) return mount;
  if (scene.robot.mounts.count("xtion")) return "xtion";
  throw std::runtime_error("scene " + scene.path + " has neither a '" + mount +
                           "' nor an 'xtion' mount");
}

}  // namespace

int main(int argc, char** argv) {
  int repetitions = 30;
  std::string scene_path = std::string(SACCADE_SOURCE_DIR) + "/configs/scenes/living_room.yaml";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--repetitions" && i + 1 < argc) {
      repetitions = std::atoi(argv[++i]);
      if (repetitions < 1) {
        std::fprintf(stderr, "--repetitions %s: expected a positive integer\n", argv[i]);
        return 2;
      }
    } else if (arg == "--scene" && i + 1 < argc) {
      scene_path = argv[++i];
    } else if (arg == "--help" || arg == "-h") {
      std::printf("usage: %s [--repetitions N] [--scene FILE] [FILE]\n", argv[0]);
      return 0;
    } else if (!arg.empty() && arg[0] != '-') {
      scene_path = arg;
    } else {
      std::fprintf(stderr, "unknown option %s (expected --repetitions N, --scene FILE)\n",
                   arg.c_str());
      return 2;
    }
  }
  try {
    const Scene scene = load_scene(scene_path);
    std::printf("scene %s: %zu rooms, %zu solids, %zu people; median of %d frames, one thread\n",
                scene.name.c_str(), scene.rooms.size(), scene.solids.size(), scene.people.size(),
                repetitions);
    const double dt = 1.0 / 30.0;

    {  // RGB-D camera (Xtion): 58° × 45°.
      const std::string mount = mount_or_xtion(scene, "xtion");
      PinholeCamera cam = PinholeCamera::from_fov(640, 480, 58.0 * M_PI / 180, 45.0 * M_PI / 180);
      CameraImages img;
      cv::Mat mm;
      measure("rgbd 640x480 (color + depth16)", repetitions, [&](int i) {
        const double t = i * dt;
        const World world = world_at(scene, t);
        cam.world_T_camera = optical_from_mount(mount_pose(scene, mount, t));
        render_camera(world, cam, CameraNoise{}, stream_seed(scene.seed, "bench.color", i), img);
        depth_to_mm(img.depth, DepthNoise{}, stream_seed(scene.seed, "bench.depth", i), mm);
      });
    }
    for (const auto& [w, h] : {std::pair{320, 240}, std::pair{640, 480}}) {  // Bumblebee, 66° HFOV
      const std::string mount = mount_or_xtion(scene, "bumblebee");
      const double hfov = 66.0 * M_PI / 180;
      PinholeCamera left = PinholeCamera::from_fov(w, h, hfov, 2 * std::atan(std::tan(hfov / 2) * h / w));
      PinholeCamera right = left;
      CameraImages a, b;
      measure("stereo " + std::to_string(w) + "x" + std::to_string(h) + " (both views)", repetitions,
              [&](int i) {
                const double t = i * dt;
                const World world = world_at(scene, t);
                left.world_T_camera = optical_from_mount(mount_pose(scene, mount, t));
                right.world_T_camera = left.world_T_camera * Eigen::Translation3d(0.12, 0, 0);
                render_camera(world, left, CameraNoise{}, stream_seed(scene.seed, "bench.l", i), a);
                render_camera(world, right, CameraNoise{}, stream_seed(scene.seed, "bench.r", i), b);
              });
    }
    {  // Pan-tilt camera.
      const std::string mount = mount_or_xtion(scene, "pantilt");
      PinholeCamera cam = PinholeCamera::from_fov(640, 480, 60.0 * M_PI / 180, 46.8 * M_PI / 180);
      CameraImages img;
      measure("pantilt 640x480", repetitions, [&](int i) {
        const double t = i * dt;
        const World world = world_at(scene, t);
        cam.world_T_camera = optical_from_mount(mount_pose(scene, mount, t));
        render_camera(world, cam, CameraNoise{}, stream_seed(scene.seed, "bench.pt", i), img);
      });
    }
    for (const auto& [points, slices] : {std::pair{181, 210}, std::pair{361, 420}}) {
      const std::string mount = mount_or_xtion(scene, "sick3d");
      LaserScanner scanner;
      scanner.points = points;
      scanner.slices = slices;
      LaserScan scan;
      measure("laser " + std::to_string(points) + "x" + std::to_string(slices) + " (one scan)",
              repetitions, [&](int i) {
                scan_laser(scene, mount, i * scanner.scan_time, scanner,
                           stream_seed(scene.seed, "bench.laser", i), scan);
              });
    }
    {  // Microphones: one video frame's worth of audio.
      const std::string mount = mount_or_xtion(scene, "microphones");
      MicrophoneModel model;
      model.spacing = scene.robot.microphone_spacing;
      MicrophoneRenderer mics(scene, mount, model, stream_seed(scene.seed, "bench.audio", 0));
      std::vector<float> buffer(2 * 1470);
      measure("microphones 1470 stereo frames", repetitions,
              [&](int i) { mics.render(uint64_t(i) * 1470, 1470, buffer.data()); });
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "saccade_sim_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
