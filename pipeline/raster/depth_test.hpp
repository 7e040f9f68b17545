// The depth test of one fragment (or sample) against the buffer's value, as DepthFunc says: the
// rasterizer's early test where it is not done in vectors, and the compositor's late test.
#pragma once

#include "context_impl.hpp"
#include "isa.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

inline bool depth_pass(DepthFunc f, float z, float ref) {
    switch (f) {
    case DepthFunc::Never: return false;
    case DepthFunc::Less: return z < ref;
    case DepthFunc::Equal: return z == ref;
    case DepthFunc::LEqual: return z <= ref;
    case DepthFunc::Greater: return z > ref;
    case DepthFunc::NotEqual: return z != ref;
    case DepthFunc::GEqual: return z >= ref;
    default: return true;
    }
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
