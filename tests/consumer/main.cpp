#include <spool/spool.hpp>

#include <cmath>
#include <cstdio>

#include "gain.hpp"

int main() {
  using namespace spool::units;
  auto filter = spool::design_lowpass<float, si::pressure>(Hz(20.0), ms(1.0));
  if (!filter) {
    std::fprintf(stderr, "%s\n", filter.error().what().c_str());
    return 1;
  }
  float p = 0;
  for (int k = 0; k < 1000; ++k) p = to_kPa(filter->step({kPa(150.0f)}).y);
  std::printf("filtered boost pressure after 1 s: %.3f kPa\n", static_cast<double>(p));
  const double here = reference_gain_of_first_order(), there = reference_gain_in_other_unit();
  std::printf("reference gain l0: %.6f here, %.6f in the other unit\n", here, there);
  return (p > 149.9f && p < 150.1f && std::abs(here - 2.0) < 1e-12 && std::abs(there - 2.0) < 1e-12) ? 0 : 1;
}
