// Image codec: PNG/JPEG/BMP/PPM/PGM/TIFF/EXR through OpenCV imgcodecs. Chooses the packet's
// pixel format from the input port's accepted formats (see read_image in io.hpp for the rules);
// never rescales bit depths implicitly.
#include <saccade/host/io.hpp>

#include "io_detail.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdlib>

namespace saccade::host {

using io_detail::fail;
using io_detail::has_extension;

namespace {

bool is_exr(const std::filesystem::path& path) { return has_extension(path, {"exr"}); }

// Debian's OpenCV 4.6 keeps its OpenEXR codec off unless this variable is set before the codec
// is first used. A value the user set explicitly (e.g. 0) is respected.
void enable_openexr() { ::setenv("OPENCV_IO_ENABLE_OPENEXR", "1", 0); }

std::string exr_hint() {
  const char* v = std::getenv("OPENCV_IO_ENABLE_OPENEXR");
  return std::string(" (OpenCV's OpenEXR codec is enabled only with OPENCV_IO_ENABLE_OPENEXR=1; "
                     "it is currently ") +
         (v ? std::string("'") + v + "'" : std::string("unset")) + ")";
}

std::string format_list(std::span<const int32_t> formats) {
  std::string s;
  for (int32_t f : formats) s += (s.empty() ? "" : ", ") + std::string(pixel_format_name(f));
  return s;
}

int cv_type(int32_t format) {
  switch (format) {
    case SACCADE_PIXEL_GRAY8: return CV_8UC1;
    case SACCADE_PIXEL_GRAY16:
    case SACCADE_PIXEL_DEPTH16: return CV_16UC1;
    case SACCADE_PIXEL_GRAY32F:
    case SACCADE_PIXEL_DEPTH32F: return CV_32FC1;
    case SACCADE_PIXEL_RGB8:
    case SACCADE_PIXEL_BGR8: return CV_8UC3;
    default: return -1;
  }
}

// A read-only cv::Mat view of an image payload, honouring its stride.
cv::Mat view(const saccade_image_t& image, const std::filesystem::path& path) {
  const int type = cv_type(image.format);
  if (type < 0)
    fail(path, "cannot write an image of pixel format " + std::to_string(image.format) + " (" +
                   pixel_format_name(image.format) + ")");
  if (image.width == 0 || image.height == 0)
    fail(path, "cannot write an empty image (" + std::to_string(image.width) + "x" +
                   std::to_string(image.height) + ")");
  if (!image.data) fail(path, "image has no pixel data");
  if (image.stride < image.width * bytes_per_pixel(image.format))
    fail(path, "image stride " + std::to_string(image.stride) + " is smaller than a row (" +
                   std::to_string(image.width * bytes_per_pixel(image.format)) + " bytes)");
  return cv::Mat(static_cast<int>(image.height), static_cast<int>(image.width), type, image.data,
                 image.stride);
}

}  // namespace

PacketRef read_image(PacketFactory& packets, uint64_t pool, const std::filesystem::path& path,
                     std::span<const int32_t> accepted, const std::string& port_name) {
  io_detail::require_readable(path);
  if (is_exr(path)) enable_openexr();
  cv::Mat m;
  try {
    m = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    fail(path, std::string("not an image OpenCV can read: ") + e.err);
  }
  if (m.empty()) {
    if (is_exr(path)) fail(path, "OpenCV could not read this EXR file" + exr_hint());
    fail(path, "not an image OpenCV can read");
  }

  const int depth = m.depth();
  const int channels = m.channels();
  const char* depth_name = depth == CV_8U    ? "8-bit"
                           : depth == CV_16U ? "16-bit"
                           : depth == CV_32F ? "32-bit float"
                                             : nullptr;
  if (!depth_name)
    fail(path, "samples of OpenCV depth " + std::to_string(depth) +
                   " are not supported; expected 8-bit, 16-bit unsigned or 32-bit float");
  if (channels != 1 && channels != 3 && channels != 4)
    fail(path, std::to_string(channels) + " channels; expected 1 (gray), 3 (color) or 4 (color "
                                          "with alpha)");
  const bool gray = channels == 1;
  const std::string kind = std::string(depth_name) + (gray ? " gray" : " color");

  // Candidates in order of preference for this kind of file.
  std::vector<int32_t> candidates;
  if (depth == CV_8U && gray)
    candidates = {SACCADE_PIXEL_GRAY8, SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8};
  else if (depth == CV_8U)
    candidates = {SACCADE_PIXEL_BGR8, SACCADE_PIXEL_RGB8, SACCADE_PIXEL_GRAY8};
  else if (depth == CV_16U && gray)
    candidates = {SACCADE_PIXEL_DEPTH16, SACCADE_PIXEL_GRAY16};
  else if (depth == CV_32F && gray)
    candidates = {SACCADE_PIXEL_GRAY32F, SACCADE_PIXEL_DEPTH32F};
  else
    fail(path, kind + " images are not supported; only 8-bit images may have color");

  int32_t chosen = SACCADE_PIXEL_UNKNOWN;
  for (int32_t c : candidates) {
    if (accepted.empty() || std::find(accepted.begin(), accepted.end(), c) != accepted.end()) {
      chosen = c;
      break;
    }
  }
  if (chosen == SACCADE_PIXEL_UNKNOWN)
    fail(path, "port '" + port_name + "' accepts " + format_list(accepted) + "; the file is " +
                   kind + " (could be " + format_list(candidates) +
                   "), and bit depths are not converted implicitly");

  cv::Mat converted;
  if (channels == 4) {
    cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);  // alpha is dropped
  }
  switch (chosen) {
    case SACCADE_PIXEL_BGR8:
      converted = gray ? cv::Mat() : m;
      if (gray) cv::cvtColor(m, converted, cv::COLOR_GRAY2BGR);
      break;
    case SACCADE_PIXEL_RGB8:
      cv::cvtColor(m, converted, gray ? cv::COLOR_GRAY2RGB : cv::COLOR_BGR2RGB);
      break;
    case SACCADE_PIXEL_GRAY8:
      if (gray)
        converted = m;
      else
        cv::cvtColor(m, converted, cv::COLOR_BGR2GRAY);
      break;
    default:  // 16-bit and float: same values
      converted = m;
      break;
  }

  PacketRef packet = packets.image(pool, static_cast<uint32_t>(converted.cols),
                                   static_cast<uint32_t>(converted.rows), chosen);
  if (!packet) fail(path, "could not allocate a " + std::to_string(converted.cols) + "x" +
                              std::to_string(converted.rows) + " image");
  saccade_image_t& img = *packet.image();
  cv::Mat dst(converted.rows, converted.cols, cv_type(chosen), img.data, img.stride);
  converted.copyTo(dst);
  return packet;
}

std::string image_write_problem(int32_t format, const std::filesystem::path& path) {
  const int type = cv_type(format);
  if (type < 0) return "unknown pixel format " + std::to_string(format);
  const std::string name = pixel_format_name(format);
  const std::string ext = io_detail::extension(path);
  const int depth = CV_MAT_DEPTH(type);
  const bool color = CV_MAT_CN(type) == 3;
  if (!has_extension(path, {"png", "jpg", "jpeg", "bmp", "ppm", "pgm", "pnm", "tif", "tiff", "exr"}))
    return "." + ext + " is not an image file extension OpenCV writes";
  if (depth == CV_32F && !has_extension(path, {"tif", "tiff", "exr"}))
    return name + " images hold float values that ." + ext +
           " cannot store without rescaling; write .tiff or .exr instead";
  if (depth == CV_16U && !has_extension(path, {"png", "pgm", "pnm", "tif", "tiff"}))
    return name + " images are 16-bit; ." + ext +
           " cannot store them; write .png, .pgm or .tiff instead";
  if (depth == CV_8U && has_extension(path, {"exr"}))
    return name + " images are 8-bit; EXR stores float maps; write .png instead";
  if (color && has_extension(path, {"pgm"}))
    return name + " is a color format; .pgm is gray only; write .ppm or .png instead";
  if (!color && has_extension(path, {"ppm"}))
    return name + " is a gray format; .ppm is color only; write .pgm or .png instead";
  return "";
}

void write_image(const saccade_image_t& image, const std::filesystem::path& path) {
  cv::Mat src = view(image, path);
  const std::string problem = image_write_problem(image.format, path);
  if (!problem.empty()) fail(path, problem);

  cv::Mat out = src;
  if (image.format == SACCADE_PIXEL_RGB8) cv::cvtColor(src, out, cv::COLOR_RGB2BGR);
  std::vector<int> params;
  if (is_exr(path)) {
    enable_openexr();
    params = {cv::IMWRITE_EXR_TYPE, cv::IMWRITE_EXR_TYPE_FLOAT};
  }
  const auto parent = path.parent_path();
  if (!parent.empty() && !std::filesystem::is_directory(parent))
    fail(path, "directory " + parent.string() + " does not exist");
  bool ok = false;
  std::string why;
  try {
    ok = cv::imwrite(path.string(), out, params);
  } catch (const cv::Exception& e) {
    why = e.err;
  }
  if (!ok) {
    if (is_exr(path)) fail(path, "OpenCV could not write this EXR file" + exr_hint());
    fail(path, "OpenCV could not write the image" + (why.empty() ? "" : ": " + why));
  }
}

}  // namespace saccade::host
