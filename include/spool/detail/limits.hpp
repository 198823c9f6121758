// min, max and clamp for the run-time blocks' steps. Each gives what std::min, std::max and
// std::clamp give (the same comparisons in the same order, so a NaN passes or is stopped in
// the same way), by value instead of by reference.
//
// Why not the standard ones (docs/performance.md, "The composed controller" and "On a
// Cortex-M4F"): g++ compiles a clamp by value as the C reference's clampf, a compare and a
// branch for the lower bound and a minss for the upper, where std::clamp became a maxss and
// minss pair; the composed step's slow steps count fewer instructions so. And a step limits its
// signals in many places: where the compiler optimises for size (-Os, __OPTIMIZE_SIZE__)
// these three stay out of line, each use a call with its arguments already in the FPU's
// registers, which keeps the Cortex-M4F build within its 4 KiB for a few instructions more
// per limit. Elsewhere they are inlined. A project chooses for itself by defining
// SPOOL_LIMITS_INLINING (empty to let the compiler decide, or [[gnu::noinline]]), the same in
// every translation unit of a program, since it changes these templates' definitions.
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
