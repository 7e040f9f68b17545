// Operators and built-in functions on shader values. Each one records a node; none computes.
#pragma once

#include "smash/frontend/value.hpp"
#include "smash/frontend/variable.hpp"

namespace smash {

namespace detail {

template <class T>
concept Operand = ShaderValue<T> || Number<T>;

// A Number operand takes the other operand's kind and dimension 1.
template <class T>
constexpr SmKind kind_of() {
    if constexpr (Number<T>) return SmKind::Param;
    else return T::kind;
}
template <class T>
constexpr int dim_of() {
    return part_dim<T>();
}

// clang-format 14 misformats requires-clauses (fixed in 15): the regions marked off are kept as written.
// clang-format off
template <class A, class B>
concept BinaryOperands = Operand<A> && Operand<B> && (ShaderValue<A> || ShaderValue<B>);
// clang-format on

template <int N, class T>
Handle widened(const T& v) {
    return make_broadcast(handle_of(v), N);
}

template <SmKind K, int N, class A, class B>
SmExpr<K, N> binary(ir::Op op, const A& a, const B& b) {
    return SmExpr<K, N>(make_node(op, {}, {widened<N>(a), widened<N>(b)}));
}

template <class... T>
constexpr int common_dim() {
    int n = 1;
    ((n = dim_of<T>() > n ? dim_of<T>() : n), ...);
    static_assert(((dim_of<T>() == 1 || dim_of<T>() == n) && ...),
                  "smash: operands have different dimensions; use a swizzle (v(0, 1)) or build a tuple");
    return n;
}

}  // namespace detail

// ---- Arithmetic: tuple op tuple is componentwise; a scalar (or a C++ number) broadcasts.
// clang-format off
template <class A, class B>
    requires detail::BinaryOperands<A, B>
auto operator+(const A& a, const B& b) {
    constexpr int n = detail::broadcast_dim<detail::dim_of<A>(), detail::dim_of<B>()>();
    constexpr SmKind k = detail::additive_kind<detail::kind_of<A>(), detail::kind_of<B>(), false>();
    return detail::binary<k, n>(ir::Op::Add, a, b);
}
template <class A, class B>
    requires detail::BinaryOperands<A, B>
auto operator-(const A& a, const B& b) {
    constexpr int n = detail::broadcast_dim<detail::dim_of<A>(), detail::dim_of<B>()>();
    constexpr SmKind k = detail::additive_kind<detail::kind_of<A>(), detail::kind_of<B>(), true>();
    return detail::binary<k, n>(ir::Op::Sub, a, b);
}
template <class A, class B>
    requires detail::BinaryOperands<A, B>
auto operator*(const A& a, const B& b) {
    constexpr int n = detail::broadcast_dim<detail::dim_of<A>(), detail::dim_of<B>()>();
    return detail::binary<detail::multiplicative_kind<detail::kind_of<A>(), detail::kind_of<B>()>(), n>(ir::Op::Mul, a, b);
}
template <class A, class B>
    requires detail::BinaryOperands<A, B>
auto operator/(const A& a, const B& b) {
    constexpr int n = detail::broadcast_dim<detail::dim_of<A>(), detail::dim_of<B>()>();
    return detail::binary<detail::multiplicative_kind<detail::kind_of<A>(), detail::kind_of<B>()>(), n>(ir::Op::Div, a, b);
}
// clang-format on
template <detail::ShaderValue A>
SmExpr<A::kind, A::dim> operator-(const A& a) {
    return SmExpr<A::kind, A::dim>(detail::make_node(ir::Op::Neg, {}, {a.handle()}));
}

// Compound assignment on variables: v op= x is v = v op x.
// clang-format off
#define SMASH_COMPOUND(op)                                                          \
    template <SmKind K, int N, detail::SlotKind S, bool P, class B>                 \
        requires detail::Operand<B>                                                 \
    SmVariable<K, N, S, P>& operator op##=(SmVariable<K, N, S, P>& v, const B& b) { \
        return v = v op b;                                                          \
    }
// clang-format on
SMASH_COMPOUND(+)
SMASH_COMPOUND(-)
SMASH_COMPOUND(*)
SMASH_COMPOUND(/)
#undef SMASH_COMPOUND

// ---- Products: | is the dot product, & the cross product (parenthesise them: low precedence).
template <detail::ShaderValue A, detail::ShaderValue B>
SmExpr<SmKind::Param, 1> operator|(const A& a, const B& b) {
    static_assert(A::dim == B::dim, "smash: the dot product needs operands of one dimension");
    return SmExpr<SmKind::Param, 1>(detail::make_node(ir::Op::Dot, {}, {a.handle(), b.handle()}));
}
template <detail::ShaderValue A, detail::ShaderValue B>
SmExpr<SmKind::Vector, 3> operator&(const A& a, const B& b) {
    static_assert(A::dim == 3 && B::dim == 3, "smash: the cross product needs two 3-component operands");
    return SmExpr<SmKind::Vector, 3>(detail::make_node(ir::Op::Cross, {}, {a.handle(), b.handle()}));
}

// ---- Functions.
#define SMASH_UNARY(fn, op)                                                              \
    template <detail::ShaderValue A>                                                     \
    SmExpr<A::kind, A::dim> fn(const A& a) {                                             \
        return SmExpr<A::kind, A::dim>(detail::make_node(ir::Op::op, {}, {a.handle()})); \
    }
SMASH_UNARY(normalize, Normalize)
SMASH_UNARY(norm, Normalize)  // the paper's alias
SMASH_UNARY(sqrt, Sqrt)
SMASH_UNARY(rsqrt, Rsqrt)
SMASH_UNARY(exp, Exp)
SMASH_UNARY(exp2, Exp2)
SMASH_UNARY(log, Log)
SMASH_UNARY(log2, Log2)
SMASH_UNARY(sin, Sin)
SMASH_UNARY(cos, Cos)
SMASH_UNARY(tan, Tan)
SMASH_UNARY(abs, Abs)
SMASH_UNARY(floor, Floor)
SMASH_UNARY(frac, Frac)
#undef SMASH_UNARY

template <detail::ShaderValue A>
SmExpr<SmKind::Param, 1> length(const A& a) {
    return SmExpr<SmKind::Param, 1>(detail::make_node(ir::Op::Length, {}, {a.handle()}));
}

// clang-format off
#define SMASH_BINARY_FN(fn, op)                                                                   \
    template <class A, class B>                                                                   \
        requires detail::BinaryOperands<A, B>                                                     \
    auto fn(const A& a, const B& b) {                                                             \
        constexpr int n = detail::broadcast_dim<detail::dim_of<A>(), detail::dim_of<B>()>();     \
        return detail::binary<detail::multiplicative_kind<detail::kind_of<A>(), detail::kind_of<B>()>(), n>( \
            ir::Op::op, a, b);                                                                    \
    }
// clang-format on
SMASH_BINARY_FN(pow, Pow)
SMASH_BINARY_FN(min, Min)
SMASH_BINARY_FN(max, Max)
#undef SMASH_BINARY_FN

// clamp(x, lo, hi) = min(max(x, lo), hi); lerp(a, b, t) = a + t*(b - a).
// clang-format off
template <class X, class L, class H>
    requires(detail::Operand<X> && detail::Operand<L> && detail::Operand<H> &&
             (detail::ShaderValue<X> || detail::ShaderValue<L> || detail::ShaderValue<H>))
auto clamp(const X& x, const L& lo, const H& hi) {
    constexpr int n = detail::common_dim<X, L, H>();
    constexpr SmKind k = detail::ShaderValue<X> ? detail::kind_of<X>() : SmKind::Param;
    return SmExpr<k, n>(detail::make_node(ir::Op::Clamp, {}, {detail::widened<n>(x), detail::widened<n>(lo), detail::widened<n>(hi)}));
}
template <class A, class B, class T>
    requires(detail::Operand<A> && detail::Operand<B> && detail::Operand<T> &&
             (detail::ShaderValue<A> || detail::ShaderValue<B> || detail::ShaderValue<T>))
auto lerp(const A& a, const B& b, const T& t) {
    constexpr int n = detail::common_dim<A, B, T>();
    constexpr SmKind k = detail::ShaderValue<A> ? detail::kind_of<A>() : detail::kind_of<B>();
    return SmExpr<k, n>(detail::make_node(ir::Op::Lerp, {}, {detail::widened<n>(a), detail::widened<n>(b), detail::widened<n>(t)}));
}
// clang-format on

// Projective normalisation: (x/w, y/w, z/w, 1) for a Point4; a Point3 is already normalised and
// becomes (x, y, z, 1).
template <detail::ShaderValue A>
SmExpr<A::kind, 4> projnorm(const A& a) {
    static_assert(A::dim == 3 || A::dim == 4, "smash: projnorm takes a 3- or 4-component point");
    const float one = 1.0f;
    if constexpr (A::dim == 3) {
        return SmExpr<A::kind, 4>(
            detail::make_node(ir::Op::Construct, {}, {a.handle(), detail::make_constant(1, &one)}));
    } else {
        const int xyz[] = {0, 1, 2}, w[] = {3};
        const detail::Handle h = a.handle();
        const detail::Handle q = detail::make_node(
            ir::Op::Div, {},
            {detail::make_swizzle(h, 4, 3, xyz), detail::make_broadcast(detail::make_swizzle(h, 4, 1, w), 3)});
        return SmExpr<A::kind, 4>(detail::make_node(ir::Op::Construct, {}, {q, detail::make_constant(1, &one)}));
    }
}

}  // namespace smash
