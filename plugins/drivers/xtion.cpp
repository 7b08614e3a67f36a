// saccade.drivers.xtion — an Asus Xtion Pro Live: 640×480 color and registered depth at 30 FPS
// plus its two microphones, rendered from a scene (`sim`), read from recordings (`file`) or
// captured from the device (`device`: OpenNI2 for color and depth, ALSA for the microphones).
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
//   backend      sim|file|device (default sim)
//   scene, seed, fps (30), mount ("xtion"), noise, loop, start, end: the sim backend's
//   microphones  sim: mount of the microphone pair (default "microphones")
//   color        file: a video file or an image folder (files in name order)
//   depth        file: a folder of 16-bit PNG depth images in millimetres
//   audio        file: a sound file (WAV); blocks as above at the file's own rate
//   truth        file: JSON lines written by saccade.io.jsonl_writer from the truth port; its
//                documents are replayed on truth / truth_objects and its timestamps are used
//   uri          device: OpenNI2 device URI; "" = the first device found; a path ending in
//                .oni plays that recording through OpenNI2's own file device (`loop` repeats it,
//                `playback_speed` 1 = as recorded, 0 = as fast as possible)
//   resolution   device: the color and depth mode, 640x480 or 320x240, at `fps` (rounded)
//   registration device: depth registered to color by the device (default true)
//   sync         device: depth/color frame sync (default true); pairs are matched by the
//                device's timestamps within half a frame either way
//   audio_device device: ALSA capture device of the microphones ("" = no audio, e.g. "hw:1,0"
//                or "plughw:CARD=Device"), 2 channels at `audio_rate` (default 44100)
//   latency      device: seconds subtracted from the steady clock at reception
//   device_timeout device: a live camera silent this long (s) is closed and reopened
// Device backend: start() opens the camera (and the microphones) or fails with one line naming
// what was tried and what to check; threads then read frames and sample periods. process()
// emits the oldest color+depth pair (and every audio sample received since the last call, as
// one block stamped with its first sample's time) or returns SACCADE_TRY_AGAIN; a device that
// goes away is reopened with bounded exponential backoff while the graph runs on, and its
// counters (frames, dropped, unpaired, bad, reconnects, audio_*) show in `saccade run`. No truth.
// Timestamps: sim frame i (scene time i / fps) at i·1e9/fps ns; file: the recorded truth
// timestamps if given, else frame k at k·1e9/fps; device: the steady clock (the host clock of
// live runs) when the pair was complete minus `latency`. End of stream at the scene's duration
// (or `end`) for sim, at the end of the shortest recording for file, at the end of an .oni
// recording without `loop` for device (a live device never ends).
//
//   camera:
//     plugin: saccade.drivers.xtion
//     params: { backend: sim, scene: ../scenes/living_room.yaml, end: 10 }
#include "device/alsa_capture.hpp"
#include "device/openni_camera.hpp"
#include "driver_support.hpp"

#include "saccade/sim/audio.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <sndfile.h>

#include <chrono>
#include <memory>
#include <tuple>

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
        .param(Param::Path("truth").doc("file: JSON lines of the truth port (jsonl_writer)."))
        .param(Param::String("uri", "").doc(
            "device: OpenNI2 device URI; empty = the first device found; a path ending in .oni "
            "plays that recording through OpenNI2's file device."))
        .param(Param::Enum("resolution", {"640x480", "320x240"}, "640x480")
                   .doc("device: the color and depth mode (at fps)."))
        .param(Param::Bool("registration", true)
                   .doc("device: depth registered to color by the device."))
        .param(Param::Bool("sync", true).doc("device: depth/color frame sync."))
        .param(Param::String("audio_device", "").doc(
            "device: ALSA capture device of the microphones (e.g. hw:1,0 or "
            "plughw:CARD=Device); empty = no audio."))
        .param(Param::Int("audio_rate", 44100).range(8000, 192000).unit("Hz").doc(
            "device: sample rate asked of the ALSA device (it may give a near one)."))
        .param(Param::Float("latency", 0.0).range(0.0, 10.0).unit("s").doc(
            "device: subtracted from the steady clock at reception to stamp frames and audio."))
        .param(Param::Float("playback_speed", 1.0).range(0.0, 100.0).doc(
            "device: .oni playback speed, 1 = as recorded, 0 = as fast as possible."))
        .param(Param::Float("device_timeout", 2.0).range(0.1, 600.0).unit("s").doc(
            "device: a live camera without a frame this long is closed and reopened."));
    return d;
  }

  explicit Xtion(const Params& p)
      : backend_(read_backend(p, kXtion, /*device_supported=*/true)),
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
    } else if (backend_ == Backend::file) {
      open_files(p);
    } else {
      read_device_params(p);
    }
  }

  ~Xtion() override {
    stop_device();
    close_audio();
  }

  void start() {
    if (backend_ == Backend::device) start_device();
    if (backend_ == Backend::sim && !microphones_model_) {
      sim::MicrophoneModel model;
      model.sample_rate = kAudioRate;
      model.spacing = scene_.robot.microphone_spacing;
      model.noise = noise_;
      microphones_model_ = std::make_unique<sim::MicrophoneRenderer>(
          scene_, microphones_, model, sim::stream_seed(scene_.seed, "xtion.audio", 0));
    }
  }
  void stop() { stop_device(); }

  // A live device has nothing to rewind; a recording starts over.
  void reset() {
    clock_.rewind();
    passes_ = 0;
    if (backend_ == Backend::file) rewind_files();
    if (backend_ == Backend::device && camera_device_ && camera_device_->is_file()) {
      stop_device();
      start_device();
    }
  }

  saccade_status_t process(Context& ctx) {
    if (backend_ == Backend::device) return process_device(ctx);
    return backend_ == Backend::sim ? process_sim(ctx) : process_file(ctx);
  }

  std::vector<Counter> counters() const override {
    if (backend_ != Backend::device) return {};
    const device::OpenNiCamera::Counts c =
        camera_device_ ? camera_device_->counts() : device::OpenNiCamera::Counts{};
    const device::AlsaCapture::Counts a =
        microphones_device_ ? microphones_device_->counts() : device::AlsaCapture::Counts{};
    return {
        {"frames", c.frames + camera_before_.frames, "color+depth pairs received"},
        {"dropped", c.dropped + camera_before_.dropped, "pairs dropped: the graph fell behind"},
        {"unpaired", c.unpaired + camera_before_.unpaired,
         "frames without a partner of the other stream within half a frame"},
        {"bad", c.bad + camera_before_.bad, "frames unreadable or of the wrong size or format"},
        {"reconnects", c.reconnects + camera_before_.reconnects,
         "camera reopened after it went away"},
        {"audio_frames", a.frames + audio_before_.frames, "sample frames received"},
        {"audio_overruns", a.overruns + audio_before_.overruns,
         "ALSA buffer overruns (samples lost in the device)"},
        {"audio_dropped", a.dropped + audio_before_.dropped,
         "sample frames dropped from a full queue or before a gap"},
        {"audio_reconnects", a.reconnects + audio_before_.reconnects,
         "microphones reopened after they went away"},
    };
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

  // --- device --------------------------------------------------------------------------------
  void read_device_params(const Params& p) {
    const std::string who = std::string(kXtion) + ": backend 'device'";
    const bool small = p.get_enum_label("resolution") == "320x240";
    rgbd_options_.uri = p.get_string("uri");
    rgbd_options_.width = small ? 320 : 640;
    rgbd_options_.height = small ? 240 : 480;
    rgbd_options_.fps = int(std::lround(fps_));
    if (rgbd_options_.fps < 1)
      throw std::invalid_argument(who + ": fps " + std::to_string(fps_) +
                                  " is below 1 (the device's modes run at whole frame rates)");
    rgbd_options_.registration = p.get_bool("registration");
    rgbd_options_.sync = p.get_bool("sync");
    rgbd_options_.loop = loop_;
    rgbd_options_.playback_speed = p.get_float("playback_speed");
    rgbd_options_.latency_ns = latency_ns(p);
    rgbd_options_.silence_s = p.get_float("device_timeout");
    rgbd_options_.who = who;
    audio_options_.device = p.get_string("audio_device");
    audio_options_.rate = unsigned(p.get_int("audio_rate"));
    audio_options_.channels = 2;
    audio_options_.latency_ns = rgbd_options_.latency_ns;
    audio_options_.who = who;
  }

  void start_device() {
    if (camera_device_) return;
    // Stamped with the steady clock (the host clock of live runs) also when replaying.
    auto clock = [] { return device::steady_now_ns(); };
    auto log = [this](int32_t level, const std::string& m) { this->log(level, m); };
    // The microphones first: a wrong ALSA name shows whether or not the camera is there.
    try {
      if (!audio_options_.device.empty()) {
        microphones_device_ = std::make_unique<device::AlsaCapture>(audio_options_, clock, log);
        microphones_device_->start();
      }
      camera_device_ = std::make_unique<device::OpenNiCamera>(rgbd_options_, clock, log);
      camera_device_->start();
    } catch (const std::runtime_error& e) {
      stop_device();
      throw Error(SACCADE_ERROR_DEVICE, e.what());
    }
  }

  // Keeps the counts of the devices it closes, so that they survive a stop/start.
  void stop_device() {
    if (camera_device_) {
      camera_device_->stop();
      const auto c = camera_device_->counts();
      camera_before_.frames += c.frames, camera_before_.dropped += c.dropped;
      camera_before_.unpaired += c.unpaired, camera_before_.bad += c.bad;
      camera_before_.reconnects += c.reconnects;
    }
    if (microphones_device_) {
      microphones_device_->stop();
      const auto a = microphones_device_->counts();
      audio_before_.frames += a.frames, audio_before_.overruns += a.overruns;
      audio_before_.dropped += a.dropped, audio_before_.reconnects += a.reconnects;
    }
    camera_device_.reset();
    microphones_device_.reset();
  }

  saccade_status_t process_device(Context& ctx) {
    start_device();
    bool emitted = false;
    const auto next = camera_device_->pop(device_frame_);
    if (next == device::OpenNiCamera::Next::frame) {
      const int64_t ts = device_frame_.timestamp_ns;
      for (const auto& [port, image, format] :
           {std::tuple{"color", &device_frame_.color, SACCADE_PIXEL_BGR8},
            std::tuple{"depth", &device_frame_.depth, SACCADE_PIXEL_DEPTH16}})
        if (!image->empty())
          write_image(ctx, port, *image, format, ts, mount_)
              .set_intrinsics(intrinsics_of(xtion_camera(image->cols, image->rows)));
      emitted = true;
    }
    uint32_t frames = 0;
    int64_t audio_ts = 0;
    if (microphones_device_ && microphones_device_->take(device_audio_, frames, audio_ts) &&
        frames > 0) {
      audio_ts = std::max(audio_ts, last_audio_ts_ + 1);  // monotonic even across a gap
      last_audio_ts_ = audio_ts;
      auto audio = ctx.alloc_audio("audio", microphones_device_->rate(),
                                   microphones_device_->channels(), frames);
      std::copy(device_audio_.begin(),
                device_audio_.begin() + std::ptrdiff_t(frames) * microphones_device_->channels(),
                audio->data);
      audio.packet->timestamp_ns = audio_ts;
      set_frame_id(audio.packet, microphones_);
      emitted = true;
    }
    if (emitted) return SACCADE_OK;
    return next == device::OpenNiCamera::Next::end ? SACCADE_END_OF_STREAM : SACCADE_TRY_AGAIN;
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

  // device
  device::RgbdOptions rgbd_options_;
  device::AlsaOptions audio_options_;
  std::unique_ptr<device::OpenNiCamera> camera_device_;
  std::unique_ptr<device::AlsaCapture> microphones_device_;
  device::OpenNiCamera::Counts camera_before_;
  device::AlsaCapture::Counts audio_before_;
  device::RgbdFrame device_frame_;
  std::vector<float> device_audio_;
  int64_t last_audio_ts_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(xtion_node, Xtion)

}  // namespace saccade::drivers
