// Shader variables: SmInput*, SmOutput*, SmReg* and the paper's type names for them.
#pragma once

#include <type_traits>

#include "smash/error.hpp"
#include "smash/frontend/value.hpp"

namespace smash {

namespace detail {

template <class P>
concept PointerToValue = std::is_pointer_v<P> && ShaderValue<std::remove_cv_t<std::remove_pointer_t<P>>>;

template <class P>
const auto& checked_deref(P p) {
    if (!p) throw Error("a null pointer to an attribute or shader value used in a shader");
    return *p;
}

template <SmKind K, int N, bool Packed>
constexpr const char* type_name() {
    if constexpr (Packed) return "Param2us";
    constexpr const char* names[6][4] = {
        {"Param1f", "Param2f", "Param3f", "Param4f"},     {"Point1f", "Point2f", "Point3f", "Point4f"},
        {"Vector1f", "Vector2f", "Vector3f", "Vector4f"}, {"Normal1f", "Normal2f", "Normal3f", "Normal4f"},
        {"Color1f", "Color2f", "Color3f", "Color4f"},     {"TexCoord1f", "TexCoord2f", "TexCoord3f", "TexCoord4f"}};
    return names[static_cast<int>(K)][N - 1];
}

}  // namespace detail

// A named slot of the shader being captured. Inputs are read from the packet in declaration
// order (and may be assigned); outputs start at zero and are written to the packet in declaration
// order; registers are temporaries. Reading a variable gives its value at that point of the
// shader; assigning records a statement.
template <SmKind K, int N, detail::SlotKind S, bool Packed = false>
class SmVariable : public SmSwizzles<SmVariable<K, N, S, Packed>, K, N> {
    static_assert(!Packed || N == 2, "smash: only 2-component parameters pack into one word (Param2us)");

public:
    static constexpr SmKind kind = K;
    static constexpr int dim = N;

    explicit SmVariable(const char* name = nullptr)
        : slot_(detail::declare_slot(S, detail::semantic_of(K), N, Packed, name, detail::type_name<K, N, Packed>())) {}

    // Registers may start from a value: SmRegPoint3f pv = modelview * pm;
    // clang-format 14 misformats requires-clauses (fixed in 15): the regions marked off are kept as written.
    // clang-format off
    template <detail::ShaderValue V>
        requires(S == detail::SlotKind::Register && (V::dim == N || V::dim == 1))
    SmVariable(const V& v) : SmVariable() {
        assign(v);
    }
    // ... or from a number: SmRegParam1f n = 0.0;
    template <detail::Number T>
        requires(S == detail::SlotKind::Register)
    SmVariable(T v) : SmVariable() {
        assign_handle(detail::make_broadcast(detail::handle_of(v), N));
    }
    // ... or from parts: SmRegVector3f((a|t1), (a|t2), (a|nv));
    template <class... P>
        requires(S == detail::SlotKind::Register && sizeof...(P) >= 2 &&
                 ((detail::Number<P> || detail::ShaderValue<P>) && ...) && (detail::part_dim<P>() + ...) == N)
    SmVariable(const P&... parts) : SmVariable() {
        assign_handle(detail::make_tuple(parts...));
    }
    SmVariable(const SmVariable& other) requires(S == detail::SlotKind::Register) : SmVariable() { assign(other); }
    // A pointer to a value (an attribute made with new, say) stands for what it points to.
    template <class P>
        requires(S == detail::SlotKind::Register && detail::PointerToValue<P>)
    SmVariable(P p) : SmVariable() {
        assign(detail::checked_deref(p));
    }
    template <class P>
        requires detail::PointerToValue<P>
    SmVariable& operator=(P p) {
        return *this = detail::checked_deref(p);
    }

    SmVariable& operator=(const SmVariable& other) {
        assign(other);
        return *this;
    }
    template <detail::ShaderValue V>
        requires(V::dim == N || V::dim == 1)
    SmVariable& operator=(const V& v) {
        assign(v);
        return *this;
    }
    template <detail::ShaderValue V>
        requires(V::dim != N && V::dim != 1)
    SmVariable& operator=(const V&) {
        static_assert(V::dim == N, "smash: the value assigned has a different number of components than the "
                                   "variable; use a swizzle (v(0, 1)) or build a tuple");
        return *this;
    }
    // clang-format on
    template <detail::Number T>
    SmVariable& operator=(T v) {
        assign_handle(detail::make_broadcast(detail::handle_of(v), N));
        return *this;
    }

    detail::Handle handle() const { return detail::read_slot(slot_); }
    detail::SlotRef slot() const { return slot_; }

private:
    template <class V>
    void assign(const V& v) {
        assign_handle(detail::make_broadcast(v.handle(), N));
    }
    void assign_handle(detail::Handle h) { detail::assign_slot(slot_, h); }
    detail::SlotRef slot_;
};

template <SmKind K, int N, bool Packed = false>
using SmInput = SmVariable<K, N, detail::SlotKind::Input, Packed>;
template <SmKind K, int N, bool Packed = false>
using SmOutput = SmVariable<K, N, detail::SlotKind::Output, Packed>;
template <SmKind K, int N>
using SmReg = SmVariable<K, N, detail::SlotKind::Register>;

// The paper's names: SmInputNormal3f, SmOutputPoint4f, SmRegParam1f, SmColor3f(...), ...
#define SMASH_DECLARE_TYPES(Kind, Dim)                          \
    using SmInput##Kind##Dim##f = SmInput<SmKind::Kind, Dim>;   \
    using SmOutput##Kind##Dim##f = SmOutput<SmKind::Kind, Dim>; \
    using SmReg##Kind##Dim##f = SmReg<SmKind::Kind, Dim>;       \
    using Sm##Kind##Dim##f = SmExpr<SmKind::Kind, Dim>;
#define SMASH_DECLARE_KIND(Kind) \
    SMASH_DECLARE_TYPES(Kind, 1) SMASH_DECLARE_TYPES(Kind, 2) SMASH_DECLARE_TYPES(Kind, 3) SMASH_DECLARE_TYPES(Kind, 4)
SMASH_DECLARE_KIND(Param)
SMASH_DECLARE_KIND(Point)
SMASH_DECLARE_KIND(Vector)
SMASH_DECLARE_KIND(Normal)
SMASH_DECLARE_KIND(Color)
SMASH_DECLARE_KIND(TexCoord)
#undef SMASH_DECLARE_KIND
#undef SMASH_DECLARE_TYPES

// Two 16-bit values in one packet word (fragment positions): read as two floats 0..65535;
// written rounded to nearest and clamped.
using SmInputParam2us = SmInput<SmKind::Param, 2, true>;
using SmOutputParam2us = SmOutput<SmKind::Param, 2, true>;

}  // namespace smash
