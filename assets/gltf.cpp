// glTF 2.0 through tinygltf: tinygltf parses the JSON, reads the buffers (checking their
// declared lengths) and hands us each image's bytes; everything it leaves unchecked (accessor
// and buffer-view bounds, index ranges, node cycles, finite numbers, sizes) is checked here,
// before the arrays it would fill are allocated.
#include <cmath>
#include <cstring>
#include <set>

#include "gltf_reader.hpp"

namespace smash::assets {

namespace detail {

namespace {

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
    const std::string element =
        "images[" + std::to_string(index) + "]" +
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

}  // namespace

Elements Reader::accessor(int index, const std::string& where, std::initializer_list<int> types,
                          std::initializer_list<int> component_types) const {
    if (index < 0 || size_t(index) >= m_.accessors.size())
        fail(where + ": accessor " + std::to_string(index) + " is not below the " +
             std::to_string(m_.accessors.size()) + " accessors");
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
        fail(name + " has componentType " + std::to_string(a.componentType) + ", which " + where +
             " cannot have (glTF 3.7.2.1)");
    if (a.count == 0) fail(name + " has count 0; an accessor holds at least one element");
    if (size_t(a.bufferView) >= m_.bufferViews.size())
        fail(name + ": bufferView " + std::to_string(a.bufferView) + " is not below the " +
             std::to_string(m_.bufferViews.size()) + " buffer views");
    const tinygltf::BufferView& v = m_.bufferViews[size_t(a.bufferView)];
    const std::string view_name = "bufferViews[" + std::to_string(a.bufferView) + "]";
    if (v.buffer < 0 || size_t(v.buffer) >= m_.buffers.size())
        fail(view_name + ": buffer " + std::to_string(v.buffer) + " is not below the " +
             std::to_string(m_.buffers.size()) + " buffers");
    const size_t buffer_bytes = m_.buffers[size_t(v.buffer)].data.size();
    if (v.byteOffset > buffer_bytes || v.byteLength > buffer_bytes - v.byteOffset)
        fail(view_name + ": " + std::to_string(v.byteLength) + " bytes from byte " + std::to_string(v.byteOffset) +
             " run past the " + std::to_string(buffer_bytes) + " bytes of buffers[" + std::to_string(v.buffer) +
             "]; the file is damaged or was cut short");
    const int components = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    const size_t element = size_t(components) * size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType)));
    const size_t stride = v.byteStride ? v.byteStride : element;
    if (stride < element)
        fail(view_name + ": byteStride " + std::to_string(v.byteStride) + " is shorter than the " +
             std::to_string(element) + "-byte elements of " + name);
    // Overflow-free: count - 1 strides and one element must fit after the accessor's offset.
    const size_t room = v.byteLength;
    if (a.byteOffset > room || element > room - a.byteOffset ||
        (a.count - 1) > (room - a.byteOffset - element) / stride)
        fail(name + ": " + std::to_string(a.count) + " elements of " + std::to_string(element) + " bytes, " +
             std::to_string(stride) + " apart from byte " + std::to_string(a.byteOffset) + ", run past the " +
             std::to_string(v.byteLength) + " bytes of " + view_name + "; the file is damaged or was cut short");
    return {m_.buffers[size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset,
            a.count,
            stride,
            components,
            a.componentType,
            a.normalized,
            index};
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

// Triangles primitive p of `mesh` makes, and its vertex count; points and lines make none.
size_t Reader::primitive_triangles(int mesh, int p, size_t& vertices) const {
    const tinygltf::Primitive& prim = m_.meshes[size_t(mesh)].primitives[size_t(p)];
    const std::string where = "meshes[" + std::to_string(mesh) + "].primitives[" + std::to_string(p) + "]";
    const auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) fail(where + " has no POSITION attribute");
    vertices =
        accessor(pos->second, where + ".attributes.POSITION", {TINYGLTF_TYPE_VEC3}, {TINYGLTF_COMPONENT_TYPE_FLOAT})
            .count;
    // The index count from its accessor, checked against its buffer view like every accessor.
    const size_t n = prim.indices < 0
                         ? vertices
                         : accessor(prim.indices, where + ".indices", {TINYGLTF_TYPE_SCALAR},
                                    {TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                                     TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT})
                               .count;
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
    if (n > size_t(UINT32_MAX))
        fail(where + ": " + std::to_string(n) + " vertices are more than 32-bit indices address");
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
    case TINYGLTF_MODE_TRIANGLES:
    case TINYGLTF_MODE_TRIANGLE_STRIP:
    case TINYGLTF_MODE_TRIANGLE_FAN: break;
    default: fail(where + ".mode " + std::to_string(prim.mode) + " is not a glTF primitive mode (0 to 6)");
    }
    Mesh mesh;
    mesh.name = where + " (nodes[" + std::to_string(inst.node) + "])";
    mesh.material = prim.material;
    if (prim.material >= int(asset.materials.size()))
        fail(where + ".material: " + std::to_string(prim.material) + " is not below the " +
             std::to_string(asset.materials.size()) + " materials");
    if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
        if (sequence.size() % 3)
            asset.notes.push_back(where + ": " + std::to_string(sequence.size() % 3) + " trailing indices dropped");
        sequence.resize(sequence.size() / 3 * 3);
        mesh.indices = std::move(sequence);
    } else if (sequence.size() >= 3) {
        mesh.indices.reserve(3 * (sequence.size() - 2));
        for (size_t i = 0; i + 2 < sequence.size(); ++i) {
            if (prim.mode == TINYGLTF_MODE_TRIANGLE_FAN)
                mesh.indices.insert(mesh.indices.end(), {sequence[0], sequence[i + 1], sequence[i + 2]});
            else if (i % 2 == 0)  // strips alternate their winding (glTF 3.7.2.1, as GL)
                mesh.indices.insert(mesh.indices.end(), {sequence[i], sequence[i + 1], sequence[i + 2]});
            else mesh.indices.insert(mesh.indices.end(), {sequence[i + 1], sequence[i], sequence[i + 2]});
        }
    }
    const Material* material = prim.material >= 0 ? &asset.materials[size_t(prim.material)] : nullptr;
    mesh.positions = floats(pos, where + ".attributes.POSITION", true);
    // Morph targets (glTF 3.7.2.2) with the node's weights, else the mesh's: each target's
    // displacements are checked whatever its weight, and added where the weight is not 0.
    const std::vector<float> weights = morph_weights(inst, prim, where);
    auto morph = [&](const char* attribute, std::vector<float>& values, int stride) {
        for (size_t t = 0; t < prim.targets.size(); ++t) {
            const auto a = prim.targets[t].find(attribute);
            if (a == prim.targets[t].end()) continue;
            const std::string twhere = where + ".targets[" + std::to_string(t) + "]." + attribute;
            const Elements e =
                accessor(a->second, twhere, {TINYGLTF_TYPE_VEC3},
                         {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT});
            if (e.count != n)
                fail(twhere + " has " + std::to_string(e.count) + " elements, POSITION " + std::to_string(n) +
                     "; a target displaces every vertex");
            if (e.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !e.normalized)
                fail("accessors[" + std::to_string(e.index) + "] (" + twhere +
                     ") holds integers that are not normalized; " +
                     "a morph target's byte or short displacements must be normalized (glTF 3.7.2.2)");
            if (weights[t] == 0 || values.empty()) continue;
            const std::vector<float> d = floats(e, twhere, true);
            for (size_t v = 0; v < n; ++v)
                for (int k = 0; k < 3; ++k) values[size_t(stride) * v + size_t(k)] += weights[t] * d[3 * v + size_t(k)];
            mesh.morphed = true;
        }
        for (float f : values)
            if (!std::isfinite(f)) fail(where + ": the morph targets' weighted sum of " + attribute + " is not finite");
    };
    std::vector<float> no_values;
    morph("POSITION", mesh.positions, 3);
    const auto nrm = prim.attributes.find("NORMAL");
    if (nrm != prim.attributes.end()) {
        const Elements e =
            accessor(nrm->second, where + ".attributes.NORMAL", {TINYGLTF_TYPE_VEC3},
                     {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT});
        if (e.count != n)
            fail(where + ".attributes.NORMAL has " + std::to_string(e.count) + " elements, POSITION " +
                 std::to_string(n));
        mesh.normals = floats(e, where + ".attributes.NORMAL", true);
        morph("NORMAL", mesh.normals, 3);
    } else {
        morph("NORMAL", no_values, 3);  // checked, not applied: the normals come from the morphed positions
        mesh.normals = detail::area_weighted_normals(mesh.positions, mesh.indices);
        mesh.normals_computed = true;
    }
    // Texture coordinates: set 0 whenever the file has it (or a map needs it), set 1 where a map reads it.
    for (int set = 0; set < 2; ++set) {
        const std::string name = "TEXCOORD_" + std::to_string(set);
        const bool needed = material && material->uses_texcoord_set(set);
        const auto uv = prim.attributes.find(name);
        if (uv != prim.attributes.end() && (set == 0 || needed)) {
            const Elements e = accessor(uv->second, where + ".attributes." + name, {TINYGLTF_TYPE_VEC2},
                                        {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                         TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
            if (e.count != n)
                fail(where + ".attributes." + name + " has " + std::to_string(e.count) + " elements, POSITION " +
                     std::to_string(n));
            (set == 0 ? mesh.uvs : mesh.uvs1) = floats(e, where + ".attributes." + name, true);
        } else if (needed) {
            fail(where + " has no " + name + ", but its material " + material->name + " reads a texture with " +
                 (set == 0 ? std::string("it") : "texCoord 1") + "; add texture coordinates or remove the texture");
        }
    }
    // COLOR_0 (glTF 3.7.2.1): float, or normalized unsigned byte or short; RGB gets alpha 1.
    if (const auto col = prim.attributes.find("COLOR_0"); col != prim.attributes.end()) {
        const std::string cwhere = where + ".attributes.COLOR_0";
        const Elements e = accessor(col->second, cwhere, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4},
                                    {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
                                     TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT});
        if (e.count != n) fail(cwhere + " has " + std::to_string(e.count) + " elements, POSITION " + std::to_string(n));
        if (e.component_type != TINYGLTF_COMPONENT_TYPE_FLOAT && !e.normalized)
            fail("accessors[" + std::to_string(e.index) + "] (" + cwhere + ") holds unsigned integers that are not " +
                 "normalized; a vertex colour's bytes or shorts must be normalized (0 to 1), glTF 3.7.2.1");
        const std::vector<float> c = floats(e, cwhere, true);
        mesh.colors.resize(4 * n);
        for (size_t v = 0; v < n; ++v)
            for (int k = 0; k < 4; ++k)
                mesh.colors[4 * v + size_t(k)] = k < e.components ? c[v * size_t(e.components) + size_t(k)] : 1.0f;
    }
    if (material && material->normal_texture >= 0) {
        const auto tan = prim.attributes.find("TANGENT");
        if (tan != prim.attributes.end()) {
            const Elements e =
                accessor(tan->second, where + ".attributes.TANGENT", {TINYGLTF_TYPE_VEC4},
                         {TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_COMPONENT_TYPE_BYTE, TINYGLTF_COMPONENT_TYPE_SHORT});
            if (e.count != n)
                fail(where + ".attributes.TANGENT has " + std::to_string(e.count) + " elements, POSITION " +
                     std::to_string(n));
            mesh.tangents = floats(e, where + ".attributes.TANGENT", true);
            for (size_t v = 0; v < n; ++v) mesh.tangents[4 * v + 3] = mesh.tangents[4 * v + 3] < 0 ? -1.0f : 1.0f;
            morph("TANGENT", mesh.tangents, 4);
        } else {
            morph("TANGENT", no_values, 4);
            mesh.tangents = detail::uv_tangents(mesh, material->normal_uv == 1 ? mesh.uvs1 : mesh.uvs);
            mesh.tangents_computed = true;
        }
    } else {
        morph("TANGENT", no_values, 4);
    }
    if (mesh.morphed) {  // morphed normals and tangents are unit again before they are transformed
        for (size_t v = 0; v < n; ++v) {
            float* nv = &mesh.normals[3 * v];
            const double l = std::sqrt(double(nv[0]) * nv[0] + double(nv[1]) * nv[1] + double(nv[2]) * nv[2]);
            for (int k = 0; k < 3; ++k) nv[k] = l > 0 ? float(nv[k] / l) : (k == 2 ? 1.0f : 0.0f);
        }
    }
    if (m_.nodes[size_t(inst.node)].skin >= 0) skin(inst, prim, where, mesh);
    else detail::to_world(mesh, inst.world);
    asset.meshes.push_back(std::move(mesh));
}

Asset Reader::read(std::vector<std::vector<Channel>>& animations) {
    Asset asset;
    asset.path = file_;
    static const std::set<std::string> supported = {"KHR_lights_punctual", "KHR_materials_emissive_strength"};
    for (const std::string& e : m_.extensionsRequired)
        if (!supported.count(e))
            fail("extensionsRequired: '" + e + "' is required by the file and smash does not implement it (it reads " +
                 "KHR_lights_punctual and KHR_materials_emissive_strength); export the asset without " + e);
    for (const std::string& e : m_.extensionsUsed)
        if (!supported.count(e)) asset.notes.push_back("extension " + e + " ignored");
    read_materials(asset);
    read_animations(asset, animations);
    read_geometry(asset, nullptr);
    return asset;
}

void Reader::read_geometry(Asset& asset, const std::vector<NodePose>* poses) const {
    poses_ = poses;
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
                fail("the scene instances over " +
                     std::to_string(vertices > options_.max_vertices ? options_.max_vertices : options_.max_triangles) +
                     (vertices > options_.max_vertices ? " vertices" : " triangles") + " (at meshes[" +
                     std::to_string(inst.mesh) + "] in nodes[" + std::to_string(inst.node) +
                     "]), smash's limit; split or simplify the asset");
        }
    for (const Instance& inst : instances)
        for (size_t p = 0; p < m_.meshes[size_t(inst.mesh)].primitives.size(); ++p) read_primitive(inst, int(p), asset);
    if (asset.points_skipped || asset.lines_skipped)
        asset.notes.push_back(std::to_string(asset.points_skipped) + " points and " +
                              std::to_string(asset.lines_skipped) + " lines skipped (smash draws triangles)");
    poses_ = nullptr;
}

}  // namespace detail

Asset load_gltf(const std::string& path, const LoadOptions& options) {
    tinygltf::TinyGLTF loader;
    detail::ImageContext images{path, options.max_texture_pixels, {}};
    loader.SetImageLoader(detail::load_image, &images);
    auto source = std::make_shared<detail::Source>();
    tinygltf::Model& model = source->model;
    std::string err, warn;
    const bool binary = path.size() >= 4 && (path.compare(path.size() - 4, 4, ".glb") == 0 ||
                                             path.compare(path.size() - 4, 4, ".GLB") == 0);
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
    Asset asset = detail::Reader(path, model, options).read(source->animations);
    if (!asset.animations.empty()) {  // kept for pose(), less the images' pixels (the textures hold them)
        for (tinygltf::Image& image : model.images) std::vector<unsigned char>().swap(image.image);
        source->options = options;
        asset.source = std::move(source);
    }
    return asset;
}

}  // namespace smash::assets
