#include "gain.hpp"

double reference_gain_in_other_unit() { return reference_gain_of_first_order(); }
