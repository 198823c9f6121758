// l0 of (4.54) for x' = -x + u, y = x under u = -x + l0 r, computed in another unit than main's:
// the design function templates are instantiated in both, and the program must still link.
#pragma once

double reference_gain_of_first_order();
