// saccade.io.image_sequence_source — reads a folder or glob of image files, one per frame, in
// name order (or timestamp order), with timestamps at a constant rate or parsed from the names.
//
// Ports: out `image` (GRAY8, BGR8, GRAY16 or DEPTH16, per file and `format`).
// Params:
//   path        path, required: a folder (its .png .jpg .jpeg .bmp .tif .tiff .pgm .ppm files),
//               a glob in the file name ("frames/depth_*.png"), or a single image file
//   fps         float > 0 (default 30): rate of the timestamps for timestamps = fps
//   timestamps  enum fps|name_ns|name_us|name_ms (default fps)
//               fps: frame k has round(k · 1e9 / fps) ns, files sorted by name (zero-pad the
//               numbers: "img_10" sorts before "img_9");
//               name_*: the last run of digits in the file name (without extension) is the
//               timestamp in ns, µs or ms ("cam_1700000000123.png" with name_ms →
//               1700000000123000000 ns); files are sorted by it; a name without digits is an
//               error naming the file
//   format      enum auto|gray8|bgr8|gray16|depth16 (default auto): auto gives GRAY8 for 8-bit
//               gray files, BGR8 for color (alpha dropped) and DEPTH16 for 16-bit gray files
//               (depth PNGs in millimetres); the others convert 8-bit files or check 16-bit
//               ones (a 16-bit file for gray8/bgr8 or an 8-bit one for gray16/depth16 is an
//               error naming the file)
//   frame_id    string (default "camera")
//   loop        bool (default false): start again at the first file after the last; with
//               fps timestamps keep counting, with name timestamps each pass is shifted by the
//               span of the sequence plus one frame interval so timestamps stay monotonic
// The file list is read at create, so the frame count is known up front (logged at start).
// After the last file (loop = false) process returns SACCADE_END_OF_STREAM.
//
//   depth:
//     plugin: saccade.io.image_sequence_source
//     params: { path: "recording/depth_*.png", timestamps: name_ns, format: depth16 }
#include "io_support.hpp"

#include <saccade/opencv.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace saccade::io {
namespace {

class ImageSequenceSource : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.image_sequence_source")
        .name("Image sequence source")
        .version("1.0.0")
        .summary("Image files of a folder or glob as frames, timestamped at a rate or by name")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SOURCE)
        .tags({"io", "source", "image"})
        .flags(SACCADE_NODE_DETERMINISTIC)
        .output(Port::image("image", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8,
                                      SACCADE_PIXEL_GRAY16, SACCADE_PIXEL_DEPTH16})
                    .doc("One image per file."))
        .param(Param::Path("path").required().doc(
            "A folder of images, a glob in the file name (frames/*.png) or one image file."))
        .param(Param::Float("fps", 30.0)
                   .min(1e-6)
                   .unit("Hz")
                   .doc("Frame rate of the timestamps when timestamps = fps."))
        .param(Param::Enum("timestamps", {"fps", "name_ns", "name_us", "name_ms"}, "fps")
                   .doc("fps: a constant rate; name_*: the last number in each file name, in "
                        "ns, us or ms."))
        .param(Param::Enum("format", {"auto", "gray8", "bgr8", "gray16", "depth16"}, "auto")
                   .doc("auto: GRAY8, BGR8, or DEPTH16 for 16-bit files; otherwise convert "
                        "8-bit files or check 16-bit ones."))
        .param(Param::String("frame_id", "camera").doc("Frame id of every packet."))
        .param(Param::Bool("loop", false)
                   .doc("Start again at the first file after the last one."));
  }

  explicit ImageSequenceSource(const Params& p)
      : format_(p.get_enum_label("format")),
        frame_id_(p.get_string("frame_id")),
        files_(p.get_path("path"),
               {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".pgm", ".ppm"},
               p.get_enum_label("timestamps"), p.get_float("fps"), p.get_bool("loop"),
               "image_sequence_source") {}

  void start() {
    info("image_sequence_source: " + std::to_string(files_.size()) + " frames");
  }
  void reset() { files_.rewind(); }

  saccade_status_t process(Context& ctx) {
    const auto frame = files_.next();
    if (!frame) return SACCADE_END_OF_STREAM;
    const std::string file = frame->file->string();
    image_ = cv::imread(file, cv::IMREAD_UNCHANGED);
    if (image_.empty())
      throw Error(SACCADE_ERROR_IO, "image_sequence_source: '" + file +
                                        "': cannot read it as an image");
    const int depth = image_.depth(), channels = image_.channels();
    const bool sixteen = depth == CV_16U;
    if ((depth != CV_8U && !sixteen) || (sixteen && channels != 1) ||
        (channels != 1 && channels != 3 && channels != 4))
      throw Error(SACCADE_ERROR_UNSUPPORTED,
                  "image_sequence_source: '" + file + "': " + cv::typeToString(image_.type()) +
                      " images are not supported (8-bit gray or color, or 16-bit gray)");
    int32_t format;
    if (format_ == "auto")
      format = sixteen ? SACCADE_PIXEL_DEPTH16
                       : channels == 1 ? SACCADE_PIXEL_GRAY8 : SACCADE_PIXEL_BGR8;
    else if (format_ == "gray8") format = SACCADE_PIXEL_GRAY8;
    else if (format_ == "bgr8") format = SACCADE_PIXEL_BGR8;
    else if (format_ == "gray16") format = SACCADE_PIXEL_GRAY16;
    else format = SACCADE_PIXEL_DEPTH16;
    const bool want_sixteen = pixel_size(format) == 2;
    if (want_sixteen != sixteen)
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  "image_sequence_source: '" + file + "' is a " + (sixteen ? "16" : "8") +
                      "-bit image; format = " + format_ + " needs " +
                      (want_sixteen ? "16" : "8") + "-bit files");

    OutputImage out = ctx.alloc_image("image", uint32_t(image_.cols), uint32_t(image_.rows),
                                      format);
    cv::Mat dst = cv_view(out);
    if (sixteen || (channels == 1 && format == SACCADE_PIXEL_GRAY8) ||
        (channels == 3 && format == SACCADE_PIXEL_BGR8))
      image_.copyTo(dst);
    else if (format == SACCADE_PIXEL_GRAY8)
      cv::cvtColor(image_, dst, channels == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    else
      cv::cvtColor(image_, dst, channels == 4 ? cv::COLOR_BGRA2BGR : cv::COLOR_GRAY2BGR);
    if (!same_buffer(dst, out))
      throw Error(SACCADE_ERROR_INTERNAL, "image_sequence_source: conversion reallocated");

    out.packet()->timestamp_ns = frame->timestamp_ns;
    set_frame_id(out.packet(), frame_id_);
    return SACCADE_OK;
  }

 private:
  std::string format_;
  std::string frame_id_;
  FileSequence files_;
  cv::Mat image_;
};

}  // namespace

SACCADE_NODE_CLASS(image_sequence_source_node, ImageSequenceSource)

}  // namespace saccade::io
