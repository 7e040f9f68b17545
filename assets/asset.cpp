#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include <tiny_gltf.h>

#include "internal.hpp"

namespace smash::assets {

namespace detail {

void fail(const std::string& file, const std::string& what) { throw Error(file + ": " + what); }

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

namespace {

uint32_t big_endian32(const uint8_t* p) {
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3];
}

// Width and height from a PNG's IHDR or a JPEG's first frame header (SOFn); false if the bytes
// are neither or end before the size.
bool image_size(const uint8_t* b, size_t n, uint64_t& width, uint64_t& height, const char*& format) {
    static const uint8_t png[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    if (n >= 24 && std::equal(png, png + 8, b) && std::equal(b + 12, b + 16, "IHDR")) {
        format = "PNG";
        width = big_endian32(b + 16), height = big_endian32(b + 20);
        return true;
    }
    if (n >= 4 && b[0] == 0xff && b[1] == 0xd8) {
        format = "JPEG";
        size_t i = 2;
        while (i + 4 <= n) {
            if (b[i] != 0xff) return false;
            const uint8_t marker = b[i + 1];
            if (marker == 0xff) {
                ++i;
                continue;
            }  // fill byte
            const size_t length = size_t(b[i + 2]) << 8 | b[i + 3];
            // SOF0..SOF15 carry the frame size; C4 (DHT), C8 (JPG) and CC (DAC) share the range.
            if (marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc) {
                if (i + 9 > n) return false;
                height = size_t(b[i + 5]) << 8 | b[i + 6], width = size_t(b[i + 7]) << 8 | b[i + 8];
                return true;
            }
            if (length < 2) return false;
            i += 2 + length;
        }
        return false;
    }
    format = nullptr;
    return false;
}

}  // namespace

void decode_image(const std::string& file, const std::string& element, const uint8_t* bytes, size_t size,
                  size_t max_pixels, Texture& out) {
    uint64_t width = 0, height = 0;
    const char* format = nullptr;
    if (!image_size(bytes, size, width, height, format))
        fail(file, element + ": " +
                       (format ? std::string("the ") + format + " data ends before its image size (" +
                                     std::to_string(size) + " bytes); the image is truncated"
                               : "not a PNG or JPEG image (" + std::to_string(size) +
                                     " bytes); smash reads textures in those two formats"));
    if (width == 0 || height == 0 || width > 65535 || height > 65535 || width * height > max_pixels)
        fail(file, element + ": the " + format + " header declares " + std::to_string(width) + "x" +
                       std::to_string(height) + " pixels, over the limit of " + std::to_string(max_pixels) +
                       " pixels (or empty); resize the image");
    if (size > size_t(INT32_MAX)) fail(file, element + ": " + std::to_string(size) + " bytes is too large an image");
    tinygltf::Image image;
    std::string err, warn;
    // No options: the pixels are expanded to 4 channels.
    if (!tinygltf::LoadImageData(&image, 0, &err, &warn, int(width), int(height), bytes, int(size), nullptr))
        fail(file, element + ": the " + std::string(format) + " image (" + std::to_string(width) + "x" +
                       std::to_string(height) + ") fails to decode; the file is corrupt or truncated");
    out.width = image.width, out.height = image.height;
    const size_t texels = size_t(image.width) * image.height;
    out.rgba8.resize(4 * texels);
    if (image.bits == 16) {
        const uint16_t* s = reinterpret_cast<const uint16_t*>(image.image.data());
        for (size_t i = 0; i < 4 * texels; ++i) out.rgba8[i] = uint8_t((uint32_t(s[i]) * 255 + 32767) / 65535);
    } else {
        std::copy(image.image.begin(), image.image.begin() + 4 * texels, out.rgba8.begin());
    }
}

std::vector<float> area_weighted_normals(const std::vector<float>& p, const std::vector<uint32_t>& indices) {
    std::vector<double> sum(p.size(), 0.0);
    for (size_t t = 0; t + 2 < indices.size(); t += 3) {
        const uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
        const glm::dvec3 pa(p[3 * a], p[3 * a + 1], p[3 * a + 2]), pb(p[3 * b], p[3 * b + 1], p[3 * b + 2]),
            pc(p[3 * c], p[3 * c + 1], p[3 * c + 2]);
        const glm::dvec3 n = glm::cross(pb - pa, pc - pa);  // twice the area, along the face normal
        for (uint32_t v : {a, b, c})
            for (int k = 0; k < 3; ++k) sum[3 * v + k] += n[k];
    }
    std::vector<float> out(p.size());
    for (size_t v = 0; v < p.size() / 3; ++v) {
        glm::dvec3 n(sum[3 * v], sum[3 * v + 1], sum[3 * v + 2]);
        const double l = glm::length(n);
        n = l > 0 ? n / l : glm::dvec3(0, 0, 1);
        for (int k = 0; k < 3; ++k) out[3 * v + k] = float(n[k]);
    }
    return out;
}

std::vector<float> uv_tangents(const Mesh& mesh, const std::vector<float>& uvs) {
    const size_t n = mesh.vertex_count();
    std::vector<glm::dvec3> du(n, glm::dvec3(0)), dv(n, glm::dvec3(0));
    auto p = [&](uint32_t v) {
        return glm::dvec3(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
    };
    auto uv = [&](uint32_t v) { return glm::dvec2(uvs[2 * v], uvs[2 * v + 1]); };
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const uint32_t a = mesh.indices[t], b = mesh.indices[t + 1], c = mesh.indices[t + 2];
        const glm::dvec3 e1 = p(b) - p(a), e2 = p(c) - p(a);
        const glm::dvec2 s1 = uv(b) - uv(a), s2 = uv(c) - uv(a);
        const double det = s1.x * s2.y - s2.x * s1.y;
        if (!(std::abs(det) > 0)) continue;
        // dP/du and dP/dv over the triangle, weighted by its area in uv (not normalised).
        const glm::dvec3 su = (e1 * s2.y - e2 * s1.y) * (det > 0 ? 1.0 : -1.0),
                         sv = (e2 * s1.x - e1 * s2.x) * (det > 0 ? 1.0 : -1.0);
        for (uint32_t v : {a, b, c}) du[v] += su, dv[v] += sv;
    }
    std::vector<float> out(4 * n);
    for (size_t v = 0; v < n; ++v) {
        const glm::dvec3 nv(mesh.normals[3 * v], mesh.normals[3 * v + 1], mesh.normals[3 * v + 2]);
        glm::dvec3 t = du[v] - nv * glm::dot(nv, du[v]);
        if (!(glm::length(t) > 1e-12)) {  // no gradient: any direction orthogonal to the normal
            t = std::abs(nv.x) < 0.9 ? glm::cross(nv, glm::dvec3(1, 0, 0)) : glm::cross(nv, glm::dvec3(0, 1, 0));
        }
        t = glm::normalize(t);
        // Up the image is decreasing v: the bitangent cross(n, t) * w points along -dP/dv.
        const double w = glm::dot(glm::cross(nv, t), dv[v]) > 0 ? -1.0 : 1.0;
        out[4 * v] = float(t.x), out[4 * v + 1] = float(t.y), out[4 * v + 2] = float(t.z), out[4 * v + 3] = float(w);
    }
    return out;
}

void to_world(Mesh& mesh, const glm::dmat4& world) {
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(world)));
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        float* p = &mesh.positions[3 * v];
        const glm::dvec4 w = world * glm::dvec4(p[0], p[1], p[2], 1.0);
        p[0] = float(w.x), p[1] = float(w.y), p[2] = float(w.z);
        float* n = &mesh.normals[3 * v];
        glm::dvec3 m = normal_matrix * glm::dvec3(n[0], n[1], n[2]);
        const double l = glm::length(m);
        m = l > 0 ? m / l : glm::dvec3(0, 0, 1);
        n[0] = float(m.x), n[1] = float(m.y), n[2] = float(m.z);
    }
    const glm::dmat3 linear(world);
    const bool mirrors = glm::determinant(linear) < 0;
    for (size_t v = 0; v < mesh.tangents.size() / 4; ++v) {
        float* t = &mesh.tangents[4 * v];
        glm::dvec3 m = linear * glm::dvec3(t[0], t[1], t[2]);
        const double l = glm::length(m);
        m = l > 0 ? m / l : glm::dvec3(1, 0, 0);
        t[0] = float(m.x), t[1] = float(m.y), t[2] = float(m.z);
        if (mirrors) t[3] = -t[3];
    }
    if (mirrors)
        for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) std::swap(mesh.indices[t + 1], mesh.indices[t + 2]);
}

}  // namespace detail

size_t Asset::triangles() const {
    size_t n = 0;
    for (const Mesh& m : meshes) n += m.triangles();
    return n;
}

size_t Asset::vertices() const {
    size_t n = 0;
    for (const Mesh& m : meshes) n += m.vertex_count();
    return n;
}

glm::vec3 Asset::bounds_min() const {
    glm::vec3 lo(INFINITY);
    for (const Mesh& m : meshes)
        for (size_t i = 0; i < m.positions.size(); ++i) lo[i % 3] = std::min(lo[i % 3], m.positions[i]);
    return lo;
}

glm::vec3 Asset::bounds_max() const {
    glm::vec3 hi(-INFINITY);
    for (const Mesh& m : meshes)
        for (size_t i = 0; i < m.positions.size(); ++i) hi[i % 3] = std::max(hi[i % 3], m.positions[i]);
    return hi;
}

void Asset::bounding_sphere(glm::vec3& centre, float& radius) const {
    if (vertices() == 0) {
        centre = glm::vec3(0), radius = 0;
        return;
    }
    centre = 0.5f * (bounds_min() + bounds_max());
    double r2 = 0;
    for (const Mesh& m : meshes)
        for (size_t v = 0; v < m.vertex_count(); ++v) {
            const glm::dvec3 d =
                glm::dvec3(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]) - glm::dvec3(centre);
            r2 = std::max(r2, glm::dot(d, d));
        }
    radius = float(std::sqrt(r2));
}

namespace {
std::string lower_extension(const std::string& path) {
    const size_t dot = path.rfind('.');
    if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return "";
    std::string e = path.substr(dot + 1);
    for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
    return e;
}
}  // namespace

bool is_asset_path(const std::string& path) {
    const std::string e = lower_extension(path);
    return e == "gltf" || e == "glb" || e == "obj";
}

Asset load(const std::string& path, const LoadOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string e = lower_extension(path);
    Asset a;
    if (e == "gltf" || e == "glb") a = load_gltf(path, options);
    else if (e == "obj") a = load_obj(path, options);
    else detail::fail(path, "not an asset smash reads: give a .gltf, .glb or .obj file");
    a.load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return a;
}

}  // namespace smash::assets
