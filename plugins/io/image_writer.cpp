// saccade.io.image_writer — writes each image it receives to its own file, named by a pattern
// with the frame's number.
//
// Ports: in `image` (any pixel format the file type can hold, see below).
// Params:
//   path               path, required: file name pattern, e.g. "frames/img_{index:06}.png";
//                      placeholders: {index} (images written by this node, from 0), {seq}
//                      (the packet's sequence number), {timestamp_ns}, each with an optional
//                      zero-padded width ({seq:06}), and printf-style %d / %06d (= {index});
//                      a pattern without a placeholder is refused. Folders are created.
//   jpeg_quality       int 0..100 (default 95)
//   png_compression    int 0..9 (default 3)
// The extension chooses the file type, and the formats it can hold:
//   .png             GRAY8, BGR8, RGB8 (written as BGR), GRAY16, DEPTH16
//   .jpg .jpeg .bmp  GRAY8, BGR8, RGB8
//   .pgm             GRAY8, GRAY16, DEPTH16;  .ppm  BGR8, RGB8
//   .tif .tiff       all formats, GRAY32F/DEPTH32F as 32-bit float
//   .exr             GRAY32F, DEPTH32F (OpenEXR; OPENCV_IO_ENABLE_OPENEXR=1 is set for it)
// An unknown extension is refused at create; a format the extension cannot hold is a
// SACCADE_ERROR_BAD_INPUT naming the file and what would work.
//
//   save_depth:
//     plugin: saccade.io.image_writer
//     inputs: { image: camera.depth }
//     params: { path: "out/depth_{seq:06}.png" }
#include "io_support.hpp"

#include <saccade/opencv.hpp>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <map>

namespace saccade::io {
namespace {

const std::map<std::string, std::vector<int32_t>>& formats_by_extension() {
  static const std::map<std::string, std::vector<int32_t>> table = {
      {".png", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8, SACCADE_PIXEL_GRAY16,
                SACCADE_PIXEL_DEPTH16}},
      {".jpg", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8}},
      {".jpeg", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8}},
      {".bmp", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8}},
      {".pgm", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_GRAY16, SACCADE_PIXEL_DEPTH16}},
      {".ppm", {SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8}},
      {".tif", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8, SACCADE_PIXEL_GRAY16,
                SACCADE_PIXEL_DEPTH16, SACCADE_PIXEL_GRAY32F, SACCADE_PIXEL_DEPTH32F}},
      {".tiff", {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8,
                 SACCADE_PIXEL_GRAY16, SACCADE_PIXEL_DEPTH16, SACCADE_PIXEL_GRAY32F,
                 SACCADE_PIXEL_DEPTH32F}},
      {".exr", {SACCADE_PIXEL_GRAY32F, SACCADE_PIXEL_DEPTH32F}},
  };
  return table;
}

std::string format_list(const std::vector<int32_t>& formats) {
  std::string s;
  for (int32_t f : formats) s += (s.empty() ? "" : ", ") + std::string(format_name(f));
  return s;
}

class ImageWriter : public Node {
 public:
  static Description describe() {
    return Description("saccade.io.image_writer")
        .name("Image file writer")
        .version("1.0.0")
        .summary("Writes each image to a numbered file (PNG, JPEG, TIFF, EXR, ...)")
        .vendor("Saccade")
        .license("Apache-2.0")
        .kind(SACCADE_KIND_SINK)
        .tags({"io", "sink", "image"})
        .input(Port::image("image").doc(
            "Images to write; the file extension decides which formats are accepted."))
        .param(Param::Path("path").required().doc(
            "File name pattern with {index}, {seq} or {timestamp_ns} (optionally {seq:06}), "
            "or %06d; e.g. frames/img_{index:06}.png."))
        .param(Param::Int("jpeg_quality", 95).range(0, 100).doc("JPEG quality."))
        .param(Param::Int("png_compression", 3).range(0, 9).doc("PNG zlib compression level."));
  }

  explicit ImageWriter(const Params& p)
      : pattern_(p.get_path("path"), "image_writer") {
    extension_ = lower_extension(fs::path(pattern_.pattern()));
    const auto& table = formats_by_extension();
    const auto it = table.find(extension_);
    if (it == table.end())
      throw std::invalid_argument("image_writer: '" + pattern_.pattern() +
                                  "': unknown image extension '" + extension_ +
                                  "' (known: .png .jpg .jpeg .bmp .pgm .ppm .tif .tiff .exr)");
    accepted_ = it->second;
    if (extension_ == ".jpg" || extension_ == ".jpeg")
      options_ = {cv::IMWRITE_JPEG_QUALITY, int(p.get_int("jpeg_quality"))};
    else if (extension_ == ".png")
      options_ = {cv::IMWRITE_PNG_COMPRESSION, int(p.get_int("png_compression"))};
    else if (extension_ == ".exr")
      options_ = {cv::IMWRITE_EXR_TYPE, cv::IMWRITE_EXR_TYPE_FLOAT};
    // OpenCV 4.6 reads this variable once, when it first meets an EXR file.
    if (extension_ == ".exr") setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0);
  }

  void reset() { index_ = 0; }

  void process(Context& ctx) {
    const Packet packet = ctx.input("image").latest();
    const ImageView in = packet.image();
    pattern_.format(index_, packet.seq(), packet.timestamp_ns(), file_);
    if (std::find(accepted_.begin(), accepted_.end(), in.format()) == accepted_.end())
      throw Error(SACCADE_ERROR_BAD_INPUT,
                  std::string("image_writer: cannot write a ") + format_name(in.format()) +
                      " image to '" + file_ + "': " + extension_ + " files hold " +
                      format_list(accepted_) +
                      (pixel_size(in.format()) == 4 ? " (use .tiff or .exr for float images)"
                                                    : ""));
    const cv::Mat view = cv_view(in);
    const cv::Mat* image = &view;
    if (in.format() == SACCADE_PIXEL_RGB8) {
      cv::cvtColor(view, bgr_, cv::COLOR_RGB2BGR);
      image = &bgr_;
    }
    create_parent_directories(fs::path(file_), "image_writer");
    bool ok = false;
    try {
      ok = cv::imwrite(file_, *image, options_);
    } catch (const cv::Exception& e) {
      throw Error(SACCADE_ERROR_IO, "image_writer: cannot write '" + file_ + "': " + e.msg);
    }
    if (!ok)
      throw Error(SACCADE_ERROR_IO, "image_writer: cannot write '" + file_ +
                                        "' (folder not writable, or disk full?)");
    ++index_;
  }

 private:
  FilePattern pattern_;
  std::string extension_;
  std::vector<int32_t> accepted_;
  std::vector<int> options_;
  std::string file_;
  cv::Mat bgr_;
  uint64_t index_ = 0;
};

}  // namespace

SACCADE_NODE_CLASS(image_writer_node, ImageWriter)

}  // namespace saccade::io
