// pipewalker/core/simd.hpp — how the exact speed limit's sample loops are compiled (private to
// the core).
//
// The loops are plain loops over samples that call the physics' inline per-sample functions
// (core/kinematics.hpp, leg_dynamics.hpp, reactions.hpp, drive_limits.hpp) and that the compiler
// vectorises. On x86-64 each also gets an AVX2 copy besides the baseline one, picked at load time
// by the CPU (glibc ifunc). AVX2 without FMA rounds every operation as SSE2 does, so results are
// bit for bit the same. Builds for the native instruction set (PIPEWALKER_NATIVE) already have the
// wider vectors. The files with these loops are compiled with -fno-math-errno
// (core/CMakeLists.txt), so that sqrt vectorises.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__AVX2__) && !defined(__clang__)
#define PW_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define PW_SIMD_CLONES
#endif
// The loop's iterations are independent (its pointers never overlap): vectorise without checks.
#if defined(__clang__)
#define PW_IVDEP _Pragma("clang loop vectorize(assume_safety)")
#elif defined(__GNUC__)
#define PW_IVDEP _Pragma("GCC ivdep")
#else
#define PW_IVDEP
#endif
