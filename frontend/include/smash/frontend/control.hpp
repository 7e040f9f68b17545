// Conditions and control keywords: comparisons give SmCond masks; SmIF .. SmENDFOR record
// tokens that SmEndShader() parses into structured control flow (masked on SIMD lanes).
#pragma once

#include <utility>

#include "smash/frontend/operators.hpp"

namespace smash {

// A per-lane truth value with N components, from a comparison.
template <int N>
class SmCond {
public:
    static constexpr int dim = N;
    explicit SmCond(detail::Handle h) : h_(h) {}
    detail::Handle handle() const { return h_; }

private:
    detail::Handle h_;
};

namespace detail {

template <int N, class A, class B>
SmCond<N> compare(ir::Op op, const A& a, const B& b) {
    return SmCond<N>(make_node(op, {}, {widened<N>(a), widened<N>(b)}));
}

}  // namespace detail

// clang-format 14 misformats requires-clauses (fixed in 15): the regions marked off are kept as written.
// clang-format off
#define SMASH_COMPARE(sym, op)                                                                  \
    template <class A, class B>                                                                 \
        requires detail::BinaryOperands<A, B>                                                   \
    auto operator sym(const A& a, const B& b) {                                                 \
        constexpr int n = detail::broadcast_dim<detail::dim_of<A>(), detail::dim_of<B>()>();   \
        return detail::compare<n>(ir::Op::op, a, b);                                            \
    }
// clang-format on
SMASH_COMPARE(<, Lt)
SMASH_COMPARE(<=, Le)
SMASH_COMPARE(>, Gt)
SMASH_COMPARE(>=, Ge)
SMASH_COMPARE(==, Eq)
SMASH_COMPARE(!=, Ne)
#undef SMASH_COMPARE

// Logic on conditions: both operands are always evaluated (they are lane masks, not branches).
template <int N>
SmCond<N> operator&&(const SmCond<N>& a, const SmCond<N>& b) {
    return SmCond<N>(detail::make_node(ir::Op::And, {}, {a.handle(), b.handle()}));
}
template <int N>
SmCond<N> operator||(const SmCond<N>& a, const SmCond<N>& b) {
    return SmCond<N>(detail::make_node(ir::Op::Or, {}, {a.handle(), b.handle()}));
}
template <int N>
SmCond<N> operator!(const SmCond<N>& a) {
    return SmCond<N>(detail::make_node(ir::Op::Not, {}, {a.handle()}));
}

// cond(c, a, b): a where c holds, b elsewhere, per lane (and per component for an N-wide c).
// clang-format off
template <int M, class A, class B>
    requires(detail::Operand<A> && detail::Operand<B>)
auto cond(const SmCond<M>& c, const A& a, const B& b) {
    constexpr int n = detail::broadcast_dim<detail::dim_of<A>(), detail::dim_of<B>()>();
    static_assert(M == 1 || M == n, "smash: cond() needs a 1-component condition or one as wide as the values");
    constexpr SmKind k = detail::multiplicative_kind<detail::kind_of<A>(), detail::kind_of<B>()>();
    const detail::Handle ch = M == 1 && n > 1 ? detail::make_broadcast(c.handle(), n) : c.handle();
    return SmExpr<k, n>(detail::make_node(ir::Op::Select, {}, {ch, detail::widened<n>(a), detail::widened<n>(b)}));
}
template <int M, class A, class B>
    requires(detail::Operand<A> && detail::Operand<B>)
auto select(const SmCond<M>& c, const A& a, const B& b) {
    return cond(c, a, b);
}
// clang-format on

// ---- Control keywords (the paper's section 2). Conditions are 1-component SmCond values.
inline void SmIF(const SmCond<1>& c) { detail::record_control(detail::StmtKind::If, c.handle()); }
inline void SmELSEIF(const SmCond<1>& c) { detail::record_control(detail::StmtKind::ElseIf, c.handle()); }
inline void SmELSE() { detail::record_control(detail::StmtKind::Else); }
inline void SmENDIF() { detail::record_control(detail::StmtKind::EndIf); }
inline void SmWHILE(const SmCond<1>& c) { detail::record_control(detail::StmtKind::While, c.handle()); }
inline void SmENDWHILE() { detail::record_control(detail::StmtKind::EndWhile); }
inline void SmDO() { detail::record_control(detail::StmtKind::Do); }
inline void SmUNTIL(const SmCond<1>& c) { detail::record_control(detail::StmtKind::Until, c.handle()); }
inline void SmBREAK() { detail::record_control(detail::StmtKind::Break); }
inline void SmCONTINUE() { detail::record_control(detail::StmtKind::Continue); }

// SmFOR(init, cond, inc) takes three callables, so that their statements are recorded in the
// right order (C++ evaluates plain arguments in an unspecified order): init runs now, cond is
// evaluated at the top of every iteration, inc runs after the body and any SmCONTINUE. The
// SM_FOR macro writes the lambdas: SM_FOR(i = 0, i < n, i += 1) ... SM_ENDFOR
template <class Init, class Cond, class Inc>
void SmFOR(Init&& init, Cond&& cond, Inc&& inc) {
    init();
    const SmCond<1> c = cond();
    detail::record_control(detail::StmtKind::For, c.handle());
    detail::push_for_increment(std::forward<Inc>(inc));
}
inline void SmENDFOR() { detail::pop_for_increment(); }

}  // namespace smash

// The paper's macros: hide the semicolons and parentheses.
#define SM_IF(cond) ::smash::SmIF(cond);
#define SM_ELSEIF(cond) ::smash::SmELSEIF(cond);
#define SM_ELSE ::smash::SmELSE();
#define SM_ENDIF ::smash::SmENDIF();
#define SM_WHILE(cond) ::smash::SmWHILE(cond);
#define SM_ENDWHILE ::smash::SmENDWHILE();
#define SM_DO ::smash::SmDO();
#define SM_UNTIL(cond) ::smash::SmUNTIL(cond);
#define SM_FOR(init, cond, inc) ::smash::SmFOR([&] { init; }, [&] { return (cond); }, [&] { inc; });
#define SM_ENDFOR ::smash::SmENDFOR();
#define SM_BREAK ::smash::SmBREAK();
#define SM_CONTINUE ::smash::SmCONTINUE();
