// asset_generate OUT.glb [--grid K] [--subdivisions S]: writes a glTF 2.0 binary of K x K
// icospheres (20 * 4^S triangles each, every sphere its own buffer data) standing on a ground
// square, a metallic-roughness material per sphere (metallic rising along one axis, roughness
// along the other), a perspective camera and two KHR_lights_punctual lights. The defaults
// (7 x 7, S = 5) make 1 003 522 triangles in about 24 MB: the scale test and bench/assets' load
// benchmark read it.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

namespace {

struct Icosphere {
    std::vector<float> p;  // unit sphere: positions are the normals
    std::vector<uint32_t> idx;
};

Icosphere icosphere(int subdivisions) {
    const double t = (1 + std::sqrt(5.0)) / 2;
    std::vector<double> v = {-1, t,  0,  1, t, 0,  -1, -t, 0,  1, -t, 0, 0,  -1, t,  0,  1, t,
                             0,  -1, -t, 0, 1, -t, t,  0,  -1, t, 0,  1, -t, 0,  -1, -t, 0, 1};
    std::vector<uint32_t> f = {0, 11, 5,  0, 5,  1, 0, 1, 7, 0, 7,  10, 0, 10, 11, 1, 5, 9, 5, 11,
                               4, 11, 10, 2, 10, 7, 6, 7, 1, 8, 3,  9,  4, 3,  4,  2, 3, 2, 6, 3,
                               6, 8,  3,  8, 9,  4, 9, 5, 2, 4, 11, 6,  2, 10, 8,  6, 7, 9, 8, 1};
    auto unit = [&](size_t i) {
        const double l = std::sqrt(v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
        for (int k = 0; k < 3; ++k) v[3 * i + k] /= l;
    };
    for (size_t i = 0; i < v.size() / 3; ++i) unit(i);
    for (int s = 0; s < subdivisions; ++s) {
        std::map<uint64_t, uint32_t> mid;
        auto midpoint = [&](uint32_t a, uint32_t b) {
            const uint64_t key = uint64_t(std::min(a, b)) << 32 | std::max(a, b);
            const auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            const uint32_t m = uint32_t(v.size() / 3);
            for (int k = 0; k < 3; ++k) v.push_back((v[3 * a + k] + v[3 * b + k]) / 2);
            unit(m);
            return mid[key] = m;
        };
        std::vector<uint32_t> g;
        for (size_t i = 0; i < f.size(); i += 3) {
            const uint32_t a = f[i], b = f[i + 1], c = f[i + 2];
            const uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
            g.insert(g.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
        }
        f.swap(g);
    }
    Icosphere out;
    out.p.assign(v.begin(), v.end());
    out.idx = f;
    return out;
}

template <class T>
size_t append(std::vector<uint8_t>& bin, const std::vector<T>& v) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t at = bin.size();
    bin.resize(at + v.size() * sizeof(T));
    std::memcpy(bin.data() + at, v.data(), v.size() * sizeof(T));
    return at;
}

}  // namespace

int main(int argc, char** argv) {
    std::string out;
    int grid = 7, subdivisions = 5;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if ((a == "--grid" || a == "--subdivisions") && i + 1 < argc) {
            const int v = std::atoi(argv[++i]);
            if (v < 1 || v > (a == "--grid" ? 64 : 8)) {
                std::fprintf(stderr, "asset_generate: %s %s is out of range\n", a.c_str(), argv[i]);
                return 2;
            }
            (a == "--grid" ? grid : subdivisions) = v;
        } else if (out.empty() && a[0] != '-') out = a;
        else {
            std::fprintf(stderr, "usage: asset_generate OUT.glb [--grid K] [--subdivisions S]\n");
            return 2;
        }
    }
    if (out.empty()) {
        std::fprintf(stderr, "usage: asset_generate OUT.glb [--grid K] [--subdivisions S]\n");
        return 2;
    }
    const Icosphere ico = icosphere(subdivisions);
    const size_t nv = ico.p.size() / 3;
    std::vector<uint8_t> bin;
    std::string views, accessors, meshes, nodes, materials, children;
    int n_views = 0, n_accessors = 0;
    auto view = [&](size_t offset, size_t length) {
        views += std::string(n_views ? "," : "") + "{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
                 ",\"byteLength\":" + std::to_string(length) + "}";
        return n_views++;
    };
    auto accessor = [&](int v, int ct, size_t count, const char* type, const std::string& extra = "") {
        accessors += std::string(n_accessors ? "," : "") + "{\"bufferView\":" + std::to_string(v) +
                     ",\"componentType\":" + std::to_string(ct) + ",\"count\":" + std::to_string(count) +
                     ",\"type\":\"" + type + "\"" + extra + "}";
        return n_accessors++;
    };
    const float radius = 0.4f, spacing = 1.0f;
    const float half = 0.5f * spacing * float(grid);
    for (int r = 0; r < grid; ++r)
        for (int c = 0; c < grid; ++c) {
            const int k = r * grid + c;
            // Every sphere's own data (as an exporter writes separate objects), in model space.
            std::vector<float> p(ico.p.size());
            for (size_t i = 0; i < p.size(); ++i) p[i] = radius * ico.p[i];
            const int pa = accessor(view(append(bin, p), p.size() * 4), 5126, nv, "VEC3",
                                    ",\"min\":[-" + std::to_string(radius) + ",-" + std::to_string(radius) + ",-" +
                                        std::to_string(radius) + "],\"max\":[" + std::to_string(radius) + "," +
                                        std::to_string(radius) + "," + std::to_string(radius) + "]");
            const int na = accessor(view(append(bin, ico.p), ico.p.size() * 4), 5126, nv, "VEC3");
            const int ia = accessor(view(append(bin, ico.idx), ico.idx.size() * 4), 5125, ico.idx.size(), "SCALAR");
            meshes += std::string(k ? "," : "") +
                      "{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(pa) +
                      ",\"NORMAL\":" + std::to_string(na) + "},\"indices\":" + std::to_string(ia) +
                      ",\"material\":" + std::to_string(k) + "}]}";
            const double metallic = grid > 1 ? double(r) / (grid - 1) : 0,
                         roughness = grid > 1 ? 0.05 + 0.95 * c / (grid - 1) : 0.5;
            char m[256];
            std::snprintf(
                m, sizeof m,
                "%s{\"name\":\"m%.2f_r%.2f\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[%.3f,%.3f,%.3f,1],"
                "\"metallicFactor\":%.4f,\"roughnessFactor\":%.4f}}",
                k ? "," : "", metallic, roughness, 0.95, 0.55 + 0.3 * r / std::max(1, grid - 1), 0.25, metallic,
                roughness);
            materials += m;
            char n[160];
            std::snprintf(n, sizeof n, "{\"mesh\":%d,\"translation\":[%.4f,%.4f,%.4f]},", k,
                          -half + spacing * (c + 0.5), radius, -half + spacing * (r + 0.5));
            nodes += n;
            children += std::to_string(k + 1) + ",";
        }
    // The ground: one square under the grid, a rough grey dielectric.
    const float g = half + 0.5f * spacing;
    const std::vector<float> gp = {-g, 0, -g, -g, 0, g, g, 0, g, g, 0, -g};
    const std::vector<float> gn = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
    const std::vector<uint32_t> gi = {0, 1, 2, 0, 2, 3};
    const int gpa = accessor(view(append(bin, gp), gp.size() * 4), 5126, 4, "VEC3",
                             ",\"min\":[" + std::to_string(-g) + ",0," + std::to_string(-g) + "],\"max\":[" +
                                 std::to_string(g) + ",0," + std::to_string(g) + "]");
    const int gna = accessor(view(append(bin, gn), gn.size() * 4), 5126, 4, "VEC3");
    const int gia = accessor(view(append(bin, gi), gi.size() * 4), 5125, 6, "SCALAR");
    const int ground = grid * grid;
    meshes += ",{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(gpa) +
              ",\"NORMAL\":" + std::to_string(gna) + "},\"indices\":" + std::to_string(gia) +
              ",\"material\":" + std::to_string(ground) + "}]}";
    materials += ",{\"name\":\"ground\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[0.35,0.36,0.38,1],"
                 "\"metallicFactor\":0,\"roughnessFactor\":0.8}}";
    nodes += "{\"mesh\":" + std::to_string(ground) + "},";
    char extra[512];
    // A camera above the front edge looking at the grid's centre, and a sun and a point light.
    std::snprintf(extra, sizeof extra,
                  "{\"camera\":0,\"translation\":[0,%.3f,%.3f],\"rotation\":[-0.2588190451,0,0,0.9659258263]},"
                  "{\"rotation\":[-0.5,0.3,0.1,0.8062257748],\"extensions\":{\"KHR_lights_punctual\":{\"light\":0}}},"
                  "{\"translation\":[%.3f,%.3f,%.3f],\"extensions\":{\"KHR_lights_punctual\":{\"light\":1}}}",
                  1.55 * half + 0.5, 2.2 * half + 1.5, -half, 1.5, half);
    nodes += extra;
    children += std::to_string(ground + 1) + "," + std::to_string(ground + 2) + "," + std::to_string(ground + 3) + "," +
                std::to_string(ground + 4);
    while (bin.size() % 4) bin.push_back(0);
    std::string json =
        "{\"asset\":{\"version\":\"2.0\",\"generator\":\"smash bench/assets/asset_generate\"},"
        "\"extensionsUsed\":[\"KHR_lights_punctual\"],"
        "\"extensions\":{\"KHR_lights_punctual\":{\"lights\":[{\"type\":\"directional\",\"color\":[1,0.96,0.9],"
        "\"intensity\":3},{\"type\":\"point\",\"color\":[0.8,0.85,1],\"intensity\":" +
        std::to_string(4.0 * half * half) +
        "}]}},"
        "\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"children\":[" +
        children + "]}," + nodes +
        "],\"cameras\":[{\"type\":\"perspective\",\"perspective\":{\"yfov\":0.7,\"znear\":0.05,\"zfar\":" +
        std::to_string(20.0 * half + 20) + "}}],\"meshes\":[" + meshes + "],\"materials\":[" + materials +
        "],\"accessors\":[" + accessors + "],\"bufferViews\":[" + views +
        "],\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) + "}]}";
    while (json.size() % 4) json += ' ';
    const uint32_t total = uint32_t(12 + 8 + json.size() + 8 + bin.size());
    std::ofstream f(out, std::ios::binary);
    auto u32 = [&](uint32_t x) { f.write(reinterpret_cast<const char*>(&x), 4); };
    u32(0x46546C67u), u32(2), u32(total), u32(uint32_t(json.size())), u32(0x4E4F534Au);
    f.write(json.data(), std::streamsize(json.size()));
    u32(uint32_t(bin.size())), u32(0x004E4942u);
    f.write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
    if (!f.flush()) {
        std::fprintf(stderr, "asset_generate: cannot write %s\n", out.c_str());
        return 1;
    }
    std::printf("asset_generate: %s: %d spheres of %zu triangles + ground = %zu triangles, %zu bytes\n", out.c_str(),
                grid * grid, ico.idx.size() / 3, size_t(grid * grid) * (ico.idx.size() / 3) + 2, size_t(total));
    return 0;
}
