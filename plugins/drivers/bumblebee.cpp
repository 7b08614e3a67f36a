// saccade.drivers.bumblebee — a PtGrey Bumblebee2 stereo camera: rectified left/right color
// images, 12 cm baseline, 640×480 or 320×240, with its calibration in OpenCV's stereo format;
// rendered from a scene (`sim`) or read from recordings (`file`).
//
// Ports (outputs):
//   left, right    BGR8, rectified (row-aligned, identical intrinsics), with intrinsics
//   truth          text: truth of the left camera as one JSON document (docs/drivers.md)
//   truth_objects  objects of the left camera, as saccade.drivers.xtion
// Geometry: both cameras look along the mount's +x; the mount origin lies midway between them,
// the left camera 6 cm to the mount's +y. The model is the 3.8 mm lens of the BB2: 66°
// horizontal field of view, square pixels, principal point at the image centre.
// Calibration file (param `calibration`): cv::FileStorage YAML with the keys OpenCV's
// stereo_calib sample writes — M1 D1 M2 D2 (camera matrices, distortion: zero, the images are
// rectified), R T (right camera from left: identity, (−0.12, 0, 0) m), R1 R2 P1 P2 Q (as
// cv::stereoRectify gives them with CALIB_ZERO_DISPARITY) — plus image_width, image_height.
// The sim backend writes it at create when the param is given (creating its folder); the file
// backend reads it when given (M1 and the image size give the intrinsics; without it the
// model above at `resolution`, scaled to the images read).
// Params:
//   backend      sim|file|device (default sim)
//   scene, seed, fps (30), mount ("bumblebee"), noise, loop, start, end: the sim backend's
//   resolution   enum 640x480|320x240 (default 640x480)
//   calibration  path: the calibration file to write (sim) or read (file)
//   left, right  file: image folders (files in name order), or
//   video        file: one side-by-side video (left half = left camera)
//   truth        file: JSON lines of the truth port (jsonl_writer)
// Timestamps: frame i at i·1e9/fps (file: the recorded truth timestamps if given).
//
//   stereo:
//     plugin: saccade.drivers.bumblebee
//     params: { scene: ../scenes/approach.yaml, resolution: 320x240, calibration: out/stereo.yml }
#include "driver_support.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

namespace saccade::drivers {
namespace {

constexpr const char* kBumblebee = "saccade.drivers.bumblebee";
constexpr double kBaseline = 0.12;
constexpr double kHfovDeg = 66.0;

sim::PinholeCamera bumblebee_camera(int width, int height) {
  sim::PinholeCamera c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * kHfovDeg * kDeg);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

void write_calibration(const std::string& path, const sim::PinholeCamera& c) {
  io::create_parent_directories(path, std::string(kBumblebee) + ": calibration");
  cv::FileStorage fs;
  if (!fs.open(path, cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML))
    throw Error(SACCADE_ERROR_IO,
                std::string(kBumblebee) + ": calibration '" + path + "': cannot write it");
  const cv::Mat M = (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
  const cv::Mat D = cv::Mat::zeros(1, 5, CV_64F);
  const cv::Mat R = cv::Mat::eye(3, 3, CV_64F);
  const cv::Mat T = (cv::Mat_<double>(3, 1) << -kBaseline, 0, 0);
  const cv::Mat P1 = (cv::Mat_<double>(3, 4) << c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0);
  const cv::Mat P2 = (cv::Mat_<double>(3, 4) << c.fx, 0, c.cx, -kBaseline * c.fx, 0, c.fy, c.cy,
                      0, 0, 0, 1, 0);
  // Q maps (x, y, disparity, 1) to homogeneous 3D points in the left camera.
  const cv::Mat Q = (cv::Mat_<double>(4, 4) << 1, 0, 0, -c.cx, 0, 1, 0, -c.cy, 0, 0, 0, c.fx,
                     0, 0, 1.0 / kBaseline, 0);
  fs << "image_width" << c.width << "image_height" << c.height;
  fs << "M1" << M << "D1" << D << "M2" << M << "D2" << D;
  fs << "R" << R << "T" << T << "R1" << R << "R2" << R << "P1" << P1 << "P2" << P2 << "Q" << Q;
}

sim::PinholeCamera read_calibration(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw Error(SACCADE_ERROR_IO, std::string(kBumblebee) + ": calibration '" + path +
                                      "': not an OpenCV YAML/XML file (" + e.what() + ")");
  }
  if (!fs.isOpened())
    throw Error(SACCADE_ERROR_IO,
                std::string(kBumblebee) + ": calibration '" + path + "': cannot open it");
  cv::Mat M;
  fs["M1"] >> M;
  if (M.rows != 3 || M.cols != 3)
    throw Error(SACCADE_ERROR_IO, std::string(kBumblebee) + ": calibration '" + path +
                                      "': no 3x3 matrix 'M1' (the left camera matrix, as "
                                      "OpenCV's stereo_calib writes it)");
  M.convertTo(M, CV_64F);
  sim::PinholeCamera c;
  c.fx = M.at<double>(0, 0);
  c.fy = M.at<double>(1, 1);
  c.cx = M.at<double>(0, 2);
  c.cy = M.at<double>(1, 2);
  int w = 0, h = 0;
  fs["image_width"] >> w;
  fs["image_height"] >> h;
  c.width = w;
  c.height = h;
  return c;
}

class Bumblebee : public Node {
 public:
  static Description describe() {
    Description d("saccade.drivers.bumblebee");
    d.name("PtGrey Bumblebee2 stereo camera")
        .version("1.0.0")
        .summary("Rectified stereo pair, 12 cm baseline: simulated from a scene or read from files")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"driver", "camera", "stereo", "sim"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(Port::image("left", {SACCADE_PIXEL_BGR8}).doc("Rectified left image."))
        .output(Port::image("right", {SACCADE_PIXEL_BGR8}).doc("Rectified right image."))
        .output(Port::of("truth", SACCADE_TYPE_TEXT).doc("Truth of the left camera as JSON."))
        .output(Port::of("truth_objects", SACCADE_TYPE_OBJECTS)
                    .doc("Truth of the left camera as objects."))
        .param(backend_param());
    add_sim_params(d, 30.0, "bumblebee");
    d.param(Param::Enum("resolution", {"640x480", "320x240"}, "640x480").doc("Image size."))
        .param(Param::Path("calibration")
                   .doc("Stereo calibration (OpenCV FileStorage YAML): written by sim, read by "
                        "file."))
        .param(Param::Path("left").doc("file: a folder of left images."))
        .param(Param::Path("right").doc("file: a folder of right images."))
        .param(Param::Path("video").doc("file: one side-by-side video (left half = left)."))
        .param(Param::Path("truth").doc("file: JSON lines of the truth port (jsonl_writer)."));
    return d;
  }

  explicit Bumblebee(const Params& p)
      : backend_(read_backend(p, kBumblebee)),
        mount_(p.get_string("mount")),
        noise_(p.get_bool("noise")),
        fps_(p.get_float("fps")),
        loop_(p.get_bool("loop")) {
    const bool small = p.get_enum_label("resolution") == "320x240";
    camera_ = bumblebee_camera(small ? 320 : 640, small ? 240 : 480);
    const std::string calibration = p.get_path("calibration");
    if (backend_ == Backend::sim) {
      scene_ = load_scene_for(p, kBumblebee);
      clock_ = FrameClock(fps_, p.get_float("start"), p.get_float("end"), scene_.duration, loop_,
                          kBumblebee);
      try {
        (void)sim::mount_pose(scene_, mount_, 0.0);
      } catch (const std::exception& e) {
        throw std::invalid_argument(std::string(kBumblebee) + ": " + e.what());
      }
      if (!calibration.empty()) write_calibration(calibration, camera_);
    } else {
      if (!calibration.empty()) {
        const sim::PinholeCamera c = read_calibration(calibration);
        camera_.fx = c.fx, camera_.fy = c.fy, camera_.cx = c.cx, camera_.cy = c.cy;
        if (c.width > 0 && c.height > 0) camera_.width = c.width, camera_.height = c.height;
      }
      open_files(p);
    }
  }

  void reset() {
    clock_.rewind();
    frame_ = passes_ = 0;
    if (video_.isOpened()) open_video();
  }

  saccade_status_t process(Context& ctx) {
    return backend_ == Backend::sim ? process_sim(ctx) : process_file(ctx);
  }

 private:
  saccade_status_t process_sim(Context& ctx) {
    const auto tick = clock_.next();
    if (!tick) return SACCADE_END_OF_STREAM;
    const sim::World world = sim::world_at(scene_, tick->t);
    const Iso3 centre = sim::optical_from_mount(sim::mount_pose(scene_, mount_, tick->t));
    sim::CameraNoise noise;
    noise.enabled = noise_;
    // Optical x points right: the left camera sits at −b/2 along it.
    sim::PinholeCamera left = camera_, right = camera_;
    left.world_T_camera = centre * Eigen::Translation3d(-0.5 * kBaseline, 0, 0);
    right.world_T_camera = centre * Eigen::Translation3d(0.5 * kBaseline, 0, 0);
    sim::render_camera(world, left, noise,
                       sim::stream_seed(scene_.seed, "bumblebee.left", tick->scene_index), left_);
    sim::render_camera(world, right, noise,
                       sim::stream_seed(scene_.seed, "bumblebee.right", tick->scene_index), right_);
    const int64_t ts = tick->timestamp_ns;
    write_image(ctx, "left", left_.color, SACCADE_PIXEL_BGR8, ts, mount_ + "_left")
        .set_intrinsics(intrinsics_of(camera_));
    write_image(ctx, "right", right_.color, SACCADE_PIXEL_BGR8, ts, mount_ + "_right")
        .set_intrinsics(intrinsics_of(camera_));
    const json doc = sim::to_json(sim::camera_truth(world, left, left_, mount_ + "_left"));
    write_text(ctx, "truth", doc.dump(), ts, mount_ + "_left");
    write_truth_objects(ctx, "truth_objects", doc, ts, mount_ + "_left");
    return SACCADE_OK;
  }

  void open_files(const Params& p) {
    const std::string left = p.get_path("left"), right = p.get_path("right");
    video_path_ = p.get_path("video");
    if (video_path_.empty() == (left.empty() || right.empty()))
      throw std::invalid_argument(std::string(kBumblebee) +
                                  ": backend 'file' needs either params 'left' and 'right' "
                                  "(image folders) or param 'video' (side by side), not both");
    const std::set<std::string> images = {".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".tif", ".tiff"};
    if (!left.empty()) {
      left_files_ = io::list_files(left, images, std::string(kBumblebee) + ": left");
      right_files_ = io::list_files(right, images, std::string(kBumblebee) + ": right");
      if (left_files_.size() != right_files_.size())
        throw Error(SACCADE_ERROR_IO, std::string(kBumblebee) + ": left '" + left + "' holds " +
                                          std::to_string(left_files_.size()) + " images but right '" +
                                          right + "' " + std::to_string(right_files_.size()));
    } else {
      std::error_code ec;
      if (!fs::is_regular_file(video_path_, ec))
        throw Error(SACCADE_ERROR_IO,
                    std::string(kBumblebee) + ": video '" + video_path_ + "': no such file");
      open_video();
    }
    if (!p.get_path("truth").empty())
      truth_ = read_records(p.get_path("truth"), "text", std::string(kBumblebee) + ": truth");
  }

  void open_video() {
    video_.release();
    if (!video_.open(video_path_, cv::CAP_FFMPEG))
      throw Error(SACCADE_ERROR_IO, std::string(kBumblebee) + ": video '" + video_path_ +
                                        "': cannot open it as a video");
  }

  int64_t file_timestamp(uint64_t k) const {
    if (truth_.empty()) return frame_time_ns(k, fps_);
    const uint64_t n = truth_.size();
    const int64_t span = truth_.back().timestamp_ns - truth_.front().timestamp_ns;
    const int64_t step = n > 1 ? span / int64_t(n - 1) : frame_time_ns(1, fps_);
    return truth_[k % n].timestamp_ns + int64_t(k / n) * (span + step);
  }

  cv::Mat read_image(const fs::path& file) {
    cv::Mat m = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (m.empty())
      throw Error(SACCADE_ERROR_IO,
                  std::string(kBumblebee) + ": '" + file.string() + "': cannot read it as an image");
    return m;
  }

  bool next_pair() {
    if (!truth_.empty() && frame_ >= truth_.size()) return false;
    if (!left_files_.empty()) {
      if (frame_ >= left_files_.size()) return false;
      left_image_ = read_image(left_files_[frame_]);
      right_image_ = read_image(right_files_[frame_]);
      return true;
    }
    if (!video_.read(side_by_side_)) return false;
    if (side_by_side_.cols % 2 != 0)
      throw Error(SACCADE_ERROR_IO, std::string(kBumblebee) + ": video '" + video_path_ +
                                        "': frames " + std::to_string(side_by_side_.cols) +
                                        " pixels wide cannot be split into two halves");
    const int half = side_by_side_.cols / 2;
    left_image_ = side_by_side_.colRange(0, half);
    right_image_ = side_by_side_.colRange(half, 2 * half);
    return true;
  }

  saccade_status_t process_file(Context& ctx) {
    if (!next_pair()) {
      if (!loop_ || frame_ == 0) return SACCADE_END_OF_STREAM;
      passes_ += frame_;
      frame_ = 0;
      if (video_.isOpened()) open_video();
      if (!next_pair()) return SACCADE_END_OF_STREAM;
    }
    const uint64_t i = frame_++;
    const int64_t ts = file_timestamp(passes_ + i);
    if (left_image_.size() != right_image_.size())
      throw Error(SACCADE_ERROR_IO, std::string(kBumblebee) + ": frame " + std::to_string(i) +
                                        ": left and right images differ in size");
    sim::PinholeCamera cam = camera_;
    if (left_image_.cols != cam.width) {  // no calibration for this size: scale the model
      const double s = double(left_image_.cols) / cam.width;
      cam.fx *= s, cam.fy *= s;
      cam.cx = 0.5 * (left_image_.cols - 1), cam.cy = 0.5 * (left_image_.rows - 1);
    }
    write_image(ctx, "left", left_image_, SACCADE_PIXEL_BGR8, ts, mount_ + "_left")
        .set_intrinsics(intrinsics_of(cam));
    write_image(ctx, "right", right_image_, SACCADE_PIXEL_BGR8, ts, mount_ + "_right")
        .set_intrinsics(intrinsics_of(cam));
    if (!truth_.empty()) {
      const std::string& text = truth_[i].text;
      write_text(ctx, "truth", text, ts, mount_ + "_left");
      write_truth_objects(ctx, "truth_objects",
                          parse_truth(text, std::string(kBumblebee) + ": truth record " +
                                                std::to_string(i + 1)),
                          ts, mount_ + "_left");
    }
    return SACCADE_OK;
  }

  Backend backend_;
  std::string mount_;
  bool noise_;
  double fps_;
  bool loop_;
  sim::PinholeCamera camera_;

  sim::Scene scene_;
  FrameClock clock_;
  sim::CameraImages left_, right_;

  std::string video_path_;
  std::vector<fs::path> left_files_, right_files_;
  std::vector<Record> truth_;
  cv::VideoCapture video_;
  cv::Mat side_by_side_, left_image_, right_image_;
  uint64_t frame_ = 0, passes_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(bumblebee_node, Bumblebee)

}  // namespace saccade::drivers
