// libdc1394 stereo capture and the interleaved-frame conversion (deinterlace, demosaic,
// rectify). See dc1394_camera.hpp.
#include "dc1394_camera.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <dc1394/conversions.h>
#include <dc1394/register.h>

#include <poll.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace saccade::device {

namespace {

std::string hex_guid(uint64_t guid) {
  char text[32];
  std::snprintf(text, sizeof text, "0x%016llx", static_cast<unsigned long long>(guid));
  return text;
}

const char* coding_name(dc1394color_coding_t c) {
  switch (c) {
    case DC1394_COLOR_CODING_MONO8: return "MONO8";
    case DC1394_COLOR_CODING_YUV411: return "YUV411";
    case DC1394_COLOR_CODING_YUV422: return "YUV422";
    case DC1394_COLOR_CODING_YUV444: return "YUV444";
    case DC1394_COLOR_CODING_RGB8: return "RGB8";
    case DC1394_COLOR_CODING_MONO16: return "MONO16";
    case DC1394_COLOR_CODING_RGB16: return "RGB16";
    case DC1394_COLOR_CODING_MONO16S: return "MONO16S";
    case DC1394_COLOR_CODING_RGB16S: return "RGB16S";
    case DC1394_COLOR_CODING_RAW8: return "RAW8";
    case DC1394_COLOR_CODING_RAW16: return "RAW16";
  }
  return "unknown";
}

dc1394color_filter_t filter_of(BayerPattern p) {
  switch (p) {
    case BayerPattern::rggb: return DC1394_COLOR_FILTER_RGGB;
    case BayerPattern::gbrg: return DC1394_COLOR_FILTER_GBRG;
    case BayerPattern::grbg: return DC1394_COLOR_FILTER_GRBG;
    case BayerPattern::bggr: return DC1394_COLOR_FILTER_BGGR;
    case BayerPattern::none: break;
  }
  return DC1394_COLOR_FILTER_RGGB;
}

// PtGrey's register holding the sensor's Bayer tile as four ASCII letters ("RGGB", "YYYY").
constexpr uint64_t kBayerTileRegister = 0x1040;

}  // namespace

std::optional<BayerPattern> parse_bayer(const std::string& text) {
  std::string t;
  for (char c : text) t += char(std::toupper(static_cast<unsigned char>(c)));
  if (t == "NONE") return BayerPattern::none;
  if (t == "RGGB") return BayerPattern::rggb;
  if (t == "GBRG") return BayerPattern::gbrg;
  if (t == "GRBG") return BayerPattern::grbg;
  if (t == "BGGR") return BayerPattern::bggr;
  return std::nullopt;
}

const char* bayer_name(BayerPattern p) {
  switch (p) {
    case BayerPattern::none: return "none";
    case BayerPattern::rggb: return "RGGB";
    case BayerPattern::gbrg: return "GBRG";
    case BayerPattern::grbg: return "GRBG";
    case BayerPattern::bggr: return "BGGR";
  }
  return "?";
}

// --- rectification ---------------------------------------------------------------------------

StereoRectifier StereoRectifier::load(const std::string& path, cv::Size image_size,
                                      const std::string& who) {
  const std::string where = who + ": calibration '" + path + "'";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(where + ": cannot open it (no such file)");
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(where + ": not an OpenCV YAML/XML file (" + e.what() + ")");
  }
  if (!fs.isOpened()) throw std::runtime_error(where + ": cannot open it");
  auto read = [&](const char* key) {
    cv::Mat m;
    fs[key] >> m;
    if (!m.empty()) m.convertTo(m, CV_64F);
    return m;
  };
  const cv::Mat M1 = read("M1"), D1 = read("D1"), M2 = read("M2"), D2 = read("D2");
  std::string missing;
  if (M1.rows != 3 || M1.cols != 3) missing += " M1 (3x3)";
  if (M2.rows != 3 || M2.cols != 3) missing += " M2 (3x3)";
  if (D1.empty()) missing += " D1";
  if (D2.empty()) missing += " D2";
  if (!missing.empty())
    throw std::runtime_error(where + ": lacks" + missing + " (expected the keys of OpenCV's "
                             "stereo_calib: M1 D1 M2 D2 and R1 R2 P1 P2, or R T)");
  int w = 0, h = 0;
  fs["image_width"] >> w;
  fs["image_height"] >> h;
  StereoRectifier r;
  r.size_ = (w > 0 && h > 0) ? cv::Size(w, h) : image_size;
  if (r.size_.width <= 0 || r.size_.height <= 0)
    throw std::runtime_error(where + ": no image_width/image_height and no image size to use");
  cv::Mat R1 = read("R1"), R2 = read("R2"), P1 = read("P1"), P2 = read("P2");
  const bool rectified = R1.rows == 3 && R1.cols == 3 && R2.rows == 3 && R2.cols == 3 &&
                         P1.rows == 3 && P1.cols == 4 && P2.rows == 3 && P2.cols == 4;
  if (!rectified) {
    const cv::Mat R = read("R"), T = read("T");
    if (R.empty() || T.total() != 3)
      throw std::runtime_error(where + ": has neither R1 R2 P1 P2 (3x3, 3x3, 3x4, 3x4) nor R T "
                               "(the right camera from the left) to compute them from");
    cv::Mat Q;
    cv::stereoRectify(M1, D1, M2, D2, r.size_, R, T.reshape(1, 3), R1, R2, P1, P2, Q,
                      cv::CALIB_ZERO_DISPARITY, 0);
  }
  r.camera_ = P1(cv::Rect(0, 0, 3, 3)).clone();
  // Already rectified images (no distortion, no rotation, P = M): nothing to remap.
  const cv::Mat eye = cv::Mat::eye(3, 3, CV_64F);
  const bool identity = cv::countNonZero(D1 != 0) == 0 && cv::countNonZero(D2 != 0) == 0 &&
                        cv::norm(R1, eye, cv::NORM_INF) < 1e-12 &&
                        cv::norm(R2, eye, cv::NORM_INF) < 1e-12 &&
                        cv::norm(P1(cv::Rect(0, 0, 3, 3)), M1, cv::NORM_INF) < 1e-9 &&
                        cv::norm(P2(cv::Rect(0, 0, 3, 3)), M2, cv::NORM_INF) < 1e-9;
  if (!identity) {
    cv::initUndistortRectifyMap(M1, D1, R1, P1, r.size_, CV_32FC1, r.map1x_, r.map1y_);
    cv::initUndistortRectifyMap(M2, D2, R2, P2, r.size_, CV_32FC1, r.map2x_, r.map2y_);
  }
  return r;
}

void StereoRectifier::rectify(const cv::Mat& left, const cv::Mat& right, cv::Mat& left_out,
                              cv::Mat& right_out) const {
  if (identity()) {
    left.copyTo(left_out);
    right.copyTo(right_out);
    return;
  }
  if (left.size() != size_ || right.size() != size_)
    throw std::runtime_error("images of " + std::to_string(left.cols) + "x" +
                             std::to_string(left.rows) + " but the calibration is for " +
                             std::to_string(size_.width) + "x" + std::to_string(size_.height));
  cv::remap(left, left_out, map1x_, map1y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(right, right_out, map2x_, map2y_, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
}

// --- interleaved frame → left/right ------------------------------------------------------------

StereoSplitter::StereoSplitter() { std::memset(&deinterlaced_, 0, sizeof deinterlaced_); }

StereoSplitter::~StereoSplitter() { std::free(deinterlaced_.image); }  // libdc1394 malloc'ed it

void StereoSplitter::split(dc1394video_frame_t& interleaved, bool left_is_first, BayerPattern bayer,
                           cv::Mat& left, cv::Mat& right) {
  if (interleaved.color_coding != DC1394_COLOR_CODING_MONO16 &&
      interleaved.color_coding != DC1394_COLOR_CODING_RAW16)
    throw std::runtime_error(std::string("a frame in ") + coding_name(interleaved.color_coding) +
                             ": expected MONO16 or RAW16 (two 8-bit images, pixel-interleaved)");
  const dc1394error_t e =
      dc1394_deinterlace_stereo_frames(&interleaved, &deinterlaced_, DC1394_STEREO_METHOD_INTERLACED);
  if (e != DC1394_SUCCESS)
    throw std::runtime_error(std::string("dc1394_deinterlace_stereo_frames: ") +
                             dc1394_error_get_string(e));
  const int w = int(deinterlaced_.size[0]), h = int(deinterlaced_.size[1] / 2);
  const cv::Mat first(h, w, CV_8UC1, deinterlaced_.image);
  const cv::Mat second(h, w, CV_8UC1, deinterlaced_.image + size_t(w) * h);
  const cv::Mat& l = left_is_first ? first : second;
  const cv::Mat& r = left_is_first ? second : first;
  auto color = [&](const cv::Mat& half, cv::Mat& out) {
    if (bayer == BayerPattern::none) {
      cv::cvtColor(half, out, cv::COLOR_GRAY2BGR);
      return;
    }
    rgb_.create(h, w, CV_8UC3);
    const dc1394error_t b = dc1394_bayer_decoding_8bit(half.data, rgb_.data, uint32_t(w), uint32_t(h),
                                                       filter_of(bayer), DC1394_BAYER_METHOD_HQLINEAR);
    if (b != DC1394_SUCCESS)
      throw std::runtime_error(std::string("dc1394_bayer_decoding_8bit (") + bayer_name(bayer) +
                               "): " + dc1394_error_get_string(b));
    cv::cvtColor(rgb_, out, cv::COLOR_RGB2BGR);
  };
  color(l, left);
  color(r, right);
}

// --- the camera --------------------------------------------------------------------------------

StereoCamera::StereoCamera(StereoCameraOptions options) : options_(std::move(options)) {}

StereoCamera::~StereoCamera() { close(); }

std::string StereoCamera::name() const {
  std::string s = "camera " + hex_guid(guid_);
  if (camera_ && camera_->vendor && camera_->model)
    s += std::string(" (") + camera_->vendor + " " + camera_->model + ")";
  return s;
}

void StereoCamera::fail(const std::string& what, dc1394error_t error) {
  const std::string who = name();
  close();
  throw Dc1394Error(options_.who + ": " + who + ": " + what + " (libdc1394: " +
                    dc1394_error_get_string(error) + ")");
}

void StereoCamera::open() {
  close();
  bus_ = dc1394_new();
  if (!bus_)
    throw Dc1394Error(options_.who + ": libdc1394 finds no IEEE 1394 support (dc1394_new failed); "
                      "check that the firewire-ohci kernel module is loaded and /dev/fw* exists "
                      "(docs/drivers.md)");
  dc1394camera_list_t* list = nullptr;
  const dc1394error_t e = dc1394_camera_enumerate(bus_, &list);
  if (e != DC1394_SUCCESS || !list || list->num == 0) {
    if (list) dc1394_camera_free_list(list);
    const std::string why = e != DC1394_SUCCESS ? std::string("libdc1394: ") + dc1394_error_get_string(e)
                                                : "libdc1394 enumerated none";
    close();
    throw Dc1394Error(options_.who + ": no IEEE 1394 camera found (" + why +
                      "); check the FireWire cable and the camera's power, that it shows in "
                      "dmesg, and the permissions of /dev/fw* (docs/drivers.md)");
  }
  uint64_t guid = list->ids[0].guid;
  if (options_.guid != 0) {
    std::string found;
    guid = 0;
    for (uint32_t k = 0; k < list->num; ++k) {
      if (list->ids[k].guid == options_.guid) guid = options_.guid;
      found += (found.empty() ? "" : ", ") + hex_guid(list->ids[k].guid);
    }
    if (guid == 0) {
      dc1394_camera_free_list(list);
      close();
      throw Dc1394Error(options_.who + ": no IEEE 1394 camera with GUID " + hex_guid(options_.guid) +
                        " (found " + found + "; guid 0 takes the first)");
    }
  }
  dc1394_camera_free_list(list);
  guid_ = guid;
  camera_ = dc1394_camera_new(bus_, guid);
  if (!camera_) {
    close();
    throw Dc1394Error(options_.who + ": camera " + hex_guid(guid) +
                      ": cannot be opened; check the permissions of /dev/fw* (docs/drivers.md)");
  }
  const auto mode = dc1394video_mode_t(DC1394_VIDEO_MODE_FORMAT7_0 + options_.format7_mode);
  dc1394video_modes_t modes;
  dc1394error_t err = dc1394_video_get_supported_modes(camera_, &modes);
  if (err != DC1394_SUCCESS) fail("cannot list its video modes", err);
  if (std::find(modes.modes, modes.modes + modes.num, mode) == modes.modes + modes.num)
    fail("has no Format7 mode " + std::to_string(options_.format7_mode), DC1394_INVALID_VIDEO_MODE);
  if ((err = dc1394_video_set_iso_speed(camera_, DC1394_ISO_SPEED_400)) != DC1394_SUCCESS)
    fail("cannot set the 400 Mb/s iso speed", err);
  if ((err = dc1394_video_set_mode(camera_, mode)) != DC1394_SUCCESS)
    fail("cannot select Format7 mode " + std::to_string(options_.format7_mode), err);
  uint32_t w = 0, h = 0, unit = 0, max_bytes = 0;
  if ((err = dc1394_format7_get_max_image_size(camera_, mode, &w, &h)) != DC1394_SUCCESS)
    fail("cannot read the Format7 image size", err);
  if ((err = dc1394_format7_get_packet_parameters(camera_, mode, &unit, &max_bytes)) != DC1394_SUCCESS)
    fail("cannot read the Format7 packet sizes", err);
  // The frame rate of a Format7 mode is set by the packet size: 8000 packets per second.
  const double packets_per_frame = 8000.0 / std::max(0.1, options_.fps);
  const double frame_bytes = double(w) * h * 2;
  uint32_t packet = uint32_t(std::ceil(frame_bytes / packets_per_frame));
  unit = std::max<uint32_t>(unit, 1);
  packet = (packet + unit - 1) / unit * unit;
  packet = std::clamp(packet, unit, std::max(unit, max_bytes));
  const dc1394color_coding_t coding =
      options_.raw16 ? DC1394_COLOR_CODING_RAW16 : DC1394_COLOR_CODING_MONO16;
  if ((err = dc1394_format7_set_roi(camera_, mode, coding, int32_t(packet), 0, 0, int32_t(w),
                                    int32_t(h))) != DC1394_SUCCESS)
    fail(std::string("cannot set Format7 ") + std::to_string(w) + "x" + std::to_string(h) + " " +
             coding_name(coding) + " with " + std::to_string(packet) + "-byte packets",
         err);
  if ((err = dc1394_capture_setup(camera_, uint32_t(std::max(2, options_.dma_buffers)),
                                  DC1394_CAPTURE_FLAGS_DEFAULT)) != DC1394_SUCCESS)
    fail("cannot set up capture (is another program using the camera?)", err);
  capturing_ = true;
  if ((err = dc1394_video_set_transmission(camera_, DC1394_ON)) != DC1394_SUCCESS)
    fail("cannot start transmission", err);
}

void StereoCamera::close() {
  if (camera_) {
    if (capturing_) {
      dc1394_video_set_transmission(camera_, DC1394_OFF);
      dc1394_capture_stop(camera_);
    }
    dc1394_camera_free(camera_);
  }
  camera_ = nullptr;
  capturing_ = false;
  if (bus_) dc1394_free(bus_);
  bus_ = nullptr;
}

dc1394video_frame_t* StereoCamera::next(std::chrono::milliseconds timeout) {
  if (!camera_) return nullptr;
  pollfd p{dc1394_capture_get_fileno(camera_), POLLIN, 0};
  const int n = ::poll(&p, 1, int(timeout.count()));
  if (n == 0 || (n < 0 && errno == EINTR)) return nullptr;
  if (n < 0) fail(std::string("waiting for a frame: ") + std::strerror(errno), DC1394_FAILURE);
  dc1394video_frame_t* frame = nullptr;
  const dc1394error_t err = dc1394_capture_dequeue(camera_, DC1394_CAPTURE_POLICY_POLL, &frame);
  if (err != DC1394_SUCCESS) fail("cannot dequeue a frame", err);
  return frame;
}

void StereoCamera::release(dc1394video_frame_t* frame) {
  if (camera_ && frame) dc1394_capture_enqueue(camera_, frame);
}

bool StereoCamera::corrupt(dc1394video_frame_t* frame) {
  return camera_ && frame && dc1394_capture_is_frame_corrupt(camera_, frame) == DC1394_TRUE;
}

BayerPattern StereoCamera::bayer_tile() {
  uint32_t value = 0;
  if (!camera_ || dc1394_get_control_register(camera_, kBayerTileRegister, &value) != DC1394_SUCCESS)
    return BayerPattern::none;
  const std::string tile = {char(value >> 24), char(value >> 16), char(value >> 8), char(value)};
  return parse_bayer(tile).value_or(BayerPattern::none);
}

}  // namespace saccade::device
