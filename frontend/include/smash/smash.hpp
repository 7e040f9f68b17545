// smash: shaders written in C++ (the SMASH paper's metaprogramming API), JIT-compiled to SIMD kernels.
#pragma once

#include "smash/error.hpp"
#include "smash/frontend/attribute.hpp"
#include "smash/frontend/control.hpp"
#include "smash/frontend/operators.hpp"
#include "smash/frontend/pointers.hpp"
#include "smash/frontend/shader.hpp"
#include "smash/frontend/texture.hpp"
#include "smash/frontend/value.hpp"
#include "smash/frontend/variable.hpp"
#include "smash/ir/ir.hpp"
#include "smash/ir/texture.hpp"
#include "smash/jit/kernel.hpp"
#include "smash/version.hpp"
