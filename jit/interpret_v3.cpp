// The interpreted tier's copy for 8 lanes (AVX2 and FMA, x86-64-v3): interpret_eval.hpp.
#define SMASH_INTERP_ISA 3
#include "interpret_eval.hpp"
