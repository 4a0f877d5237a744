// pipewalker/core/build_info.hpp — what the core binary was compiled for.
//
// Results of the portable build and of a -march=native build (PIPEWALKER_NATIVE=ON) agree
// within 1e-12 relative, not bit for bit: files record the instruction set so that shards
// computed on different machines can be told apart.
#pragma once

#include <string_view>

namespace pw {

// The vector instruction set the core was compiled for, e.g. "x86-64 sse2" or
// "x86-64 avx2 fma (native)", from the compiler's predefined macros.
std::string_view build_instruction_set();

}  // namespace pw
