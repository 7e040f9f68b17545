// The rasterizer's AVX2 copy (x86-64-v3; raster/isa.hpp).
#define SMASH_ISA 3
#include "binning.hpp"
#include "packets.hpp"
#include "rasterize.hpp"
