#pragma once
// Range checks of numeric flags, so that a bad value is refused naming the flag the user typed
// ("--power: 1e300: must be a finite number in (0, 64]") rather than a library field.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

#include "modal/number_format.hpp"

namespace redmill::cli {

// A finite number in [lo, hi], or (lo, hi] with open_lo.
inline CLI::Validator finite_in(double lo, double hi, bool open_lo = false) {
  const std::string range =
      std::string(open_lo ? "(" : "[") + format_number(lo) + ", " + format_number(hi) + "]";
  return CLI::Validator(
      [lo, hi, open_lo, range](std::string& value) -> std::string {
        char* end = nullptr;
        const double number = std::strtod(value.c_str(), &end);
        const bool above_lo = open_lo ? number > lo : number >= lo;
        if (end == value.c_str() || *end != '\0' || !std::isfinite(number) || !above_lo ||
            number > hi) {
          return value + ": must be a finite number in " + range;
        }
        return {};
      },
      "in " + range);
}

}  // namespace redmill::cli
