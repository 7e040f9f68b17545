// Operators and functions on pointers to shader values, attributes and matrix attributes: the
// paper's "operators are overloaded on both the classes themselves and pointers to them so either
// implicit or explicit allocation and deallocation can be used" (section 4).
//
//   SmAttributeColor3f* tint = new SmAttributeColor3f("tint");
//   fc = tint * ec;  fc += tint;  c = normalize(n_ptr) | lvv;  pd = perspective_ptr * pv;
//
// C++ lets an operator be overloaded only where one operand is of class type, so these cannot
// work and do not compile: an operator between two pointers (tint * other_ptr, a | b_ptr with
// both pointers), a pointer and a number (tint * 2.0), unary minus on a pointer (-tint), and
// subscripts (tex_ptr[u]: write (*tex_ptr)[u]). Dereference one operand there (*tint * 2.0).
// Functions take pointers anywhere (pow(tint_ptr, 2.0), clamp(x, lo_ptr, hi_ptr)).
#pragma once

#include <type_traits>

#include "smash/error.hpp"
#include "smash/frontend/attribute.hpp"
#include "smash/frontend/operators.hpp"

namespace smash {

namespace detail {

template <class T>
using pointee_t = std::remove_cv_t<std::remove_pointer_t<T>>;

// A pointer to something the DSL takes by value: a shader value or a matrix attribute.
// clang-format 14 misformats requires-clauses (fixed in 15) and these macros' trailing return
// types (`->decltype`, `v op * b`): the regions marked off are kept as written.
// clang-format off
template <class T>
concept ValuePointer = std::is_pointer_v<T> && (ShaderValue<pointee_t<T>> || MatrixLike<pointee_t<T>>);
// clang-format on

template <class T>
const auto& deref(const T& v) {
    if constexpr (std::is_pointer_v<T>) {
        if (!v) throw Error("a null pointer to an attribute or shader value used in a shader expression");
        return *v;
    } else {
        return v;
    }
}

template <class... T>
concept AnyPointer = (ValuePointer<T> || ...);

}  // namespace detail

// clang-format off
#define SMASH_POINTER_OPERATOR(op)                                                         \
    template <class A, class B>                                                            \
        requires detail::AnyPointer<A, B>                                                  \
    auto operator op(const A& a, const B& b) -> decltype(detail::deref(a) op detail::deref(b)) { \
        return detail::deref(a) op detail::deref(b);                                       \
    }
SMASH_POINTER_OPERATOR(+)
SMASH_POINTER_OPERATOR(-)
SMASH_POINTER_OPERATOR(*)
SMASH_POINTER_OPERATOR(/)
SMASH_POINTER_OPERATOR(|)
SMASH_POINTER_OPERATOR(&)
#undef SMASH_POINTER_OPERATOR

#define SMASH_POINTER_COMPOUND(op)                                                            \
    template <SmKind K, int N, detail::SlotKind S, bool P, detail::ValuePointer B>            \
    auto operator op##=(SmVariable<K, N, S, P>& v, const B& b) -> decltype(v = v op *b) {     \
        return v = v op detail::deref(b);                                                     \
    }
SMASH_POINTER_COMPOUND(+)
SMASH_POINTER_COMPOUND(-)
SMASH_POINTER_COMPOUND(*)
SMASH_POINTER_COMPOUND(/)
#undef SMASH_POINTER_COMPOUND

#define SMASH_POINTER_UNARY(fn)                                                   \
    template <detail::ValuePointer A>                                             \
    auto fn(const A& a) -> decltype(fn(*a)) {                                     \
        return fn(detail::deref(a));                                              \
    }
SMASH_POINTER_UNARY(normalize)
SMASH_POINTER_UNARY(norm)
SMASH_POINTER_UNARY(sqrt)
SMASH_POINTER_UNARY(rsqrt)
SMASH_POINTER_UNARY(exp)
SMASH_POINTER_UNARY(exp2)
SMASH_POINTER_UNARY(log)
SMASH_POINTER_UNARY(log2)
SMASH_POINTER_UNARY(sin)
SMASH_POINTER_UNARY(cos)
SMASH_POINTER_UNARY(tan)
SMASH_POINTER_UNARY(abs)
SMASH_POINTER_UNARY(floor)
SMASH_POINTER_UNARY(frac)
SMASH_POINTER_UNARY(length)
SMASH_POINTER_UNARY(projnorm)
SMASH_POINTER_UNARY(transpose)
SMASH_POINTER_UNARY(inverse)
SMASH_POINTER_UNARY(adjoint)
#undef SMASH_POINTER_UNARY

#define SMASH_POINTER_BINARY_FN(fn)                                                         \
    template <class A, class B>                                                             \
        requires detail::AnyPointer<A, B>                                                   \
    auto fn(const A& a, const B& b) -> decltype(fn(detail::deref(a), detail::deref(b))) {   \
        return fn(detail::deref(a), detail::deref(b));                                      \
    }
SMASH_POINTER_BINARY_FN(pow)
SMASH_POINTER_BINARY_FN(min)
SMASH_POINTER_BINARY_FN(max)
#undef SMASH_POINTER_BINARY_FN

#define SMASH_POINTER_TERNARY_FN(fn)                                                                       \
    template <class A, class B, class C>                                                                   \
        requires detail::AnyPointer<A, B, C>                                                               \
    auto fn(const A& a, const B& b, const C& c) -> decltype(fn(detail::deref(a), detail::deref(b), detail::deref(c))) { \
        return fn(detail::deref(a), detail::deref(b), detail::deref(c));                                   \
    }
SMASH_POINTER_TERNARY_FN(clamp)
SMASH_POINTER_TERNARY_FN(lerp)
#undef SMASH_POINTER_TERNARY_FN
// clang-format on

}  // namespace smash
