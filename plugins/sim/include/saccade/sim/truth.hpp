// Ground truth of a rendered frame: per person the visible body box and the head box with the
// visible fraction, head-pose class, 3D position; per solid its box; the room; active sounds.
// Serialized as one JSON document per frame (schema in docs/scenes.md) and as objects.
#pragma once

#include "saccade/sim/audio.hpp"
#include "saccade/sim/render.hpp"

#include <nlohmann/json_fwd.hpp>

#include <string>
#include <vector>

namespace saccade::sim {

// Head-pose classes of Aguirre et al. from the angle between the face direction and the
// direction from the head to the camera: A (frontal) below 15°, B (slightly turned) below 40°,
// C otherwise. Yaw and pitch are combined as the angle between the two unit vectors.
inline constexpr double kHeadPoseFrontalDeg = 15.0;
inline constexpr double kHeadPoseTurnedDeg = 40.0;
char head_pose_class(double angle_deg);

struct PersonTruth {
  int index = -1;          // into Scene::people
  std::string id;
  // Camera: bounds x, y, w, h of the visible part of body and head (modal: what an annotator
  // draws; clipped to the image). Laser: bounds of the readings that hit the person.
  double box[4] = {0, 0, 0, 0};
  double head_box[4] = {0, 0, 0, 0};  // camera: the projected head ellipse (amodal)
  double visibility = 0.0;  // visible pixels / pixels it would cover without occluders
  double head_visibility = 0.0;
  Vec3 position_camera;     // head-centre-under-foot: floor point, optical frame
  Vec3 head_camera;         // head centre, optical frame
  Vec3 position_world;
  double distance = 0.0;    // metres, camera to head centre
  double azimuth = 0.0;     // rad, + = left, of the head in the camera
  double head_angle_deg = 0.0;  // between face direction and direction to the camera
  char head_pose = 'C';
  bool speaking = false;
};

struct SolidTruth {
  int index = -1;
  std::string id, label;
  double box[4] = {0, 0, 0, 0};
  double visibility = 0.0;
  Vec3 position_camera, position_world;
};

struct FrameTruth {
  double t = 0.0;
  std::string sensor;  // "xtion", "bumblebee", ...
  std::string room;    // label of the room the sensor is in, "" outside every room
  Iso3 world_T_sensor = Iso3::Identity();
  std::vector<PersonTruth> people;  // only those with visibility > 0
  std::vector<SolidTruth> solids;   // only those with visibility > 0 and truth = true
  std::vector<MicrophoneRenderer::Arrival> sounds;  // active sound sources
};

// Truth for a camera image rendered from `world` (uses its owner buffer for visibility).
FrameTruth camera_truth(const World& world, const PinholeCamera& camera,
                        const CameraImages& images, const std::string& sensor);
// Truth for a laser scan: boxes are in range-image pixels (column, row).
FrameTruth laser_truth(const Scene& scene, const std::string& mount, double t_start,
                       const LaserScanner& scanner, const LaserScan& scan);

nlohmann::json to_json(const FrameTruth& truth);

}  // namespace saccade::sim
