// The rasterizer's baseline copy (x86-64 without AVX, or any other CPU; raster/isa.hpp).
#define SMASH_ISA 0
#include "binning.hpp"
#include "packets.hpp"
#include "rasterize.hpp"
