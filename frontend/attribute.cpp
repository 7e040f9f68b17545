#include "smash/frontend/attribute.hpp"

#include <cmath>
#include <cstring>
#include <mutex>
#include <unordered_map>

#include "capture_state.hpp"
#include "smash/error.hpp"

namespace smash::detail {

namespace {

struct Entry {
    std::string name;
    int words = 0;
    float value[16] = {};
    std::vector<std::array<float, 16>> stack;
    bool constant = false;
};

using Registry = IdRegistry<Entry>;

Registry& registry() {
    static Registry r;
    return r;
}

Entry& entry(Registry& r, uint32_t id, const char* what) {
    auto it = r.entries.find(id);
    if (it == r.entries.end())
        throw Error(std::string("attribute #") + std::to_string(id) + ": " + what +
                    " after the attribute was destroyed (or moved from); keep attributes alive while shaders use them");
    return it->second;
}

// 4x4 determinant expansion in double: the adjugate (transpose of the cofactor matrix) and det.
void adjugate(const float* m, double* adj, double& det) {
    double a[16];
    for (int i = 0; i < 16; ++i) a[i] = m[i];
    auto minor3 = [&](int skip_r, int skip_c) {
        double s[9];
        int k = 0;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                if (r != skip_r && c != skip_c) s[k++] = a[4 * r + c];
        return s[0] * (s[4] * s[8] - s[5] * s[7]) - s[1] * (s[3] * s[8] - s[5] * s[6]) +
               s[2] * (s[3] * s[7] - s[4] * s[6]);
    };
    det = 0;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) {
            const double cof = ((r + c) % 2 ? -1.0 : 1.0) * minor3(r, c);
            adj[4 * c + r] = cof;  // transpose
            if (r == 0) det += a[c] * cof;
        }
}

}  // namespace

uint32_t attribute_create(int words, const char* type_name, const char* name) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    const uint32_t id = r.next_id++;
    Entry& e = r.entries[id];
    e.words = words;
    e.name = name ? name : std::string(type_name) + "#" + std::to_string(id);
    return id;
}

void attribute_destroy(uint32_t id) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    r.entries.erase(id);
}

void attribute_set(uint32_t id, const float* values) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    Entry& e = entry(r, id, "set");
    std::memcpy(e.value, values, sizeof(float) * e.words);
}

void attribute_get(uint32_t id, float* values) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    Entry& e = entry(r, id, "read");
    std::memcpy(values, e.value, sizeof(float) * e.words);
}

void attribute_push(uint32_t id) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    Entry& e = entry(r, id, "push");
    std::array<float, 16> saved;
    std::memcpy(saved.data(), e.value, sizeof e.value);
    e.stack.push_back(saved);
}

void attribute_pop(uint32_t id) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    Entry& e = entry(r, id, "pop");
    if (e.stack.empty()) throw Error("attribute '" + e.name + "': pop() without a matching push()");
    std::memcpy(e.value, e.stack.back().data(), sizeof e.value);
    e.stack.pop_back();
}

void attribute_rename(uint32_t id, const std::string& name) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    entry(r, id, "rename").name = name;
}

std::string attribute_name(uint32_t id) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    auto it = r.entries.find(id);
    return it == r.entries.end() ? "attribute#" + std::to_string(id) + " (destroyed)" : it->second.name;
}

std::vector<uint32_t> attribute_find(const std::string& name) { return ids_named(registry(), name); }

int attribute_words(uint32_t id) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    return entry(r, id, "size query").words;
}

void attribute_set_constant(uint32_t id, bool constant) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    entry(r, id, "constant()").constant = constant;
}

bool attribute_is_constant(uint32_t id) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    auto it = r.entries.find(id);
    return it != r.entries.end() && it->second.constant;
}

ir::MatrixForm matrix_form(ir::MatrixForm base, bool transposed) {
    using F = ir::MatrixForm;
    if (!transposed) return base;
    switch (base) {
    case F::Plain: return F::Transpose;
    case F::Inverse: return F::InverseTranspose;
    case F::Adjoint: return F::AdjointTranspose;
    default: SMASH_ASSERT(false, "matrix refs carry transposition in their type");
    }
}

ir::MatrixForm inverse_of(ir::MatrixForm base) {
    using F = ir::MatrixForm;
    switch (base) {
    case F::Plain: return F::Inverse;
    case F::Inverse: return F::Plain;
    default: throw Error("inverse(adjoint(m)) is not supported: use m itself (up to a scale factor) or inverse(m)");
    }
}

ir::MatrixForm adjoint_of(ir::MatrixForm base) {
    if (base != ir::MatrixForm::Plain)
        throw Error("adjoint() takes a plain matrix attribute (or its transpose), not an inverse or an adjoint");
    return ir::MatrixForm::Adjoint;
}

// Matrix forms are computed here, on the host, when a shader's uniforms are loaded: in double,
// rounded once to float.
void attribute_load(uint32_t id, ir::MatrixForm form, float* out, int words, const std::string& shader) {
    Registry& r = registry();
    std::lock_guard lock(r.mutex);
    auto it = r.entries.find(id);
    if (it == r.entries.end())
        throw Error("shader '" + shader + "' uses attribute #" + std::to_string(id) +
                    ", which was destroyed; keep attributes alive while shaders that use them run");
    const Entry& e = it->second;
    SMASH_ASSERT(words == e.words, "uniform block size differs from the attribute's");
    using F = ir::MatrixForm;
    if (form == F::Plain) {
        std::memcpy(out, e.value, sizeof(float) * words);
        return;
    }
    double m[16];
    if (form == F::Transpose) {
        for (int i = 0; i < 16; ++i) m[i] = e.value[i];
    } else {
        double det;
        adjugate(e.value, m, det);
        if (form == F::Inverse || form == F::InverseTranspose) {
            if (det == 0 || !std::isfinite(det))
                throw Error("shader '" + shader + "' binds inverse(" + e.name + "), but the matrix is singular (det " +
                            std::to_string(det) + "); give it an invertible value or use adjoint()");
            for (double& x : m) x /= det;
        }
    }
    const bool transpose = form == F::Transpose || form == F::InverseTranspose || form == F::AdjointTranspose;
    for (int rr = 0; rr < 4; ++rr)
        for (int c = 0; c < 4; ++c) out[4 * rr + c] = static_cast<float>(transpose ? m[4 * c + rr] : m[4 * rr + c]);
}

}  // namespace smash::detail
