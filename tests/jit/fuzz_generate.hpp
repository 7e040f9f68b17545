// Random well-typed shader programs for the differential fuzzer, built with ir::Builder: packet
// inputs (1-4 wide, some packed Param2us), uniforms and constants; a DAG of float and bool ops of
// matching types; nested if/else and counted loops with break/continue; variables (Load/Store)
// carrying values across regions; derivatives and outputs at the top level. Header-only, no gtest.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include "smash/ir/program.hpp"

namespace smash::fuzz {

struct Case {
    ir::Program program;
    std::vector<float> uniforms;  // Program::uniform_words() registers, the same for every lane
};

// Deterministic in the seed (with one standard library: the distributions are its own), one
// program per Generator. Most operands that could leave an op's domain are made safe
// (log(|x| + c), x / (|y| + c), exp(clamp(x)) ...), the rest are left raw so that NaN and infinity
// reach later ops. Conditions compare inputs, counters and simple values against constants, which
// keeps control decisions well separated from rounding (see fuzz_bounds.hpp).
class Generator {
public:
    explicit Generator(uint64_t seed) : rng_(seed) {}

    using ValueId = ir::ValueId;

    Case generate(const std::string& name) {
        Case c;
        ir::Program& p = c.program;
        p.name = name;
        int word = 0;
        for (int k = 0, n = integer(1, 4); k < n; ++k) {
            const bool packed = chance(0.15);
            const int w = packed ? 2 : integer(1, 4);
            p.inputs.push_back({"in" + std::to_string(k), ir::Semantic::Param, static_cast<uint8_t>(w), packed, word});
            word += packed ? 1 : w;
        }
        int reg = 0;
        for (int k = 0, n = integer(0, 2); k < n; ++k) {
            const int words = integer(1, 4);
            p.uniforms.push_back(
                {static_cast<uint32_t>(k), "u" + std::to_string(k), ir::MatrixForm::Plain, reg, words});
            reg += words;
        }
        for (int k = 0; k < reg; ++k)
            c.uniforms.push_back(chance(0.3) ? static_cast<float>(integer(-3, 3)) : static_cast<float>(uniform(-3, 3)));
        word = 0;
        for (int k = 0, n = integer(1, 3); k < n; ++k) {
            const bool packed = chance(0.12);
            const int w = packed ? 2 : integer(1, 4);
            p.outputs.push_back(
                {"out" + std::to_string(k), ir::Semantic::Param, static_cast<uint8_t>(w), packed, word});
            word += packed ? 1 : w;
        }
        p.loop_limit = chance(0.3) ? static_cast<uint32_t>(integer(2, 12)) : 32;
        derivatives_ = chance(0.3);
        p.depth = derivatives_ ? 1 : 0;
        limit_ = static_cast<size_t>(integer(25, 90));

        ir::Builder b(p);
        p_ = &p;
        b_ = &b;
        scopes_.assign(1, {});
        for (size_t k = 0; k < p.inputs.size(); ++k) add(b.input(static_cast<int>(k)));
        for (const ir::UniformBlock& u : p.uniforms) add(b.uniform(u.offset, u.words));
        leaves_ = scopes_.back();
        // The declared variables start with a store; loop counters, which later statements read
        // too, may be loaded where no store reached them (variables start at 0 on both sides).
        for (int k = 0, n = integer(1, 3); k < n; ++k) {
            const int w = integer(1, 4);
            const int var = b.variable(ir::Type::f32(w));
            b.store(var, expr(w, 1));
            float_vars_.push_back(var);
        }
        if (chance(0.5)) {
            const int w = chance(0.6) ? 1 : integer(2, 4);
            const int var = b.variable(ir::Type::boolean(w));
            b.store(var, cond(w, 1));
            bool_vars_.push_back(var);
        }
        block(0, integer(2, 6));
        // Outputs read the variables' final values (what the control flow computed) or new values.
        std::vector<ValueId> finals;
        for (int var : float_vars_) finals.push_back(b.load(var));
        for (ValueId v : finals) add(v);
        for (size_t k = 0; k < p.outputs.size(); ++k) {
            const ir::Slot& s = p.outputs[k];
            ValueId v = chance(0.6) ? adapt(finals[integer(0, static_cast<int>(finals.size()) - 1)], s.width)
                                    : expr(s.width, 2);
            if (s.packed && chance(0.7))
                v = b.binary(ir::Op::Mul, b.unary(ir::Op::Abs, v),
                             constant_splat(pick_of({1.0f, 100.0f, 1000.0f, 30000.0f}), 2));
            b.output(static_cast<int>(k), v);
        }
        return c;
    }

private:
    using Op = ir::Op;

    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
    double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
    bool chance(double p) { return uniform(0, 1) < p; }
    template <class T>
    T pick_of(std::initializer_list<T> v) {
        return *(v.begin() + integer(0, static_cast<int>(v.size()) - 1));
    }
    ir::Type type(ValueId v) const { return b_->type(v); }
    bool full() const { return p_->insts.size() >= limit_; }
    void add(ValueId v) { scopes_.back().push_back(v); }

    // A visible value of the given scalar kind, recent ones likelier; no_value if there is none.
    ValueId pick(ir::Scalar s) {
        std::vector<ValueId> all;
        for (const auto& scope : scopes_)
            for (ValueId v : scope)
                if (type(v).scalar == s) all.push_back(v);
        if (all.empty()) return ir::no_value;
        const int n = static_cast<int>(all.size());
        return chance(0.5) ? all[n - 1 - integer(0, std::min(5, n - 1))] : all[integer(0, n - 1)];
    }

    // v reshaped to w components: itself, a swizzle (also broadcast), or a construct of pieces.
    ValueId adapt(ValueId v, int w) {
        const int vw = type(v).width;
        if (vw == w && chance(0.8)) return v;
        auto swizzled = [&](ValueId x, int n) {
            std::vector<int> comps(n);
            for (int& c : comps) c = integer(0, type(x).width - 1);
            return b_->swizzle(x, comps);
        };
        if (w == 1 || chance(0.6)) return swizzled(v, w);
        std::vector<ValueId> parts;
        for (int have = 0; have < w;) {
            ValueId q = parts.empty() ? ir::no_value : pick(type(v).scalar);
            if (q == ir::no_value) q = v;
            const int take = integer(1, std::min<int>(type(q).width, w - have));
            parts.push_back(take == type(q).width ? q : swizzled(q, take));
            have += take;
        }
        return b_->construct(parts);
    }

    ValueId constant_splat(float value, int w) { return b_->constant(value, w); }

    ValueId constant(int w) {
        auto one = [&]() -> float {
            if (chance(0.02)) return pick_of({INFINITY, -INFINITY, NAN, 1e-40f, 3e38f});
            if (chance(0.7))
                return pick_of({0.0f, 1.0f, -1.0f, 0.5f, 2.0f, -2.0f, 3.0f, 0.25f, 10.0f, 3.14159274f, 1e-3f, 100.0f,
                                -0.5f, 4.0f});
            return static_cast<float>(uniform(-5, 5));
        };
        if (chance(0.6)) return constant_splat(one(), w);
        std::array<float, 4> v{};
        for (int c = 0; c < w; ++c) v[c] = one();
        return b_->constant(ir::Type::f32(w), v);
    }

    ValueId positive(int w) { return constant_splat(pick_of({0.125f, 0.25f, 0.5f, 1.0f, 1.5f, 2.0f}), w); }

    // An input or uniform: exact on both sides, so decisions on it are certain.
    ValueId exact_leaf(int w) {
        if (leaves_.empty() || chance(0.2)) return constant(w);
        return adapt(leaves_[integer(0, static_cast<int>(leaves_.size()) - 1)], w);
    }

    ValueId leaf(int w) {
        const ValueId v = pick(ir::Scalar::F32);
        if (v == ir::no_value || chance(0.15)) return constant(w);
        return adapt(v, w);
    }

    // A float expression of width w, up to `depth` ops deep.
    ValueId expr(int w, int depth) {
        if (depth <= 0 || chance(0.2) || full()) return leaf(w);
        ir::Builder& b = *b_;
        const bool safe = chance(0.75);
        auto sub = [&](int width) { return expr(width, depth - 1); };
        ValueId v;
        switch (integer(0, 15)) {
        case 0:
        case 1:
        case 2:
        case 3: {
            const Op op = pick_of({Op::Add, Op::Sub, Op::Mul, Op::Min, Op::Max, Op::Add, Op::Sub, Op::Mul});
            const ValueId x = sub(w);
            v = b.binary(op, x, op == Op::Mul && chance(0.15) ? x : sub(w));
            break;
        }
        case 4: {
            const ValueId y = sub(w);
            const ValueId den = !safe         ? y
                                : chance(0.5) ? b.binary(Op::Add, b.unary(Op::Abs, y), positive(w))
                                              : b.binary(Op::Max, b.unary(Op::Abs, y), positive(w));
            v = b.binary(Op::Div, sub(w), den);
            break;
        }
        case 5: v = b.unary(pick_of({Op::Neg, Op::Abs, Op::Floor, Op::Frac}), sub(w)); break;
        case 6:
        case 7: {
            const Op op = pick_of({Op::Sqrt, Op::Rsqrt, Op::Exp, Op::Exp2, Op::Log, Op::Log2, Op::Sin, Op::Cos});
            ValueId x = sub(w);
            if (safe) {
                switch (op) {
                case Op::Sqrt: x = b.unary(Op::Abs, x); break;
                case Op::Rsqrt:
                case Op::Log:
                case Op::Log2: x = b.binary(Op::Add, b.unary(Op::Abs, x), positive(w)); break;
                case Op::Exp:
                case Op::Exp2: {
                    const float k = pick_of({4.0f, 10.0f, 30.0f});
                    x = b.ternary(Op::Clamp, x, constant_splat(-k, w), constant_splat(k, w));
                    break;
                }
                default: break;
                }
            }
            v = b.unary(op, x);
            break;
        }
        case 8: {
            ValueId x = sub(w), y;
            if (chance(0.3)) {
                y = constant_splat(static_cast<float>(integer(-2, 4)), w);
            } else {
                y = sub(w);
                if (safe) y = b.ternary(Op::Clamp, y, constant_splat(-3, w), constant_splat(3, w));
            }
            if (safe) x = b.binary(Op::Add, b.unary(Op::Abs, x), positive(w));
            v = b.binary(Op::Pow, x, y);
            break;
        }
        case 9: {
            const ValueId x = sub(w);
            if (chance(0.7)) {
                const float lo = pick_of({-1.0f, 0.0f, -4.0f, 0.5f}), hi = lo + pick_of({1.0f, 2.0f, 8.0f, -0.5f});
                v = b.ternary(Op::Clamp, x, constant_splat(lo, w), constant_splat(hi, w));
            } else {
                v = b.ternary(Op::Clamp, x, sub(w), sub(w));
            }
            break;
        }
        case 10: {
            const ValueId t = chance(0.5) ? constant_splat(static_cast<float>(uniform(0, 1)), w) : sub(w);
            v = b.ternary(Op::Lerp, sub(w), sub(w), t);
            break;
        }
        case 11: v = b.ternary(Op::Select, cond(w, depth - 1), sub(w), sub(w)); break;
        case 12: {
            const int n = integer(1, 4);
            switch (integer(0, 3)) {
            case 0: {
                const ValueId x = sub(n);
                v = b.broadcast(b.binary(Op::Dot, x, chance(0.2) ? x : sub(n)), w);
                break;
            }
            case 1: v = b.broadcast(b.unary(Op::Length, sub(n)), w); break;
            case 2:
                v = w > 1 ? b.unary(Op::Normalize, sub(w)) : adapt(b.unary(Op::Normalize, sub(std::max(n, 2))), 1);
                break;
            default: v = adapt(b.binary(Op::Cross, sub(3), sub(3)), w); break;
            }
            break;
        }
        case 13: v = b.broadcast(b.unary(Op::Noise, sub(integer(1, 4))), w); break;
        case 14: v = adapt(sub(integer(1, 4)), w); break;
        default:
            v = float_vars_.empty()
                    ? leaf(w)
                    : adapt(b.load(float_vars_[integer(0, static_cast<int>(float_vars_.size()) - 1)]), w);
            break;
        }
        if (chance(0.08)) {  // keep magnitudes in range now and then
            switch (integer(0, 2)) {
            case 0: v = b.ternary(Op::Clamp, v, constant_splat(-8, w), constant_splat(8, w)); break;
            case 1: v = b.unary(Op::Sin, v); break;
            default: v = b.binary(Op::Div, v, b.binary(Op::Add, b.unary(Op::Abs, v), positive(w))); break;
            }
        }
        return v;
    }

    // A bool tuple of width w.
    ValueId cond(int w, int depth) {
        ir::Builder& b = *b_;
        const ValueId existing = pick(ir::Scalar::Bool);
        const int kind = depth <= 0 || full() ? 0 : integer(0, 10);
        if (kind == 10) return b.ternary(Op::Select, cond(w, depth - 1), cond(w, depth - 1), cond(w, depth - 1));
        if (kind == 7 && existing != ir::no_value) return adapt(existing, w);
        if (kind == 8 && !bool_vars_.empty())
            return adapt(b.load(bool_vars_[integer(0, static_cast<int>(bool_vars_.size()) - 1)]), w);
        if (kind == 9) return b.unary(Op::Not, cond(w, depth - 1));
        if (kind == 6) return b.binary(pick_of({Op::And, Op::Or}), cond(w, depth - 1), cond(w, depth - 1));
        const Op op = pick_of({Op::Lt, Op::Le, Op::Gt, Op::Ge, Op::Eq, Op::Ne});
        const ValueId x = kind < 3 ? leaf(w) : expr(w, depth - 1);
        return b.binary(op, x, chance(0.6) ? constant(w) : leaf(w));
    }

    // A scalar condition for if/break/continue: mostly inputs or loop counters against constants.
    ValueId control_cond() {
        ir::Builder& b = *b_;
        const Op op = pick_of({Op::Lt, Op::Le, Op::Gt, Op::Ge, Op::Eq, Op::Ne});
        const int kind = integer(0, 9);
        if (kind < 2 && !counters_.empty())
            return b.binary(op, b.load(counters_[integer(0, static_cast<int>(counters_.size()) - 1)]),
                            constant_splat(static_cast<float>(integer(0, 4)), 1));
        if (kind < 7) return b.binary(op, chance(0.6) ? exact_leaf(1) : leaf(1), constant(1));
        return cond(1, 2);
    }

    void block(int depth, int statements) {
        for (int k = 0; k < statements && !full(); ++k) statement(depth);
    }

    void statement(int depth) {
        ir::Builder& b = *b_;
        const int kind = integer(0, 99);
        if (kind < 25) {
            const int w = integer(1, 4);
            add(expr(w, integer(1, 3)));
        } else if (kind < 55) {
            store_statement();
        } else if (kind < 62 && !bool_vars_.empty()) {
            const int var = bool_vars_[integer(0, static_cast<int>(bool_vars_.size()) - 1)];
            b.store(var, cond(p_->vars[var].width, 1));
        } else if (kind < 75 && depth < 3) {
            b.marker(Op::If, control_cond());
            scopes_.emplace_back();
            block(depth + 1, integer(1, 3));
            scopes_.pop_back();
            if (chance(0.5)) {
                b.marker(Op::Else);
                scopes_.emplace_back();
                block(depth + 1, integer(1, 3));
                scopes_.pop_back();
            }
            b.marker(Op::EndIf);
        } else if (kind < 85 && depth < 3 && loops_ < 2) {
            loop(depth);
        } else if (kind < 95 && loops_ > 0) {
            exit_statement(depth);
        } else if (depth == 0 && derivatives_) {
            const int w = integer(1, 4);
            const ValueId x = chance(0.5) && !float_vars_.empty()
                                  ? adapt(b.load(float_vars_[integer(0, static_cast<int>(float_vars_.size()) - 1)]), w)
                                  : expr(w, 1);
            add(b.unary(chance(0.5) ? Op::DerivX : Op::DerivY, x));
        } else {
            add(expr(integer(1, 4), 1));
        }
    }

    // A break or continue, alone or at the end of an if, then (mostly) a store, so that lanes
    // that left must not run what follows.
    void exit_statement(int depth) {
        ir::Builder& b = *b_;
        const Op m = chance(0.6) ? Op::Break : Op::Continue;
        if (chance(0.5)) {
            b.marker(m, control_cond());
        } else {
            b.marker(Op::If, control_cond());
            scopes_.emplace_back();
            if (chance(0.5)) statement(depth + 1);
            b.marker(m, chance(0.5) ? b.constant(ir::Type::boolean(1), {1, 0, 0, 0}) : control_cond());
            scopes_.pop_back();
            b.marker(Op::EndIf);
        }
        if (chance(0.7)) store_statement();
    }

    void store_statement() {
        ir::Builder& b = *b_;
        const int var = float_vars_[integer(0, static_cast<int>(float_vars_.size()) - 1)];
        const int w = p_->vars[var].width;
        const ValueId cur = b.load(var);
        ValueId v;
        switch (integer(0, 3)) {
        case 0: v = expr(w, 2); break;
        case 1: v = b.binary(pick_of({Op::Add, Op::Mul, Op::Sub, Op::Max}), cur, expr(w, 1)); break;
        case 2: v = b.ternary(Op::Lerp, cur, expr(w, 1), constant_splat(pick_of({0.25f, 0.5f, 0.9f}), w)); break;
        default: v = b.ternary(Op::Select, cond(w, 1), cur, expr(w, 1)); break;
        }
        b.store(var, v);
    }

    // for (i = start; i < n; i += step) { body } with the exit test at the top, at the bottom,
    // or absent (the body's breaks or Program::loop_limit end it).
    void loop(int depth) {
        ir::Builder& b = *b_;
        const int counter = b.variable(ir::Type::f32(1));
        const float start = chance(0.7) ? 0.0f : static_cast<float>(integer(-2, 2));
        b.store(counter, constant_splat(start, 1));
        ValueId n;
        switch (integer(0, 3)) {
        case 0:
        case 1: n = constant_splat(start + static_cast<float>(integer(0, 6)), 1); break;
        case 2:
            n = b.unary(Op::Floor, b.ternary(Op::Clamp, exact_leaf(1), constant_splat(0, 1), constant_splat(6, 1)));
            break;
        default:
            n = b.binary(Op::Add, constant_splat(start + 2, 1),
                         b.unary(Op::Floor, b.ternary(Op::Clamp, chance(0.7) ? exact_leaf(1) : expr(1, 1),
                                                      constant_splat(-1, 1), constant_splat(3, 1))));
            break;
        }
        const int style = integer(0, 19);  // 0-12 test at the top, 13-16 at the bottom, else none
        b.marker(Op::Loop);
        ++loops_;
        counters_.push_back(counter);
        scopes_.emplace_back();
        if (style < 13) {
            const ValueId i = b.load(counter);
            add(i);
            b.marker(Op::Break, b.binary(chance(0.8) ? Op::Ge : Op::Gt, i, n));
        }
        block(depth + 1, integer(1, 3));
        if (chance(0.5) && !full()) exit_statement(depth + 1);
        if (style >= 13 && style < 17)
            b.marker(Op::Break, b.binary(Op::Ge, b.binary(Op::Add, b.load(counter), constant_splat(1, 1)), n));
        // After the latch only loads and values from outside the loop: a lane that continued
        // skipped the body's definitions.
        scopes_.pop_back();
        scopes_.emplace_back();
        b.marker(Op::Latch);
        b.store(counter, b.binary(Op::Add, b.load(counter), constant_splat(pick_of({1.0f, 1.0f, 2.0f, 0.5f}), 1)));
        if (chance(0.25)) {
            const int var = float_vars_[integer(0, static_cast<int>(float_vars_.size()) - 1)];
            const int w = p_->vars[var].width;
            b.store(var, b.binary(Op::Add, b.load(var), b.binary(Op::Mul, adapt(b.load(counter), w), positive(w))));
        }
        scopes_.pop_back();
        counters_.pop_back();
        --loops_;
        b.marker(Op::EndLoop);
        float_vars_.push_back(counter);
    }

    std::mt19937_64 rng_;
    ir::Program* p_ = nullptr;
    ir::Builder* b_ = nullptr;
    std::vector<std::vector<ValueId>> scopes_;  // values visible per open region
    std::vector<ValueId> leaves_;               // inputs and uniforms
    std::vector<int> float_vars_, bool_vars_, counters_;
    int loops_ = 0;
    bool derivatives_ = false;
    size_t limit_ = 80;
};

}  // namespace smash::fuzz
