#pragma once
// MODALKIN_FLATTEN: inline everything a hot-path function calls. GCC 12 at -O3 leaves Eigen's
// fixed-size 3x3 products and assignments as out-of-line calls inside the arm's loops; flattening the
// few hot functions makes the arm's forward kinematics ~3x faster (bench: arm_fk, arm_jacobian).
// Off in the sanitizer build (MODALKIN_SANITIZED, the asan preset): it changes only inlining, not the
// code the sanitizers check, and the forced inlining of whole arms into one function made
// instrumenting them the bulk of CI (test_jacobian: 494 s of compile with it, 34 s without).
#if (defined(__GNUC__) || defined(__clang__)) && !defined(MODALKIN_SANITIZED)
#define MODALKIN_FLATTEN __attribute__((flatten))
#else
#define MODALKIN_FLATTEN
#endif
