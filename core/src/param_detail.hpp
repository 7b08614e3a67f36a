// Helpers shared by the param code of the loader (library.cpp) and the param parser (params.cpp).
#pragma once

#include <saccade/saccade.h>

#include <charconv>
#include <cmath>
#include <string>

namespace saccade::host::detail {

// Shortest text that reads back as `v` ("0.5", "1e-06", "inf", "nan").
inline std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// Whether `v` lies within the param's declared bounds (a missing bound does not limit).
inline bool in_range(const saccade_param_desc_t& p, double v) {
  if ((p.flags & SACCADE_PARAM_HAS_MIN) && v < p.min) return false;
  if ((p.flags & SACCADE_PARAM_HAS_MAX) && v > p.max) return false;
  return true;
}

}  // namespace saccade::host::detail
