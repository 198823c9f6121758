// min, max and clamp for the run-time blocks' steps. Each gives what std::min, std::max and
// std::clamp give (the same comparisons in the same order, so a NaN passes or is stopped in
// the same way), by value instead of by reference.
//
// Why not the standard ones: a step limits its signals in forty places or so, and on a
// Cortex-M4F each inlined clamp is a compare, a move of the flags and a conditional move for
// each bound, some 20 bytes. In a build that optimises for size (-Os, where the compiler
// defines __OPTIMIZE_SIZE__) these three are therefore kept out of line: every use is then a
// call of a few bytes with its arguments already in the FPU registers, and the composed
// controller's step shrinks by about a seventh for a few instructions more per limit
// (docs/performance.md, "On a Cortex-M4F"). Elsewhere (-O2, -O3) they are inlined as the
// standard ones are, to the same instructions. A project defines SPOOL_LIMITS_INLINING to
// choose for itself: empty to let the compiler decide, or [[gnu::noinline]].
#pragma once

#ifndef SPOOL_LIMITS_INLINING
#if defined(__OPTIMIZE_SIZE__) && (defined(__GNUC__) || defined(__clang__))
#define SPOOL_LIMITS_INLINING [[gnu::noinline]]
#else
#define SPOOL_LIMITS_INLINING
#endif
#endif

namespace spool::detail {

/// std::min(a, b): b if b < a, else a.
template <class T>
SPOOL_LIMITS_INLINING constexpr T min(T a, T b) noexcept {
  return b < a ? b : a;
}
/// std::max(a, b): b if a < b, else a.
template <class T>
SPOOL_LIMITS_INLINING constexpr T max(T a, T b) noexcept {
  return a < b ? b : a;
}
/// std::clamp(v, lo, hi) for lo <= hi: lo if v < lo, hi if hi < v, else v (so a NaN v passes).
template <class T>
SPOOL_LIMITS_INLINING constexpr T clamp(T v, T lo, T hi) noexcept {
  return v < lo ? lo : hi < v ? hi : v;
}

}  // namespace spool::detail
