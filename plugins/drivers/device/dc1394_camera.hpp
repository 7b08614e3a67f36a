// A stereo camera on IEEE 1394 through libdc1394 (PtGrey Bumblebee2): Format7 capture of the
// pixel-interleaved 16-bit stereo image, and the conversion of one such frame into a rectified
// left/right pair — dc1394_deinterlace_stereo_frames (which byte is the left camera is a
// choice: the Bumblebee2 in its default little-endian mode sends the right one first), Bayer
// demosaicing for color models (dc1394_bayer_decoding_8bit), rectification from a calibration
// file in OpenCV's stereo format. The conversion needs no camera (tests feed it synthesized
// frames).
#pragma once

#include <opencv2/core.hpp>

#include <dc1394/dc1394.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace saccade::device {

// A camera that cannot be found, opened or set up; one line naming it, libdc1394's reason and
// what to check.
struct Dc1394Error : std::runtime_error {
  using runtime_error::runtime_error;
};

// The color filter of a raw sensor, by the colors of its top-left 2×2 tile read row by row.
enum class BayerPattern { none, rggb, gbrg, grbg, bggr };
// "none", "RGGB", … (case-insensitive); nullopt for anything else.
std::optional<BayerPattern> parse_bayer(const std::string& text);
const char* bayer_name(BayerPattern p);

// Rectification of a stereo pair from OpenCV's stereo calibration (cv::FileStorage YAML/XML as
// the stereo_calib sample writes it): M1 D1 M2 D2 with R1 R2 P1 P2 (or R T, from which
// cv::stereoRectify computes them with CALIB_ZERO_DISPARITY), image_width/image_height (or the
// size the caller gives).
class StereoRectifier {
 public:
  StereoRectifier() = default;  // identity: images pass unchanged
  // Throws std::runtime_error naming the file and the keys it lacks (`who` prefixes it).
  static StereoRectifier load(const std::string& path, cv::Size image_size, const std::string& who);

  // Remaps each image with its cv::initUndistortRectifyMap maps (bilinear); identity copies.
  void rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& left_out, cv::Mat& right_out) const;

  bool identity() const { return map1x_.empty(); }
  cv::Size size() const { return size_; }
  // The rectified cameras' matrix (P1's left 3×3), or empty for identity.
  const cv::Mat& camera_matrix() const { return camera_; }

 private:
  cv::Size size_;
  cv::Mat map1x_, map1y_, map2x_, map2y_, camera_;
};

// Interleaved frame → left/right BGR8 (before rectification). Owns the deinterlacing buffer
// that libdc1394 allocates (and this frees).
class StereoSplitter {
 public:
  StereoSplitter();
  ~StereoSplitter();
  StereoSplitter(const StereoSplitter&) = delete;
  StereoSplitter& operator=(const StereoSplitter&) = delete;

  // `interleaved`: MONO16 or RAW16 (image, size, color_coding and image_bytes set). Each 16-bit
  // pixel holds one byte of each camera; after dc1394_deinterlace_stereo_frames the first byte
  // of every pixel is the top half of the result. Throws std::runtime_error on a frame
  // libdc1394 refuses (naming its color coding and libdc1394's reason).
  void split(dc1394video_frame_t& interleaved, bool left_is_first, BayerPattern bayer,
             cv::Mat& left, cv::Mat& right);

 private:
  dc1394video_frame_t deinterlaced_;
  cv::Mat rgb_;
};

struct StereoCameraOptions {
  uint64_t guid = 0;        // 0 = the first camera found
  int format7_mode = 3;     // Format7 mode 0..7 (the Bumblebee2 sends both images in mode 3)
  bool raw16 = true;        // RAW16 (color models) or MONO16
  double fps = 15;          // sets the packet size (IIDC: 8000 packets per second)
  int dma_buffers = 4;
  std::string who;          // message prefix, e.g. "saccade.drivers.bumblebee: backend 'device'"
};

// One camera, opened and capturing; not thread-safe.
class StereoCamera {
 public:
  explicit StereoCamera(StereoCameraOptions options);
  ~StereoCamera();
  StereoCamera(const StereoCamera&) = delete;
  StereoCamera& operator=(const StereoCamera&) = delete;

  void open();  // throws Dc1394Error
  void close();
  bool is_open() const { return camera_ != nullptr; }

  // Waits up to `timeout` for a frame; nullptr on timeout. The frame stays valid until
  // release(). Throws Dc1394Error when capture fails (the camera is then closed).
  dc1394video_frame_t* next(std::chrono::milliseconds timeout);
  void release(dc1394video_frame_t* frame);
  // dc1394_capture_is_frame_corrupt
  bool corrupt(dc1394video_frame_t* frame);

  // The camera's Bayer tile from PtGrey's BAYER_TILE_MAPPING register (0x1040), none when it
  // reports "YYYY" (mono) or cannot be read.
  BayerPattern bayer_tile();
  uint64_t guid() const { return guid_; }
  std::string name() const;  // "camera 0x00b09d01006fb1bd (Point Grey Research Bumblebee2 BB2-03S2C)"

 private:
  [[noreturn]] void fail(const std::string& what, dc1394error_t error);

  StereoCameraOptions options_;
  dc1394_t* bus_ = nullptr;
  dc1394camera_t* camera_ = nullptr;
  uint64_t guid_ = 0;
  bool capturing_ = false;
};

}  // namespace saccade::device
