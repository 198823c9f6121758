#include "spool/detail/round_to_long.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

// The reference is std::lround itself: the helper must give its result for every input, the
// halves (away from zero), the largest double below one half, the ends of the fast path and the
// values beyond it included. Run on a host whose long has 64 bits; the bounds of the fast path
// are those of a 32-bit long, so that the conversion is defined there as well.
TEST_CASE("round_to_long gives std::lround's result for every double", "[detail]") {
  const double below_half = std::nextafter(0.5, 0.0);  // 0.49999999999999994: floor(x + 0.5) gets it wrong
  const double two31 = 2147483648.0;
  std::vector<double> values = {0.0,         -0.0,        0.5,         -0.5,        1.5,
                                -1.5,        2.5,         -2.5,        below_half,  -below_half,
                                1.0,         -1.0,        std::nextafter(1.0, 0.0), std::nextafter(1.0, 2.0),
                                two31 - 1.0, two31 - 0.5, -two31,      -two31 + 0.5, two31,
                                two31 + 0.5, 4503599627370495.5,       1e15,        -1e15,       1e18,
                                std::numeric_limits<double>::denorm_min(), 1e-3 / 1e-4, 1e-3 / 1e-3, 0.3 / 0.1};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-3e9, 3e9), narrow(-20.0, 20.0);
  for (int i = 0; i < 20000; ++i) {
    values.push_back(wide(rng));
    values.push_back(narrow(rng));
    values.push_back(std::round(narrow(rng)));  // whole numbers: the fast path
    values.push_back(std::round(narrow(rng) * 2.0) / 2.0);  // halves
  }
  for (int k = 1; k <= 1000; ++k) values.push_back((k * 1e-3) / 1e-4);  // steps in an interval
  for (const double v : values) {
    INFO("q = " << v);
    CHECK(spool::detail::round_to_long(v) == std::lround(v));
  }
}

TEST_CASE("round_to_long leaves NaN and infinities to std::lround", "[detail]") {
  for (const double v : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                         -std::numeric_limits<double>::infinity()}) {
    CHECK(spool::detail::round_to_long(v) == std::lround(v));
  }
}
