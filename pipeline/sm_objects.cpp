// The C API's named objects: attributes (tuples, matrices, arrays of tuples) and textures,
// created, set, loaded and destroyed by name. They are the C++ registry's objects (detail::
// attribute_create, texture_create), so shaders bind and shader files find them as they do C++ ones.
#include <map>
#include <mutex>
#include <vector>

#include "sm_guard.hpp"
#include "sm_objects.hpp"
#include "smash/frontend/texture.hpp"

namespace smash::capi {

namespace {

struct Objects {
    std::mutex mutex;
    std::map<std::string, AttributeInfo> attributes;
    std::map<std::string, int> arrays;  // array name -> item count (items are in `attributes`)
    std::map<std::string, TextureInfo> textures;
};

Objects& objects() {
    static Objects o;
    return o;
}

std::string quoted(const char* name) { return name ? "'" + std::string(name) + "'" : "NULL"; }

// A name for a new object: given, not empty, not taken by an attribute, array or texture.
void check_new_name(Objects& o, const char* name, const char* call) {
    if (!name || !*name)
        throw Coded{SM_INVALID_NAME,
                    std::string(call) + " without a name: attributes and textures are found by name, give one"};
    if (o.attributes.count(name) || o.arrays.count(name) || o.textures.count(name))
        throw Coded{SM_INVALID_NAME, std::string(call) + "('" + name +
                                         "'): the name is taken; destroy the other object first or pick another name"};
}

void check_components(int components, const char* call, const char* name) {
    if (components < 1 || components > 4)
        throw Coded{SM_INVALID_VALUE, std::string(call) + "('" + name + "', " + std::to_string(components) +
                                          " components): tuples have 1 to 4 components"};
}

AttributeInfo& attribute(Objects& o, const char* name, const char* call) {
    auto it = name ? o.attributes.find(name) : o.attributes.end();
    if (it == o.attributes.end())
        throw Coded{SM_INVALID_NAME, std::string(call) + "(" + quoted(name) +
                                         "): no attribute of that name; create it with smCreateAttribute, "
                                         "smCreateMatrixAttribute or smCreateAttributeArray"};
    return it->second;
}

// Floats a set/get moves: a tuple's components, a matrix's 16 (12 for an affine one) row-major.
void check_count(const AttributeInfo& a, int count, const void* values, const char* call, const char* name) {
    const bool ok = a.matrix ? count == 16 || (count == 12 && a.shape == SmMatrixShape::Affine) : count == a.width;
    if (!ok)
        throw Coded{SM_INVALID_VALUE,
                    std::string(call) + "('" + name + "', " + std::to_string(count) + " floats): the attribute takes " +
                        (a.matrix ? std::string(a.shape == SmMatrixShape::Affine ? "12 or 16" : "16") + " (row-major)"
                                  : std::to_string(a.width))};
    if (!values) throw Coded{SM_INVALID_VALUE, std::string(call) + "('" + name + "') with a null pointer"};
}

// load(id, width, height, depth, values, texels) loads the checked texels.
template <class T, class Load>
int tex_image(const char* name, int width, int height, int depth, const T* texels, const char* call, Load load) {
    return guard(SM_INVALID_VALUE, [&] {
        TextureInfo t;
        {
            Objects& o = objects();
            std::lock_guard lock(o.mutex);
            auto it = name ? o.textures.find(name) : o.textures.end();
            if (it == o.textures.end())
                throw Coded{SM_INVALID_NAME, std::string(call) + "(" + quoted(name) +
                                                 "): no texture of that name; create it with smCreateTexture"};
            t = it->second;
        }
        // 0 stands for the size the kind implies (1, or a cube map's face size and 6 faces).
        using K = ir::TextureKind;
        const bool cube = t.kind == K::Cube;
        if (height == 0) height = cube ? width : 1;
        if (depth == 0) depth = cube ? 6 : 1;
        const bool shape_ok = t.kind == K::Tex1D   ? height == 1 && depth == 1
                              : t.kind == K::Tex2D ? depth == 1
                              : cube               ? height == width && depth == 6
                                                   : true;
        const std::string size = std::to_string(width) + " x " + std::to_string(height) + " x " + std::to_string(depth);
        if (!shape_ok)
            throw Coded{SM_INVALID_VALUE,
                        std::string(call) + "('" + name + "', " + size + "): a " + ir::to_string(t.kind) +
                            " texture takes width (1D), width x height (2D), width x height x depth (3D) "
                            "or six width x width faces (cube: height = width, depth = 6)"};
        // Checked before converting, so that a bad size allocates nothing.
        if (width < 1 || height < 1 || depth < 1 || width > (1 << 16) || height > (1 << 16) || depth > (1 << 16) ||
            double(width) * height * depth > double(1 << 28))
            throw Coded{SM_INVALID_VALUE, std::string(call) + "('" + name + "', " + size +
                                              "): 1..65536 texels per axis, at most 2^28 in all"};
        if (!texels) throw Coded{SM_INVALID_VALUE, std::string(call) + "('" + name + "') with a null pointer"};
        load(t.id, width, height, depth, size_t(width) * height * depth * t.channels, texels);
    });
}

bool enum_ok(unsigned v, unsigned first, unsigned last) { return v >= first && v <= last; }

}  // namespace

bool kind_of_semantic(unsigned semantic, SmKind& kind) {
    if (!enum_ok(semantic, SM_PARAM, SM_TEXCOORD)) return false;
    kind = static_cast<SmKind>(semantic - SM_PARAM);
    return true;
}

AttributeInfo find_attribute(const char* name, const std::string& where) {
    Objects& o = objects();
    std::lock_guard lock(o.mutex);
    auto it = name ? o.attributes.find(name) : o.attributes.end();
    if (it != o.attributes.end()) return it->second;
    throw Coded{
        SM_INVALID_NAME,
        where + ": no attribute named " + quoted(name) +
            (name && o.arrays.count(name) ? " (that is an array: name an item, " + std::string(name) + "[0])" : "") +
            "; create it first (smCreateAttribute, smCreateMatrixAttribute, smCreateAttributeArray)"};
}

TextureInfo find_texture(const char* name, const std::string& where) {
    Objects& o = objects();
    std::lock_guard lock(o.mutex);
    auto it = name ? o.textures.find(name) : o.textures.end();
    if (it != o.textures.end()) return it->second;
    throw Coded{SM_INVALID_NAME,
                where + ": no texture named " + quoted(name) + "; create it first with smCreateTexture"};
}

}  // namespace smash::capi

using namespace smash;
using namespace smash::capi;

extern "C" {

int smCreateAttribute(const char* name, unsigned semantic, int components) {
    return guard(SM_INVALID_VALUE, [&] {
        Objects& o = objects();
        std::lock_guard lock(o.mutex);
        check_new_name(o, name, "smCreateAttribute");
        AttributeInfo a;
        if (!kind_of_semantic(semantic, a.kind))
            throw Coded{
                SM_INVALID_ENUM,
                "smCreateAttribute('" + std::string(name) + "', " + std::to_string(semantic) +
                    "): the semantic must be SM_PARAM, SM_POINT, SM_VECTOR, SM_NORMAL, SM_COLOR or SM_TEXCOORD"};
        check_components(components, "smCreateAttribute", name);
        a.width = components;
        a.id = detail::attribute_create(components, "attribute", name);
        o.attributes[name] = a;
    });
}

int smCreateMatrixAttribute(const char* name, unsigned shape) {
    return guard(SM_INVALID_VALUE, [&] {
        Objects& o = objects();
        std::lock_guard lock(o.mutex);
        check_new_name(o, name, "smCreateMatrixAttribute");
        if (!enum_ok(shape, SM_AFFINE_3X4, SM_MATRIX_4X4))
            throw Coded{SM_INVALID_ENUM, "smCreateMatrixAttribute('" + std::string(name) + "', " +
                                             std::to_string(shape) +
                                             "): the shape must be SM_AFFINE_3X4, SM_PROJECTIVE_4X4 or SM_MATRIX_4X4"};
        AttributeInfo a;
        a.matrix = true;
        a.shape = static_cast<SmMatrixShape>(shape - SM_AFFINE_3X4);
        a.id = detail::attribute_create(16, "matrix", name);
        const float identity[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
        detail::attribute_set(a.id, identity);
        o.attributes[name] = a;
    });
}

int smCreateAttributeArray(const char* name, unsigned semantic, int components, int count) {
    return guard(SM_INVALID_VALUE, [&] {
        Objects& o = objects();
        std::lock_guard lock(o.mutex);
        check_new_name(o, name, "smCreateAttributeArray");
        AttributeInfo a;
        if (!kind_of_semantic(semantic, a.kind))
            throw Coded{
                SM_INVALID_ENUM,
                "smCreateAttributeArray('" + std::string(name) +
                    "'): the semantic must be SM_PARAM, SM_POINT, SM_VECTOR, SM_NORMAL, SM_COLOR or SM_TEXCOORD"};
        check_components(components, "smCreateAttributeArray", name);
        if (count < 1 || count > 65536)
            throw Coded{SM_INVALID_VALUE, "smCreateAttributeArray('" + std::string(name) + "', count " +
                                              std::to_string(count) + "): 1 to 65536 items"};
        for (int i = 0; i < count; ++i)
            check_new_name(o, (std::string(name) + "[" + std::to_string(i) + "]").c_str(), "smCreateAttributeArray");
        a.width = components;
        for (int i = 0; i < count; ++i) {
            const std::string item = std::string(name) + "[" + std::to_string(i) + "]";
            a.id = detail::attribute_create(components, "attribute", item.c_str());
            o.attributes[item] = a;
        }
        o.arrays[name] = count;
    });
}

int smSetAttributefv(const char* name, int count, const float* values) {
    return guard(SM_INVALID_VALUE, [&] {
        Objects& o = objects();
        std::lock_guard lock(o.mutex);
        const AttributeInfo& a = attribute(o, name, "smSetAttributefv");
        check_count(a, count, values, "smSetAttributefv", name);
        if (!a.matrix) return detail::attribute_set(a.id, values);
        float m[16] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1};
        for (int i = 0; i < count; ++i) m[i] = values[i];
        // As SmAttributeAffXform3x4f::set: an affine matrix's last row is 0 0 0 1 whatever is given.
        if (a.shape == SmMatrixShape::Affine) m[12] = m[13] = m[14] = 0, m[15] = 1;
        detail::attribute_set(a.id, m);
    });
}

int smGetAttributefv(const char* name, int count, float* values) {
    return guard(SM_INVALID_VALUE, [&] {
        Objects& o = objects();
        std::lock_guard lock(o.mutex);
        const AttributeInfo& a = attribute(o, name, "smGetAttributefv");
        check_count(a, count, values, "smGetAttributefv", name);
        float m[16];
        detail::attribute_get(a.id, m);
        for (int i = 0; i < count; ++i) values[i] = m[i];
    });
}

int smPushAttribute(const char* name) {
    return guard(SM_INVALID_OPERATION, [&] {
        Objects& o = objects();
        std::lock_guard lock(o.mutex);
        detail::attribute_push(attribute(o, name, "smPushAttribute").id);
    });
}

int smPopAttribute(const char* name) {
    return guard(SM_INVALID_OPERATION, [&] {
        Objects& o = objects();
        std::lock_guard lock(o.mutex);
        detail::attribute_pop(attribute(o, name, "smPopAttribute").id);
    });
}

int smDestroyAttribute(const char* name) {
    return guard(SM_INVALID_VALUE, [&] {
        Objects& o = objects();
        std::lock_guard lock(o.mutex);
        auto array = name ? o.arrays.find(name) : o.arrays.end();
        if (array != o.arrays.end()) {
            for (int i = 0; i < array->second; ++i) {
                auto it = o.attributes.find(std::string(name) + "[" + std::to_string(i) + "]");
                if (it == o.attributes.end()) continue;  // an item destroyed on its own
                detail::attribute_destroy(it->second.id);
                o.attributes.erase(it);
            }
            o.arrays.erase(array);
            return;
        }
        detail::attribute_destroy(attribute(o, name, "smDestroyAttribute").id);
        o.attributes.erase(name);
    });
}

int smCreateTexture(const char* name, unsigned kind, int channels, const SmTextureSampler* sampler) {
    return guard(SM_INVALID_VALUE, [&] {
        Objects& o = objects();
        std::lock_guard lock(o.mutex);
        check_new_name(o, name, "smCreateTexture");
        const std::string call = "smCreateTexture('" + std::string(name) + "')";
        if (!enum_ok(kind, SM_TEXTURE_1D, SM_TEXTURE_CUBE))
            throw Coded{SM_INVALID_ENUM,
                        call + ": the kind must be SM_TEXTURE_1D, SM_TEXTURE_2D, SM_TEXTURE_3D or SM_TEXTURE_CUBE"};
        if (channels < 1 || channels > 4)
            throw Coded{SM_INVALID_VALUE, call + ": " + std::to_string(channels) + " channels; textures have 1 to 4"};
        SmSampler s;
        if (sampler) {
            for (int a = 0; a < 3; ++a) {
                if (!enum_ok(sampler->wrap[a], SM_REPEAT, SM_MIRROR))
                    throw Coded{SM_INVALID_ENUM,
                                call + ": wrap[" + std::to_string(a) + "] must be SM_REPEAT, SM_CLAMP or SM_MIRROR"};
                s.wrap[a] = static_cast<Wrap>(sampler->wrap[a] - SM_REPEAT);
            }
            if (!enum_ok(sampler->filter, SM_NEAREST, SM_LINEAR))
                throw Coded{SM_INVALID_ENUM, call + ": the filter must be SM_NEAREST or SM_LINEAR"};
            if (!enum_ok(sampler->mip, SM_MIP_NONE, SM_MIP_LINEAR))
                throw Coded{SM_INVALID_ENUM, call + ": mip must be SM_MIP_NONE, SM_MIP_NEAREST or SM_MIP_LINEAR"};
            if (!enum_ok(sampler->format, SM_TEXELS_FLOAT32, SM_TEXELS_UNORM8))
                throw Coded{SM_INVALID_ENUM, call + ": the format must be SM_TEXELS_FLOAT32 or SM_TEXELS_UNORM8"};
            s.filter = static_cast<Filter>(sampler->filter - SM_NEAREST);
            s.mip = static_cast<MipFilter>(sampler->mip - SM_MIP_NONE);
            s.format = static_cast<TexelFormat>(sampler->format - SM_TEXELS_FLOAT32);
        }
        TextureInfo t;
        t.kind = static_cast<ir::TextureKind>(kind - SM_TEXTURE_1D);
        t.channels = channels;
        t.id = detail::texture_create(t.kind, channels, s, name);
        o.textures[name] = t;
    });
}

int smTexImagef(const char* name, int width, int height, int depth, const float* texels) {
    return tex_image(
        name, width, height, depth, texels, "smTexImagef",
        [](uint32_t id, int w, int h, int d, size_t, const float* t) { detail::texture_load(id, w, h, d, t); });
}
int smTexImageub(const char* name, int width, int height, int depth, const uint8_t* texels) {
    return tex_image(name, width, height, depth, texels, "smTexImageub",
                     [](uint32_t id, int w, int h, int d, size_t, const uint8_t* t) {
                         detail::texture_load_unorm8(id, w, h, d, t);
                     });
}
int smTexImageh(const char* name, int width, int height, int depth, const uint16_t* texels) {
    return tex_image(name, width, height, depth, texels, "smTexImageh",
                     [](uint32_t id, int w, int h, int d, size_t n, const uint16_t* t) {
                         std::vector<float> f(n);
                         for (size_t i = 0; i < n; ++i) f[i] = detail::half_to_float(t[i]);
                         detail::texture_load(id, w, h, d, f.data());
                     });
}

int smDestroyTexture(const char* name) {
    return guard(SM_INVALID_VALUE, [&] {
        Objects& o = objects();
        std::lock_guard lock(o.mutex);
        auto it = name ? o.textures.find(name) : o.textures.end();
        if (it == o.textures.end())
            throw Coded{SM_INVALID_NAME, "smDestroyTexture(" + quoted(name) + "): no texture of that name"};
        detail::texture_destroy(it->second.id);
        o.textures.erase(it);
    });
}

}  // extern "C"
