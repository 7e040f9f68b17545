// Shader values: SmExpr (an expression), the kinds (Point, Vector, ...) and their rules, swizzles.
#pragma once

#include <concepts>
#include <type_traits>

#include "smash/frontend/capture.hpp"

namespace smash {

// The paper's semantic kinds. They decide how matrices act (a Point translates, a Vector does
// not, a Normal is a row vector) and what arithmetic means (Point - Point is a Vector).
enum class SmKind : uint8_t { Param, Point, Vector, Normal, Color, TexCoord };

namespace detail {

constexpr ir::Semantic semantic_of(SmKind k) { return static_cast<ir::Semantic>(k); }

// Anything usable as a shader value: expressions, inputs, outputs, registers, attributes.
template <class T>
concept ShaderValue = requires(const T& t) {
    { t.handle() } -> std::same_as<Handle>;
    { T::kind } -> std::convertible_to<SmKind>;
    { T::dim } -> std::convertible_to<int>;
};

template <class T>
concept Number = std::is_arithmetic_v<T>;

template <class T>
constexpr int part_dim() {
    if constexpr (Number<T>) return 1;
    else return T::dim;
}

template <class T>
Handle handle_of(const T& v) {
    if constexpr (Number<T>) {
        const float f = static_cast<float>(v);
        return make_constant(1, &f);
    } else {
        return v.handle();
    }
}

// The kind of a + b and a - b: Point - Point = Vector, Point +- Vector = Point; Param takes the
// other operand's kind; otherwise the left operand's.
template <SmKind A, SmKind B, bool Subtract>
constexpr SmKind additive_kind() {
    static_assert(Subtract || !(A == SmKind::Point && B == SmKind::Point),
                  "smash: adding two Points has no meaning; subtract them to get a Vector, or convert one "
                  "to a Vector explicitly");
    if constexpr (A == SmKind::Point && B == SmKind::Point) return SmKind::Vector;
    else if constexpr (A == SmKind::Param) return B;
    else if constexpr (B == SmKind::Point) return SmKind::Point;
    else return A;
}

template <SmKind A, SmKind B>
constexpr SmKind multiplicative_kind() {
    if constexpr (A == SmKind::Param) return B;
    else return A;
}

template <int A, int B>
constexpr int broadcast_dim() {
    static_assert(A == B || A == 1 || B == 1,
                  "smash: operands have different dimensions; use a swizzle (v(0, 1)) or build a tuple");
    return A > B ? A : B;
}

}  // namespace detail

template <SmKind K, int N>
class SmExpr;

// Swizzles shared by every value type: v(0, 2) picks components, v.x() .. v.w() one component.
template <class Derived, SmKind K, int N>
class SmSwizzles {
public:
    // clang-format 14 misformats requires-clauses (fixed in 15): the regions marked off are kept as written.
    // clang-format off
    template <std::integral... I>
        requires(sizeof...(I) >= 1 && sizeof...(I) <= 4)
    SmExpr<K, sizeof...(I)> operator()(I... index) const {
        const int comps[] = {static_cast<int>(index)...};
        return SmExpr<K, sizeof...(I)>(
            detail::make_swizzle(self().handle(), N, sizeof...(I), comps));
    }
    // clang-format on
    SmExpr<K, 1> x() const { return (*this)(0); }
    SmExpr<K, 1> y() const requires(N >= 2) { return (*this)(1); }
    SmExpr<K, 1> z() const requires(N >= 3) { return (*this)(2); }
    SmExpr<K, 1> w() const requires(N >= 4) { return (*this)(3); }

private:
    const Derived& self() const { return static_cast<const Derived&>(*this); }
};

namespace detail {

// Builds a tuple from numbers and values whose dimensions add up to N.
template <class... P>
Handle make_tuple(const P&... parts) {
    if constexpr ((Number<P> && ...)) {
        const float values[] = {static_cast<float>(parts)...};
        return make_constant(sizeof...(P), values);
    } else {
        const Handle hs[] = {handle_of(parts)...};
        switch (sizeof...(P)) {
        case 1: return hs[0];
        case 2: return make_node(ir::Op::Construct, {}, {hs[0], hs[1]});
        case 3: return make_node(ir::Op::Construct, {}, {hs[0], hs[1], hs[2]});
        default: return make_node(ir::Op::Construct, {}, {hs[0], hs[1], hs[2], hs[3]});
        }
    }
}

}  // namespace detail

// An expression value: the result of an operator or function, or a tuple built from parts
// (SmColor3f(0.0, 0.0, 0.0), SmVector3f(a, b, c)).
template <SmKind K, int N>
class SmExpr : public SmSwizzles<SmExpr<K, N>, K, N> {
    static_assert(N >= 1 && N <= 4, "smash: tuples have 1 to 4 components");

public:
    static constexpr SmKind kind = K;
    static constexpr int dim = N;

    explicit SmExpr(detail::Handle h) : h_(h) {}
    // Numbers and values whose components add up to N.
    // clang-format off
    template <class... P>
        requires(sizeof...(P) >= 1 && ((detail::Number<P> || detail::ShaderValue<P>) && ...) &&
                 (detail::part_dim<P>() + ...) == N && !(sizeof...(P) == 1 && (detail::ShaderValue<P> && ...)))
    SmExpr(const P&... parts) : h_(detail::make_tuple(parts...)) {}
    // A value of another kind with the same dimension (e.g. a Param3f used as a Color).
    template <detail::ShaderValue V>
        requires(V::dim == N)
    SmExpr(const V& v) : h_(v.handle()) {}
    // clang-format on

    detail::Handle handle() const { return h_; }

private:
    detail::Handle h_;
};

}  // namespace smash
