// glTF metallic-roughness materials and their textures (image + sampler).
#include <cmath>

#include "gltf_reader.hpp"

namespace smash::assets::detail {

int Reader::texture(Asset& asset, const tinygltf::TextureInfo& info, bool srgb, const std::string& where) const {
    if (info.index < 0) return -1;
    if (size_t(info.index) >= m_.textures.size())
        fail(where + ".index: " + std::to_string(info.index) + " is not below the " +
             std::to_string(m_.textures.size()) + " textures");
    // The set is checked here; read_materials keeps it in the material's *_uv.
    if (info.texCoord != 0 && info.texCoord != 1)
        fail(where + ".texCoord: " + std::to_string(info.texCoord) + " names TEXCOORD_" +
             std::to_string(info.texCoord) + "; smash reads TEXCOORD_0 and TEXCOORD_1 (texCoord 0 or 1)");
    const auto key = std::make_pair(info.index, srgb);
    if (const auto it = textures_.find(key); it != textures_.end()) return it->second;
    const tinygltf::Texture& t = m_.textures[size_t(info.index)];
    const std::string tname = "textures[" + std::to_string(info.index) + "]";
    if (t.source < 0 || size_t(t.source) >= m_.images.size())
        fail(tname + ".source: " + std::to_string(t.source) + " is not below the " + std::to_string(m_.images.size()) +
             " images (is the image in an extension smash does not read?)");
    const tinygltf::Image& image = m_.images[size_t(t.source)];
    const std::string iname = "images[" + std::to_string(t.source) + "]" +
                              (image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? "" : " '" + image.uri + "'");
    if (image.image.empty() || image.width <= 0 || image.height <= 0)
        fail(iname + " (used by " + where + ") could not be read: the image file is missing or empty");
    Texture out;
    out.name = iname;
    out.width = image.width, out.height = image.height;
    out.rgba8 = image.image;
    out.srgb = srgb;
    if (t.sampler >= 0) {
        if (size_t(t.sampler) >= m_.samplers.size())
            fail(tname + ".sampler: " + std::to_string(t.sampler) + " is not below the " +
                 std::to_string(m_.samplers.size()) + " samplers");
        const tinygltf::Sampler& s = m_.samplers[size_t(t.sampler)];
        auto wrap = [](int w) {
            return w == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? ir::Wrap::Clamp
                   : w == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? ir::Wrap::Mirror
                                                                : ir::Wrap::Repeat;
        };
        out.wrap_s = wrap(s.wrapS), out.wrap_t = wrap(s.wrapT);
        switch (s.minFilter) {
        case TINYGLTF_TEXTURE_FILTER_NEAREST: out.filter = ir::Filter::Nearest, out.mip = ir::MipFilter::None; break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR: out.filter = ir::Filter::Linear, out.mip = ir::MipFilter::None; break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST:
            out.filter = ir::Filter::Nearest, out.mip = ir::MipFilter::Nearest;
            break;
        case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST:
            out.filter = ir::Filter::Linear, out.mip = ir::MipFilter::Nearest;
            break;
        case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR:
            out.filter = ir::Filter::Nearest, out.mip = ir::MipFilter::Linear;
            break;
        default:
            out.filter = ir::Filter::Linear, out.mip = ir::MipFilter::Linear;
            break;  // LINEAR_MIPMAP_LINEAR, unset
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
            mat.base_color = glm::vec4(pbr.baseColorFactor[0], pbr.baseColorFactor[1], pbr.baseColorFactor[2],
                                       pbr.baseColorFactor[3]);
        mat.metallic = float(pbr.metallicFactor), mat.roughness = float(pbr.roughnessFactor);
        if (g.emissiveFactor.size() == 3)
            mat.emissive = glm::vec3(g.emissiveFactor[0], g.emissiveFactor[1], g.emissiveFactor[2]);
        // KHR_materials_emissive_strength: the emissive factor's multiplier (HDR emission).
        if (const auto e = g.extensions.find("KHR_materials_emissive_strength"); e != g.extensions.end()) {
            const tinygltf::Value& v = e->second.Get("emissiveStrength");
            const double strength = v.IsNumber() ? v.GetNumberAsDouble() : 1.0;
            if (!(strength >= 0) || !std::isfinite(strength))
                fail(where + ".extensions.KHR_materials_emissive_strength.emissiveStrength: " + number(strength) +
                     " is not a finite value >= 0");
            mat.emissive *= float(strength);
        }
        const float values[] = {mat.base_color.r, mat.base_color.g, mat.base_color.b, mat.base_color.a, mat.metallic,
                                mat.roughness,    mat.emissive.r,   mat.emissive.g,   mat.emissive.b};
        for (float v : values)
            if (!std::isfinite(v)) fail(where + ": a factor is " + number(v) + "; factors must be finite");
        mat.base_color_texture =
            texture(asset, pbr.baseColorTexture, true, where + ".pbrMetallicRoughness.baseColorTexture");
        mat.base_color_uv = pbr.baseColorTexture.texCoord;
        mat.metallic_roughness_texture = texture(asset, pbr.metallicRoughnessTexture, false,
                                                 where + ".pbrMetallicRoughness.metallicRoughnessTexture");
        mat.metallic_roughness_uv = pbr.metallicRoughnessTexture.texCoord;
        tinygltf::TextureInfo normal, occlusion;
        normal.index = g.normalTexture.index, normal.texCoord = g.normalTexture.texCoord;
        occlusion.index = g.occlusionTexture.index, occlusion.texCoord = g.occlusionTexture.texCoord;
        mat.normal_texture = texture(asset, normal, false, where + ".normalTexture");
        mat.normal_uv = normal.texCoord;
        mat.normal_scale = float(g.normalTexture.scale);
        mat.occlusion_texture = texture(asset, occlusion, false, where + ".occlusionTexture");
        mat.occlusion_uv = occlusion.texCoord;
        mat.occlusion_strength = float(g.occlusionTexture.strength);
        mat.emissive_texture = texture(asset, g.emissiveTexture, true, where + ".emissiveTexture");
        mat.emissive_uv = g.emissiveTexture.texCoord;
        // A map's set only matters where the map is there.
        if (mat.base_color_texture < 0) mat.base_color_uv = 0;
        if (mat.metallic_roughness_texture < 0) mat.metallic_roughness_uv = 0;
        if (mat.normal_texture < 0) mat.normal_uv = 0;
        if (mat.occlusion_texture < 0) mat.occlusion_uv = 0;
        if (mat.emissive_texture < 0) mat.emissive_uv = 0;
        if (g.alphaMode == "MASK") mat.alpha_mode = Material::Alpha::Mask;
        else if (g.alphaMode == "BLEND") mat.alpha_mode = Material::Alpha::Blend;
        else if (!g.alphaMode.empty() && g.alphaMode != "OPAQUE")
            fail(where + ".alphaMode: '" + g.alphaMode + "' is not one of OPAQUE, MASK and BLEND (glTF 2.0, 5.19)");
        mat.alpha_cutoff = float(g.alphaCutoff);
        if (!(g.alphaCutoff >= 0) || !std::isfinite(g.alphaCutoff))
            fail(where + ".alphaCutoff: " + number(g.alphaCutoff) + " is not a finite value >= 0");
        mat.double_sided = g.doubleSided;
        asset.materials.push_back(mat);
    }
}

}  // namespace smash::assets::detail
