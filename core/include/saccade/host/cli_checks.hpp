// Checks for the command-line options of `saccade` and `saccade-emulate` (CLI11 validators)
// whose messages say what the value must be. CLI11's own PositiveNumber and NonNegativeNumber
// range over doubles: they quote the largest double as the bound, let "1.5" through to a
// conversion error for an integer option, and let a value beyond the integer type through
// (`run --frames 99999999999999999999` ran without end).
#pragma once

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

namespace saccade::cli_checks {

// A whole number from `min` to `max` (decimal digits only), e.g. "--frames: '1.5' is not a whole
// number ≥ 1". `max` is named in the message only when it is a real limit (given by the caller).
inline CLI::Validator whole_number(int64_t min, int64_t max = INT64_MAX) {
  const std::string wanted =
      max == INT64_MAX ? "≥ " + std::to_string(min)
                       : "from " + std::to_string(min) + " to " + std::to_string(max);
  return CLI::Validator(
      [min, max, wanted](std::string& text) -> std::string {
        int64_t value = 0;
        const char* first = text.data();
        const char* last = first + text.size();
        const auto [end, error] = std::from_chars(first, last, value);
        if (text.empty() || error == std::errc::invalid_argument || end != last)
          return "'" + text + "' is not a whole number " + wanted;
        if (error == std::errc::result_out_of_range || value < min || value > max)
          return "'" + text + "' is out of range: give a whole number " + wanted;
        return {};
      },
      "INT " + wanted);
}

// A finite number above `min` (or at least `min` with `inclusive`), e.g. "--speed: '-3' is not a
// number > 0".
inline CLI::Validator number_above(double min, bool inclusive = false) {
  std::string bound = std::to_string(min);
  bound.erase(bound.find_last_not_of('0') + 1);
  if (!bound.empty() && bound.back() == '.') bound.pop_back();
  const std::string wanted = std::string(inclusive ? "≥ " : "> ") + bound;
  return CLI::Validator(
      [min, inclusive, wanted](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) ||
            (inclusive ? value < min : value <= min))
          return "'" + text + "' is not a number " + wanted;
        return {};
      },
      "NUMBER " + wanted);
}

}  // namespace saccade::cli_checks
