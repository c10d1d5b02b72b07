#pragma once
// MODALKIN_FLATTEN: inline everything a hot-path function calls. GCC 12 at -O3 leaves Eigen's
// fixed-size 3x3 products and assignments as out-of-line calls inside the arm's loops; flattening the
// few hot functions makes the arm's forward kinematics ~3x faster (bench: arm_fk, arm_jacobian).
#if defined(__GNUC__) || defined(__clang__)
#define MODALKIN_FLATTEN __attribute__((flatten))
#else
#define MODALKIN_FLATTEN
#endif

