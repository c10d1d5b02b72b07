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
