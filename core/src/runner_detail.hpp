// Internals of the graph runner shared by its files: the packet ring used for every edge, the
// per-node latency histogram, and the runtime form of nodes and edges.
#pragma once

#include <saccade/host/runner.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <vector>

namespace saccade::host::detail {

// FIFO of packets in a power-of-two ring. Grows only when full, so a steady flow allocates
// nothing; std::deque would allocate and free blocks as the flow moves through it.
class PacketRing {
 public:
  void reserve(size_t n) {
    if (n > slots_.size()) grow(std::bit_ceil(std::max<size_t>(n, 4)));
  }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  PacketRef& at(size_t i) { return slots_[(head_ + i) & (slots_.size() - 1)]; }
  PacketRef& front() { return at(0); }
  PacketRef& back() { return at(size_ - 1); }
  void push_back(PacketRef p) {
    if (size_ == slots_.size()) grow(std::max<size_t>(4, slots_.size() * 2));
    at(size_) = std::move(p);
    ++size_;
  }
  PacketRef pop_front() {
    PacketRef p = std::move(front());
    head_ = (head_ + 1) & (slots_.size() - 1);
    --size_;
    return p;
  }
  void clear() {
    while (size_) pop_front();
    head_ = 0;
  }

 private:
  void grow(size_t capacity) {
    std::vector<PacketRef> bigger(capacity);
    for (size_t i = 0; i < size_; ++i) bigger[i] = std::move(at(i));
    slots_.swap(bigger);
    head_ = 0;
  }
  std::vector<PacketRef> slots_;
  size_t head_ = 0, size_ = 0;
};

// Latency histogram with 16 logarithmic buckets per octave (about 4% wide): percentiles
// without storing samples, so recording allocates nothing.
class LatencyHistogram {
 public:
  static constexpr int kSubBuckets = 16;
  void clear() { counts_.fill(0); }
  void add(uint64_t ns) { ++counts_[index(ns)]; }
  // Value below which `fraction` of the samples lie (bucket midpoint); 0 without samples.
  double percentile(double fraction) const {
    uint64_t total = 0;
    for (uint32_t c : counts_) total += c;
    if (total == 0) return 0;
    const double rank = fraction * double(total);
    uint64_t seen = 0;
    for (size_t i = 0; i < counts_.size(); ++i) {
      seen += counts_[i];
      if (double(seen) >= rank && counts_[i] > 0) return midpoint(i);
    }
    return midpoint(counts_.size() - 1);
  }

 private:
  static size_t index(uint64_t ns) {
    if (ns < kSubBuckets) return size_t(ns);  // exact for tiny values
    const int octave = 63 - std::countl_zero(ns);
    const uint64_t sub = (ns >> (octave - 4)) & (kSubBuckets - 1);
    return size_t(octave) * kSubBuckets + size_t(sub);
  }
  static double midpoint(size_t i) {
    if (i < kSubBuckets) return double(i);
    const int octave = int(i / kSubBuckets);
    const double sub = double(i % kSubBuckets);
    const double lo = std::ldexp(1.0 + sub / kSubBuckets, octave);
    return lo + std::ldexp(0.5 / kSubBuckets, octave);
  }
  std::array<uint32_t, 64 * kSubBuckets> counts_{};
};

}  // namespace saccade::host::detail
