// OBJ + MTL through tinyobjloader. tinyobjloader parses the text and the MTL library; it does not
// check index ranges, so polygons are read untriangulated (it would index the positions to
// triangulate) and every index is checked here before it is used; faces become fans.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <tuple>
#include <unordered_map>

#include <tiny_obj_loader.h>

#include "internal.hpp"

namespace smash::assets {

namespace {

using detail::fail;
using detail::number;

std::vector<uint8_t> read_file(const std::string& obj, const std::string& element, const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary | std::ios::ate);
    if (!in)
        fail(obj, element + ": cannot open '" + p.string() + "'; put the image beside the .mtl file or fix the path");
    const std::streamoff size = in.tellg();
    if (size <= 0) fail(obj, element + ": '" + p.string() + "' is empty");
    if (size > (std::streamoff(1) << 30))
        fail(obj, element + ": '" + p.string() + "' is over 1 GiB, too large an image");
    std::vector<uint8_t> bytes(static_cast<size_t>(size));
    in.seekg(0);
    if (!in.read(reinterpret_cast<char*>(bytes.data()), size))
        fail(obj, element + ": cannot read '" + p.string() + "'");
    return bytes;
}

}  // namespace

Asset load_obj(const std::string& path, const LoadOptions& options) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) fail(path, "no such file (or not a regular file)");
    tinyobj::ObjReaderConfig config;
    config.triangulate = false;  // see the top of this file
    config.vertex_color = false;
    config.mtl_search_path = fs::path(path).parent_path().string();
    tinyobj::ObjReader reader;
    const bool ok = reader.ParseFromFile(path, config);
    if (!ok) {
        std::string e = reader.Error();
        while (!e.empty() && (e.back() == '\n' || e.back() == ' ')) e.pop_back();
        fail(path, "cannot be read as OBJ: " + (e.empty() ? std::string("unknown error") : e));
    }
    Asset asset;
    asset.path = path;
    if (!reader.Warning().empty()) {
        std::string w = reader.Warning();
        while (!w.empty() && w.back() == '\n') w.pop_back();
        asset.notes.push_back(w);
    }
    const tinyobj::attrib_t& attrib = reader.GetAttrib();
    const std::vector<tinyobj::shape_t>& shapes = reader.GetShapes();
    const std::vector<tinyobj::material_t>& materials = reader.GetMaterials();
    const size_t positions = attrib.vertices.size() / 3, normals = attrib.normals.size() / 3,
                 texcoords = attrib.texcoords.size() / 2;
    for (size_t v = 0; v < attrib.vertices.size(); ++v)
        if (!std::isfinite(attrib.vertices[v]))
            fail(path, "v " + std::to_string(v / 3 + 1) + ": (" + number(attrib.vertices[3 * (v / 3)]) + ", " +
                           number(attrib.vertices[3 * (v / 3) + 1]) + ", " + number(attrib.vertices[3 * (v / 3) + 2]) +
                           ") is not finite");
    for (size_t v = 0; v < attrib.normals.size(); ++v)
        if (!std::isfinite(attrib.normals[v])) fail(path, "vn " + std::to_string(v / 3 + 1) + " is not finite");
    for (size_t v = 0; v < attrib.texcoords.size(); ++v)
        if (!std::isfinite(attrib.texcoords[v])) fail(path, "vt " + std::to_string(v / 2 + 1) + " is not finite");

    // Materials: MTL Phong; its maps decoded from beside the .mtl (the .obj's folder).
    for (size_t i = 0; i < materials.size(); ++i) {
        const tinyobj::material_t& t = materials[i];
        Material m;
        m.model = Material::Model::Phong;
        m.name = "material '" + t.name + "'";
        m.kd = glm::vec3(t.diffuse[0], t.diffuse[1], t.diffuse[2]);
        m.ks = glm::vec3(t.specular[0], t.specular[1], t.specular[2]);
        m.ns = float(t.shininess);
        for (float v : {m.kd.x, m.kd.y, m.kd.z, m.ks.x, m.ks.y, m.ks.z, m.ns})
            if (!std::isfinite(v)) fail(path, m.name + ": Kd, Ks and Ns must be finite");
        // A map read from beside the .mtl (the .obj's folder); `keyword` names it in messages.
        auto map = [&](const std::string& texname, const char* keyword, bool srgb, Texture& tex) {
            const std::string element = m.name + " " + keyword + " '" + texname + "'";
            const std::vector<uint8_t> bytes = read_file(path, element, fs::path(config.mtl_search_path) / texname);
            tex.name = std::string(keyword) + " '" + texname + "'";
            tex.srgb = srgb;
            detail::decode_image(path, element, bytes.data(), bytes.size(), options.max_texture_pixels, tex);
        };
        // OBJ's vt has v = 0 at the bottom; the texture rows start at the top (see asset.hpp).
        if (!t.diffuse_texname.empty()) {
            Texture tex;
            map(t.diffuse_texname, "map_Kd", true, tex);
            asset.textures.push_back(std::move(tex));
            m.kd_texture = int(asset.textures.size()) - 1;
        }
        if (!t.specular_texname.empty()) {  // a colour map, like map_Kd
            Texture tex;
            map(t.specular_texname, "map_Ks", true, tex);
            asset.textures.push_back(std::move(tex));
            m.ks_texture = int(asset.textures.size()) - 1;
        }
        // Normal maps: `norm` is one by definition (the PBR extension of MTL); `map_Bump` / `bump`
        // is, in the MTL specification, a height map, but the exporters that write it today
        // (Blender's among them, with -bm its strength) put a tangent-space normal map there, and
        // importers read it back as one. So a map_Bump is taken as a normal map (its -bm the
        // scale of x and y) unless its image is grey (R = G = B everywhere): a height map, which
        // smash does not read (noted, left out).
        const bool from_norm = !t.normal_texname.empty();
        const std::string& normal_name = from_norm ? t.normal_texname : t.bump_texname;
        if (!normal_name.empty()) {
            Texture tex;
            map(normal_name, from_norm ? "norm" : "map_Bump", false, tex);
            bool grey = true;
            for (size_t i = 0; grey && i + 3 < tex.rgba8.size(); i += 4)
                grey = tex.rgba8[i] == tex.rgba8[i + 1] && tex.rgba8[i] == tex.rgba8[i + 2];
            const float scale = float(from_norm ? t.normal_texopt.bump_multiplier : t.bump_texopt.bump_multiplier);
            if (!std::isfinite(scale))
                fail(path,
                     m.name + " " + (from_norm ? "norm" : "map_Bump") + ": -bm " + number(scale) + " is not finite");
            if (!from_norm && grey) {
                asset.notes.push_back(m.name + ": map_Bump '" + normal_name +
                                      "' is grey, a height map (smash reads normal maps only): left out");
            } else {
                asset.textures.push_back(std::move(tex));
                m.normal_texture = int(asset.textures.size()) - 1;
                m.normal_scale = scale;
            }
        }
        if (!t.alpha_texname.empty())
            asset.notes.push_back(m.name + ": map_d '" + t.alpha_texname + "' left out (MTL materials draw opaque)");
        asset.materials.push_back(m);
    }

    // Sizes first: corners and the fans' triangles of every face, against the limits.
    size_t corners = 0, triangles = 0;
    for (const tinyobj::shape_t& s : shapes) {
        for (unsigned char k : s.mesh.num_face_vertices) corners += k, triangles += k >= 3 ? k - 2 : 0;
        asset.points_skipped += s.points.indices.size();
        for (int k : s.lines.num_line_vertices) asset.lines_skipped += k > 1 ? size_t(k - 1) : 0;
    }
    if (corners > options.max_vertices || triangles > options.max_triangles)
        fail(path, std::to_string(triangles) + " triangles over " + std::to_string(corners) +
                       " face corners are over smash's limit of " + std::to_string(options.max_triangles) +
                       " triangles and " + std::to_string(options.max_vertices) + " vertices; split the file");

    for (size_t si = 0; si < shapes.size(); ++si) {
        const tinyobj::shape_t& s = shapes[si];
        const std::string sname = "shape '" + (s.name.empty() ? std::to_string(si) : s.name) + "'";
        // One mesh per material of the shape, its vertices the distinct (v, vt, vn) corners.
        std::map<int, Mesh> by_material;
        std::map<int, std::unordered_map<uint64_t, uint32_t>> corner_ids;  // (v, vt, vn) packed -> vertex
        std::map<int, bool> any_normal_missing;
        size_t first = 0;
        for (size_t f = 0; f < s.mesh.num_face_vertices.size(); ++f) {
            const size_t k = s.mesh.num_face_vertices[f];
            const int mat = f < s.mesh.material_ids.size() ? s.mesh.material_ids[f] : -1;
            if (mat >= int(asset.materials.size()))
                fail(path, sname + " face " + std::to_string(f + 1) + ": material " + std::to_string(mat) +
                               " is not below the " + std::to_string(asset.materials.size()) + " materials");
            Mesh& mesh = by_material[mat];
            auto& ids = corner_ids[mat];
            std::vector<uint32_t> face(k);
            for (size_t c = 0; c < k; ++c) {
                const tinyobj::index_t& ix = s.mesh.indices[first + c];
                const std::string where = sname + " face " + std::to_string(f + 1) + " corner " + std::to_string(c + 1);
                if (ix.vertex_index < 0 || size_t(ix.vertex_index) >= positions)
                    fail(path, where + ": position " + std::to_string(ix.vertex_index + 1) + " is not one of the " +
                                   std::to_string(positions) + " positions (v lines) before it");
                if (ix.texcoord_index >= 0 && size_t(ix.texcoord_index) >= texcoords)
                    fail(path, where + ": texture coordinate " + std::to_string(ix.texcoord_index + 1) +
                                   " is not one of the " + std::to_string(texcoords) + " vt lines");
                if (ix.normal_index >= 0 && size_t(ix.normal_index) >= normals)
                    fail(path, where + ": normal " + std::to_string(ix.normal_index + 1) + " is not one of the " +
                                   std::to_string(normals) + " vn lines");
                if (ix.texcoord_index < -1 || ix.normal_index < -1)
                    fail(path, where + ": a relative index reaches before the first vt or vn line");
                const uint64_t key = uint64_t(uint32_t(ix.vertex_index)) << 40 ^
                                     uint64_t(uint32_t(ix.texcoord_index + 1) & 0xfffff) << 20 ^
                                     uint64_t(uint32_t(ix.normal_index + 1) & 0xfffff);
                auto [it, fresh] = ids.emplace(key, uint32_t(mesh.vertex_count()));
                if (fresh) {
                    const float* p = &attrib.vertices[3 * size_t(ix.vertex_index)];
                    mesh.positions.insert(mesh.positions.end(), {p[0], p[1], p[2]});
                    if (ix.normal_index >= 0) {
                        const float* n = &attrib.normals[3 * size_t(ix.normal_index)];
                        mesh.normals.insert(mesh.normals.end(), {n[0], n[1], n[2]});
                    } else {
                        mesh.normals.insert(mesh.normals.end(), {0, 0, 0});
                        any_normal_missing[mat] = true;
                    }
                    if (ix.texcoord_index >= 0) {
                        const float* t = &attrib.texcoords[2 * size_t(ix.texcoord_index)];
                        mesh.uvs.insert(mesh.uvs.end(), {t[0], 1.0f - t[1]});
                    } else {
                        mesh.uvs.insert(mesh.uvs.end(), {0, 0});
                        if (mat >= 0 && asset.materials[size_t(mat)].uses_texcoords())
                            fail(path, where + " has no texture coordinate, but " + asset.materials[size_t(mat)].name +
                                           " has a map (map_Kd, map_Ks, norm or map_Bump); give every face vt indices "
                                           "or remove the map");
                    }
                }
                face[c] = it->second;
            }
            for (size_t c = 1; c + 1 < k; ++c) mesh.indices.insert(mesh.indices.end(), {face[0], face[c], face[c + 1]});
            first += k;
        }
        for (auto& [mat, mesh] : by_material) {
            if (mesh.indices.empty()) continue;
            mesh.material = mat;
            mesh.name = sname + (mat >= 0 ? " " + asset.materials[size_t(mat)].name : "");
            if (any_normal_missing[mat]) {  // the file's normals where it has them, else area-weighted
                const std::vector<float> computed = detail::area_weighted_normals(mesh.positions, mesh.indices);
                for (size_t v = 0; v < mesh.vertex_count(); ++v)
                    if (mesh.normals[3 * v] == 0 && mesh.normals[3 * v + 1] == 0 && mesh.normals[3 * v + 2] == 0)
                        for (int c = 0; c < 3; ++c) mesh.normals[3 * v + c] = computed[3 * v + c];
                mesh.normals_computed = true;
            }
            if (mat >= 0 && asset.materials[size_t(mat)].normal_texture >= 0) {  // tangents from the uvs (OBJ has none)
                detail::to_world(mesh, glm::dmat4(1.0));                         // the tangents want unit normals
                mesh.tangents = detail::uv_tangents(mesh, mesh.uvs);
                mesh.tangents_computed = true;
            }
            detail::to_world(mesh, glm::dmat4(1.0));  // normalises the file's normals
            asset.meshes.push_back(std::move(mesh));
        }
    }
    if (asset.points_skipped || asset.lines_skipped)
        asset.notes.push_back(std::to_string(asset.points_skipped) + " points and " +
                              std::to_string(asset.lines_skipped) + " lines skipped (smash draws triangles)");
    return asset;
}

}  // namespace smash::assets
