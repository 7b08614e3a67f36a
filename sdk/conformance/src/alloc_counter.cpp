// Counts heap allocations made by a plugin during process, for the steady-state check.
// glibc 2.34 removed the malloc hooks and mallinfo2() only sees net growth (not a malloc/free
// pair per frame), so the executable that links this file interposes malloc, calloc, realloc
// and operator new, forwarding to glibc's __libc_* functions. A call is counted only while
// counting is on and only if its caller lies outside the validator's own executable image,
// i.e. in the plugin or a library the plugin uses. Sanitizers replace malloc themselves, so
// under ASan/TSan nothing is interposed and the check reports that it cannot count.
#include "internal.hpp"

#include <dlfcn.h>
#include <link.h>

#include <atomic>
#include <filesystem>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SACCADE_NO_ALLOC_HOOK 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define SACCADE_NO_ALLOC_HOOK 1
#endif
#endif

namespace {
std::atomic<bool> g_counting{false};
std::atomic<uint64_t> g_count{0};
uintptr_t g_self_lo = 0, g_self_hi = 0;
uintptr_t g_plugin_lo = 0, g_plugin_hi = 0;
std::atomic<uint64_t> g_plugin_count{0};
// The first few callers, to tell the author where the allocations come from.
constexpr int kCallers = 4;
std::atomic<void*> g_callers[kCallers];

inline void note(void* caller) {
  if (!g_counting.load(std::memory_order_relaxed)) return;
  auto a = reinterpret_cast<uintptr_t>(caller);
  if (a >= g_self_lo && a < g_self_hi) return;
  if (a >= g_plugin_lo && a < g_plugin_hi) g_plugin_count.fetch_add(1, std::memory_order_relaxed);
  uint64_t n = g_count.fetch_add(1, std::memory_order_relaxed);
  if (n < kCallers) g_callers[n].store(caller, std::memory_order_relaxed);
}

void segments(dl_phdr_info* info, uintptr_t& lo, uintptr_t& hi) {
  lo = UINTPTR_MAX;
  hi = 0;
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const auto& ph = info->dlpi_phdr[i];
    if (ph.p_type != PT_LOAD) continue;
    uintptr_t start = info->dlpi_addr + ph.p_vaddr;
    lo = std::min(lo, start);
    hi = std::max(hi, start + ph.p_memsz);
  }
}

int find_self(dl_phdr_info* info, size_t, void* data) {
  auto target = reinterpret_cast<uintptr_t>(data);
  uintptr_t lo, hi;
  segments(info, lo, hi);
  if (target >= lo && target < hi) {
    g_self_lo = lo;
    g_self_hi = hi;
    return 1;
  }
  return 0;
}

int find_plugin(dl_phdr_info* info, size_t, void* data) {
  const auto* path = static_cast<const std::string*>(data);
  if (!info->dlpi_name || !*info->dlpi_name) return 0;
  std::error_code ec;
  if (!std::filesystem::equivalent(info->dlpi_name, *path, ec)) return 0;
  segments(info, g_plugin_lo, g_plugin_hi);
  return 1;
}
}  // namespace

#ifndef SACCADE_NO_ALLOC_HOOK
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);

void* malloc(size_t n) {
  note(__builtin_return_address(0));
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) {
  note(__builtin_return_address(0));
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
  note(__builtin_return_address(0));
  return __libc_realloc(p, n);
}
}

// operator new is replaced too, so that the caller seen is the code that asked for memory
// rather than libstdc++. operator delete stays the default (free), which matches.
void* operator new(size_t n) {
  note(__builtin_return_address(0));
  void* p = __libc_malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new[](size_t n) {
  note(__builtin_return_address(0));
  void* p = __libc_malloc(n ? n : 1);
  if (!p) throw std::bad_alloc();
  return p;
}
void* operator new(size_t n, const std::nothrow_t&) noexcept {
  note(__builtin_return_address(0));
  return __libc_malloc(n ? n : 1);
}
void* operator new[](size_t n, const std::nothrow_t&) noexcept {
  note(__builtin_return_address(0));
  return __libc_malloc(n ? n : 1);
}
#endif

namespace saccade::conformance::detail {

bool alloc_counting_available() {
#ifdef SACCADE_NO_ALLOC_HOOK
  return false;
#else
  return true;
#endif
}

void alloc_counting_begin(const std::string& plugin_path) {
  if (g_self_hi == 0)
    dl_iterate_phdr(find_self, reinterpret_cast<void*>(&alloc_counting_begin));
  if (g_plugin_hi == 0) {
    std::string path = plugin_path;
    dl_iterate_phdr(find_plugin, &path);
  }
  g_count.store(0);
  g_plugin_count.store(0);
  g_counting.store(true);
}

AllocCount alloc_counting_end() {
  g_counting.store(false);
  return {g_count.load(), g_plugin_count.load()};
}

std::string alloc_callers() {
  std::string out;
  const uint64_t n = std::min<uint64_t>(g_count.load(), kCallers);
  for (uint64_t i = 0; i < n; ++i) {
    void* a = g_callers[i].load();
    Dl_info info{};
    std::string where = "?";
    if (a && dladdr(a, &info) && info.dli_fname) {
      std::string file = info.dli_fname;
      where = file.substr(file.rfind('/') + 1);
      char off[32];
      snprintf(off, sizeof off, "+0x%zx",
               size_t(reinterpret_cast<uintptr_t>(a) - reinterpret_cast<uintptr_t>(info.dli_fbase)));
      where += off;
      if (info.dli_sname) where += std::string(" (in ") + info.dli_sname + ")";
    }
    out += (i ? ", " : "") + where;
  }
  return out;
}

}  // namespace saccade::conformance::detail
