// saccade.drivers.xtion — an Asus Xtion Pro Live: 640×480 color and registered depth at 30 FPS
// plus its two microphones, rendered from a scene (`sim`) or read from recordings (`file`).
//
// Ports (outputs, one packet each per frame, all with the frame's timestamp):
//   color          BGR8 640×480 with intrinsics (the OpenNI2 depth-to-world model: a pinhole
//                  of 58° × 45° field of view, principal point at the centre)
//   depth          DEPTH16 millimetres, registered to color (same intrinsics); 0 = no reading
//   audio          2 channels (left = the mount's +y side), float, 44.1 kHz, 1470 frames per
//                  video frame at 30 FPS (block i holds samples [round(i·r/fps), round((i+1)·r/fps)))
//   truth          text: one JSON document per frame (docs/drivers.md, "Truth")
//   truth_objects  objects: people (label "person", id = scene index, box = body box, position =
//                  head centre in the optical frame, attributes visibility, head_x, head_y,
//                  head_w, head_h, head_pose 0=A 1=B 2=C, distance, speaking) and solids (their
//                  labels, id = 1000 + index, attribute visibility)
// Params:
//   backend      sim|file|device (default sim; device: not available yet)
//   scene, seed, fps (30), mount ("xtion"), noise, loop, start, end: the sim backend's
//   microphones  sim: mount of the microphone pair (default "microphones")
//   color        file: a video file or an image folder (files in name order)
//   depth        file: a folder of 16-bit PNG depth images in millimetres
//   audio        file: a sound file (WAV); blocks as above at the file's own rate
//   truth        file: JSON lines written by saccade.io.jsonl_writer from the truth port; its
//                documents are replayed on truth / truth_objects and its timestamps are used
// Timestamps: sim frame i (scene time i / fps) at i·1e9/fps ns; file: the recorded truth
// timestamps if given, else frame k at k·1e9/fps. End of stream at the scene's duration (or
// `end`) for sim, at the end of the shortest recording for file.
//
//   camera:
//     plugin: saccade.drivers.xtion
//     params: { backend: sim, scene: ../scenes/living_room.yaml, end: 10 }
#include "driver_support.hpp"

#include "saccade/sim/audio.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <sndfile.h>

#include <memory>

namespace saccade::drivers {
namespace {

constexpr const char* kXtion = "saccade.drivers.xtion";
constexpr uint32_t kAudioRate = 44100;

// The Xtion's color/depth camera model (OpenNI2: 58° × 45°).
sim::PinholeCamera xtion_camera(int width, int height) {
  return sim::PinholeCamera::from_fov(width, height, 58.0 * kDeg, 45.0 * kDeg);
}

// Sample index of the start of video frame i.
uint64_t audio_sample(uint64_t frame, uint32_t rate, double fps) {
  return static_cast<uint64_t>(std::llround(double(frame) * rate / fps));
}

class Xtion : public Node {
 public:
  static Description describe() {
    Description d("saccade.drivers.xtion");
    d.name("Asus Xtion Pro Live")
        .version("1.0.0")
        .summary("RGB-D camera with two microphones: simulated from a scene or read from files")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"driver", "camera", "depth", "audio", "sim"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(Port::image("color", {SACCADE_PIXEL_BGR8})
                    .doc("Color 640x480 with intrinsics (58 x 45 degree field of view)."))
        .output(Port::image("depth", {SACCADE_PIXEL_DEPTH16})
                    .doc("Depth in mm registered to color; 0 = no reading."))
        .output(Port::of("audio", SACCADE_TYPE_AUDIO)
                    .doc("Two microphones (left = +y), 44.1 kHz float, one block per frame."))
        .output(Port::of("truth", SACCADE_TYPE_TEXT).doc("Truth of the frame as one JSON document."))
        .output(Port::of("truth_objects", SACCADE_TYPE_OBJECTS)
                    .doc("Truth as objects: people and labelled solids with boxes."))
        .param(backend_param());
    add_sim_params(d, 30.0, "xtion");
    d.param(Param::String("microphones", "microphones")
                .doc("sim: the sensor mount of the microphone pair."))
        .param(Param::Path("color").doc("file: a video file or a folder of color images."))
        .param(Param::Path("depth").doc("file: a folder of 16-bit PNG depth images (mm)."))
        .param(Param::Path("audio").doc("file: a sound file (WAV) of the microphones."))
        .param(Param::Path("truth").doc("file: JSON lines of the truth port (jsonl_writer)."));
    return d;
  }

  explicit Xtion(const Params& p)
      : backend_(read_backend(p, kXtion)),
        mount_(p.get_string("mount")),
        microphones_(p.get_string("microphones")),
        noise_(p.get_bool("noise")),
        fps_(p.get_float("fps")),
        loop_(p.get_bool("loop")) {
    if (backend_ == Backend::sim) {
      scene_ = load_scene_for(p, kXtion);
      clock_ = FrameClock(fps_, p.get_float("start"), p.get_float("end"), scene_.duration, loop_,
                          kXtion);
      try {
        (void)sim::mount_pose(scene_, mount_, 0.0);
        (void)sim::mount_pose(scene_, microphones_, 0.0);
      } catch (const std::exception& e) {
        throw std::invalid_argument(std::string(kXtion) + ": " + e.what());
      }
      camera_ = xtion_camera(640, 480);
    } else {
      open_files(p);
    }
  }

  ~Xtion() { close_audio(); }

  void start() {
    if (backend_ == Backend::sim && !microphones_model_) {
      sim::MicrophoneModel model;
      model.sample_rate = kAudioRate;
      model.spacing = scene_.robot.microphone_spacing;
      model.noise = noise_;
      microphones_model_ = std::make_unique<sim::MicrophoneRenderer>(
          scene_, microphones_, model, sim::stream_seed(scene_.seed, "xtion.audio", 0));
    }
  }
  void reset() {
    clock_.rewind();
    passes_ = 0;
    if (backend_ == Backend::file) rewind_files();
  }

  saccade_status_t process(Context& ctx) {
    return backend_ == Backend::sim ? process_sim(ctx) : process_file(ctx);
  }

 private:
  // --- sim -----------------------------------------------------------------------------------
  saccade_status_t process_sim(Context& ctx) {
    start();
    const auto tick = clock_.next();
    if (!tick) return SACCADE_END_OF_STREAM;
    const sim::World world = sim::world_at(scene_, tick->t);
    camera_.world_T_camera = sim::optical_from_mount(sim::mount_pose(scene_, mount_, tick->t));
    sim::CameraNoise color_noise;
    color_noise.enabled = noise_;
    sim::render_camera(world, camera_, color_noise,
                       sim::stream_seed(scene_.seed, "xtion.color", tick->scene_index), images_);
    sim::DepthNoise depth_noise;
    depth_noise.enabled = noise_;
    sim::depth_to_mm(images_.depth, depth_noise,
                     sim::stream_seed(scene_.seed, "xtion.depth", tick->scene_index), depth_mm_);
    const int64_t ts = tick->timestamp_ns;
    write_image(ctx, "color", images_.color, SACCADE_PIXEL_BGR8, ts, mount_)
        .set_intrinsics(intrinsics_of(camera_));
    write_image(ctx, "depth", depth_mm_, SACCADE_PIXEL_DEPTH16, ts, mount_)
        .set_intrinsics(intrinsics_of(camera_));

    const uint64_t first = audio_sample(tick->scene_index, kAudioRate, fps_);
    const uint64_t end = audio_sample(tick->scene_index + 1, kAudioRate, fps_);
    auto audio = ctx.alloc_audio("audio", kAudioRate, 2, uint32_t(end - first));
    microphones_model_->render(first, uint32_t(end - first), audio->data);
    audio.packet->timestamp_ns = ts;
    set_frame_id(audio.packet, microphones_);

    sim::FrameTruth truth = sim::camera_truth(world, camera_, images_, mount_);
    truth.sounds = microphones_model_->arrivals(tick->t);
    const json doc = sim::to_json(truth);
    write_text(ctx, "truth", doc.dump(), ts, mount_);
    write_truth_objects(ctx, "truth_objects", doc, ts, mount_);
    return SACCADE_OK;
  }

  // --- file ----------------------------------------------------------------------------------
  void open_files(const Params& p) {
    color_spec_ = p.get_path("color");
    const std::string depth = p.get_path("depth");
    audio_path_ = p.get_path("audio");
    const std::string truth = p.get_path("truth");
    if (color_spec_.empty() && depth.empty())
      throw std::invalid_argument(std::string(kXtion) +
                                  ": backend 'file' needs param 'color' (a video or an image "
                                  "folder) or 'depth' (a folder of 16-bit PNGs), or both");
    std::error_code ec;
    if (!color_spec_.empty()) {
      if (fs::is_directory(color_spec_, ec) || io::has_wildcard(color_spec_)) {
        color_files_ = io::list_files(color_spec_, {".png", ".jpg", ".jpeg", ".bmp", ".ppm", ".tif", ".tiff"},
                                      std::string(kXtion) + ": color");
      } else if (!fs::is_regular_file(color_spec_, ec)) {
        throw Error(SACCADE_ERROR_IO, std::string(kXtion) + ": color '" + color_spec_ +
                                          "': no such file or directory");
      } else {
        color_video_ = true;
      }
    }
    if (!depth.empty())
      depth_files_ = io::list_files(depth, {".png", ".pgm", ".tif", ".tiff"},
                                    std::string(kXtion) + ": depth");
    if (!audio_path_.empty() && !fs::is_regular_file(audio_path_, ec))
      throw Error(SACCADE_ERROR_IO,
                  std::string(kXtion) + ": audio '" + audio_path_ + "': no such file");
    if (!truth.empty()) truth_ = read_records(truth, "text", std::string(kXtion) + ": truth");
    rewind_files();
  }

  void close_audio() {
    if (sound_) sf_close(sound_);
    sound_ = nullptr;
  }

  void rewind_files() {
    frame_ = 0;
    if (color_video_) {
      video_.release();
      if (!video_.open(color_spec_, cv::CAP_FFMPEG))
        throw Error(SACCADE_ERROR_IO, std::string(kXtion) + ": color '" + color_spec_ +
                                          "': cannot open it as a video (nor is it a folder)");
    }
    close_audio();
    if (!audio_path_.empty()) {
      sound_info_ = SF_INFO{};
      sound_ = sf_open(audio_path_.c_str(), SFM_READ, &sound_info_);
      if (!sound_)
        throw Error(SACCADE_ERROR_IO, std::string(kXtion) + ": audio '" + audio_path_ +
                                          "': cannot read it as a sound file (" +
                                          sf_strerror(nullptr) + ")");
    }
  }

  // Timestamp of recorded frame k (over all loops).
  int64_t file_timestamp(uint64_t k) const {
    if (truth_.empty()) return frame_time_ns(k, fps_);
    const uint64_t n = truth_.size();
    const int64_t span = truth_.back().timestamp_ns - truth_.front().timestamp_ns;
    const int64_t step = n > 1 ? span / int64_t(n - 1) : frame_time_ns(1, fps_);
    return truth_[k % n].timestamp_ns + int64_t(k / n) * (span + step);
  }

  bool frames_left(uint64_t i) {
    if (!color_files_.empty() && i >= color_files_.size()) return false;
    if (!depth_files_.empty() && i >= depth_files_.size()) return false;
    if (!truth_.empty() && i >= truth_.size()) return false;
    return true;
  }

  saccade_status_t process_file(Context& ctx) {
    if (!frames_left(frame_) || (color_video_ && !video_.read(color_frame_))) {
      if (!loop_ || frame_ == 0) return SACCADE_END_OF_STREAM;
      passes_ += frame_;
      rewind_files();
      if (color_video_ && !video_.read(color_frame_)) return SACCADE_END_OF_STREAM;
    }
    const uint64_t i = frame_++;
    const int64_t ts = file_timestamp(passes_ + i);
    if (!color_video_ && !color_files_.empty()) {
      const std::string f = color_files_[i].string();
      color_frame_ = cv::imread(f, cv::IMREAD_COLOR);
      if (color_frame_.empty())
        throw Error(SACCADE_ERROR_IO, std::string(kXtion) + ": color '" + f +
                                          "': cannot read it as an image");
    }
    if (!color_frame_.empty()) {
      if (color_frame_.type() != CV_8UC3)
        throw Error(SACCADE_ERROR_IO, std::string(kXtion) + ": color '" + color_spec_ +
                                          "': frames of type " + cv::typeToString(color_frame_.type()) +
                                          " (expected 8-bit BGR)");
      write_image(ctx, "color", color_frame_, SACCADE_PIXEL_BGR8, ts, mount_)
          .set_intrinsics(intrinsics_of(xtion_camera(color_frame_.cols, color_frame_.rows)));
    }
    if (!depth_files_.empty()) {
      const std::string f = depth_files_[i].string();
      depth_mm_ = cv::imread(f, cv::IMREAD_UNCHANGED);
      if (depth_mm_.empty() || depth_mm_.type() != CV_16UC1)
        throw Error(SACCADE_ERROR_IO,
                    std::string(kXtion) + ": depth '" + f + "': " +
                        (depth_mm_.empty() ? std::string("cannot read it as an image")
                                           : "an image of type " + cv::typeToString(depth_mm_.type())) +
                        " (expected a 16-bit single-channel PNG in millimetres)");
      write_image(ctx, "depth", depth_mm_, SACCADE_PIXEL_DEPTH16, ts, mount_)
          .set_intrinsics(intrinsics_of(xtion_camera(depth_mm_.cols, depth_mm_.rows)));
    }
    if (sound_) {
      const uint32_t rate = uint32_t(sound_info_.samplerate);
      const uint32_t channels = uint32_t(sound_info_.channels);
      const uint32_t frames =
          uint32_t(audio_sample(i + 1, rate, fps_) - audio_sample(i, rate, fps_));
      audio_.resize(size_t(frames) * channels);
      const sf_count_t got = sf_readf_float(sound_, audio_.data(), frames);
      if (got > 0) {
        auto audio = ctx.alloc_audio("audio", rate, channels, uint32_t(got));
        std::copy(audio_.begin(), audio_.begin() + got * channels, audio->data);
        audio.packet->timestamp_ns = ts;
        set_frame_id(audio.packet, microphones_);
      }
    }
    if (!truth_.empty()) {
      const std::string& text = truth_[i].text;
      write_text(ctx, "truth", text, ts, mount_);
      write_truth_objects(ctx, "truth_objects",
                          parse_truth(text, std::string(kXtion) + ": truth record " +
                                                std::to_string(i + 1)),
                          ts, mount_);
    }
    return SACCADE_OK;
  }

  Backend backend_;
  std::string mount_, microphones_;
  bool noise_;
  double fps_;
  bool loop_;

  // sim
  sim::Scene scene_;
  FrameClock clock_;
  sim::PinholeCamera camera_;
  sim::CameraImages images_;
  std::unique_ptr<sim::MicrophoneRenderer> microphones_model_;

  // file
  std::string color_spec_, audio_path_;
  bool color_video_ = false;
  std::vector<fs::path> color_files_, depth_files_;
  std::vector<Record> truth_;
  cv::VideoCapture video_;
  SNDFILE* sound_ = nullptr;
  SF_INFO sound_info_{};
  std::vector<float> audio_;
  uint64_t frame_ = 0, passes_ = 0;

  cv::Mat color_frame_, depth_mm_;
};

}  // namespace

SACCADE_NODE_CLASS(xtion_node, Xtion)

}  // namespace saccade::drivers
