// The scans a scanner client keeps until read_scan takes them: streamed telegrams that arrive
// while the client waits for an answer, or while nobody reads. Those that began before the
// last drain() are dropped, so that after a tilt step only scans swept since are returned.
// Shared by the LMS 2xx and the CoLa-A clients.
#pragma once

#include <chrono>
#include <deque>
#include <optional>
#include <utility>

namespace saccade::device {

// `Scan` has a member `received`, the reception time of its first byte.
template <class Scan>
class ScanQueue {
 public:
  using Clock = std::chrono::steady_clock;

  // Whether a telegram whose first byte came at `first_byte` began before the last drain().
  bool stale(Clock::time_point first_byte) const { return first_byte < not_before_; }
  void push(Scan scan) { scans_.push_back(std::move(scan)); }

  // The oldest kept scan, waiting up to `timeout`: `collect()` moves the decoded telegrams in
  // (push), `pump(ms)` reads the link once for at most that long.
  template <class Collect, class Pump>
  std::optional<Scan> wait(std::chrono::milliseconds timeout, Collect&& collect, Pump&& pump) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      collect();
      while (!scans_.empty() && stale(scans_.front().received)) scans_.pop_front();
      if (!scans_.empty()) {
        Scan s = std::move(scans_.front());
        scans_.pop_front();
        return s;
      }
      const auto now = Clock::now();
      if (now >= deadline) return std::nullopt;
      pump(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now) +
           std::chrono::milliseconds(1));
    }
  }

  // Drops every kept scan, and any whose first byte arrived before now: the caller has read
  // and dropped what was pending on the link, including a telegram in progress.
  void drained() {
    scans_.clear();
    not_before_ = Clock::now();
  }
  void clear() { scans_.clear(); }

 private:
  std::deque<Scan> scans_;
  Clock::time_point not_before_{};
};

}  // namespace saccade::device
