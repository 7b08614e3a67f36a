// The clock of the device backends: the steady clock in ns, which is the host clock of live runs
// (docs/scheduling.md). Reception times, timeouts and backoff run on it, also when a graph is
// replayed (the replay clock stands still while a device is waited for).
#pragma once

#include <chrono>
#include <cstdint>

namespace saccade::device {

inline int64_t steady_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

inline int64_t steady_ns(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

}  // namespace saccade::device
