// Zero-copy cv::Mat views of Saccade image packets, honouring the row stride, and the mapping
// between Saccade pixel formats and OpenCV types. Optional: include it only in nodes that use
// OpenCV (link opencv_core).
//
//   cv::Mat in = saccade::cv_view(ctx.image("image"));      // read-only by contract
//   saccade::OutputImage out = ctx.alloc_image("image", w, h, SACCADE_PIXEL_GRAY8);
//   cv::Mat dst = saccade::cv_view(out);                    // writes go into the packet
//   cv::cvtColor(in, dst, cv::COLOR_BGR2GRAY);              // dst must keep its size and type
//
// Including it also makes every node of the library size OpenCV's worker pool (one per process)
// to the host's thread budget when the node is created (saccade.ext.threads/1): with
// `--threads 1` OpenCV runs on the calling thread instead of starting a worker per core, which
// spin between calls and oversubscribe the host's own threads.
#pragma once

#include <saccade/plugin.hpp>

#include <opencv2/core.hpp>

#include <algorithm>
#include <string>

namespace saccade {

namespace detail {
inline void follow_host_threads(const saccade_host_t* host) noexcept {
  const uint32_t budget = host_threads(host);
  if (budget == 0) return;
  const int threads = static_cast<int>(std::min<uint32_t>(budget, 1024));
  try {
    if (cv::getNumThreads() != threads) cv::setNumThreads(threads);
  } catch (...) {
    // A pool that cannot be resized keeps OpenCV's default: slower, never wrong.
  }
}
inline const bool opencv_follows_host_threads = (create_hook = &follow_host_threads, true);
}  // namespace detail

// OpenCV type of a pixel format. Throws SACCADE_ERROR_UNSUPPORTED for unknown formats.
inline int cv_type(int32_t format) {
  switch (format) {
    case SACCADE_PIXEL_GRAY8: return CV_8UC1;
    case SACCADE_PIXEL_GRAY16:
    case SACCADE_PIXEL_DEPTH16: return CV_16UC1;
    case SACCADE_PIXEL_GRAY32F:
    case SACCADE_PIXEL_DEPTH32F: return CV_32FC1;
    case SACCADE_PIXEL_RGB8:
    case SACCADE_PIXEL_BGR8: return CV_8UC3;
    default:
      throw Error(SACCADE_ERROR_UNSUPPORTED,
                  "pixel format " + std::to_string(format) +
                      " has no OpenCV type (known: GRAY8, GRAY16, GRAY32F, RGB8, BGR8, DEPTH16, "
                      "DEPTH32F)");
  }
}

// Pixel format for an OpenCV type. The type alone is ambiguous for CV_8UC3 (RGB8 or BGR8) and
// CV_16UC1 / CV_32FC1 (gray or depth): this returns BGR8 (OpenCV's order) and the GRAY formats
// unless `depth` is set. Throws SACCADE_ERROR_UNSUPPORTED for any other type.
inline int32_t pixel_format_of(int type, bool depth = false) {
  switch (type) {
    case CV_8UC1: return SACCADE_PIXEL_GRAY8;
    case CV_16UC1: return depth ? SACCADE_PIXEL_DEPTH16 : SACCADE_PIXEL_GRAY16;
    case CV_32FC1: return depth ? SACCADE_PIXEL_DEPTH32F : SACCADE_PIXEL_GRAY32F;
    case CV_8UC3: return SACCADE_PIXEL_BGR8;
    default:
      throw Error(SACCADE_ERROR_UNSUPPORTED,
                  "OpenCV type " + cv::typeToString(type) +
                      " has no Saccade pixel format (supported: CV_8UC1, CV_16UC1, CV_32FC1, "
                      "CV_8UC3)");
  }
}

// A cv::Mat sharing the image's memory (no copy). The Mat must not outlive the packet.
// Input images are read-only: the returned Mat is const and must not be written through.
inline const cv::Mat cv_view(const saccade_image_t& image) {
  return cv::Mat(static_cast<int>(image.height), static_cast<int>(image.width),
                 cv_type(image.format), image.data, image.stride);
}
inline const cv::Mat cv_view(const ImageView& image) { return cv_view(image.raw()); }

// A writable cv::Mat over an output image. Operations writing into it must not reallocate it
// (keep the size and type, e.g. `src.convertTo(dst, dst.type())`); check with same_buffer().
inline cv::Mat cv_view(const OutputImage& image) {
  const saccade_image_t& raw = image.raw();
  return cv::Mat(static_cast<int>(raw.height), static_cast<int>(raw.width), cv_type(raw.format),
                 raw.data, raw.stride);
}

// True if `mat` still points at the output image's buffer (OpenCV did not reallocate it).
inline bool same_buffer(const cv::Mat& mat, const OutputImage& image) {
  return mat.data == image.data();
}

}  // namespace saccade
