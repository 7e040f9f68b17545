// Small distinct programs for the kernel cache tests (shared by the test suite and the child
// process that fills a cache from outside).
#pragma once

#include <string>

#include "smash/ir/passes.hpp"
#include "smash/ir/program.hpp"

namespace smash::test {

// out = sin(x * k) + sqrt(|y|) * k: one program per k (the constant makes each key distinct).
inline ir::Program cache_program(float k, const std::string& name = "cached", ir::Tier tier = ir::Tier::Accurate) {
    ir::Program p;
    p.name = name;
    p.tier = tier;
    p.inputs.push_back({"x", ir::Semantic::Param, 1, false, 0});
    p.inputs.push_back({"y", ir::Semantic::Param, 1, false, 1});
    p.outputs.push_back({"o", ir::Semantic::Param, 1, false, 0});
    ir::Builder b(p);
    const ir::ValueId x = b.input(0), y = b.input(1), c = b.constant(k);
    const ir::ValueId s = b.unary(ir::Op::Sin, b.binary(ir::Op::Mul, x, c));
    const ir::ValueId r = b.binary(ir::Op::Mul, b.unary(ir::Op::Sqrt, b.unary(ir::Op::Abs, y)), c);
    b.output(0, b.binary(ir::Op::Add, s, r));
    ir::optimize(p);
    return p;
}

}  // namespace smash::test
