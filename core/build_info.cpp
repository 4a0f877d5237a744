#include "core/build_info.hpp"

namespace pw {

std::string_view build_instruction_set() {
#if defined(__x86_64__)
#define PW_ARCH "x86-64"
#elif defined(__aarch64__)
#define PW_ARCH "aarch64"
#else
#define PW_ARCH "unknown"
#endif
#if defined(__AVX512F__)
#define PW_SIMD " avx512f"
#elif defined(__AVX2__)
#define PW_SIMD " avx2"
#elif defined(__AVX__)
#define PW_SIMD " avx"
#elif defined(__SSE4_2__)
#define PW_SIMD " sse4.2"
#elif defined(__SSE2__)
#define PW_SIMD " sse2"
#elif defined(__ARM_NEON)
#define PW_SIMD " neon"
#else
#define PW_SIMD ""
#endif
#if defined(__FMA__)
#define PW_FMA " fma"
#else
#define PW_FMA ""
#endif
  return PW_ARCH PW_SIMD PW_FMA;
#undef PW_ARCH
#undef PW_SIMD
#undef PW_FMA
}

}  // namespace pw
