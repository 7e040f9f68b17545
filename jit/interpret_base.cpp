// The interpreted tier's copy for 4 lanes on CPUs without FMA (SSE4.1): interpret_eval.hpp.
#define SMASH_INTERP_ISA 0
#include "interpret_eval.hpp"
