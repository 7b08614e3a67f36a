// saccade.io.video_source — decodes a video file frame by frame with OpenCV's VideoCapture
// (its FFmpeg backend: probing the others, GStreamer and camera backends, is slow and leaks).
//
// Ports: out `image` (BGR8, or GRAY8 with format = gray8).
// Params:
//   path      path, required: the video file (any container/codec FFmpeg reads)
//   fps       float >= 0 (default 0): frame rate for the timestamps; 0 = the file's own rate
//             (CAP_PROP_FPS), or 30 if the file does not tell
//   format    enum bgr8|gray8 (default bgr8)
//   frame_id  string (default "camera"), copied into every packet
//   loop      bool (default false): rewind at the end instead of ending the stream
// Timestamps: frame k (counted over all loops) has timestamp_ns = round(k · 1e9 / fps), so they
// stay monotonic across loops. At the end of the file (loop = false) process returns
// SACCADE_END_OF_STREAM. The frame count the container reports is logged at start (it is an
// estimate for some formats). stop() closes the file; start() reopens it from the beginning.
//
//   camera:
//     plugin: saccade.io.video_source
//     params: { path: clips/office.mp4, fps: 0, format: bgr8, loop: false }
#include "io_support.hpp"

#include <saccade/opencv.hpp>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>

namespace saccade::io {
namespace {

class VideoSource : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.video_source")
        .name("Video file source")
        .version("1.0.0")
        .summary("Frames of a video file (OpenCV VideoCapture), timestamped at a constant rate")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"io", "source", "video"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(Port::image("image", {SACCADE_PIXEL_BGR8, SACCADE_PIXEL_GRAY8})
                    .doc("Decoded frames: BGR8, or GRAY8 with format = gray8."))
        .param(Param::Path("path").required().doc("The video file to read."))
        .param(Param::Float("fps", 0.0)
                   .min(0.0)
                   .unit("Hz")
                   .doc("Frame rate used for the timestamps; 0 = the file's own rate (30 if "
                        "the file does not give one)."))
        .param(Param::Enum("format", {"bgr8", "gray8"}, "bgr8")
                   .doc("Pixel format of the output frames."))
        .param(Param::String("frame_id", "camera").doc("Frame id of every packet."))
        .param(Param::Bool("loop", false)
                   .doc("Rewind at the end of the file instead of ending the stream."));
  }

  explicit VideoSource(const Params& p)
      : path_(p.get_path("path")),
        fps_param_(p.get_float("fps")),
        gray_(p.get_enum_label("format") == "gray8"),
        frame_id_(p.get_string("frame_id")),
        loop_(p.get_bool("loop")) {
    std::error_code ec;
    if (!fs::is_regular_file(path_, ec))
      throw Error(SACCADE_ERROR_IO, "video_source: '" + path_ + "': no such file");
  }

  void start() {
    open();
    const double count = capture_.get(cv::CAP_PROP_FRAME_COUNT);
    info("video_source: '" + path_ + "': " + std::to_string(static_cast<long long>(count)) +
         " frames at " + std::to_string(fps_) + " fps");
  }
  void stop() { capture_.release(); }
  void reset() {
    if (capture_.isOpened()) open();
    emitted_ = 0;
  }

  saccade_status_t process(Context& ctx) {
    if (!capture_.isOpened()) open();
    if (!capture_.read(frame_)) {
      if (!loop_ || frames_in_file_ == 0) return SACCADE_END_OF_STREAM;
      rewind();
      if (!capture_.read(frame_)) return SACCADE_END_OF_STREAM;
    }
    ++frames_in_file_;
    OutputImage out = ctx.alloc_image("image", static_cast<uint32_t>(frame_.cols),
                                      static_cast<uint32_t>(frame_.rows),
                                      gray_ ? SACCADE_PIXEL_GRAY8 : SACCADE_PIXEL_BGR8);
    cv::Mat dst = cv_view(out);
    if (frame_.type() == CV_8UC3)
      gray_ ? cv::cvtColor(frame_, dst, cv::COLOR_BGR2GRAY) : frame_.copyTo(dst);
    else if (frame_.type() == CV_8UC1)
      gray_ ? frame_.copyTo(dst) : cv::cvtColor(frame_, dst, cv::COLOR_GRAY2BGR);
    else
      throw Error(SACCADE_ERROR_UNSUPPORTED, "video_source: '" + path_ + "': decoded frames of "
                                             "type " + cv::typeToString(frame_.type()) +
                                             " (expected 8-bit gray or BGR)");
    if (!same_buffer(dst, out))
      throw Error(SACCADE_ERROR_INTERNAL, "video_source: frame conversion reallocated");
    out.packet()->timestamp_ns = frame_time_ns(emitted_++, fps_);
    set_frame_id(out.packet(), frame_id_);
    return SACCADE_OK;
  }

 private:
  void open() {
    capture_.release();
    if (!capture_.open(path_, cv::CAP_FFMPEG))
      throw Error(SACCADE_ERROR_IO, "video_source: '" + path_ +
                                        "': cannot open it as a video (unknown container or "
                                        "codec, or not a video file)");
    fps_ = fps_param_ > 0 ? fps_param_ : capture_.get(cv::CAP_PROP_FPS);
    if (!(fps_ > 0) || !std::isfinite(fps_)) fps_ = 30.0;
    frames_in_file_ = 0;
  }
  // Reopening is the one rewind every backend supports.
  void rewind() { open(); }

  std::string path_;
  double fps_param_;
  bool gray_;
  std::string frame_id_;
  bool loop_;
  double fps_ = 30.0;
  cv::VideoCapture capture_;
  cv::Mat frame_;
  uint64_t emitted_ = 0;
  uint64_t frames_in_file_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(video_source_node, VideoSource)

}  // namespace saccade::io
