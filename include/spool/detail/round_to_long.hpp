// std::lround for the simulation loops, which call it once per plant step to count the steps of
// a fixed length in an interval. The quotient is nearly always a whole number (an interval that
// is a multiple of the step); that case is converted exactly in registers, every other value
// goes to std::lround, so the result is std::lround's for every input.
#pragma once

#include <cmath>

namespace spool::detail {

[[nodiscard]] inline long round_to_long(double q) noexcept {
  // strictly inside (-2^31, 2^31) the truncation lies in [-(2^31 - 1), 2^31 - 1], which every
  // long (at least 32 bits) holds
  if (q > -2147483648.0 && q < 2147483648.0) {
    const auto n = static_cast<long>(q);  // truncation: exact when q is whole
    if (static_cast<double>(n) == q) return n;
  }
  return std::lround(q);
}

}  // namespace spool::detail
