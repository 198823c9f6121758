// The debounce every safety block counts with: a condition must hold for `samples` samples in
// a row before it counts. The counter saturates at `samples` and falls to zero on the first
// sample the condition does not hold; `samples` = 0 or 1 acts on the first sample.
#pragma once

#include <cstdint>

#include "spool/detail/limits.hpp"

namespace spool::detail {

/// Advances `count` by one sample of `condition`; true once it has held for `samples` samples.
[[nodiscard]] constexpr bool debounce(std::uint32_t& count, bool condition, std::uint32_t samples) noexcept {
  count = condition ? detail::min(count + 1, samples) : 0;
  return count >= samples;
}

}  // namespace spool::detail
