// saccade.drivers.pantilt — a color camera on a pan-tilt unit (modelled on a Directed Perception
// PTU-46: pan ±159°, tilt −47° to +31°), steered by absolute pan/tilt targets with slew-rate
// limits; rendered from a scene (`sim`) or read from recordings (`file`).
//
// Ports:
//   in  command   vector (optional): absolute targets in degrees, [pan, tilt], or named
//                 elements "pan" and/or "tilt" (a named vector may set only one). Targets
//                 beyond the limits are clamped, with a warning.
//   out image     BGR8 (640×480 by default) with intrinsics
//   out state     vector named pan, tilt, pan_speed, tilt_speed (degrees, deg/s) and moving
//                 (1 while either axis is short of its target), at the frame's time
//   out truth     text: the frame's truth document (docs/drivers.md)
//   out truth_objects  objects, as saccade.drivers.xtion
// Kinematics: each frame the axes move toward their targets by at most speed / fps (a command
// received with frame k is reached from frame k on, at the slew rate); the camera pose is
// mount ∘ Rz(pan) ∘ Ry(−tilt): pan + = left, tilt + = up, the camera looking along the
// rotated mount +x. Frame 0 starts at `initial_pan`, `initial_tilt`.
// Params:
//   backend                     sim|file|device (default sim)
//   scene, seed, fps (30), mount ("pantilt"), noise, loop, start, end: the sim backend's
//   width, height (640, 480), hfov (deg, 60): the camera
//   pan_speed, tilt_speed       deg/s (default 60, 60)
//   pan_min, pan_max            deg (default −159, 159)
//   tilt_min, tilt_max          deg (default −47, 31)
//   initial_pan, initial_tilt   deg (default 0, 0)
//   image                       file: a video file or an image folder
//   states                      file: JSON lines of the state port (jsonl_writer); without it
//                               the state is constant at initial_pan / initial_tilt
//   truth                       file: JSON lines of the truth port
// Timestamps: frame i at i·1e9/fps (file: the recorded state or truth timestamps if given).
// The runner steps this node like a source when its command arrives through a `delay: 1` edge
// (the usual feedback loop from a gaze controller).
//
//   ptu:
//     plugin: saccade.drivers.pantilt
//     inputs: { command: { from: gaze.command, delay: 1 } }
//     params: { backend: sim, scene: ../scenes/apartment.yaml, pan_speed: 60 }
#include "driver_support.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <algorithm>

namespace saccade::drivers {
namespace {

constexpr const char* kPantilt = "saccade.drivers.pantilt";

class PanTilt : public Node {
 public:
  static Description describe() {
    Description d("saccade.drivers.pantilt");
    d.name("Pan-tilt color camera")
        .version("1.0.0")
        .summary("Color camera on a pan-tilt unit with slew-rate and position limits (PTU-46)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_FILTER)
        .tags({"driver", "camera", "pan-tilt", "sim"})
        .flags(SACCADE_NODE_DETERMINISTIC | SACCADE_NODE_STEPPED)
        .input(Port::of("command", SACCADE_TYPE_VECTOR)
                   .optional()
                   .doc("Absolute targets in degrees: [pan, tilt] or named 'pan'/'tilt'."))
        .output(Port::image("image", {SACCADE_PIXEL_BGR8}).doc("Camera image with intrinsics."))
        .output(Port::of("state", SACCADE_TYPE_VECTOR)
                    .doc("pan, tilt, pan_speed, tilt_speed (deg, deg/s), moving (0/1)."))
        .output(Port::of("truth", SACCADE_TYPE_TEXT).doc("Truth of the frame as JSON."))
        .output(Port::of("truth_objects", SACCADE_TYPE_OBJECTS).doc("Truth as objects."))
        .param(backend_param());
    add_sim_params(d, 30.0, "pantilt");
    d.param(Param::Int("width", 640).range(16, 4096).unit("px").doc("Image width."))
        .param(Param::Int("height", 480).range(16, 4096).unit("px").doc("Image height."))
        .param(Param::Float("hfov", 60.0).range(5, 150).unit("deg")
                   .doc("Horizontal field of view (square pixels)."))
        .param(Param::Float("pan_speed", 60.0).range(0.1, 1000).unit("deg/s")
                   .doc("Pan slew rate."))
        .param(Param::Float("tilt_speed", 60.0).range(0.1, 1000).unit("deg/s")
                   .doc("Tilt slew rate."))
        .param(Param::Float("pan_min", -159.0).range(-180, 180).unit("deg").doc("Pan limit."))
        .param(Param::Float("pan_max", 159.0).range(-180, 180).unit("deg").doc("Pan limit."))
        .param(Param::Float("tilt_min", -47.0).range(-90, 90).unit("deg").doc("Tilt limit (down)."))
        .param(Param::Float("tilt_max", 31.0).range(-90, 90).unit("deg").doc("Tilt limit (up)."))
        .param(Param::Float("initial_pan", 0.0).range(-180, 180).unit("deg").doc("Pan at frame 0."))
        .param(Param::Float("initial_tilt", 0.0).range(-90, 90).unit("deg").doc("Tilt at frame 0."))
        .param(Param::Path("image").doc("file: a video file or a folder of images."))
        .param(Param::Path("states").doc("file: JSON lines of the state port (jsonl_writer)."))
        .param(Param::Path("truth").doc("file: JSON lines of the truth port (jsonl_writer)."));
    return d;
  }

  explicit PanTilt(const Params& p)
      : backend_(read_backend(p, kPantilt)),
        mount_(p.get_string("mount")),
        noise_(p.get_bool("noise")),
        fps_(p.get_float("fps")),
        loop_(p.get_bool("loop")),
        pan_speed_(p.get_float("pan_speed")),
        tilt_speed_(p.get_float("tilt_speed")),
        pan_min_(p.get_float("pan_min")),
        pan_max_(p.get_float("pan_max")),
        tilt_min_(p.get_float("tilt_min")),
        tilt_max_(p.get_float("tilt_max")),
        initial_pan_(p.get_float("initial_pan")),
        initial_tilt_(p.get_float("initial_tilt")) {
    if (pan_min_ > pan_max_ || tilt_min_ > tilt_max_)
      throw std::invalid_argument(std::string(kPantilt) + ": pan_min (" + std::to_string(pan_min_) +
                                  ") must not exceed pan_max (" + std::to_string(pan_max_) +
                                  "), nor tilt_min (" + std::to_string(tilt_min_) +
                                  ") tilt_max (" + std::to_string(tilt_max_) + ")");
    if (initial_pan_ < pan_min_ || initial_pan_ > pan_max_ || initial_tilt_ < tilt_min_ ||
        initial_tilt_ > tilt_max_)
      throw std::invalid_argument(std::string(kPantilt) + ": initial_pan/initial_tilt (" +
                                  std::to_string(initial_pan_) + ", " +
                                  std::to_string(initial_tilt_) + ") lie outside the limits");
    const int w = int(p.get_int("width")), h = int(p.get_int("height"));
    const double f = 0.5 * w / std::tan(0.5 * p.get_float("hfov") * kDeg);
    camera_.width = w;
    camera_.height = h;
    camera_.fx = camera_.fy = f;
    camera_.cx = 0.5 * (w - 1);
    camera_.cy = 0.5 * (h - 1);
    if (backend_ == Backend::sim) {
      scene_ = load_scene_for(p, kPantilt);
      clock_ = FrameClock(fps_, p.get_float("start"), p.get_float("end"), scene_.duration, loop_,
                          kPantilt);
      try {
        (void)sim::mount_pose(scene_, mount_, 0.0);
      } catch (const std::exception& e) {
        throw std::invalid_argument(std::string(kPantilt) + ": " + e.what());
      }
    } else {
      open_files(p);
    }
    reset();
  }

  void reset() {
    clock_.rewind();
    pan_ = target_pan_ = initial_pan_;
    tilt_ = target_tilt_ = initial_tilt_;
    pan_rate_ = tilt_rate_ = 0;
    first_ = true;
    frame_ = passes_ = 0;
    if (video_.isOpened()) open_video();
  }

  saccade_status_t process(Context& ctx) {
    const Input command = ctx.input("command");
    if (command.present()) take_command(command.latest());
    return backend_ == Backend::sim ? process_sim(ctx) : process_file(ctx);
  }

  // One frame of motion (1 / fps) toward the targets at the slew rates.
  void step() {
    const double dt = 1.0 / fps_;
    const auto move = [dt](double& x, double target, double speed, double& rate) {
      const double before = x;
      const double limit = speed * dt;
      x += std::clamp(target - x, -limit, limit);
      rate = (x - before) / dt;
    };
    move(pan_, target_pan_, pan_speed_, pan_rate_);
    move(tilt_, target_tilt_, tilt_speed_, tilt_rate_);
  }

 private:
  void take_command(const Packet& packet) {
    const saccade_vector_t& v = packet.vector();
    std::optional<double> pan, tilt;
    if (v.names) {
      for (uint32_t k = 0; k < v.count; ++k) {
        const std::string name(v.names + size_t(k) * SACCADE_NAME_SIZE,
                               strnlen(v.names + size_t(k) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE));
        if (name == "pan") pan = v.data[k];
        if (name == "tilt") tilt = v.data[k];
      }
      if (!pan && !tilt)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'command': a named vector without 'pan' or 'tilt' elements");
    } else {
      if (v.count != 2)
        throw Error(SACCADE_ERROR_BAD_INPUT,
                    "input 'command': expected 2 elements [pan, tilt] in degrees (or named "
                    "'pan'/'tilt'), got " + std::to_string(v.count));
      pan = v.data[0];
      tilt = v.data[1];
    }
    if ((pan && !std::isfinite(*pan)) || (tilt && !std::isfinite(*tilt)))
      throw Error(SACCADE_ERROR_BAD_INPUT, "input 'command': pan/tilt must be finite numbers");
    if (pan) target_pan_ = clamp_axis("pan", *pan, pan_min_, pan_max_);
    if (tilt) target_tilt_ = clamp_axis("tilt", *tilt, tilt_min_, tilt_max_);
  }

  double clamp_axis(const char* axis, double value, double lo, double hi) const {
    const double c = std::clamp(value, lo, hi);
    if (c != value)
      warn(std::string(kPantilt) + ": " + axis + " command " + std::to_string(value) +
           " deg is beyond the limits [" + std::to_string(lo) + ", " + std::to_string(hi) +
           "]: clamped to " + std::to_string(c));
    return c;
  }

  void advance() {
    if (!first_) step();
    first_ = false;
  }

  void write_state(Context& ctx, int64_t ts) {
    static const char* names[] = {"pan", "tilt", "pan_speed", "tilt_speed", "moving"};
    auto out = ctx.alloc_vector("state", 5, true);
    const double moving = (pan_ != target_pan_ || tilt_ != target_tilt_) ? 1.0 : 0.0;
    const double values[] = {pan_, tilt_, pan_rate_, tilt_rate_, moving};
    for (uint32_t k = 0; k < 5; ++k) {
      out->data[k] = float(values[k]);
      std::snprintf(out->names + size_t(k) * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s", names[k]);
    }
    out.packet->timestamp_ns = ts;
    set_frame_id(out.packet, mount_);
  }

  // --- sim -----------------------------------------------------------------------------------
  saccade_status_t process_sim(Context& ctx) {
    const auto tick = clock_.next();
    if (!tick) return SACCADE_END_OF_STREAM;
    advance();
    Iso3 head = sim::mount_pose(scene_, mount_, tick->t);
    head.rotate(Eigen::AngleAxisd(pan_ * kDeg, Vec3::UnitZ()));
    head.rotate(Eigen::AngleAxisd(-tilt_ * kDeg, Vec3::UnitY()));
    camera_.world_T_camera = sim::optical_from_mount(head);
    const sim::World world = sim::world_at(scene_, tick->t);
    sim::CameraNoise noise;
    noise.enabled = noise_;
    sim::render_camera(world, camera_, noise,
                       sim::stream_seed(scene_.seed, "pantilt.color", tick->scene_index), images_);
    const int64_t ts = tick->timestamp_ns;
    write_image(ctx, "image", images_.color, SACCADE_PIXEL_BGR8, ts, mount_)
        .set_intrinsics(intrinsics_of(camera_));
    write_state(ctx, ts);
    const json doc = sim::to_json(sim::camera_truth(world, camera_, images_, mount_));
    write_text(ctx, "truth", doc.dump(), ts, mount_);
    write_truth_objects(ctx, "truth_objects", doc, ts, mount_);
    return SACCADE_OK;
  }

  // --- file ----------------------------------------------------------------------------------
  void open_files(const Params& p) {
    image_spec_ = p.get_path("image");
    if (image_spec_.empty())
      throw std::invalid_argument(std::string(kPantilt) +
                                  ": backend 'file' needs param 'image' (a video or an image folder)");
    std::error_code ec;
    if (fs::is_directory(image_spec_, ec) || io::has_wildcard(image_spec_))
      image_files_ = io::list_files(image_spec_, {".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".tif", ".tiff"},
                                    std::string(kPantilt) + ": image");
    else if (!fs::is_regular_file(image_spec_, ec))
      throw Error(SACCADE_ERROR_IO, std::string(kPantilt) + ": image '" + image_spec_ +
                                        "': no such file or directory");
    else
      open_video();
    if (!p.get_path("states").empty())
      states_ = read_records(p.get_path("states"), "vector", std::string(kPantilt) + ": states");
    if (!p.get_path("truth").empty())
      truth_ = read_records(p.get_path("truth"), "text", std::string(kPantilt) + ": truth");
  }

  void open_video() {
    video_.release();
    if (!video_.open(image_spec_, cv::CAP_FFMPEG))
      throw Error(SACCADE_ERROR_IO, std::string(kPantilt) + ": image '" + image_spec_ +
                                        "': cannot open it as a video (nor is it a folder)");
  }

  int64_t file_timestamp(uint64_t k) const {
    const std::vector<Record>& r = !states_.empty() ? states_ : truth_;
    if (r.empty()) return frame_time_ns(k, fps_);
    const uint64_t n = r.size();
    const int64_t span = r.back().timestamp_ns - r.front().timestamp_ns;
    const int64_t step = n > 1 ? span / int64_t(n - 1) : frame_time_ns(1, fps_);
    return r[k % n].timestamp_ns + int64_t(k / n) * (span + step);
  }

  bool frames_left(uint64_t i) const {
    return !((!image_files_.empty() && i >= image_files_.size()) ||
             (!states_.empty() && i >= states_.size()) || (!truth_.empty() && i >= truth_.size()));
  }

  saccade_status_t process_file(Context& ctx) {
    if (!frames_left(frame_) || (image_files_.empty() && !video_.read(frame_image_))) {
      if (!loop_ || frame_ == 0) return SACCADE_END_OF_STREAM;
      passes_ += frame_;
      frame_ = 0;
      if (image_files_.empty()) {
        open_video();
        if (!video_.read(frame_image_)) return SACCADE_END_OF_STREAM;
      }
    }
    const uint64_t i = frame_++;
    const int64_t ts = file_timestamp(passes_ + i);
    if (!image_files_.empty()) {
      const std::string f = image_files_[i].string();
      frame_image_ = cv::imread(f, cv::IMREAD_COLOR);
      if (frame_image_.empty())
        throw Error(SACCADE_ERROR_IO, std::string(kPantilt) + ": image '" + f +
                                          "': cannot read it as an image");
    }
    sim::PinholeCamera cam = camera_;
    if (frame_image_.cols != cam.width || frame_image_.rows != cam.height) {
      const double s = double(frame_image_.cols) / cam.width;
      cam.fx *= s;
      cam.fy *= s;
      cam.cx = 0.5 * (frame_image_.cols - 1);
      cam.cy = 0.5 * (frame_image_.rows - 1);
    }
    write_image(ctx, "image", frame_image_, SACCADE_PIXEL_BGR8, ts, mount_)
        .set_intrinsics(intrinsics_of(cam));
    if (!states_.empty()) {
      const Record& r = states_[i];
      auto out = ctx.alloc_vector("state", uint32_t(r.vector.size()), !r.names.empty());
      for (size_t k = 0; k < r.vector.size(); ++k) {
        out->data[k] = float(r.vector[k]);
        if (!r.names.empty() && k < r.names.size())
          std::snprintf(out->names + k * SACCADE_NAME_SIZE, SACCADE_NAME_SIZE, "%s",
                        r.names[k].c_str());
      }
      out.packet->timestamp_ns = ts;
      set_frame_id(out.packet, mount_);
    } else {
      write_state(ctx, ts);
    }
    if (!truth_.empty()) {
      const std::string& text = truth_[i].text;
      write_text(ctx, "truth", text, ts, mount_);
      write_truth_objects(ctx, "truth_objects",
                          parse_truth(text, std::string(kPantilt) + ": truth record " +
                                                std::to_string(i + 1)),
                          ts, mount_);
    }
    return SACCADE_OK;
  }

  Backend backend_;
  std::string mount_;
  bool noise_;
  double fps_;
  bool loop_;
  double pan_speed_, tilt_speed_, pan_min_, pan_max_, tilt_min_, tilt_max_;
  double initial_pan_, initial_tilt_;
  double pan_ = 0, tilt_ = 0, target_pan_ = 0, target_tilt_ = 0, pan_rate_ = 0, tilt_rate_ = 0;
  bool first_ = true;
  sim::PinholeCamera camera_;

  sim::Scene scene_;
  FrameClock clock_;
  sim::CameraImages images_;

  std::string image_spec_;
  std::vector<fs::path> image_files_;
  cv::VideoCapture video_;
  std::vector<Record> states_, truth_;
  cv::Mat frame_image_;
  uint64_t frame_ = 0, passes_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(pantilt_node, PanTilt)

}  // namespace saccade::drivers
