// The interpreted tier's copy for 16 lanes (AVX-512, x86-64-v4): interpret_eval.hpp.
#define SMASH_INTERP_ISA 4
#include "interpret_eval.hpp"
