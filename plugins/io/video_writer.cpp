// saccade.io.video_writer — encodes the images it receives into one video file with OpenCV's
// VideoWriter.
//
// Ports: in `image` (GRAY8, BGR8, RGB8; written as color frames).
// Params:
//   path    path, required: the video file; its folder is created
//   fourcc  string of 4 characters (default "MJPG"): the codec, e.g. MJPG (in .avi), mp4v
//           (in .mp4), FFV1 (lossless, in .avi/.mkv); which ones work depends on the OpenCV build
//   fps     float > 0 (default 30): frame rate stored in the file (packet timestamps are not
//           used: frames are written in arrival order)
// The file is opened on the first frame, whose size fixes the video's size; a later frame of
// another size is a SACCADE_ERROR_BAD_INPUT naming both sizes (the frame is not written).
// stop() finishes and closes the file; a later start() overwrites it.
//
//   record:
//     plugin: saccade.io.video_writer
//     inputs: { image: overlay.rendered }
//     params: { path: out/run.avi, fourcc: MJPG, fps: 30 }
#include "io_support.hpp"

#include <saccade/opencv.hpp>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

namespace saccade::io {
namespace {

class VideoWriter : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.video_writer")
        .name("Video file writer")
        .version("1.0.0")
        .summary("Encodes images into a video file (OpenCV VideoWriter)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SINK)
        .tags({"io", "sink", "video"})
        .input(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8})
                   .doc("Frames, all of the size of the first."))
        .param(Param::Path("path").required().doc("The video file to write."))
        .param(Param::String("fourcc", "MJPG")
                   .doc("Four-character codec code (MJPG, mp4v, FFV1, ...)."))
        .param(Param::Float("fps", 30.0).min(1e-3).unit("Hz").doc("Frame rate of the file."));
  }

  explicit VideoWriter(const Params& p)
      : path_(p.get_path("path")), fourcc_(p.get_string("fourcc")), fps_(p.get_float("fps")) {
    if (path_.empty()) throw std::invalid_argument("video_writer: path is empty");
    if (fourcc_.size() != 4)
      throw std::invalid_argument("video_writer: fourcc '" + fourcc_ +
                                  "' must be exactly 4 characters (e.g. MJPG)");
  }

  void stop() { writer_.release(); }
  void reset() { writer_.release(); }

  void process(Context& ctx) {
    const ImageView in = ctx.image("image");
    const cv::Size size(int(in.width()), int(in.height()));
    if (!writer_.isOpened()) {
      create_parent_directories(fs::path(path_), "video_writer");
      const int code = cv::VideoWriter::fourcc(fourcc_[0], fourcc_[1], fourcc_[2], fourcc_[3]);
      bool ok = false;
      try {
        ok = writer_.open(path_, code, fps_, size, true);
      } catch (const cv::Exception& e) {
        throw Error(SACCADE_ERROR_IO, "video_writer: cannot open '" + path_ + "': " + e.msg);
      }
      if (!ok)
        throw Error(SACCADE_ERROR_IO,
                    "video_writer: cannot open '" + path_ + "' for writing with codec '" +
                        fourcc_ + "' (codec unsupported for this container, or folder not "
                        "writable)");
      size_ = size;
    }
    if (size != size_)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "video_writer: '" + path_ + "': frame of " + std::to_string(size.width) + "x" +
                      std::to_string(size.height) + " differs from the first frame's " +
                      std::to_string(size_.width) + "x" + std::to_string(size_.height) +
                      " (a video keeps one size; resize upstream)");
    const cv::Mat view = cv_view(in);
    if (in.format() == SACCADE_PIXEL_BGR8) {
      writer_.write(view);
    } else {
      cv::cvtColor(view, bgr_,
                   in.format() == SACCADE_PIXEL_RGB8 ? cv::COLOR_RGB2BGR : cv::COLOR_GRAY2BGR);
      writer_.write(bgr_);
    }
  }

 private:
  std::string path_;
  std::string fourcc_;
  double fps_;
  cv::VideoWriter writer_;
  cv::Size size_;
  cv::Mat bgr_;
};

}  // namespace

SACCADE_NODE_CLASS(video_writer_node, VideoWriter)

}  // namespace saccade::io
