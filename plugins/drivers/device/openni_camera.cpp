// OpenNI2 RGB-D capture: opening a device by URI (or the first one, or an .oni recording),
// choosing the color and depth modes among those the sensors list, registration, frame sync
// and playback settings, the reader thread that pairs frames by device timestamp, and the
// reconnection. See openni_camera.hpp.
#include "openni_camera.hpp"

#include "byte_link.hpp"  // Backoff
#include "steady_clock.hpp"

#include <saccade/saccade.h>

#include <OpenNI.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <chrono>
#include <cstdlib>
#include <filesystem>

namespace saccade::device {

namespace {

constexpr int kWaitMs = 100;  // longest wait of the thread: bounds how long stop() takes

// OpenNI2 is one library-wide context, initialized by the first camera and kept for the life
// of the process: its shutdown unloads the drivers it loaded, whose start-up allocations are
// then lost (LeakSanitizer reports them), and a later start would load them all again.
std::mutex g_openni_mutex;
bool g_openni_ready = false;

std::string extended_error() {
  const char* e = openni::OpenNI::getExtendedError();
  // One line: its tabs and line breaks become spaces, runs of them one.
  std::string s;
  for (const char* c = e ? e : ""; *c; ++c) {
    const bool space = *c == ' ' || *c == '\t' || *c == '\n' || *c == '\r';
    if (space && (s.empty() || s.back() == ' ')) continue;
    s += space ? ' ' : *c;
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "no further detail" : s;
}

bool is_recording(const std::string& uri) {
  if (uri.size() < 4) return false;
  std::string tail = uri.substr(uri.size() - 4);
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return tail == ".oni";
}

const char* format_name(openni::PixelFormat f) {
  switch (f) {
    case openni::PIXEL_FORMAT_DEPTH_1_MM: return "DEPTH_1_MM";
    case openni::PIXEL_FORMAT_DEPTH_100_UM: return "DEPTH_100_UM";
    case openni::PIXEL_FORMAT_SHIFT_9_2: return "SHIFT_9_2";
    case openni::PIXEL_FORMAT_SHIFT_9_3: return "SHIFT_9_3";
    case openni::PIXEL_FORMAT_RGB888: return "RGB888";
    case openni::PIXEL_FORMAT_YUV422: return "YUV422";
    case openni::PIXEL_FORMAT_GRAY8: return "GRAY8";
    case openni::PIXEL_FORMAT_GRAY16: return "GRAY16";
    case openni::PIXEL_FORMAT_JPEG: return "JPEG";
    case openni::PIXEL_FORMAT_YUYV: return "YUYV";
  }
  return "?";
}

std::string mode_text(const openni::VideoMode& m) {
  return std::to_string(m.getResolutionX()) + "x" + std::to_string(m.getResolutionY()) + " " +
         format_name(m.getPixelFormat()) + " at " + std::to_string(m.getFps()) + " fps";
}


}  // namespace

struct OpenNiCamera::Impl {
  openni::Device device;
  openni::VideoStream color, depth;
  bool open = false, file = false, has_color = false, has_depth = false;
  int color_frames_in_file = 0, depth_frames_in_file = 0;  // 0 = unknown
  int color_read = 0, depth_read = 0;
  uint64_t half_period_us = 16667;
  int mismatches_in_a_row = 0;  // pairs refused by device timestamp since the last match
  int64_t last_frame_ns = 0;  // steady clock
};

OpenNiCamera::OpenNiCamera(RgbdOptions options, HostClock clock, HostLog log)
    : options_(std::move(options)), clock_(std::move(clock)), log_(std::move(log)),
      impl_(std::make_unique<Impl>()) {
  if (!log_) log_ = [](int32_t, const std::string&) {};
  impl_->file = is_recording(options_.uri);
}

OpenNiCamera::~OpenNiCamera() { stop(); }

bool OpenNiCamera::is_file() const { return impl_->file; }

void OpenNiCamera::open_device() {
  Impl& d = *impl_;
  const std::string& uri = options_.uri;
  if (d.file) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(uri, ec))
      throw OpenNiError(options_.who + ": recording '" + uri + "': no such file");
  }
  if (d.device.open(uri.empty() ? openni::ANY_DEVICE : uri.c_str()) != openni::STATUS_OK) {
    const std::string why = extended_error();
    if (d.file)
      throw OpenNiError(options_.who + ": recording '" + uri +
                        "': OpenNI2's file device cannot open it (OpenNI2: " + why + ")");
    if (uri.empty())
      throw OpenNiError(options_.who + ": no OpenNI2 device found (OpenNI2: " + why +
                        "); check the USB cable, that the Xtion shows in lsusb, and the udev "
                        "rule (docs/drivers.md)");
    throw OpenNiError(options_.who + ": OpenNI2 device '" + uri + "' cannot be opened (OpenNI2: " +
                      why + "); check the URI (empty = the first device), the USB cable, that "
                            "the Xtion shows in lsusb, and the udev rule (docs/drivers.md)");
  }
  const std::string name = d.file ? "recording '" + uri + "'"
                                  : "OpenNI2 device '" + std::string(d.device.getDeviceInfo().getUri()) + "'";
  auto fail = [&](const std::string& what) {
    close_device();
    throw OpenNiError(options_.who + ": " + name + ": " + what);
  };

  // One stream per sensor the device has, at the configured mode (a recording plays as recorded).
  auto setup = [&](openni::SensorType type, openni::VideoStream& stream, openni::PixelFormat want,
                   const char* kind) -> bool {
    if (!d.device.hasSensor(type)) return false;
    if (stream.create(d.device, type) != openni::STATUS_OK)
      fail(std::string("cannot create the ") + kind + " stream (OpenNI2: " + extended_error() + ")");
    if (d.file) return true;
    const openni::SensorInfo& info = stream.getSensorInfo();
    const auto& modes = info.getSupportedVideoModes();
    const openni::VideoMode* chosen = nullptr;
    std::string offered;
    for (int k = 0; k < modes.getSize(); ++k) {
      const openni::VideoMode& m = modes[k];
      offered += (offered.empty() ? "" : ", ") + mode_text(m);
      if (m.getResolutionX() == options_.width && m.getResolutionY() == options_.height &&
          m.getFps() == options_.fps && m.getPixelFormat() == want && !chosen)
        chosen = &m;
    }
    if (!chosen)
      fail(std::string("no ") + kind + " mode " + std::to_string(options_.width) + "x" +
           std::to_string(options_.height) + " " + format_name(want) + " at " +
           std::to_string(options_.fps) + " fps (it offers " + offered +
           "); set resolution and fps to one of them");
    const openni::VideoMode current = stream.getVideoMode();
    const bool same = current.getResolutionX() == chosen->getResolutionX() &&
                      current.getResolutionY() == chosen->getResolutionY() &&
                      current.getFps() == chosen->getFps() &&
                      current.getPixelFormat() == chosen->getPixelFormat();
    if (!same && stream.setVideoMode(*chosen) != openni::STATUS_OK)
      fail(std::string("cannot set the ") + kind + " mode " + mode_text(*chosen) + " (OpenNI2: " +
           extended_error() + ")");
    stream.setMirroringEnabled(false);  // OpenNI2 may mirror by default; the model is unmirrored
    return true;
  };
  d.has_color = setup(openni::SENSOR_COLOR, d.color, openni::PIXEL_FORMAT_RGB888, "color");
  d.has_depth = setup(openni::SENSOR_DEPTH, d.depth, openni::PIXEL_FORMAT_DEPTH_1_MM, "depth");
  if (!d.has_color && !d.has_depth) fail("neither a color nor a depth stream");

  if (d.has_color && d.has_depth && !d.file) {
    if (options_.registration) {
      if (!d.device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
        log_(SACCADE_LOG_WARNING, options_.who + ": " + name +
                                      " cannot register depth to color: depth pixels are not "
                                      "aligned with color ones");
      else if (d.device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR) !=
               openni::STATUS_OK)
        log_(SACCADE_LOG_WARNING, options_.who + ": " + name +
                                      ": depth-to-color registration refused (OpenNI2: " +
                                      extended_error() + ")");
    } else {
      d.device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_OFF);
    }
  }
  if (d.has_color && d.has_depth && d.device.setDepthColorSyncEnabled(options_.sync) != openni::STATUS_OK &&
      !d.file)
    log_(SACCADE_LOG_WARNING, options_.who + ": " + name + ": frame sync " +
                                  (options_.sync ? "on" : "off") + " refused (OpenNI2: " +
                                  extended_error() + "); pairs are matched by timestamp");
  d.color_frames_in_file = d.depth_frames_in_file = 0;
  if (d.file) {
    if (openni::PlaybackControl* playback = d.device.getPlaybackControl()) {
      playback->setRepeatEnabled(options_.loop);
      playback->setSpeed(float(options_.playback_speed));
      if (d.has_color) d.color_frames_in_file = playback->getNumberOfFrames(d.color);
      if (d.has_depth) d.depth_frames_in_file = playback->getNumberOfFrames(d.depth);
    }
  }
  if (d.has_color && d.color.start() != openni::STATUS_OK)
    fail("cannot start the color stream (OpenNI2: " + extended_error() + ")");
  if (d.has_depth && d.depth.start() != openni::STATUS_OK)
    fail("cannot start the depth stream (OpenNI2: " + extended_error() + ")");
  const int fps = d.has_color ? d.color.getVideoMode().getFps() : d.depth.getVideoMode().getFps();
  d.half_period_us = uint64_t(500000 / std::max(1, fps));
  d.mismatches_in_a_row = 0;
  d.color_read = d.depth_read = 0;
  d.last_frame_ns = steady_now_ns();
  have_color_ = have_depth_ = false;
  d.open = true;
}

void OpenNiCamera::close_device() {
  Impl& d = *impl_;
  const bool started = d.color.isValid() || d.depth.isValid();
  d.color.stop();
  d.depth.stop();
  // A driver's own thread may still be finishing a frame after stop (OpenNI2's Dummy test
  // driver checks its stop flag only every 33 ms): let it, before the stream is destroyed.
  if (started) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  d.color.destroy();
  d.depth.destroy();
  d.device.close();
  d.open = false;
}

void OpenNiCamera::start() {
  if (thread_.joinable()) return;
  {
    std::lock_guard lock(g_openni_mutex);
    if (!g_openni_ready && openni::OpenNI::initialize() != openni::STATUS_OK)
      throw OpenNiError(options_.who + ": OpenNI2 cannot initialize (OpenNI2: " + extended_error() +
                        "); check that its drivers are installed (Debian: libopenni2-0, "
                        "OpenNI2/Drivers beside libOpenNI2.so)");
    g_openni_ready = true;
  }
  try {
    open_device();
  } catch (...) {
    stop();
    throw;
  }
  connected_ = true;
  stop_ = false;
  end_ = false;
  thread_ = std::thread([this] { run(); });
}

void OpenNiCamera::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  if (impl_->open) close_device();
  connected_ = false;
}

void OpenNiCamera::lose(const std::string& reason) {
  close_device();
  connected_ = false;
  log_(SACCADE_LOG_WARNING,
         options_.who + ": OpenNI2 device '" + (options_.uri.empty() ? "(first found)" : options_.uri) +
             "' lost (" + reason + "); no frames until it is back, retrying");
}

void OpenNiCamera::push_pair() {
  int64_t rx = std::max(have_color_ ? color_rx_ : 0, have_depth_ ? depth_rx_ : 0);
  pending_.timestamp_ns = std::max(rx - options_.latency_ns, last_ts_ + 1);
  last_ts_ = pending_.timestamp_ns;
  pending_.device_us = std::max(have_color_ ? color_us_ : 0, have_depth_ ? depth_us_ : 0);
  if (!have_color_) pending_.color.release();
  if (!have_depth_) pending_.depth.release();
  have_color_ = have_depth_ = false;
  std::lock_guard lock(mutex_);
  while (queue_.size() >= std::max<size_t>(1, options_.queue)) {
    spare_.push_back(std::move(queue_.front()));
    queue_.pop_front();
    ++dropped_;
  }
  RgbdFrame slot;
  if (!spare_.empty()) {
    slot = std::move(spare_.front());
    spare_.pop_front();
  }
  std::swap(slot, pending_);  // pending_ gets reused buffers
  queue_.push_back(std::move(slot));
  ++frames_;
}

void OpenNiCamera::run() {
  Impl& d = *impl_;
  Backoff backoff;
  int64_t next_attempt = 0;
  int bad_in_a_row = 0;
  while (!stop_) {
    if (!d.open) {
      const int64_t now = steady_now_ns();
      if (now < next_attempt) {
        std::this_thread::sleep_for(
            std::chrono::nanoseconds(std::min<int64_t>(next_attempt - now, kWaitMs * 1000000LL)));
        continue;
      }
      try {
        open_device();
        connected_ = true;
        ++reconnects_;
        backoff.reset();
        bad_in_a_row = 0;
        log_(SACCADE_LOG_INFO, options_.who + ": OpenNI2 device '" +
                                     std::string(d.device.getDeviceInfo().getUri()) + "' is back");
      } catch (const OpenNiError&) {
        next_attempt = steady_now_ns() + std::chrono::nanoseconds(backoff.next()).count();
      }
      continue;
    }
    openni::VideoStream* streams[2];
    bool is_color[2];
    int n = 0;
    if (d.has_color) streams[n] = &d.color, is_color[n++] = true;
    if (d.has_depth) streams[n] = &d.depth, is_color[n++] = false;
    int ready = -1;
    const openni::Status rc = openni::OpenNI::waitForAnyStream(streams, n, &ready, kWaitMs);
    const int64_t now = steady_now_ns();
    if (rc == openni::STATUS_TIME_OUT || (rc == openni::STATUS_OK && ready < 0)) {
      const bool all_read = (!d.has_color || (d.color_frames_in_file > 0 && d.color_read >= d.color_frames_in_file)) &&
                            (!d.has_depth || (d.depth_frames_in_file > 0 && d.depth_read >= d.depth_frames_in_file));
      const bool silent = double(now - d.last_frame_ns) > options_.silence_s * 1e9;
      if (d.file && !options_.loop && (all_read || silent)) {
        // A player that falls silent before the end: say so, or the run just ends short.
        if (!all_read) {
          char wait[32];
          std::snprintf(wait, sizeof wait, "%g", options_.silence_s);
          log_(SACCADE_LOG_WARNING,
               options_.who + ": recording '" + options_.uri + "' gave no frame for " + wait +
                   " s after " +
                   std::to_string(d.color_read) + " of " + std::to_string(d.color_frames_in_file) +
                   " color and " + std::to_string(d.depth_read) + " of " +
                   std::to_string(d.depth_frames_in_file) +
                   " depth frames (OpenNI2's player stopped): ending it there");
        }
        if (have_color_ || have_depth_) ++unpaired_;
        have_color_ = have_depth_ = false;
        end_ = true;
        close_device();
        return;
      }
      if (!d.file && silent) {
        lose("no frame for " + std::to_string(options_.silence_s) + " s");
        next_attempt = now + std::chrono::nanoseconds(backoff.next()).count();
      }
      continue;
    }
    if (rc != openni::STATUS_OK) {
      lose("waiting for frames: " + extended_error());
      next_attempt = now + std::chrono::nanoseconds(backoff.next()).count();
      continue;
    }
    const bool color = is_color[ready];
    openni::VideoFrameRef frame;
    if (streams[ready]->readFrame(&frame) != openni::STATUS_OK || !frame.isValid()) {
      ++bad_;
      if (++bad_in_a_row >= 10) {
        lose("10 frames in a row could not be read: " + extended_error());
        next_attempt = now + std::chrono::nanoseconds(backoff.next()).count();
      }
      continue;
    }
    const int64_t received = clock_();
    d.last_frame_ns = now;
    (color ? d.color_read : d.depth_read)++;
    const int w = frame.getWidth(), h = frame.getHeight(), stride = frame.getStrideInBytes();
    const openni::PixelFormat format = frame.getVideoMode().getPixelFormat();
    const int bytes = color ? 3 : 2;
    const bool format_ok = color ? format == openni::PIXEL_FORMAT_RGB888
                                 : (format == openni::PIXEL_FORMAT_DEPTH_1_MM ||
                                    format == openni::PIXEL_FORMAT_DEPTH_100_UM);
    if (!format_ok || w <= 0 || h <= 0 || stride < w * bytes ||
        int64_t(frame.getDataSize()) < int64_t(stride) * (h - 1) + int64_t(w) * bytes || !frame.getData()) {
      ++bad_;
      ++bad_in_a_row;
      continue;
    }
    bad_in_a_row = 0;
    void* data = const_cast<void*>(frame.getData());
    // A frame replacing one still waiting for its partner: that one had none.
    if (color ? have_color_ : have_depth_) ++unpaired_;
    if (color) {
      cv::cvtColor(cv::Mat(h, w, CV_8UC3, data, size_t(stride)), pending_.color, cv::COLOR_RGB2BGR);
      have_color_ = true, color_us_ = frame.getTimestamp(), color_rx_ = received;
    } else {
      const cv::Mat src(h, w, CV_16UC1, data, size_t(stride));
      if (format == openni::PIXEL_FORMAT_DEPTH_100_UM)
        src.convertTo(pending_.depth, CV_16U, 0.1);
      else
        src.copyTo(pending_.depth);
      have_depth_ = true, depth_us_ = frame.getTimestamp(), depth_rx_ = received;
    }
    if (d.has_color && d.has_depth) {
      if (!have_color_ || !have_depth_) continue;
      // By the device's timestamps; when those never agree (streams whose clocks are offset by
      // whole frames: then no frame would ever find its partner), by the time of arrival.
      const bool by_arrival = d.mismatches_in_a_row >= 8;
      const int64_t a = by_arrival ? color_rx_ / 1000 : int64_t(color_us_);
      const int64_t b = by_arrival ? depth_rx_ / 1000 : int64_t(depth_us_);
      if (uint64_t(std::llabs(a - b)) > d.half_period_us) {  // the older one has no partner
        ++unpaired_;
        (a < b ? have_color_ : have_depth_) = false;
        if (++d.mismatches_in_a_row == 8)
          log_(SACCADE_LOG_WARNING, options_.who + ": the color and depth timestamps of " +
                                        (options_.uri.empty() ? "the device" : "'" + options_.uri + "'") +
                                        " never agree (" + std::to_string(std::llabs(a - b) / 1000) +
                                        " ms apart): pairing them by time of arrival");
        continue;
      }
      if (!by_arrival) d.mismatches_in_a_row = 0;
    }
    push_pair();
  }
}

OpenNiCamera::Next OpenNiCamera::pop(RgbdFrame& out) {
  std::lock_guard lock(mutex_);
  if (queue_.empty()) return end_ ? Next::end : Next::none;
  std::swap(out, queue_.front());
  spare_.push_back(std::move(queue_.front()));
  queue_.pop_front();
  return Next::frame;
}

OpenNiCamera::Counts OpenNiCamera::counts() const {
  return Counts{frames_.load(), dropped_.load(), unpaired_.load(), bad_.load(), reconnects_.load()};
}

}  // namespace saccade::device
