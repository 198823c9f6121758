// The design-time functions compiled in one translation unit: the explicit instantiation
// definitions of every function template that spool/detail/design_instance.hpp marks.
//
// A program whose units are built with SPOOL_EXTERN_DESIGN needs exactly one unit of
//     #define SPOOL_INSTANTIATE_DESIGN
//     #include "spool/compiled_design.hpp"
// built with the same compiler options as the rest (spool's own tests, examples and
// benchmarks do this; docs/building.md, "Compile time").
#pragma once

#if !defined(SPOOL_INSTANTIATE_DESIGN)
#error "spool/compiled_design.hpp is for the one unit that defines SPOOL_INSTANTIATE_DESIGN before it"
#endif

// The mode is fixed where a unit first includes spool/detail/design_instance.hpp (every header
// with design functions does): one included before the macro was defined left the definitions
// out of this unit, and the link would fail later.
#include "spool/detail/design_instance.hpp"
#if !defined(SPOOL_DESIGN_INSTANTIATING)
#error "a spool header was included before SPOOL_INSTANTIATE_DESIGN was defined: define it first in this unit"
#endif

#include "spool/control/kalman.hpp"
#include "spool/control/lqr.hpp"
#include "spool/ident/process_models.hpp"
#include "spool/linalg/detail/checks.hpp"
#include "spool/linalg/riccati.hpp"
#include "spool/linalg/zoh.hpp"
#include "spool/turbo/detail/least_squares.hpp"
