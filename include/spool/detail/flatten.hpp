// SPOOL_FLATTEN on a composed controller's step: with GCC, every call it makes into the blocks'
// steps is inlined into it, as in a hand-written ECU task. Without it GCC keeps a large block's
// step (the wastegate servo's) out of line, and the call costs its prologue, its epilogue and
// the output returned through memory on every step (docs/performance.md, "The composed
// controller"). Calls into the C library (powf, logf) and functions declared noinline stay
// calls; clang's flatten inlines direct calls only. A project that wants the blocks' steps as
// functions of their own defines SPOOL_FLATTEN empty (-DSPOOL_FLATTEN=).
#pragma once

#ifndef SPOOL_FLATTEN
#if defined(__GNUC__) || defined(__clang__)
#define SPOOL_FLATTEN [[gnu::flatten]]
#else
#define SPOOL_FLATTEN
#endif
#endif
