// glTF 2.0 through tinygltf: tinygltf parses the JSON, reads the buffers (checking their
// declared lengths) and hands us each image's bytes; everything it leaves unchecked (accessor
// and buffer-view bounds, index ranges, node cycles, finite numbers, sizes) is checked here,
// before the arrays it would fill are allocated.
#include <cmath>
#include <cstring>
#include <map>
#include <set>

#include <glm/gtc/quaternion.hpp>
#include <tiny_gltf.h>

#include "internal.hpp"

namespace smash::assets {

namespace {

using detail::number;

const char* type_name(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "an unknown type";
    }
}

// The image loader tinygltf calls with each image's bytes: the size is checked from the header,
// then the pixels decoded to RGBA8. The first error is kept to be thrown as it stands.
struct ImageContext {
    std::string file;
    size_t max_pixels;
    std::string error;
};

bool load_image(tinygltf::Image* image, int index, std::string* err, std::string*, int, int, const unsigned char* bytes,
                int size, void* user) {
    ImageContext& c = *static_cast<ImageContext*>(user);
    const std::string element = "images[" + std::to_string(index) + "]" +
                                (image->uri.empty() || image->uri.rfind("data:", 0) == 0 ? "" : " '" + image->uri + "'");
    try {
        Texture t;
        detail::decode_image(c.file, element, bytes, size_t(size), c.max_pixels, t);
        image->width = t.width, image->height = t.height, image->component = 4, image->bits = 8;
        image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
        image->image = std::move(t.rgba8);
        return true;
    } catch (const Error& e) {
        if (c.error.empty()) c.error = e.what();
        if (err) *err += e.what();
        return false;
    }
}

// An accessor after its bounds are checked: `count` elements of `components` values, `stride`
// bytes apart from `data`.
struct Elements {
    const uint8_t* data;
    size_t count, stride;
    int components, component_type;
    bool normalized;
    int index;
};

class Reader {
public:
    Reader(const std::string& file, const tinygltf::Model& model, const LoadOptions& options)
        : file_(file), m_(model), options_(options) {}

    Asset read();

private:
    struct Instance {
        int node, mesh;
        glm::dmat4 world;
    };

    [[noreturn]] void fail(const std::string& what) const { detail::fail(file_, what); }
    Elements accessor(int index, const std::string& where, std::initializer_list<int> types,
                      std::initializer_list<int> component_types) const;
    std::vector<float> floats(const Elements& e, const std::string& where, bool check_finite) const;
    void walk_nodes(std::vector<Instance>& instances, Asset& asset) const;
    glm::dmat4 local_matrix(int n) const;
    void read_materials(Asset& asset) const;
    int texture(Asset& asset, const tinygltf::TextureInfo& info, bool srgb, const std::string& where) const;
    void read_primitive(const Instance& inst, int p, Asset& asset) const;
    size_t primitive_triangles(int mesh, int p, size_t& vertices) const;

    std::string file_;
    const tinygltf::Model& m_;
    const LoadOptions& options_;
    mutable std::map<std::pair<int, bool>, int> textures_;  // (glTF texture, sRGB) -> Asset::textures
};

Elements Reader::accessor(int index, const std::string& where, std::initializer_list<int> types,
                          std::initializer_list<int> component_types) const {
    if (index < 0 || size_t(index) >= m_.accessors.size())
        fail(where + ": accessor " + std::to_string(index) + " is not below the " + std::to_string(m_.accessors.size()) +
             " accessors");
    const tinygltf::Accessor& a = m_.accessors[size_t(index)];
    const std::string name = "accessors[" + std::to_string(index) + "] (" + where + ")";
    if (a.sparse.isSparse) fail(name + " is sparse; smash reads dense accessors only: export without sparse storage");
    if (a.bufferView < 0) fail(name + " has no bufferView; smash needs its data in a buffer");
    bool type_ok = false, component_ok = false;
    std::string wanted;
    for (int t : types) type_ok |= a.type == t, wanted += (wanted.empty() ? "" : " or ") + std::string(type_name(t));
    if (!type_ok) fail(name + " is " + type_name(a.type) + "; " + where + " needs " + wanted);
    for (int c : component_types) component_ok |= a.componentType == c;
    if (!component_ok)
        fail(name + " has componentType " + std::to_string(a.componentType) + ", which " + where + " cannot have (glTF 3.7.2.1)");
    if (a.count == 0) fail(name + " has count 0; an accessor holds at least one element");
    if (size_t(a.bufferView) >= m_.bufferViews.size())
        fail(name + ": bufferView " + std::to_string(a.bufferView) + " is not below the " +
             std::to_string(m_.bufferViews.size()) + " buffer views");
    const tinygltf::BufferView& v = m_.bufferViews[size_t(a.bufferView)];
    const std::string view_name = "bufferViews[" + std::to_string(a.bufferView) + "]";
    if (v.buffer < 0 || size_t(v.buffer) >= m_.buffers.size())
        fail(view_name + ": buffer " + std::to_string(v.buffer) + " is not below the " + std::to_string(m_.buffers.size()) +
             " buffers");
    const size_t buffer_bytes = m_.buffers[size_t(v.buffer)].data.size();
    if (v.byteOffset > buffer_bytes || v.byteLength > buffer_bytes - v.byteOffset)
        fail(view_name + ": " + std::to_string(v.byteLength) + " bytes from byte " + std::to_string(v.byteOffset) +
             " run past the " + std::to_string(buffer_bytes) + " bytes of buffers[" + std::to_string(v.buffer) +
             "]; the file is damaged or was cut short");
    const int components = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    const size_t element = size_t(components) * size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType)));
    const size_t stride = v.byteStride ? v.byteStride : element;
    if (stride < element)
        fail(view_name + ": byteStride " + std::to_string(v.byteStride) + " is shorter than the " + std::to_string(element) +
             "-byte elements of " + name);
    // Overflow-free: count - 1 strides and one element must fit after the accessor's offset.
    const size_t room = v.byteLength;
    if (a.byteOffset > room || element > room - a.byteOffset || (a.count - 1) > (room - a.byteOffset - element) / stride)
        fail(name + ": " + std::to_string(a.count) + " elements of " + std::to_string(element) + " bytes, " +
             std::to_string(stride) + " apart from byte " + std::to_string(a.byteOffset) + ", run past the " +
             std::to_string(v.byteLength) + " bytes of " + view_name + "; the file is damaged or was cut short");
    return {m_.buffers[size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset, a.count, stride, components,
            a.componentType, a.normalized, index};
}

// Element i component k as a float, normalised integers as glTF 3.11 maps them.
float component(const Elements& e, size_t i, int k) {
    const uint8_t* p = e.data + i * e.stride;
    switch (e.component_type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: {
            float f;
            std::memcpy(&f, p + 4 * k, 4);
            return f;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return e.normalized ? p[k] / 255.0f : float(p[k]);
        case TINYGLTF_COMPONENT_TYPE_BYTE: {
            const int8_t c = int8_t(p[k]);
            return e.normalized ? std::max(c / 127.0f, -1.0f) : float(c);
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t c;
            std::memcpy(&c, p + 2 * k, 2);
            return e.normalized ? c / 65535.0f : float(c);
        }
        case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t c;
            std::memcpy(&c, p + 2 * k, 2);
            return e.normalized ? std::max(c / 32767.0f, -1.0f) : float(c);
        }
        default: return 0;
    }
}

uint32_t index_at(const Elements& e, size_t i) {
    const uint8_t* p = e.data + i * e.stride;
    if (e.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return p[0];
    if (e.component_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        uint16_t c;
        std::memcpy(&c, p, 2);
        return c;
    }
    uint32_t c;
    std::memcpy(&c, p, 4);
    return c;
}

std::vector<float> Reader::floats(const Elements& e, const std::string& where, bool check_finite) const {
    std::vector<float> out(e.count * size_t(e.components));
    for (size_t i = 0; i < e.count; ++i)
        for (int k = 0; k < e.components; ++k) {
            const float f = component(e, i, k);
            if (check_finite && !std::isfinite(f)) {
                std::string value;
                for (int j = 0; j < e.components; ++j) value += (j ? ", " : "") + number(component(e, i, j));
                fail(where + "[" + std::to_string(i) + "]: (" + value + ") is not finite (accessors[" +
                     std::to_string(e.index) + "])");
            }
            out[i * size_t(e.components) + size_t(k)] = f;
        }
    return out;
}

glm::dmat4 Reader::local_matrix(int n) const {
    const tinygltf::Node& node = m_.nodes[size_t(n)];
    const std::string name = "nodes[" + std::to_string(n) + "]";
    auto finite = [&](const std::vector<double>& v, const char* what) {
        for (double x : v)
            if (!std::isfinite(x)) fail(name + "." + what + " holds " + number(x) + "; every value must be finite");
    };
    if (node.matrix.size() == 16) {
        finite(node.matrix, "matrix");
        glm::dmat4 m;
        for (int c = 0; c < 4; ++c)
            for (int r = 0; r < 4; ++r) m[c][r] = node.matrix[size_t(4 * c + r)];  // column-major, as glTF
        return m;
    }
    if (!node.matrix.empty()) fail(name + ".matrix has " + std::to_string(node.matrix.size()) + " values, not 16");
    glm::dmat4 t(1.0), r(1.0), s(1.0);
    if (!node.translation.empty()) {
        if (node.translation.size() != 3) fail(name + ".translation has " + std::to_string(node.translation.size()) + " values, not 3");
        finite(node.translation, "translation");
        t[3] = glm::dvec4(node.translation[0], node.translation[1], node.translation[2], 1);
    }
    if (!node.rotation.empty()) {
        if (node.rotation.size() != 4) fail(name + ".rotation has " + std::to_string(node.rotation.size()) + " values, not 4");
        finite(node.rotation, "rotation");
        const glm::dquat q(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);  // w, x, y, z
        if (!(glm::length(q) > 0)) fail(name + ".rotation is the zero quaternion; give a unit quaternion x, y, z, w");
        r = glm::mat4_cast(glm::normalize(q));
    }
    if (!node.scale.empty()) {
        if (node.scale.size() != 3) fail(name + ".scale has " + std::to_string(node.scale.size()) + " values, not 3");
        finite(node.scale, "scale");
        s[0][0] = node.scale[0], s[1][1] = node.scale[1], s[2][2] = node.scale[2];
    }
    return t * r * s;
}

// Depth-first from the scene's roots, parents before children; a child reached twice is a
// second parent or a cycle, both invalid (glTF 3.5.2: the nodes form disjoint strict trees).
void Reader::walk_nodes(std::vector<Instance>& instances, Asset& asset) const {
    std::vector<int> roots;
    if (!m_.scenes.empty()) {
        const int s = m_.defaultScene >= 0 ? m_.defaultScene : 0;
        if (size_t(s) >= m_.scenes.size())
            fail("scene " + std::to_string(s) + " is not below the " + std::to_string(m_.scenes.size()) + " scenes");
        roots = m_.scenes[size_t(s)].nodes;
        if (m_.scenes.size() > 1) asset.notes.push_back("drew scenes[" + std::to_string(s) + "] of " + std::to_string(m_.scenes.size()));
    } else {
        std::vector<bool> child(m_.nodes.size(), false);
        for (const tinygltf::Node& n : m_.nodes)
            for (int c : n.children)
                if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
        for (size_t n = 0; n < m_.nodes.size(); ++n)
            if (!child[n]) roots.push_back(int(n));
    }
    std::vector<int> parent(m_.nodes.size(), -2);  // -2 unvisited, -1 a root
    struct Item {
        int node, parent;
        glm::dmat4 parent_world;
    };
    std::vector<Item> stack;
    for (size_t i = roots.size(); i-- > 0;) {
        const int r = roots[i];
        if (r < 0 || size_t(r) >= m_.nodes.size())
            fail("scenes: node " + std::to_string(r) + " is not below the " + std::to_string(m_.nodes.size()) + " nodes");
        stack.push_back({r, -1, glm::dmat4(1.0)});
    }
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const std::string name = "nodes[" + std::to_string(it.node) + "]";
        if (parent[size_t(it.node)] != -2) {
            // Reached again: through its own descendants (a cycle) or from a second parent.
            std::string chain = name;
            bool cycle = false;
            for (int a = it.parent; a >= 0; a = parent[size_t(a)]) {
                chain = "nodes[" + std::to_string(a) + "] -> " + chain;
                if (a == it.node) {
                    cycle = true;
                    break;
                }
            }
            if (cycle) fail("the node graph has a cycle: " + chain + "; a node cannot be its own ancestor");
            const int first = parent[size_t(it.node)];
            fail(name + " has two parents (" + (first >= 0 ? "nodes[" + std::to_string(first) + "]" : "the scene") +
                 " and " + (it.parent >= 0 ? "nodes[" + std::to_string(it.parent) + "]" : "the scene") +
                 "); a glTF node has at most one");
        }
        parent[size_t(it.node)] = it.parent;
        const tinygltf::Node& node = m_.nodes[size_t(it.node)];
        const glm::dmat4 world = it.parent_world * local_matrix(it.node);
        if (node.mesh >= 0) {
            if (size_t(node.mesh) >= m_.meshes.size())
                fail(name + ".mesh: " + std::to_string(node.mesh) + " is not below the " + std::to_string(m_.meshes.size()) + " meshes");
            instances.push_back({it.node, node.mesh, world});
        }
        if (node.skin >= 0) asset.notes.push_back(name + ": skin ignored (drawn in its bind pose)");
        if (node.camera >= 0) {
            if (size_t(node.camera) >= m_.cameras.size())
                fail(name + ".camera: " + std::to_string(node.camera) + " is not below the " +
                     std::to_string(m_.cameras.size()) + " cameras");
            const tinygltf::Camera& c = m_.cameras[size_t(node.camera)];
            const std::string cname = "cameras[" + std::to_string(node.camera) + "]";
            if (c.type == "perspective") {
                const tinygltf::PerspectiveCamera& p = c.perspective;
                if (!(p.yfov > 0 && p.yfov < M_PI) || !(p.znear > 0) || !(p.zfar >= 0) || (p.zfar > 0 && !(p.zfar > p.znear)))
                    fail(cname + ": yfov " + number(p.yfov) + ", znear " + number(p.znear) + ", zfar " + number(p.zfar) +
                         " is not a perspective camera (0 < yfov < pi, 0 < znear < zfar)");
                Camera cam;
                cam.name = cname + (c.name.empty() ? "" : " '" + c.name + "'") + " (" + name + ")";
                cam.world = glm::mat4(world);
                cam.yfov_radians = float(p.yfov), cam.znear = float(p.znear), cam.zfar = float(p.zfar);
                cam.aspect = float(p.aspectRatio);
                asset.cameras.push_back(cam);
            } else {
                asset.notes.push_back(cname + ": " + c.type + " camera skipped (smash-render takes perspective cameras)");
            }
        }
        const auto light = node.extensions.find("KHR_lights_punctual");
        if (light != node.extensions.end() && light->second.Has("light")) {
            const int l = light->second.Get("light").GetNumberAsInt();
            if (l < 0 || size_t(l) >= m_.lights.size())
                fail(name + ".extensions.KHR_lights_punctual.light: " + std::to_string(l) + " is not below the " +
                     std::to_string(m_.lights.size()) + " lights");
            const tinygltf::Light& g = m_.lights[size_t(l)];
            Light out;
            out.name = "KHR_lights_punctual.lights[" + std::to_string(l) + "]" + (g.name.empty() ? "" : " '" + g.name + "'");
            if (g.type == "directional") out.type = Light::Type::Directional;
            else if (g.type == "point") out.type = Light::Type::Point;
            else if (g.type == "spot") out.type = Light::Type::Spot;
            else fail(out.name + ": type '" + g.type + "' is not directional, point or spot");
            if (g.color.size() == 3) out.color = glm::vec3(g.color[0], g.color[1], g.color[2]);
            out.intensity = float(g.intensity);
            out.range = float(g.range);
            if (!std::isfinite(out.intensity) || !std::isfinite(out.color.x + out.color.y + out.color.z))
                fail(out.name + ": colour and intensity must be finite");
            out.position = glm::vec3(world * glm::dvec4(0, 0, 0, 1));
            out.direction = glm::vec3(glm::normalize(glm::dvec3(world * glm::dvec4(0, 0, -1, 0))));
            if (out.type == Light::Type::Spot) asset.notes.push_back(out.name + ": spot cone not applied (lit as a point light)");
            asset.lights.push_back(out);
        }
        for (size_t i = node.children.size(); i-- > 0;) {
            const int c = node.children[i];
            if (c < 0 || size_t(c) >= m_.nodes.size())
                fail(name + ".children[" + std::to_string(i) + "]: " + std::to_string(c) + " is not below the " +
                     std::to_string(m_.nodes.size()) + " nodes");
            stack.push_back({c, it.node, world});
        }
    }
}

int Reader::texture(Asset& asset, const tinygltf::TextureInfo& info, bool srgb, const std::string& where) const {
    if (info.index < 0) return -1;
    if (size_t(info.index) >= m_.textures.size())
        fail(where + ".index: " + std::to_string(info.index) + " is not below the " + std::to_string(m_.textures.size()) +
             " textures");
    if (info.texCoord != 0) asset.notes.push_back(where + " uses TEXCOORD_" + std::to_string(info.texCoord) + "; read with TEXCOORD_0");
    const auto key = std::make_pair(info.index, srgb);
    if (const auto it = textures_.find(key); it != textures_.end()) return it->second;
    const tinygltf::Texture& t = m_.textures[size_t(info.index)];
    const std::string tname = "textures[" + std::to_string(info.index) + "]";
    if (t.source < 0 || size_t(t.source) >= m_.images.size())
        fail(tname + ".source: " + std::to_string(t.source) + " is not below the " + std::to_string(m_.images.size()) +
             " images (is the image in an extension smash does not read?)");
    const tinygltf::Image& image = m_.images[size_t(t.source)];
    const std::string iname = "images[" + std::to_string(t.source) + "]" + (image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? "" : " '" + image.uri + "'");
    if (image.image.empty() || image.width <= 0 || image.height <= 0)
        fail(iname + " (used by " + where + ") could not be read: the image file is missing or empty");
    Texture out;
    out.name = iname;
    out.width = image.width, out.height = image.height;
    out.rgba8 = image.image;
    out.srgb = srgb;
    if (t.sampler >= 0) {
        if (size_t(t.sampler) >= m_.samplers.size())
            fail(tname + ".sampler: " + std::to_string(t.sampler) + " is not below the " + std::to_string(m_.samplers.size()) +
                 " samplers");
        const tinygltf::Sampler& s = m_.samplers[size_t(t.sampler)];
        auto wrap = [](int w) {
            return w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE ? ir::Wrap::Clamp
                   : w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? ir::Wrap::Mirror
                                                                : ir::Wrap::Repeat;
        };
        out.wrap_s = wrap(s.wrapS), out.wrap_t = wrap(s.wrapT);
        switch (s.minFilter) {
            case TINYGLTF_TEXTURE_FILTER_NEAREST: out.filter = ir::Filter::Nearest, out.mip = ir::MipFilter::None; break;
            case TINYGLTF_TEXTURE_FILTER_LINEAR: out.filter = ir::Filter::Linear, out.mip = ir::MipFilter::None; break;
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST: out.filter = ir::Filter::Nearest, out.mip = ir::MipFilter::Nearest; break;
            case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST: out.filter = ir::Filter::Linear, out.mip = ir::MipFilter::Nearest; break;
            case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR: out.filter = ir::Filter::Nearest, out.mip = ir::MipFilter::Linear; break;
            default: out.filter = ir::Filter::Linear, out.mip = ir::MipFilter::Linear; break;  // LINEAR_MIPMAP_LINEAR, unset
        }
    }
    asset.textures.push_back(std::move(out));
    textures_[key] = int(asset.textures.size()) - 1;
    return int(asset.textures.size()) - 1;
}

void Reader::read_materials(Asset& asset) const {
    for (size_t i = 0; i < m_.materials.size(); ++i) {
        const tinygltf::Material& g = m_.materials[i];
        const std::string where = "materials[" + std::to_string(i) + "]";
        Material mat;
        mat.name = where + (g.name.empty() ? "" : " '" + g.name + "'");
        const tinygltf::PbrMetallicRoughness& pbr = g.pbrMetallicRoughness;
        if (pbr.baseColorFactor.size() == 4)
            mat.base_color = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2], pbr.baseColorFactor[3]);
        mat.metallic = float(pbr.metallicFactor), mat.roughness = float(pbr.roughnessFactor);
        if (g.emissiveFactor.size() == 3) mat.emissive = glm::vec3(g.emissiveFactor[0], g.emissiveFactor[1], g.emissiveFactor[2]);
        const float values[] = {mat.base_color.r, mat.base_color.g, mat.base_color.b, mat.base_color.a, mat.metallic,
                                mat.roughness, mat.emissive.r, mat.emissive.g, mat.emissive.b};
        for (float v : values)
            if (!std::isfinite(v)) fail(where + ": a factor is " + number(v) + "; factors must be finite");
        mat.base_color_texture = texture(asset, pbr.baseColorTexture, true, where + ".pbrMetallicRoughness.baseColorTexture");
        mat.metallic_roughness_texture =
            texture(asset, pbr.metallicRoughnessTexture, false, where + ".pbrMetallicRoughness.metallicRoughnessTexture");
        tinygltf::TextureInfo normal, occlusion;
        normal.index = g.normalTexture.index, normal.texCoord = g.normalTexture.texCoord;
        occlusion.index = g.occlusionTexture.index, occlusion.texCoord = g.occlusionTexture.texCoord;
        mat.normal_texture = texture(asset, normal, false, where + ".normalTexture");
        mat.normal_scale = float(g.normalTexture.scale);
        mat.occlusion_texture = texture(asset, occlusion, false, where + ".occlusionTexture");
        mat.occlusion_strength = float(g.occlusionTexture.strength);
        mat.emissive_texture = texture(asset, g.emissiveTexture, true, where + ".emissiveTexture");
        if (g.alphaMode == "MASK") mat.alpha_mode = Material::Alpha::Mask;
        else if (g.alphaMode == "BLEND") {
            mat.alpha_mode = Material::Alpha::Blend;
            asset.notes.push_back(where + ": alphaMode BLEND drawn opaque (the compositor does not blend yet)");
        }
        mat.alpha_cutoff = float(g.alphaCutoff);
        mat.double_sided = g.doubleSided;
        asset.materials.push_back(mat);
    }
}

// Triangles primitive p of `mesh` makes, and its vertex count; points and lines make none.
size_t Reader::primitive_triangles(int mesh, int p, size_t& vertices) const {
    const tinygltf::Primitive& prim = m_.meshes[size_t(mesh)].primitives[size_t(p)];
    const std::string where = "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(p) + "]";
    const auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) fail(where + " has no POSITION attribute");
    vertices = accessor(pos->second, where + ".attributes.POSITION", {TINYGLTF_TYPE_VEC3}, {TINYGLTF_COMPONENT_TYPE_FLOAT}).count;
    const size_t n = prim.indices >= 0 ? m_.accessors.size() > size_t(prim.indices) ? m_.accessors[size_t(prim.indices)].count : 0 : vertices;
    switch (prim.mode) {
        case TINYGLTF_MODE_TRIANGLES: return n / 3;
        case TINYGLTF_MODE_TRIANGLE_STRIP:
        case TINYGLTF_MODE_TRIANGLE_FAN: return n >= 3 ? n - 2 : 0;
        default: return 0;
    }
}

void Reader::read_primitive(const Instance& inst, int p, Asset& asset) const {
    const tinygltf::Primitive& prim = m_.meshes[size_t(inst.mesh)].primitives[size_t(p)];
    const std::string where = "meshes[" + std::to_string(inst.mesh) + "].primitives[" + std::to_string(p) + "]";
    const Elements pos = accessor(prim.attributes.at("POSITION"), where + ".attributes.POSITION", {TINYGLTF_TYPE_VEC3},
                                  {TINYGLTF_COMPONENT_TYPE_FLOAT});
    const size_t n = pos.count;
    if (n > size_t(UINT32_MAX)) fail(where + ": " + std::to_string(n) + " vertices are more than 32-bit indices address");
    // The index sequence (the vertices in order when there is no index accessor).
    std::vector<uint32_t> sequence;
    if (prim.indices >= 0) {
        const Elements idx = accessor(prim.indices, where + ".indices", {TINYGLTF_TYPE_SCALAR},
                                      {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                       TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT});
        sequence.resize(idx.count);
        for (size_t i = 0; i < idx.count; ++i) {
            const uint32_t v = index_at(idx, i);
            if (v >= n)
                fail(where + ".indices[" + std::to_string(i) + "]: " + std::to_string(v) + " is not below the " +
                     std::to_string(n) + " vertices");
            sequence[i] = v;
        }
    } else {
        sequence.resize(n);
        for (size_t i = 0; i < n; ++i) sequence[i] = uint32_t(i);
    }
    switch (prim.mode) {
        case TINYGLTF_MODE_POINTS: asset.points_skipped += sequence.size(); return;
        case TINYGLTF_MODE_LINE: asset.lines_skipped += sequence.size() / 2; return;
        case TINYGLTF_MODE_LINE_STRIP: asset.lines_skipped += sequence.size() > 1 ? sequence.size() - 1 : 0; return;
        case TINYGLTF_MODE_LINE_LOOP: asset.lines_skipped += sequence.size() > 1 ? sequence.size() : 0; return;
        case TINYGLTF_MODE_TRIANGLES: case TINYGLTF_MODE_TRIANGLE_STRIP: case TINYGLTF_MODE_TRIANGLE_FAN: break;
        default: fail(where + ".mode " + std::to_string(prim.mode) + " is not a glTF primitive mode (0 to 6)");
    }
    Mesh mesh;
    mesh.name = where + " (nodes[" + std::to_string(inst.node) + "])";
    mesh.material = prim.material;
    if (prim.material >= int(asset.materials.size()))
        fail(where + ".material: " + std::to_string(prim.material) + " is not below the " +
             std::to_string(asset.materials.size()) + " materials");
    if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
        if (sequence.size() % 3) asset.notes.push_back(where + ": " + std::to_string(sequence.size() % 3) + " trailing indices dropped");
        sequence.resize(sequence.size() / 3 * 3);
        mesh.indices = std::move(sequence);
    } else if (sequence.size() >= 3) {
        mesh.indices.reserve(3 * (sequence.size() - 2));
        for (size_t i = 0; i + 2 < sequence.size(); ++i) {
            if (prim.mode == TINYGLTF_MODE_TRIANGLE_FAN)
                mesh.indices.insert(mesh.indices.end(), {sequence[0], sequence[i + 1], sequence[i + 2]});
            else if (i % 2 == 0)  // strips alternate their winding (glTF 3.7.2.1, as GL)
                mesh.indices.insert(mesh.indices.end(), {sequence[i], sequence[i + 1], sequence[i + 2]});
            else
                mesh.indices.insert(mesh.indices.end(), {sequence[i + 1], sequence[i], sequence[i + 2]});
        }
    }
    mesh.positions = floats(pos, where + ".attributes.POSITION", true);
    const auto nrm = prim.attributes.find("NORMAL");
    if (nrm != prim.attributes.end()) {
        const Elements e = accessor(nrm->second, where + ".attributes.NORMAL", {TINYGLTF_TYPE_VEC3},
                                    {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT});
        if (e.count != n)
            fail(where + ".attributes.NORMAL has " + std::to_string(e.count) + " elements, POSITION " + std::to_string(n));
        mesh.normals = floats(e, where + ".attributes.NORMAL", true);
    } else {
        mesh.normals = detail::area_weighted_normals(mesh.positions, mesh.indices);
        mesh.normals_computed = true;
    }
    const auto uv = prim.attributes.find("TEXCOORD_0");
    if (uv != prim.attributes.end()) {
        const Elements e = accessor(uv->second, where + ".attributes.TEXCOORD_0", {TINYGLTF_TYPE_VEC2},
                                    {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                     TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        if (e.count != n)
            fail(where + ".attributes.TEXCOORD_0 has " + std::to_string(e.count) + " elements, POSITION " + std::to_string(n));
        mesh.uvs = floats(e, where + ".attributes.TEXCOORD_0", true);
    } else if (prim.material >= 0 && asset.materials[size_t(prim.material)].uses_texcoords()) {
        fail(where + " has no TEXCOORD_0, but its material " + asset.materials[size_t(prim.material)].name +
             " reads a texture; add texture coordinates or remove the texture");
    }
    if (prim.material >= 0 && asset.materials[size_t(prim.material)].normal_texture >= 0) {
        const auto tan = prim.attributes.find("TANGENT");
        if (tan != prim.attributes.end()) {
            const Elements e = accessor(tan->second, where + ".attributes.TANGENT", {TINYGLTF_TYPE_VEC4},
                                        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT});
            if (e.count != n)
                fail(where + ".attributes.TANGENT has " + std::to_string(e.count) + " elements, POSITION " + std::to_string(n));
            mesh.tangents = floats(e, where + ".attributes.TANGENT", true);
            for (size_t v = 0; v < n; ++v) mesh.tangents[4 * v + 3] = mesh.tangents[4 * v + 3] < 0 ? -1.0f : 1.0f;
        } else {
            mesh.tangents = detail::uv_tangents(mesh);
            mesh.tangents_computed = true;
        }
    }
    detail::to_world(mesh, inst.world);
    asset.meshes.push_back(std::move(mesh));
}

Asset Reader::read() {
    Asset asset;
    asset.path = file_;
    static const std::set<std::string> supported = {"KHR_lights_punctual"};
    for (const std::string& e : m_.extensionsRequired)
        if (!supported.count(e))
            fail("extensionsRequired: '" + e + "' is required by the file and smash does not implement it (it reads " +
                 "KHR_lights_punctual); export the asset without " + e);
    for (const std::string& e : m_.extensionsUsed)
        if (!supported.count(e)) asset.notes.push_back("extension " + e + " ignored");
    read_materials(asset);
    std::vector<Instance> instances;
    walk_nodes(instances, asset);
    // Every size is known from the accessors: check the totals before any mesh is allocated.
    size_t vertices = 0, triangles = 0;
    for (const Instance& inst : instances)
        for (size_t p = 0; p < m_.meshes[size_t(inst.mesh)].primitives.size(); ++p) {
            size_t v = 0;
            triangles += primitive_triangles(inst.mesh, int(p), v);
            vertices += v;
            if (vertices > options_.max_vertices || triangles > options_.max_triangles)
                fail("the scene instances over " + std::to_string(vertices > options_.max_vertices ? options_.max_vertices : options_.max_triangles) +
                     (vertices > options_.max_vertices ? " vertices" : " triangles") + " (at meshes[" + std::to_string(inst.mesh) +
                     "] in nodes[" + std::to_string(inst.node) + "]), smash's limit; split or simplify the asset");
        }
    for (const Instance& inst : instances)
        for (size_t p = 0; p < m_.meshes[size_t(inst.mesh)].primitives.size(); ++p) read_primitive(inst, int(p), asset);
    if (asset.points_skipped || asset.lines_skipped)
        asset.notes.push_back(std::to_string(asset.points_skipped) + " points and " + std::to_string(asset.lines_skipped) +
                              " lines skipped (smash draws triangles)");
    return asset;
}

}  // namespace

Asset load_gltf(const std::string& path, const LoadOptions& options) {
    tinygltf::TinyGLTF loader;
    ImageContext images{path, options.max_texture_pixels, {}};
    loader.SetImageLoader(load_image, &images);
    tinygltf::Model model;
    std::string err, warn;
    const bool binary = path.size() >= 4 && (path.compare(path.size() - 4, 4, ".glb") == 0 || path.compare(path.size() - 4, 4, ".GLB") == 0);
    const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path)
                           : loader.LoadASCIIFromFile(&model, &err, &warn, path);
    if (!images.error.empty()) throw Error(images.error);
    if (!ok) {
        while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
        detail::fail(path, (err.empty() ? std::string("cannot be read as glTF") : err) +
                               (binary ? " (read as binary glTF, .glb)" : " (read as glTF JSON, .gltf)"));
    }
    // tinygltf leaves an external image it cannot find as a warning with no pixels; a texture
    // that uses it is refused in Reader::texture.
    return Reader(path, model, options).read();
}

}  // namespace smash::assets
