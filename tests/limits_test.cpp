#include "spool/detail/limits.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

namespace {
// the same value to the bit: -0 is not +0, and a NaN is the NaN that went in
template <class T>
bool same_bits(T a, T b) {
  using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
  return std::bit_cast<Bits>(a) == std::bit_cast<Bits>(b);
}
template <class T>
std::vector<T> awkward_values() {
  const T inf = std::numeric_limits<T>::infinity(), nan = std::numeric_limits<T>::quiet_NaN();
  return {-inf, std::numeric_limits<T>::lowest(), T(-1.5), T(-0.0), T(0.0), std::numeric_limits<T>::denorm_min(),
          T(0.25), T(1), T(1.5), std::numeric_limits<T>::max(), inf, nan, -nan};
}
}  // namespace

TEMPLATE_TEST_CASE("the steps' min, max and clamp give what the standard library's give, NaN and signed zeros included",
                   "[limits]", float, double) {
  using T = TestType;
  const auto values = awkward_values<T>();
  for (T a : values)
    for (T b : values) {
      INFO("a = " << a << ", b = " << b);
      CHECK(same_bits(spool::detail::min(a, b), std::min(a, b)));
      CHECK(same_bits(spool::detail::max(a, b), std::max(a, b)));
    }
  for (T v : values)
    for (T lo : values)
      for (T hi : values) {
        if (hi < lo) continue;  // std::clamp's precondition
        INFO("v = " << v << ", lo = " << lo << ", hi = " << hi);
        CHECK(same_bits(spool::detail::clamp(v, lo, hi), std::clamp(v, lo, hi)));
      }
}

TEST_CASE("the steps' min, max and clamp work on integers and in constant expressions", "[limits]") {
  static_assert(spool::detail::min(3u, 7u) == 3u && spool::detail::max(3u, 7u) == 7u);
  static_assert(spool::detail::clamp(-4, 0, 10) == 0 && spool::detail::clamp(12, 0, 10) == 10 &&
                spool::detail::clamp(5, 0, 10) == 5);
  static_assert(std::is_same_v<decltype(spool::detail::clamp(1.0f, 0.0f, 2.0f)), float>);
  // a NaN passes a clamp and is stopped by neither bound's comparison, as with std::clamp
  CHECK(std::isnan(spool::detail::clamp(std::numeric_limits<float>::quiet_NaN(), 0.0f, 1.0f)));
  // a NaN first argument of min or max is kept, a NaN second argument is not
  CHECK(std::isnan(spool::detail::min(std::numeric_limits<double>::quiet_NaN(), 1.0)));
  CHECK(spool::detail::min(1.0, std::numeric_limits<double>::quiet_NaN()) == 1.0);
}
