// saccade.drivers.bumblebee — a PtGrey Bumblebee2 stereo camera: rectified left/right color
// images, 12 cm baseline, 640×480 or 320×240, with its calibration in OpenCV's stereo format;
// rendered from a scene (`sim`), read from recordings (`file`) or captured from the camera
// on IEEE 1394 through libdc1394 (`device`).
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
// model above at `resolution`, scaled to the images read); the device backend rectifies with it
// (R1 R2 P1 P2, or computed from R T by cv::stereoRectify; the intrinsics are P1's).
// Params:
//   backend      sim|file|device (default sim)
//   scene, seed, fps (30), mount ("bumblebee"), noise, loop, start, end: the sim backend's
//   resolution   enum 640x480|320x240 (default 640x480)
//   calibration  path: the calibration file to write (sim) or read (file)
//   left, right  file: image folders (files in name order), or
//   video        file: one side-by-side video (left half = left camera)
//   truth        file: JSON lines of the truth port (jsonl_writer)
//   guid         device: the camera's 64-bit GUID (hex 0x… or decimal); "" or 0 = the first
//   format7_mode device: Format7 mode 0..7 (default 3: both images, pixel-interleaved)
//   color_coding device: raw16 (color models: two Bayer mosaics) or mono16
//   bayer        device: auto (the camera's BAYER_TILE_MAPPING register) | none | RGGB | GBRG |
//                GRBG | BGGR
//   left_is_first device: the first byte of each 16-bit pixel is the left camera (default false:
//                a Bumblebee2 in PtGrey's default little-endian mode sends the right one first)
//   latency      device: seconds subtracted from the steady clock at reception
//   device_timeout device: a camera without a frame this long (s) is closed and reopened
// Device backend: start() opens the camera (Format7 at its full size, the packet size set from
// fps) or fails with one line; process() waits up to 100 ms for a frame, splits it
// (dc1394_deinterlace_stereo_frames), demosaics, rectifies and emits left/right, or returns
// SACCADE_TRY_AGAIN; a camera that goes away is reopened with bounded exponential backoff and
// the counters (frames, bad, reconnects) show in `saccade run`. Images come at the camera's
// size (`resolution` is for sim and file). No truth.
// Timestamps: frame i at i·1e9/fps (file: the recorded truth timestamps if given; device: the
// steady clock — the host clock of live runs — at reception minus `latency`).
//
//   stereo:
//     plugin: saccade.drivers.bumblebee
//     params: { scene: ../scenes/approach.yaml, resolution: 320x240, calibration: out/stereo.yml }
#include "device/byte_link.hpp"
#include "device/dc1394_camera.hpp"
#include "driver_support.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <atomic>
#include <chrono>
#include <thread>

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
        .param(Param::Path("truth").doc("file: JSON lines of the truth port (jsonl_writer)."))
        .param(Param::String("guid", "").doc(
            "device: the camera's GUID (hex 0x... or decimal); empty or 0 = the first camera."))
        .param(Param::Int("format7_mode", 3).range(0, 7).doc(
            "device: Format7 mode (the Bumblebee2 sends both images in mode 3)."))
        .param(Param::Enum("color_coding", {"raw16", "mono16"}, "raw16")
                   .doc("device: raw16 (color models, Bayer mosaics) or mono16."))
        .param(Param::Enum("bayer", {"auto", "none", "RGGB", "GBRG", "GRBG", "BGGR"}, "auto")
                   .doc("device: the sensors' color filter; auto = as the camera reports it."))
        .param(Param::Bool("left_is_first", false).doc(
            "device: the first byte of each 16-bit pixel is the left camera's (the Bumblebee2 "
            "in its default little-endian mode sends the right one first)."))
        .param(latency_param())
        .param(Param::Float("device_timeout", 2.0).range(0.1, 600.0).unit("s").doc(
            "device: a camera without a frame this long is closed and reopened."));
    return d;
  }

  explicit Bumblebee(const Params& p)
      : backend_(read_backend(p, kBumblebee, /*device_supported=*/true)),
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
    } else if (backend_ == Backend::device) {
      read_device_params(p, calibration);
    } else {
      if (!calibration.empty()) {
        const sim::PinholeCamera c = read_calibration(calibration);
        camera_.fx = c.fx, camera_.fy = c.fy, camera_.cx = c.cx, camera_.cy = c.cy;
        if (c.width > 0 && c.height > 0) camera_.width = c.width, camera_.height = c.height;
      }
      open_files(p);
    }
  }

  void start() {
    if (backend_ != Backend::device || stereo_device_->is_open()) return;
    try {
      open_device();
    } catch (const device::Dc1394Error& e) {
      throw Error(SACCADE_ERROR_DEVICE, e.what());
    }
  }
  void stop() {
    if (stereo_device_) stereo_device_->close();
  }

  void reset() {
    clock_.rewind();
    frame_ = passes_ = 0;
    if (video_.isOpened()) open_video();
  }

  saccade_status_t process(Context& ctx) {
    if (backend_ == Backend::device) return process_device(ctx);
    return backend_ == Backend::sim ? process_sim(ctx) : process_file(ctx);
  }

  std::vector<Counter> counters() const override {
    if (backend_ != Backend::device) return {};
    return {{"frames", device_frames_.load(), "stereo frames received"},
            {"bad", device_bad_.load(),
             "frames corrupt (libdc1394) or not a 16-bit interleaved stereo image"},
            {"reconnects", device_reconnects_.load(), "camera reopened after it went away"}};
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

  // --- device --------------------------------------------------------------------------------
  void read_device_params(const Params& p, const std::string& calibration) {
    const std::string who = std::string(kBumblebee) + ": backend 'device'";
    device::StereoCameraOptions& o = device_options_;
    o.who = who;
    const std::string guid = p.get_string("guid");
    if (!guid.empty()) {
      size_t used = 0;
      try {
        o.guid = std::stoull(guid, &used, 0);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != guid.size())
        throw std::invalid_argument(who + ": guid '" + guid +
                                    "' is not a number (hex 0x00b09d01006fb1bd or decimal)");
    }
    o.format7_mode = int(p.get_int("format7_mode"));
    o.raw16 = p.get_enum_label("color_coding") == "raw16";
    o.fps = fps_;
    stereo_device_ = std::make_unique<device::StereoCamera>(o);
    const std::string bayer = p.get_enum_label("bayer");
    bayer_auto_ = bayer == "auto";
    bayer_ = bayer_auto_ ? device::BayerPattern::none : *device::parse_bayer(bayer);
    left_is_first_ = p.get_bool("left_is_first");
    latency_ns_ = latency_ns(p);
    silence_ns_ = int64_t(std::llround(p.get_float("device_timeout") * 1e9));
    if (!calibration.empty()) {
      try {
        rectifier_ = device::StereoRectifier::load(calibration, cv::Size(camera_.width, camera_.height),
                                                   std::string(kBumblebee));
      } catch (const std::runtime_error& e) {
        throw Error(SACCADE_ERROR_IO, e.what());
      }
    }
  }

  void open_device() {
    stereo_device_->open();
    if (bayer_auto_)
      bayer_ = device_options_.raw16 ? stereo_device_->bayer_tile() : device::BayerPattern::none;
    last_frame_ns_ = device::steady_now_ns();
  }

  // `message` names the camera and what happened (logged once: the camera is then away).
  void lose_device(const std::string& message) {
    stereo_device_->close();
    warn(message + "; no frames until the camera is back, retrying");
    next_attempt_ns_ = device::steady_now_ns() + std::chrono::nanoseconds(backoff_.next()).count();
  }

  saccade_status_t process_device(Context& ctx) {
    if (!stereo_device_->is_open()) {
      const int64_t now = device::steady_now_ns();
      if (now < next_attempt_ns_) {
        // Wait here a little rather than being polled every 0.5 ms while the camera is away.
        std::this_thread::sleep_for(std::chrono::nanoseconds(std::min<int64_t>(next_attempt_ns_ - now, 50'000'000)));
        return SACCADE_TRY_AGAIN;
      }
      try {
        open_device();
      } catch (const device::Dc1394Error&) {
        next_attempt_ns_ = device::steady_now_ns() + std::chrono::nanoseconds(backoff_.next()).count();
        return SACCADE_TRY_AGAIN;
      }
      ++device_reconnects_;
      backoff_.reset();
      info(device_options_.who + ": " + stereo_device_->name() + " is back");
    }
    dc1394video_frame_t* frame = nullptr;
    try {
      frame = stereo_device_->next(std::chrono::milliseconds(100));
    } catch (const device::Dc1394Error& e) {
      lose_device(e.what());
      return SACCADE_TRY_AGAIN;
    }
    const int64_t received = device::steady_now_ns();  // the host clock of live runs, also when replaying
    const int64_t steady = received;
    if (!frame) {
      if (steady - last_frame_ns_ > silence_ns_)
        lose_device(device_options_.who + ": " + stereo_device_->name() + ": no frame for " +
                    std::to_string(double(silence_ns_) / 1e9) + " s");
      return SACCADE_TRY_AGAIN;
    }
    last_frame_ns_ = steady;
    struct Requeue {  // the frame goes back to the capture ring whatever happens below
      device::StereoCamera* camera;
      dc1394video_frame_t* frame;
      ~Requeue() { camera->release(frame); }
    } requeue{stereo_device_.get(), frame};
    if (stereo_device_->corrupt(frame)) {
      ++device_bad_;
      return SACCADE_TRY_AGAIN;
    }
    try {
      splitter_.split(*frame, left_is_first_, bayer_, left_image_, right_image_);
      rectifier_.rectify(left_image_, right_image_, left_rectified_, right_rectified_);
    } catch (const std::runtime_error& e) {
      if (device_bad_++ == 0) warn(device_options_.who + ": " + stereo_device_->name() + ": " + e.what());
      return SACCADE_TRY_AGAIN;
    }
    ++device_frames_;
    const int64_t ts = std::max(received - latency_ns_, last_ts_ + 1);
    last_ts_ = ts;
    sim::PinholeCamera cam = bumblebee_camera(left_rectified_.cols, left_rectified_.rows);
    if (!rectifier_.camera_matrix().empty()) {
      const cv::Mat& K = rectifier_.camera_matrix();
      cam.fx = K.at<double>(0, 0), cam.fy = K.at<double>(1, 1);
      cam.cx = K.at<double>(0, 2), cam.cy = K.at<double>(1, 2);
    }
    write_image(ctx, "left", left_rectified_, SACCADE_PIXEL_BGR8, ts, mount_ + "_left")
        .set_intrinsics(intrinsics_of(cam));
    write_image(ctx, "right", right_rectified_, SACCADE_PIXEL_BGR8, ts, mount_ + "_right")
        .set_intrinsics(intrinsics_of(cam));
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

  // device
  device::StereoCameraOptions device_options_;
  std::unique_ptr<device::StereoCamera> stereo_device_;
  device::StereoSplitter splitter_;
  device::StereoRectifier rectifier_;
  device::BayerPattern bayer_ = device::BayerPattern::none;
  bool bayer_auto_ = false, left_is_first_ = false;
  int64_t latency_ns_ = 0, silence_ns_ = 2'000'000'000, last_frame_ns_ = 0, last_ts_ = 0;
  int64_t next_attempt_ns_ = 0;
  device::Backoff backoff_;
  cv::Mat left_rectified_, right_rectified_;
  std::atomic<uint64_t> device_frames_{0}, device_bad_{0}, device_reconnects_{0};
};

}  // namespace

SACCADE_NODE_CLASS(bumblebee_node, Bumblebee)

}  // namespace saccade::drivers
