// l0 of (4.54) for x' = -x + u, y = x under u = -x + l0 r, computed in another unit than main's.
// Both units include every spool header, and both instantiate reference_gain(): the program
// must still link (no header defines a non-inline function, and the templates' instances merge).
#pragma once

double reference_gain_of_first_order();
