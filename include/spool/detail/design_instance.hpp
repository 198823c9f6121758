// SPOOL_DESIGN_INSTANCE(signature): where a design-time function template is compiled.
//
// The design functions that solve with Eigen (Riccati, LQ, Kalman, matrix exponential,
// identification, least squares) are function templates with one defaulted parameter, so
// that a translation unit compiles them only if it calls them (docs/building.md, "Compile
// time"). A program with many such units may compile them once instead:
//   - every unit is built with SPOOL_EXTERN_DESIGN defined: each function is then an
//     explicit instantiation declaration (extern template), called but not compiled there;
//   - one unit defines SPOOL_INSTANTIATE_DESIGN and includes spool/compiled_design.hpp,
//     which holds the explicit instantiation definitions of them all.
// With neither macro, spool stays header-only and nothing changes.
#pragma once

#if defined(SPOOL_INSTANTIATE_DESIGN)
#define SPOOL_DESIGN_INSTANCE(...) template __VA_ARGS__;
#define SPOOL_DESIGN_INSTANTIATING 1  // checked by spool/compiled_design.hpp
#elif defined(SPOOL_EXTERN_DESIGN)
#define SPOOL_DESIGN_INSTANCE(...) extern template __VA_ARGS__;
#else
#define SPOOL_DESIGN_INSTANCE(...)
#endif
