// Which copy of the rasterizer a file is compiled for: SMASH_ISA (4, 3 or 0: x86-64-v4, -v3 or
// the baseline), which the copy's .cpp (isa_v4.cpp, isa_v3.cpp, isa_base.cpp) defines before it
// includes the chapters; the namespace of that copy; the GCC target region its code lies in.
//
// Each chapter includes what it uses first, then opens the region (SMASH_ISA_BEGIN ...
// SMASH_ISA_END) around its own code alone: only code written in a region takes its instructions,
// and the standard library's templates are instantiated from their definitions, outside, so no
// inline function the library shares with other files is built for a CPU it may not run on. Read
// alone (a tool, an IDE) a chapter is the baseline copy. A copy can use its instruction set's
// intrinsics (#if SMASH_ISA >= 3).
#pragma once

#include "copies.hpp"

#if SMASH_MULTI_ISA
#include <immintrin.h>
#endif

#ifndef SMASH_ISA
#define SMASH_ISA 0
#endif

#define SMASH_INLINE inline __attribute__((always_inline))
#define SMASH_INLINE_LAMBDA __attribute__((always_inline))

#if SMASH_ISA == 4 && SMASH_MULTI_ISA
#define SMASH_ISA_NAMESPACE isa_v4
#define SMASH_ISA_BEGIN _Pragma("GCC push_options") _Pragma("GCC target(\"arch=x86-64-v4\")")
#define SMASH_ISA_END _Pragma("GCC pop_options")
#elif SMASH_ISA == 3 && SMASH_MULTI_ISA
#define SMASH_ISA_NAMESPACE isa_v3
#define SMASH_ISA_BEGIN _Pragma("GCC push_options") _Pragma("GCC target(\"arch=x86-64-v3\")")
#define SMASH_ISA_END _Pragma("GCC pop_options")
#elif SMASH_ISA == 0
#define SMASH_ISA_NAMESPACE isa_base
#define SMASH_ISA_BEGIN
#define SMASH_ISA_END
#else
#error "SMASH_ISA is 4 or 3 (GCC for x86-64 only: see copies.hpp) or 0"
#endif
