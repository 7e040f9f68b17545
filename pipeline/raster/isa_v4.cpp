// The rasterizer's AVX-512 copy (x86-64-v4; raster/isa.hpp).
#define SMASH_ISA 4
#include "binning.hpp"
#include "packets.hpp"
#include "rasterize.hpp"
