// Audio capture from an ALSA PCM device (an Asus Xtion's two microphones are a USB audio
// device; OpenNI2 has no audio): opened by name ("hw:1,0", "plughw:CARD=Device"), read by a
// thread in periods of interleaved signed 16-bit samples, converted to float, stamped with the
// caller's clock at reception and queued for the node. A device that goes away is reopened with
// bounded exponential backoff; the thread logs once per state change.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

typedef struct _snd_pcm snd_pcm_t;

namespace saccade::device {

// A clock in ns (the nodes pass the steady clock, the host clock of live runs) and the node's
// log (SACCADE_LOG_* levels).
using HostClock = std::function<int64_t()>;
using HostLog = std::function<void(int32_t level, const std::string& message)>;

// An ALSA device that cannot be opened or configured; the message is one line naming the
// device, ALSA's reason (snd_strerror) and what to check.
struct AlsaError : std::runtime_error {
  using runtime_error::runtime_error;
};

struct AlsaOptions {
  std::string device;          // ALSA PCM name
  unsigned rate = 44100;       // requested; the device may give a near one (rate())
  unsigned channels = 2;
  unsigned period_ms = 10;     // one read per period
  int64_t latency_ns = 0;      // subtracted from the reception time
  double max_queued_s = 1.0;   // older samples are dropped (and counted) beyond this
  std::string who;             // message prefix, e.g. "saccade.drivers.xtion: backend 'device'"
};

class AlsaCapture {
 public:
  AlsaCapture(AlsaOptions options, HostClock clock, HostLog log);
  ~AlsaCapture();
  AlsaCapture(const AlsaCapture&) = delete;
  AlsaCapture& operator=(const AlsaCapture&) = delete;

  // Opens and configures the device (throws AlsaError) and starts the reader thread. [main]
  void start();
  // Ends the thread (within one wait of ~100 ms) and closes the device. [main]
  void stop();

  // Moves every queued sample, oldest first, into `samples` (interleaved floats in [-1, 1));
  // `frames` is their count per channel and `timestamp_ns` the time of the first (the clock
  // at reception, minus the buffering and the latency). False when nothing is queued. [any-thread]
  bool take(std::vector<float>& samples, uint32_t& frames, int64_t& timestamp_ns);

  unsigned rate() const { return rate_; }          // as negotiated with the device
  unsigned channels() const { return options_.channels; }
  bool connected() const { return connected_; }

  struct Counts {
    uint64_t frames = 0;      // sample frames received
    uint64_t overruns = 0;    // the device's buffer overflowed (samples lost in the device)
    uint64_t dropped = 0;     // sample frames dropped from a full queue
    uint64_t reconnects = 0;  // reopened after the device went away
  };
  Counts counts() const;

 private:
  void open_pcm();  // throws AlsaError
  void close_pcm();
  void run();
  [[noreturn]] void fail(const std::string& what, int error_code) const;
  void lose(const std::string& reason);

  AlsaOptions options_;
  HostClock clock_;
  HostLog log_;
  snd_pcm_t* pcm_ = nullptr;
  unsigned rate_ = 0;
  unsigned long period_frames_ = 0;
  std::vector<int16_t> period_;

  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> connected_{false};

  mutable std::mutex mutex_;  // guards queued_*
  std::vector<float> queued_;
  int64_t queued_first_ns_ = 0;
  int64_t next_expected_ns_ = 0;  // where the queue's end is in time (to stamp appended blocks)

  std::atomic<uint64_t> frames_{0}, overruns_{0}, dropped_{0}, reconnects_{0};
};

}  // namespace saccade::device
