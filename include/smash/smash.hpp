// smash: shaders written in C++ (the SMASH paper's metaprogramming API), JIT-compiled to SIMD
// kernels and drawn by the packet pipeline. The one include of the public API: the DSL (capture),
// ShaderKernel (compiled shaders a program runs on its own arrays) and the pipeline with its
// sm* C API. The IR beneath (smash::ir) is smash's own: only the types the API names come along.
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
#include "smash/ir/texture.hpp"
#include "smash/kernel/shader_kernel.hpp"
#include "smash/pipeline/pipeline.hpp"
#include "smash/version.hpp"
