// Named attributes: host-side values (tuples and matrices) that shaders read from constant
// registers. Setting one takes effect at the next bind or uniform snapshot.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "smash/frontend/value.hpp"

namespace smash {

namespace detail {

// The process-wide attribute registry (thread-safe). Matrices store 16 floats row-major.
uint32_t attribute_create(int words, const char* type_name, const char* name);
void attribute_destroy(uint32_t id);
void attribute_set(uint32_t id, const float* values);
void attribute_get(uint32_t id, float* values);
void attribute_push(uint32_t id);
void attribute_pop(uint32_t id);
void attribute_rename(uint32_t id, const std::string& name);
void attribute_set_constant(uint32_t id, bool constant);
bool attribute_is_constant(uint32_t id);
std::string attribute_name(uint32_t id);
// The live attributes named `name` (shader files bind by name), and an attribute's size in words.
std::vector<uint32_t> attribute_find(const std::string& name);
int attribute_words(uint32_t id);

// Owns one registry entry; movable, not copyable.
class AttributeBase {
public:
    AttributeBase(int words, const char* type_name, const char* name) : id_(attribute_create(words, type_name, name)) {}
    ~AttributeBase() {
        if (id_) attribute_destroy(id_);
    }
    AttributeBase(const AttributeBase&) = delete;
    AttributeBase& operator=(const AttributeBase&) = delete;
    AttributeBase(AttributeBase&& o) noexcept : id_(o.id_) { o.id_ = 0; }

    uint32_t id() const { return id_; }
    // Saves the current value on this attribute's stack / restores the last saved one.
    void push() { attribute_push(id_); }
    void pop() { attribute_pop(id_); }
    void name(const std::string& n) { attribute_rename(id_, n); }
    std::string name() const { return attribute_name(id_); }
    // A constant attribute is folded into the kernels compiled while it is marked: they are
    // specialised on its current value (compile again after changing it). Off by default.
    void constant(bool c) { attribute_set_constant(id_, c); }
    bool constant() const { return attribute_is_constant(id_); }

protected:
    uint32_t id_;
};

}  // namespace detail

// A tuple attribute (SmAttributeColor3f light_color;). In a shader it reads as a value.
template <SmKind K, int N>
class SmAttribute : public detail::AttributeBase, public SmSwizzles<SmAttribute<K, N>, K, N> {
public:
    static constexpr SmKind kind = K;
    static constexpr int dim = N;

    explicit SmAttribute(const char* name = nullptr) : AttributeBase(N, "attribute", name) {}
    // clang-format 14 misformats requires-clauses (fixed in 15): the regions marked off are kept as written.
    // clang-format off
    template <detail::Number... T>
        requires(sizeof...(T) == N)
    SmAttribute(T... values) : SmAttribute() {
        set({static_cast<float>(values)...});
    }
    // clang-format on

    void set(const std::array<float, N>& v) { detail::attribute_set(id_, v.data()); }
    std::array<float, N> value() const {
        std::array<float, N> v;
        detail::attribute_get(id_, v.data());
        return v;
    }
    SmAttribute& operator=(const glm::vec<N, float>& v) {
        std::array<float, N> a;
        for (int i = 0; i < N; ++i) a[i] = v[i];
        set(a);
        return *this;
    }
    // clang-format off
    template <detail::Number T>
        requires(N == 1)
    SmAttribute& operator=(T v) {
        set({static_cast<float>(v)});
        return *this;
    }
    // clang-format on

    detail::Handle handle() const { return detail::read_attribute(id_, ir::MatrixForm::Plain, N, 0, N); }
};

// Attribute arrays indexed by host ints (hf_alpha[m]).
template <class Attribute>
class SmAttributeArray {
public:
    // With a name, item i is named "name[i]" (shader files bind attributes by name).
    explicit SmAttributeArray(size_t n, const char* name = nullptr) {
        items_.reserve(n);
        for (size_t i = 0; i < n; ++i)
            if (name) items_.emplace_back((std::string(name) + "[" + std::to_string(i) + "]").c_str());
            else items_.emplace_back();
    }
    Attribute& operator[](size_t i) { return items_.at(i); }
    const Attribute& operator[](size_t i) const { return items_.at(i); }
    size_t size() const { return items_.size(); }

private:
    std::vector<Attribute> items_;
};

#define SMASH_DECLARE_ATTRIBUTES(Kind, Dim)                           \
    using SmAttribute##Kind##Dim##f = SmAttribute<SmKind::Kind, Dim>; \
    using SmAttributeArray##Kind##Dim##f = SmAttributeArray<SmAttribute##Kind##Dim##f>;
#define SMASH_DECLARE_ATTRIBUTE_KIND(Kind) \
    SMASH_DECLARE_ATTRIBUTES(Kind, 1)      \
    SMASH_DECLARE_ATTRIBUTES(Kind, 2) SMASH_DECLARE_ATTRIBUTES(Kind, 3) SMASH_DECLARE_ATTRIBUTES(Kind, 4)
SMASH_DECLARE_ATTRIBUTE_KIND(Param)
SMASH_DECLARE_ATTRIBUTE_KIND(Point)
SMASH_DECLARE_ATTRIBUTE_KIND(Vector)
SMASH_DECLARE_ATTRIBUTE_KIND(Normal)
SMASH_DECLARE_ATTRIBUTE_KIND(Color)
SMASH_DECLARE_ATTRIBUTE_KIND(TexCoord)
#undef SMASH_DECLARE_ATTRIBUTE_KIND
#undef SMASH_DECLARE_ATTRIBUTES

// ---- Matrices --------------------------------------------------------------------------------

// Affine (3x4: the last row is 0 0 0 1, so a 3-component point stays 3-component), projective and
// general 4x4 matrices.
enum class SmMatrixShape : uint8_t { Affine, Projective, General };

// A matrix attribute as a shader sees it: which attribute, which form (inverse, adjoint), and
// whether transposed. transpose/inverse/adjoint compose; the form is computed on the host.
template <SmMatrixShape Shape, bool Transposed>
struct SmMatrixRef {
    uint32_t id;
    ir::MatrixForm base;  // Plain, Inverse or Adjoint
};

template <SmMatrixShape Shape>
class SmMatrixAttribute : public detail::AttributeBase {
public:
    explicit SmMatrixAttribute(const char* name = nullptr) : AttributeBase(16, "matrix", name) { set(glm::mat4(1.0f)); }
    // From GLM (column-major, as GLM and OpenGL store matrices). An affine matrix's last row is
    // forced to 0 0 0 1.
    SmMatrixAttribute& operator=(const glm::mat4& m) {
        set(m);
        return *this;
    }
    void set(const glm::mat4& m) {
        float rows[16];
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) rows[4 * r + c] = m[c][r];
        if constexpr (Shape == SmMatrixShape::Affine) rows[12] = rows[13] = rows[14] = 0, rows[15] = 1;
        detail::attribute_set(id_, rows);
    }
    // Row-major floats: 12 for an affine matrix, 16 otherwise.
    void set_rows(const float* rows) {
        float m[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
        for (int i = 0; i < (Shape == SmMatrixShape::Affine ? 12 : 16); ++i) m[i] = rows[i];
        detail::attribute_set(id_, m);
    }
    glm::mat4 value() const {
        float rows[16];
        detail::attribute_get(id_, rows);
        glm::mat4 m;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) m[c][r] = rows[4 * r + c];
        return m;
    }
    operator SmMatrixRef<Shape, false>() const { return {id_, ir::MatrixForm::Plain}; }
};

using SmAttributeAffXform3x4f = SmMatrixAttribute<SmMatrixShape::Affine>;
using SmAttributeProjXform4x4f = SmMatrixAttribute<SmMatrixShape::Projective>;
using SmAttributeMatrix4x4f = SmMatrixAttribute<SmMatrixShape::General>;

namespace detail {

template <class M>
struct matrix_ref_of;
template <SmMatrixShape S>
struct matrix_ref_of<SmMatrixAttribute<S>> {
    using type = SmMatrixRef<S, false>;
};
template <SmMatrixShape S, bool T>
struct matrix_ref_of<SmMatrixRef<S, T>> {
    using type = SmMatrixRef<S, T>;
};
template <class M>
using matrix_ref_t = typename matrix_ref_of<std::remove_cvref_t<M>>::type;

// clang-format off
template <class M>
concept MatrixLike = requires { typename matrix_ref_t<M>; };
// clang-format on

template <class R>
struct ref_traits;
template <SmMatrixShape S, bool T>
struct ref_traits<SmMatrixRef<S, T>> {
    static constexpr SmMatrixShape shape = S;
    static constexpr bool transposed = T;
};

ir::MatrixForm matrix_form(ir::MatrixForm base, bool transposed);
ir::MatrixForm inverse_of(ir::MatrixForm base);  // throws smash::Error for an adjoint
ir::MatrixForm adjoint_of(ir::MatrixForm base);  // throws smash::Error unless base is Plain

}  // namespace detail

template <detail::MatrixLike M>
auto transpose(const M& m) {
    using R = detail::matrix_ref_t<M>;
    const R r = m;
    return SmMatrixRef<detail::ref_traits<R>::shape, !detail::ref_traits<R>::transposed>{r.id, r.base};
}
template <detail::MatrixLike M>
detail::matrix_ref_t<M> inverse(const M& m) {
    detail::matrix_ref_t<M> r = m;
    r.base = detail::inverse_of(r.base);
    return r;
}
template <detail::MatrixLike M>
detail::matrix_ref_t<M> adjoint(const M& m) {
    detail::matrix_ref_t<M> r = m;
    r.base = detail::adjoint_of(r.base);
    return r;
}

namespace detail {

// M * v, v a column. An affine matrix keeps a 3-component value 3-component; a 3-component Point
// gets w = 1 (it translates), other 3-component values w = 0 (they do not).
template <SmMatrixShape Shape, bool Transposed, class V>
auto matrix_times(const SmMatrixRef<Shape, Transposed>& m, const V& v) {
    static_assert(V::dim == 3 || V::dim == 4, "smash: matrices act on 3- or 4-component values");
    constexpr bool affine3 = Shape == SmMatrixShape::Affine && !Transposed && V::dim == 3;
    constexpr int out_dim = affine3 ? 3 : 4;
    constexpr bool append_one = V::dim == 3 && V::kind == SmKind::Point;
    return SmExpr<V::kind, out_dim>(
        matrix_times_column(m.id, matrix_form(m.base, Transposed), out_dim, v.handle(), V::dim, append_one));
}

}  // namespace detail

// Column vector on the right: an affine matrix translates a Point3 and not a Vector3; a
// projective one takes a Point3 to a homogeneous Point4.
template <detail::MatrixLike M, detail::ShaderValue V>
auto operator*(const M& m, const V& v) {
    static_assert(V::kind != SmKind::Normal,
                  "smash: a Normal on the right of a matrix is not transformed as a normal; write n * inverse(m) "
                  "(the normal as a row vector times the inverse)");
    return detail::matrix_times(detail::matrix_ref_t<M>(m), v);
}

// Row vector on the left: v * m = transpose(m) * v. A 3-component direction (Normal, Vector)
// meets only the upper 3x3 block and stays 3-component: normals transform as n * inverse(m).
template <detail::ShaderValue V, detail::MatrixLike M>
auto operator*(const V& v, const M& m) {
    const auto t = transpose(m);
    if constexpr (V::dim == 3 && (V::kind == SmKind::Normal || V::kind == SmKind::Vector)) {
        using R = std::remove_cvref_t<decltype(t)>;
        return SmExpr<V::kind, 3>(detail::matrix_times_column(
            t.id, detail::matrix_form(t.base, detail::ref_traits<R>::transposed), 3, v.handle(), 3, false));
    } else {
        return detail::matrix_times(t, v);
    }
}

}  // namespace smash
