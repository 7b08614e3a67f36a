// An RGB-D camera through OpenNI2 (Asus Xtion, PrimeSense Carmine, or an .oni recording
// through OpenNI2's own file device): color and depth streams at the configured mode,
// depth-to-color registration and frame sync, read by a thread that pairs color with depth
// and queues the pairs, stamped with the caller's clock at reception. A device that goes silent or
// fails is closed and reopened with bounded exponential backoff; the thread logs once per state
// change. stop() ends the thread within one wait (waitForAnyStream with a timeout).
#pragma once

#include "alsa_capture.hpp"  // HostClock, HostLog

#include <opencv2/core.hpp>

#include <atomic>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

namespace saccade::device {

// A device or recording that cannot be opened or set up: one line naming it, OpenNI2's own
// extended error and what to check.
struct OpenNiError : std::runtime_error {
  using runtime_error::runtime_error;
};

struct RgbdOptions {
  std::string uri;             // "" = the first device; a path ending in .oni = a recording
  int width = 640, height = 480, fps = 30;
  bool registration = true;    // depth registered to color by the device
  bool sync = true;            // depth/color frame sync
  bool loop = false;           // recordings: start again after the last frame
  double playback_speed = 1;   // recordings: 1 = as recorded, 0 = as fast as possible
  int64_t latency_ns = 0;      // subtracted from the reception time
  double silence_s = 2.0;      // a live device without a frame for this long is reopened
  size_t queue = 4;            // pairs kept for the node; older ones are dropped (and counted)
  std::string who;             // message prefix, e.g. "saccade.drivers.xtion: backend 'device'"
};

// One color/depth pair. Color BGR8, depth CV_16UC1 in millimetres (0 = no reading); either may
// be empty when the device has no such stream.
struct RgbdFrame {
  cv::Mat color, depth;
  int64_t timestamp_ns = 0;  // the clock when the pair was complete, minus the latency
  uint64_t device_us = 0;    // the device's own timestamp of the later frame
};

class OpenNiCamera {
 public:
  OpenNiCamera(RgbdOptions options, HostClock clock, HostLog log);
  ~OpenNiCamera();
  OpenNiCamera(const OpenNiCamera&) = delete;
  OpenNiCamera& operator=(const OpenNiCamera&) = delete;

  // Opens the device and starts its streams (throws OpenNiError), then the reader thread. [main]
  void start();
  // Ends the thread and closes the device. [main]
  void stop();

  enum class Next { frame, none, end };
  // The oldest queued pair (swapped into `out`, whose buffers are reused), none yet, or the end
  // of a recording that does not loop. [any-thread]
  Next pop(RgbdFrame& out);

  bool connected() const { return connected_; }
  bool is_file() const;

  struct Counts {
    uint64_t frames = 0;      // pairs queued
    uint64_t dropped = 0;     // pairs dropped from a full queue (the node fell behind)
    uint64_t unpaired = 0;    // frames without a partner of the other stream in time
    uint64_t bad = 0;         // frames of the wrong size or format, or that could not be read
    uint64_t reconnects = 0;  // reopened after the device went away
  };
  Counts counts() const;

 private:
  struct Impl;  // the OpenNI2 objects (OpenNI.h stays out of this header)
  void open_device();  // throws OpenNiError
  void close_device();
  void run();
  void lose(const std::string& reason);
  void push_pair();

  RgbdOptions options_;
  HostClock clock_;
  HostLog log_;
  std::unique_ptr<Impl> impl_;

  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> connected_{false};
  std::atomic<bool> end_{false};

  // The frames waiting for a partner (thread only).
  RgbdFrame pending_;
  bool have_color_ = false, have_depth_ = false;
  uint64_t color_us_ = 0, depth_us_ = 0;
  int64_t color_rx_ = 0, depth_rx_ = 0;
  int64_t last_ts_ = 0;

  mutable std::mutex mutex_;  // guards queue_ and spare_
  std::deque<RgbdFrame> queue_;
  std::deque<RgbdFrame> spare_;  // buffers to reuse

  std::atomic<uint64_t> frames_{0}, dropped_{0}, unpaired_{0}, bad_{0}, reconnects_{0};
};

}  // namespace saccade::device
