// The interpreted tier's copy for 4 lanes (the SSE4.1 baseline; SLEEF's avx2128 or sse4 build): interpret_eval.hpp.
#define SMASH_INTERP_ISA 0
#include "interpret_eval.hpp"
