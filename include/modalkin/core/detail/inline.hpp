#pragma once
// MODALKIN_FLATTEN: inline everything a hot-path function calls, for the compiler leaves Eigen's
// fixed-size products out of line inside the arm's loops otherwise. Off in the sanitizer build
// (MODALKIN_SANITIZED), where it changes no checked code and costs most of the compile time
// (docs/implementation_notes.md).
#if (defined(__GNUC__) || defined(__clang__)) && !defined(MODALKIN_SANITIZED)
#define MODALKIN_FLATTEN __attribute__((flatten))
#else
#define MODALKIN_FLATTEN
#endif

// MODALKIN_KERNEL_INLINE: `inline` on the kinematics functions that hold a flattened body, so that a
// caller's constant xi folds into it; nothing where those bodies are compiled once instead
// (MODALKIN_PRECOMPILED, set by linking the modalkin_instances library: docs/build_times.md), since
// an inline function is instantiated in every unit that calls it, extern template or not.
#ifdef MODALKIN_PRECOMPILED
#define MODALKIN_KERNEL_INLINE
#else
#define MODALKIN_KERNEL_INLINE inline
#endif
