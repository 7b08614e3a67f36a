// ALSA capture: the PCM set-up (interleaved S16_LE, the channel count, a rate near the
// requested one, 10 ms periods in a buffer of about half a second), the reader thread with its
// reconnection and the time-stamped sample queue. See alsa_capture.hpp.
#include "alsa_capture.hpp"

#include "byte_link.hpp"

#include <saccade/saccade.h>

#include <alsa/asoundlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace saccade::device {

namespace {
constexpr int kWaitMs = 100;  // longest wait of the thread: bounds how long stop() takes
}  // namespace

AlsaCapture::AlsaCapture(AlsaOptions options, HostClock clock, HostLog log)
    : options_(std::move(options)), clock_(std::move(clock)), log_(std::move(log)) {
  if (!log_) log_ = [](int32_t, const std::string&) {};
}

AlsaCapture::~AlsaCapture() { stop(); }

void AlsaCapture::fail(const std::string& what, int error_code) const {
  throw AlsaError(options_.who + ": ALSA device '" + options_.device + "': " + what +
                  (error_code < 0 ? std::string(": ") + snd_strerror(error_code) : std::string()) +
                  " (arecord -l lists the capture devices)");
}

void AlsaCapture::open_pcm() {
  snd_pcm_t* pcm = nullptr;
  int rc = snd_pcm_open(&pcm, options_.device.c_str(), SND_PCM_STREAM_CAPTURE, SND_PCM_NONBLOCK);
  if (rc < 0) {
    throw AlsaError(options_.who + ": ALSA device '" + options_.device + "': " + snd_strerror(rc) +
                    " (arecord -l lists the capture devices)");
  }
  pcm_ = pcm;
  snd_pcm_hw_params_t* hw = nullptr;
  snd_pcm_hw_params_malloc(&hw);
  struct FreeParams {
    snd_pcm_hw_params_t* p;
    ~FreeParams() { snd_pcm_hw_params_free(p); }
  } free_params{hw};
  auto check = [&](int code, const std::string& what) {
    if (code < 0) {
      close_pcm();
      fail(what, code);
    }
  };
  check(snd_pcm_hw_params_any(pcm_, hw), "no capture configuration");
  check(snd_pcm_hw_params_set_access(pcm_, hw, SND_PCM_ACCESS_RW_INTERLEAVED),
        "no interleaved access");
  check(snd_pcm_hw_params_set_format(pcm_, hw, SND_PCM_FORMAT_S16_LE),
        "no signed 16-bit little-endian samples (a plughw: name converts)");
  if (snd_pcm_hw_params_set_channels(pcm_, hw, options_.channels) < 0) {
    unsigned lo = 0, hi = 0;
    snd_pcm_hw_params_get_channels_min(hw, &lo);
    snd_pcm_hw_params_get_channels_max(hw, &hi);
    close_pcm();
    fail("cannot capture " + std::to_string(options_.channels) + " channels (it offers " +
             std::to_string(lo) + " to " + std::to_string(hi) + "; a plughw: name converts)",
         0);
  }
  unsigned rate = options_.rate;
  check(snd_pcm_hw_params_set_rate_near(pcm_, hw, &rate, nullptr),
        "no sample rate near " + std::to_string(options_.rate) + " Hz");
  snd_pcm_uframes_t period = std::max<snd_pcm_uframes_t>(16, rate * options_.period_ms / 1000);
  check(snd_pcm_hw_params_set_period_size_near(pcm_, hw, &period, nullptr),
        "no period of " + std::to_string(period) + " frames");
  snd_pcm_uframes_t buffer = std::max<snd_pcm_uframes_t>(4 * period, rate / 2);
  check(snd_pcm_hw_params_set_buffer_size_near(pcm_, hw, &buffer), "no buffer size");
  check(snd_pcm_hw_params(pcm_, hw), "cannot apply the configuration");
  check(snd_pcm_prepare(pcm_), "cannot prepare capture");
  check(snd_pcm_start(pcm_), "cannot start capture");
  rate_ = rate;
  period_frames_ = period;
  period_.resize(size_t(period) * options_.channels);
}

void AlsaCapture::close_pcm() {
  if (pcm_) snd_pcm_close(pcm_);
  pcm_ = nullptr;
}

void AlsaCapture::start() {
  if (thread_.joinable()) return;
  open_pcm();
  connected_ = true;
  stop_ = false;
  next_expected_ns_ = 0;
  thread_ = std::thread([this] { run(); });
}

void AlsaCapture::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
  close_pcm();
  connected_ = false;
}

void AlsaCapture::lose(const std::string& reason) {
  close_pcm();
  connected_ = false;
  log_(SACCADE_LOG_WARNING, options_.who + ": ALSA device '" + options_.device + "' lost (" +
                                  reason + "); no audio until it is back, retrying");
}

void AlsaCapture::run() {
  Backoff backoff;
  auto next_attempt = std::chrono::steady_clock::now();
  while (!stop_) {
    if (!pcm_) {
      const auto now = std::chrono::steady_clock::now();
      if (now < next_attempt) {
        std::this_thread::sleep_for(
            std::min<std::chrono::steady_clock::duration>(next_attempt - now,
                                                          std::chrono::milliseconds(kWaitMs)));
        continue;
      }
      try {
        open_pcm();
        connected_ = true;
        ++reconnects_;
        backoff.reset();
        log_(SACCADE_LOG_INFO, options_.who + ": ALSA device '" + options_.device +
                                     "' is back at " + std::to_string(rate_) + " Hz");
      } catch (const AlsaError&) {
        next_attempt = std::chrono::steady_clock::now() + backoff.next();
      }
      continue;
    }
    int rc = snd_pcm_wait(pcm_, kWaitMs);
    if (rc == 0) continue;  // nothing within the wait: look at stop_ again
    if (rc < 0) {
      // Overrun (-EPIPE) or suspend (-ESTRPIPE) are recovered; anything else means it is gone.
      if (rc == -EPIPE) ++overruns_;
      if (snd_pcm_recover(pcm_, rc, 1) < 0) {
        lose(snd_strerror(rc));
        next_attempt = std::chrono::steady_clock::now() + backoff.next();
      } else {
        snd_pcm_start(pcm_);
      }
      continue;
    }
    const snd_pcm_sframes_t got = snd_pcm_readi(pcm_, period_.data(), period_frames_);
    if (got == -EAGAIN) continue;
    if (got < 0) {
      if (got == -EPIPE) ++overruns_;
      if (snd_pcm_recover(pcm_, int(got), 1) < 0) {
        lose(snd_strerror(int(got)));
        next_attempt = std::chrono::steady_clock::now() + backoff.next();
      } else {
        snd_pcm_start(pcm_);
      }
      continue;
    }
    if (got == 0) continue;
    // The first sample of this block was captured (got + still buffered) frames ago.
    snd_pcm_sframes_t buffered = 0;
    if (snd_pcm_delay(pcm_, &buffered) < 0 || buffered < 0) buffered = 0;
    const int64_t received = clock_();
    const int64_t block_ns = int64_t(std::llround(double(got) * 1e9 / rate_));
    const int64_t first_ns = received - int64_t(std::llround(double(got + buffered) * 1e9 / rate_)) -
                             options_.latency_ns;
    frames_ += uint64_t(got);
    const size_t values = size_t(got) * options_.channels;
    std::lock_guard lock(mutex_);
    const size_t channels = options_.channels;
    // A gap (overrun, reconnection) of more than two periods: what is queued no longer runs
    // up to this block, so it goes, and the queue restarts here with its own time.
    if (!queued_.empty() && std::llabs(first_ns - next_expected_ns_) > 2 * block_ns) {
      dropped_ += queued_.size() / channels;
      queued_.clear();
    }
    if (queued_.empty()) queued_first_ns_ = first_ns;
    for (size_t k = 0; k < values; ++k) queued_.push_back(float(period_[k]) / 32768.0f);
    next_expected_ns_ = first_ns + block_ns;
    const size_t max_values = size_t(options_.max_queued_s * rate_) * channels;
    if (queued_.size() > max_values) {
      const size_t excess = (queued_.size() - max_values) / channels * channels;
      queued_.erase(queued_.begin(), queued_.begin() + std::ptrdiff_t(excess));
      dropped_ += excess / channels;
      queued_first_ns_ += int64_t(std::llround(double(excess / channels) * 1e9 / rate_));
    }
  }
}

bool AlsaCapture::take(std::vector<float>& samples, uint32_t& frames, int64_t& timestamp_ns) {
  std::lock_guard lock(mutex_);
  if (queued_.empty()) return false;
  samples.swap(queued_);
  queued_.clear();
  frames = uint32_t(samples.size() / options_.channels);
  timestamp_ns = queued_first_ns_;
  return true;
}

AlsaCapture::Counts AlsaCapture::counts() const {
  return Counts{frames_.load(), overruns_.load(), dropped_.load(), reconnects_.load()};
}

}  // namespace saccade::device
