// Nodes of the dispatch benchmark: a GRAY8 frame source, a pass-through filter that forwards its
// input packet unchanged (no copy), and a sink that discards what it receives. Together they
// measure what the framework costs per node call, with no processing in the nodes.
// And a replay source (saccade.bench.replay) that loads a recording of the simulated Xtion into
// memory at create and emits it with the Xtion's ports and formats, so that a system benchmark
// times the system's nodes, not rendering or decoding files. A second replay source
// (saccade.bench.stereo_replay) does the same for a recorded Bumblebee stereo pair and, optionally,
// its disparity images, for the System 2 benchmark with and without stereo matching.
#include <saccade/opencv.hpp>
#include <saccade/plugin.hpp>

#include <opencv2/imgcodecs.hpp>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

// The files of `dir` whose extension (any case) is one of `extensions`, in name order; an error
// naming the node and the param (`what`) when the folder is missing or holds none.
std::vector<std::string> bench_files_in(const std::string& node, const std::string& dir,
                                        const std::set<std::string>& extensions,
                                        const std::string& what) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw saccade::Error(SACCADE_ERROR_IO, node + ": " + what + " '" + dir + "': no such directory");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    if (e.is_regular_file(ec) && extensions.count(ext)) files.push_back(e.path().string());
  }
  if (files.empty())
    throw saccade::Error(SACCADE_ERROR_IO, node + ": " + what + " '" + dir +
                                               "': the folder holds no image file");
  std::sort(files.begin(), files.end());
  return files;
}

// Emits `frames` images with timestamps 1/fps apart, then END_OF_STREAM. Buffers come from the
// output pool, so in steady state the same buffer is reused. With fill=false the pixels are left
// as the pool hands them out (the benchmark measures dispatch, not filling 300 KB per frame).
class FrameSource : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("saccade.bench.frames")
        .name("Benchmark frames")
        .version("1.0.0")
        .summary("Emits N GRAY8 frames with increasing timestamps")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"test", "benchmark"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(saccade::Port::image("image", {SACCADE_PIXEL_GRAY8}).doc("the frames"))
        .param(saccade::Param::Int("frames", 100).range(1, 1e12).doc("frames before the end"))
        .param(saccade::Param::Int("width", 640).range(1, 16384).unit("px").doc("frame width"))
        .param(saccade::Param::Int("height", 480).range(1, 16384).unit("px").doc("frame height"))
        .param(saccade::Param::Float("fps", 30).range(0.001, 1e6).unit("Hz").doc("frame rate"))
        .param(saccade::Param::Bool("fill", true)
                   .doc("write the frame number into every pixel; false leaves the buffer as is"));
  }
  explicit FrameSource(const saccade::Params& p)
      : frames_(p.get_int("frames")),
        width_(static_cast<uint32_t>(p.get_int("width"))),
        height_(static_cast<uint32_t>(p.get_int("height"))),
        period_ns_(1e9 / p.get_float("fps")),
        fill_(p.get_bool("fill")) {}

  saccade_status_t process(saccade::Context& ctx) {
    if (frame_ >= frames_) return SACCADE_END_OF_STREAM;
    saccade::OutputImage out = ctx.alloc_image("image", width_, height_, SACCADE_PIXEL_GRAY8);
    if (fill_)
      for (uint32_t y = 0; y < height_; ++y)
        std::memset(out.row(y), static_cast<int>(frame_ & 0xff), width_);
    out.packet()->timestamp_ns = static_cast<int64_t>(static_cast<double>(frame_) * period_ns_);
    ++frame_;
    return SACCADE_OK;
  }
  void reset() { frame_ = 0; }

 private:
  int64_t frames_;
  uint32_t width_, height_;
  double period_ns_;
  bool fill_;
  int64_t frame_ = 0;
};

// Forwards its input packet, retained, to its output: the cheapest possible node. It still checks
// the packet is a well-formed image, as any real node would before passing it on.
class PassThrough : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("saccade.bench.passthrough")
        .name("Pass-through")
        .version("1.0.0")
        .summary("Forwards its input packet unchanged (no copy)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .tags({"test", "benchmark"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(saccade::Port::of("in", SACCADE_TYPE_IMAGE).doc("any image"))
        .output(saccade::Port::of("out", SACCADE_TYPE_IMAGE).doc("the same packet"));
  }
  void process(saccade::Context& ctx) {
    const saccade::Packet in = ctx.input(0u).latest();
    in.image();
    ctx.forward(0u, in);
  }
};

// Accepts images (checked to be well-formed) and drops them.
class Discard : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("saccade.bench.discard")
        .name("Discard")
        .version("1.0.0")
        .summary("Accepts images and does nothing with them")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SINK)
        .tags({"test", "benchmark"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .input(saccade::Port::of("in", SACCADE_TYPE_IMAGE).doc("any image"));
  }
  void process(saccade::Context& ctx) { ctx.image(0u); }
};

// saccade.bench.replay — the recording of a simulated Xtion (configs/examples/
// sim_record_xtion.yaml: color PNGs, 16-bit depth PNGs in mm, a WAV of the two microphones) held
// in memory and emitted frame by frame with the ports, formats and frame ids of
// saccade.drivers.xtion, so that the nodes after it can be timed without the simulator's render
// time or PNG decoding. Everything is read and decoded at create; process only copies a frame
// into a pool buffer, as a camera driver delivers one.
//
// Ports (outputs, one packet each per frame, all with the frame's timestamp k·1e9/fps):
//   color  BGR8 with the Xtion's intrinsics (58° × 45° pinhole at the image's size)
//   depth  DEPTH16 mm, same intrinsics
//   audio  the WAV's channels as float at its rate; frame k carries samples
//          [round(i·rate/fps), round((i+1)·rate/fps)) of recorded frame i = k mod N (none once
//          the file is shorter than that)
// Params:
//   color   path: folder of color images (png, jpg, bmp, ppm), name order; "" = no color port
//   depth   path: folder of 16-bit single-channel PNGs (mm); "" = no depth packets
//   audio   path: a sound file libsndfile reads; "" = no audio packets
//   fps     float Hz (default 30): frame rate of the recording
//   frames  int ≥ 0 (default 0): frames before the end; 0 = the recording's N frames (the
//           shorter of color and depth); more than N loops, timestamps keep increasing
//
//   camera:
//     plugin: saccade.bench.replay
//     params: { color: rec/color, depth: rec/depth, audio: rec/audio.wav }
class Replay : public saccade::Node {
 public:
  static saccade::Description describe() {
    return saccade::Description("saccade.bench.replay")
        .name("Replay from memory")
        .version("1.0.0")
        .summary("A recorded Xtion (color, depth, audio) loaded at create and replayed from memory")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"test", "benchmark", "camera", "depth", "audio"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(saccade::Port::image("color", {SACCADE_PIXEL_BGR8})
                    .doc("Recorded color frames with the Xtion's intrinsics."))
        .output(saccade::Port::image("depth", {SACCADE_PIXEL_DEPTH16})
                    .doc("Recorded depth in mm; 0 = no reading."))
        .output(saccade::Port::of("audio", SACCADE_TYPE_AUDIO)
                    .doc("Recorded microphones, one block per frame."))
        .param(saccade::Param::Path("color").doc("Folder of color images (name order)."))
        .param(saccade::Param::Path("depth").doc("Folder of 16-bit PNG depth images (mm)."))
        .param(saccade::Param::Path("audio").doc("Sound file of the microphones (WAV)."))
        .param(saccade::Param::Float("fps", 30).range(0.01, 1e6).unit("Hz").doc("frame rate"))
        .param(saccade::Param::Int("frames", 0)
                   .range(0, 1e12)
                   .doc("frames before the end; 0 = the recording's, more loops it"));
  }

  explicit Replay(const saccade::Params& p)
      : fps_(p.get_float("fps")), frames_(p.get_int("frames")) {
    const std::string color = p.get_path("color"), depth = p.get_path("depth");
    if (color.empty() && depth.empty())
      throw std::invalid_argument(
          "saccade.bench.replay: param 'color' (a folder of color images) or 'depth' (a folder "
          "of 16-bit PNGs) is required");
    if (!color.empty())
      for (const auto& f : files_in(color, {".png", ".jpg", ".jpeg", ".bmp", ".ppm"}, "color")) {
        cv::Mat m = cv::imread(f, cv::IMREAD_COLOR);
        if (m.empty())
          throw saccade::Error(SACCADE_ERROR_IO, "saccade.bench.replay: color '" + f +
                                                     "': cannot read it as an image");
        same_size(m, f);
        color_.push_back(std::move(m));
      }
    if (!depth.empty())
      for (const auto& f : files_in(depth, {".png"}, "depth")) {
        cv::Mat m = cv::imread(f, cv::IMREAD_UNCHANGED);
        if (m.type() != CV_16UC1)
          throw saccade::Error(SACCADE_ERROR_IO,
                               "saccade.bench.replay: depth '" + f + "': " +
                                   (m.empty() ? std::string("cannot read it as an image")
                                              : "an image of type " + cv::typeToString(m.type())) +
                                   " (expected a 16-bit single-channel PNG in millimetres)");
        same_size(m, f);
        depth_.push_back(std::move(m));
      }
    recorded_ = color_.empty()   ? depth_.size()
                : depth_.empty() ? color_.size()
                                 : std::min(color_.size(), depth_.size());
    if (frames_ == 0) frames_ = int64_t(recorded_);
    const std::string audio = p.get_path("audio");
    if (!audio.empty()) read_audio(audio);
    // The Xtion's model at the recorded size (saccade.drivers.xtion, OpenNI2's 58° × 45°).
    const double pi = 3.14159265358979323846;
    intrinsics_.fx = 0.5 * size_.width / std::tan(29.0 * pi / 180.0);
    intrinsics_.fy = 0.5 * size_.height / std::tan(22.5 * pi / 180.0);
    intrinsics_.cx = 0.5 * (size_.width - 1);
    intrinsics_.cy = 0.5 * (size_.height - 1);
  }

  saccade_status_t process(saccade::Context& ctx) {
    if (frame_ >= frames_) return SACCADE_END_OF_STREAM;
    const size_t i = size_t(frame_) % recorded_;
    const int64_t ts = std::llround(double(frame_) * 1e9 / fps_);
    if (!color_.empty()) emit(ctx, "color", color_[i], SACCADE_PIXEL_BGR8, ts);
    if (!depth_.empty()) emit(ctx, "depth", depth_[i], SACCADE_PIXEL_DEPTH16, ts);
    if (!samples_.empty()) {
      const size_t first = block_start(i), end = std::min(block_start(i + 1), sample_frames());
      if (end > first) {
        auto out = ctx.alloc_audio("audio", rate_, channels_, uint32_t(end - first));
        std::memcpy(out->data, samples_.data() + first * channels_,
                    (end - first) * channels_ * sizeof(float));
        out.packet->timestamp_ns = ts;
        std::snprintf(out.packet->frame_id, SACCADE_FRAME_ID_SIZE, "%s", "microphones");
      }
    }
    ++frame_;
    return SACCADE_OK;
  }
  void reset() { frame_ = 0; }

 private:
  static std::vector<std::string> files_in(const std::string& dir,
                                           const std::set<std::string>& extensions,
                                           const std::string& what) {
    return bench_files_in("saccade.bench.replay", dir, extensions, what);
  }

  // Every color and depth frame must have the first frame's size.
  void same_size(const cv::Mat& m, const std::string& file) {
    if (size_.empty()) size_ = m.size();
    if (m.size() != size_)
      throw saccade::Error(SACCADE_ERROR_IO,
                           "saccade.bench.replay: '" + file + "' is " + std::to_string(m.cols) +
                               "x" + std::to_string(m.rows) + ", the first frame " +
                               std::to_string(size_.width) + "x" + std::to_string(size_.height));
  }

  void read_audio(const std::string& path) {
    SF_INFO info{};
    SNDFILE* f = sf_open(path.c_str(), SFM_READ, &info);
    if (!f)
      throw saccade::Error(SACCADE_ERROR_IO, "saccade.bench.replay: audio '" + path +
                                                 "': cannot read it as a sound file (" +
                                                 sf_strerror(nullptr) + ")");
    rate_ = uint32_t(info.samplerate);
    channels_ = uint32_t(info.channels);
    samples_.resize(size_t(info.frames) * channels_);
    const sf_count_t got = sf_readf_float(f, samples_.data(), info.frames);
    sf_close(f);
    samples_.resize(size_t(std::max<sf_count_t>(got, 0)) * channels_);
  }

  size_t sample_frames() const { return channels_ ? samples_.size() / channels_ : 0; }
  size_t block_start(size_t frame) const {
    return size_t(std::llround(double(frame) * rate_ / fps_));
  }

  void emit(saccade::Context& ctx, const char* port, const cv::Mat& m, int32_t format,
            int64_t ts) const {
    saccade::OutputImage out = ctx.alloc_image(port, uint32_t(m.cols), uint32_t(m.rows), format);
    cv::Mat dst = saccade::cv_view(out);
    m.copyTo(dst);
    out.set_intrinsics(intrinsics_);
    out.packet()->timestamp_ns = ts;
    std::snprintf(out.packet()->frame_id, SACCADE_FRAME_ID_SIZE, "%s", "xtion");
  }

  double fps_;
  int64_t frames_;
  std::vector<cv::Mat> color_, depth_;
  size_t recorded_ = 0;
  cv::Size size_;
  saccade_intrinsics_t intrinsics_{};
  std::vector<float> samples_;  // interleaved
  uint32_t rate_ = 0, channels_ = 0;
  int64_t frame_ = 0;
};

// saccade.bench.stereo_replay — a recorded Bumblebee2 stereo pair (what configs/examples/
// sim_record_bumblebee.yaml writes: left/ and right/ folders of rectified color PNGs) and,
// optionally, a folder of disparity images (32-bit float TIFFs in px, as saccade.io.image_writer
// writes saccade.stereo.disparity's output), held in memory and emitted frame by frame with the
// ports, formats, intrinsics and frame ids of saccade.drivers.bumblebee (and of the disparity
// node for `disparity`), so that System 2 can be timed with or without stereo matching and
// without rendering or decoding. Everything is read at create; process copies each frame into a
// pool buffer, as a driver delivers it.
//
// Ports (outputs, one packet each per frame, timestamp k·1e9/fps): `left`, `right` BGR8;
// `disparity` GRAY32F px (0 = none); all with the Bumblebee's intrinsics at the recorded size
// (66° horizontal field of view, square pixels, principal point at the centre).
// Params:
//   left, right  path: image folders (png, jpg, bmp, ppm), name order; "" = no such port's packets
//   disparity    path: folder of 32-bit single-channel TIFFs; "" = no disparity packets
//   mount        string (bumblebee): frame ids are MOUNT_left and MOUNT_right
//   fps          float Hz (default 30)
//   frames       int ≥ 0 (default 0): frames before the end; 0 = the recording's N frames (the
//                fewest of the folders given); more than N loops, timestamps keep increasing
//
//   camera:
//     plugin: saccade.bench.stereo_replay
//     params: { left: rec/left, right: rec/right, disparity: rec/disparity }
class StereoReplay : public saccade::Node {
 public:
  static constexpr const char* kName = "saccade.bench.stereo_replay";
  static saccade::Description describe() {
    return saccade::Description(kName)
        .name("Stereo replay from memory")
        .version("1.0.0")
        .summary("A recorded stereo pair and its disparity loaded at create and replayed from memory")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"test", "benchmark", "camera", "stereo"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(saccade::Port::image("left", {SACCADE_PIXEL_BGR8})
                    .doc("Recorded rectified left images."))
        .output(saccade::Port::image("right", {SACCADE_PIXEL_BGR8})
                    .doc("Recorded rectified right images."))
        .output(saccade::Port::image("disparity", {SACCADE_PIXEL_GRAY32F})
                    .doc("Recorded disparity in px of the left image; 0 = none."))
        .param(saccade::Param::Path("left").doc("Folder of left images (name order)."))
        .param(saccade::Param::Path("right").doc("Folder of right images (name order)."))
        .param(saccade::Param::Path("disparity")
                   .doc("Folder of 32-bit float TIFF disparity images (name order)."))
        .param(saccade::Param::String("mount", "bumblebee").doc("Frame ids are MOUNT_left/right."))
        .param(saccade::Param::Float("fps", 30).range(0.01, 1e6).unit("Hz").doc("frame rate"))
        .param(saccade::Param::Int("frames", 0)
                   .range(0, 1e12)
                   .doc("frames before the end; 0 = the recording's, more loops it"));
  }

  explicit StereoReplay(const saccade::Params& p)
      : fps_(p.get_float("fps")), frames_(p.get_int("frames")) {
    const std::string mount = p.get_string("mount");
    if (mount.size() + 7 >= SACCADE_FRAME_ID_SIZE)
      throw std::invalid_argument(std::string(kName) + ": param 'mount' = \"" + mount +
                                  "\": too long for a frame id (at most " +
                                  std::to_string(SACCADE_FRAME_ID_SIZE - 8) + " characters)");
    left_id_ = mount + "_left";
    right_id_ = mount + "_right";
    read_folder(p.get_path("left"), "left", cv::IMREAD_COLOR, CV_8UC3, left_);
    read_folder(p.get_path("right"), "right", cv::IMREAD_COLOR, CV_8UC3, right_);
    read_folder(p.get_path("disparity"), "disparity", cv::IMREAD_UNCHANGED, CV_32FC1, disparity_);
    for (const auto* frames : {&left_, &right_, &disparity_})
      if (!frames->empty()) recorded_ = recorded_ ? std::min(recorded_, frames->size()) : frames->size();
    if (recorded_ == 0)
      throw std::invalid_argument(std::string(kName) +
                                  ": params 'left', 'right', 'disparity': give at least one folder");
    if (frames_ == 0) frames_ = int64_t(recorded_);
    // saccade.drivers.bumblebee's model: 66° horizontal field of view, square pixels.
    const double pi = 3.14159265358979323846;
    intrinsics_.fx = intrinsics_.fy = 0.5 * size_.width / std::tan(33.0 * pi / 180.0);
    intrinsics_.cx = 0.5 * (size_.width - 1);
    intrinsics_.cy = 0.5 * (size_.height - 1);
  }

  saccade_status_t process(saccade::Context& ctx) {
    if (frame_ >= frames_) return SACCADE_END_OF_STREAM;
    const size_t i = size_t(frame_) % recorded_;
    const int64_t ts = std::llround(double(frame_) * 1e9 / fps_);
    if (!left_.empty()) emit(ctx, "left", left_[i], SACCADE_PIXEL_BGR8, ts, left_id_);
    if (!right_.empty()) emit(ctx, "right", right_[i], SACCADE_PIXEL_BGR8, ts, right_id_);
    if (!disparity_.empty()) emit(ctx, "disparity", disparity_[i], SACCADE_PIXEL_GRAY32F, ts, left_id_);
    ++frame_;
    return SACCADE_OK;
  }
  void reset() { frame_ = 0; }

 private:
  void read_folder(const std::string& dir, const char* what, int flags, int type,
                   std::vector<cv::Mat>& frames) {
    if (dir.empty()) return;
    const std::set<std::string> extensions =
        type == CV_32FC1 ? std::set<std::string>{".tif", ".tiff"}
                         : std::set<std::string>{".png", ".jpg", ".jpeg", ".bmp", ".ppm"};
    for (const auto& f : bench_files_in(kName, dir, extensions, what)) {
      cv::Mat m = cv::imread(f, flags);
      if (m.type() != type || m.empty())
        throw saccade::Error(SACCADE_ERROR_IO,
                             std::string(kName) + ": " + what + " '" + f + "': " +
                                 (m.empty() ? std::string("cannot read it as an image")
                                            : "an image of type " + cv::typeToString(m.type())) +
                                 " (expected " +
                                 (type == CV_32FC1 ? "a 32-bit float single-channel TIFF"
                                                   : "a color image") + ")");
      if (size_.empty()) size_ = m.size();
      if (m.size() != size_)
        throw saccade::Error(SACCADE_ERROR_IO,
                             std::string(kName) + ": " + what + " '" + f + "' is " +
                                 std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                                 ", the first frame " + std::to_string(size_.width) + "x" +
                                 std::to_string(size_.height));
      frames.push_back(std::move(m));
    }
  }

  void emit(saccade::Context& ctx, const char* port, const cv::Mat& m, int32_t format, int64_t ts,
            const std::string& frame_id) const {
    saccade::OutputImage out = ctx.alloc_image(port, uint32_t(m.cols), uint32_t(m.rows), format);
    cv::Mat dst = saccade::cv_view(out);
    m.copyTo(dst);
    out.set_intrinsics(intrinsics_);
    out.packet()->timestamp_ns = ts;
    std::snprintf(out.packet()->frame_id, SACCADE_FRAME_ID_SIZE, "%s", frame_id.c_str());
  }

  double fps_;
  int64_t frames_;
  std::string left_id_, right_id_;
  std::vector<cv::Mat> left_, right_, disparity_;
  size_t recorded_ = 0;
  cv::Size size_;
  saccade_intrinsics_t intrinsics_{};
  int64_t frame_ = 0;
};

}  // namespace

SACCADE_PLUGIN("saccade-bench", "1.0.0", FrameSource, PassThrough, Discard, Replay, StereoReplay);
