// glTF's metallic-roughness materials as neumann's BSDFs (the table in docs/scene_import.md):
// transmission -> (rough) dielectric with KHR_materials_ior; metallic -> rough conductor with
// baseColor as its reflectance (F0); KHR_materials_specular with specularFactor 0 -> Lambert;
// otherwise plastic (a dielectric coating of ior 1.5, F0 = 0.04, over a diffuse baseColor base).
// GGX alpha is roughness squared, as in the glTF BRDF. Emission becomes an area light.
#include <algorithm>

#include "film/io/image_io.h"
#include "scene_file/gltf/importer.h"

namespace neumann::gltf {

namespace {

double number_in(const tinygltf::ExtensionMap& ext, const char* extension, const char* key, double def) {
    auto it = ext.find(extension);
    if (it == ext.end() || !it->second.Has(key) || !it->second.Get(key).IsNumber()) return def;
    return it->second.Get(key).GetNumberAsDouble();
}

}  // namespace

const Importer::MadeMaterial& Importer::material(int index) {
    auto it = material_cache_.find(index);
    if (it == material_cache_.end()) it = material_cache_.emplace(index, make_material(index)).first;
    return it->second;
}

Importer::MadeMaterial Importer::make_material(int index) {
    // A primitive without a material gets glTF's default one: white, metallic 1, roughness 1.
    static const tinygltf::Material default_material;
    const tinygltf::Material& m = index >= 0 ? model_.materials[size_t(index)] : default_material;
    const std::string what = index >= 0 ? "material " + std::to_string(index) + (m.name.empty() ? "" : " '" + m.name + "'")
                                        : "the default material";
    const tinygltf::PbrMetallicRoughness& pbr = m.pbrMetallicRoughness;
    Spectrum base(1.0f);
    if (pbr.baseColorFactor.size() >= 3)
        base = Spectrum(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]), float(pbr.baseColorFactor[2]));
    const float opacity = pbr.baseColorFactor.size() == 4 ? float(pbr.baseColorFactor[3]) : 1.0f;
    const float metallic = std::clamp(float(pbr.metallicFactor), 0.0f, 1.0f);
    const float roughness = std::clamp(float(pbr.roughnessFactor), 0.0f, 1.0f);
    const float alpha = roughness * roughness;
    const float transmission = float(number_in(m.extensions, "KHR_materials_transmission", "transmissionFactor", 0));
    const float ior = float(number_in(m.extensions, "KHR_materials_ior", "ior", 1.5));
    const float specular = float(number_in(m.extensions, "KHR_materials_specular", "specularFactor", 1));
    const float strength = float(number_in(m.extensions, "KHR_materials_emissive_strength", "emissiveStrength", 1));
    const SourceLoc loc = at({"materials", index});

    for (const auto& [name, value] : m.extensions)
        if (name != "KHR_materials_transmission" && name != "KHR_materials_ior" && name != "KHR_materials_specular" &&
            name != "KHR_materials_emissive_strength")
            diag_.warning(at({"materials", index, "extensions", name.c_str()}), what + ": extension '" + name + "' is not supported; it is ignored");
    if (pbr.metallicRoughnessTexture.index >= 0)
        diag_.warning(at({"materials", index, "pbrMetallicRoughness", "metallicRoughnessTexture"}),
                      what + ": 'metallicRoughnessTexture' is not supported; the factors are used");
    if (m.normalTexture.index >= 0)
        diag_.warning(at({"materials", index, "normalTexture"}), what + ": 'normalTexture' is not supported; the mesh's normals are used");
    if (m.occlusionTexture.index >= 0)
        diag_.warning(at({"materials", index, "occlusionTexture"}), what + ": 'occlusionTexture' is not used (light transport computes occlusion)");
    if (m.emissiveTexture.index >= 0)
        diag_.warning(at({"materials", index, "emissiveTexture"}), what + ": 'emissiveTexture' is not supported; 'emissiveFactor' is emitted uniformly");
    if (m.alphaMode == "BLEND" && opacity < 1)
        diag_.warning(at({"materials", index, "alphaMode"}), what + ": alphaMode BLEND is not supported; the surface is opaque");
    if (!(ior >= 1 && ior <= 10)) diag_.error(at({"materials", index, "extensions", "KHR_materials_ior", "ior"}), what + ": 'ior' must be in [1, 10]");
    if (specular != 0 && specular != 1)
        diag_.warning(at({"materials", index, "extensions", "KHR_materials_specular"}),
                      what + ": only specularFactor 0 (no specular layer: Lambert) is supported; " + num(specular) + " is read as 1");

    Material out;
    out.name = m.name;
    bool diffuse_base = false;
    if (transmission > 0) {
        if (transmission < 1)
            diag_.warning(at({"materials", index, "extensions", "KHR_materials_transmission"}),
                          what + ": a transmissionFactor below 1 is rendered as 1 (a clear dielectric)");
        if (std::min({base.r, base.g, base.b}) < 1)
            diag_.warning(loc, what + ": the baseColor tint of a transmissive material is not supported; the glass is clear");
        if (alpha < 1e-3f) out.bsdf = Dielectric{.eta = ior};
        else out.bsdf = RoughDielectric{.eta = ior, .alpha = alpha};
    } else if (metallic >= 0.5f) {
        out.bsdf = RoughConductor{.alpha = std::max(alpha, 1e-3f), .use_fresnel = false, .reflectance = base};
        if (pbr.baseColorTexture.index >= 0)
            diag_.warning(at({"materials", index, "pbrMetallicRoughness", "baseColorTexture"}),
                          what + ": a baseColorTexture on a metal is not supported; 'baseColorFactor' is its reflectance");
    } else if (specular == 0) {
        out.bsdf = Lambert{.albedo = base};
        diffuse_base = true;
    } else {
        out.bsdf = Plastic{.albedo = base, .eta = ior, .alpha = alpha < 1e-3f ? 0.0f : alpha};
        diffuse_base = true;
    }
    if (metallic > 0 && metallic < 1)
        diag_.warning(at({"materials", index, "pbrMetallicRoughness", "metallicFactor"}),
                      what + ": metallicFactor " + num(metallic) + " is rendered as " + (metallic >= 0.5f ? "1" : "0") +
                          " (no blend of metal and dielectric)");
    if (diffuse_base && pbr.baseColorTexture.index >= 0) out.albedo_texture = TextureRef(base_color_texture(index, pbr.baseColorTexture));
    if (m.alphaMode == "MASK" && opacity < float(m.alphaCutoff)) out.opacity = 0;

    MadeMaterial made;
    made.index = uint32_t(scene_.materials.size());
    scene_.materials.push_back(std::move(out));
    Spectrum emitted(0.0f);
    if (m.emissiveFactor.size() == 3)
        emitted = Spectrum(float(m.emissiveFactor[0]), float(m.emissiveFactor[1]), float(m.emissiveFactor[2])) * strength;
    if (emitted.max_component() > 0) {
        made.emission.present = true;
        made.emission.L = emitted;
        made.emission.two_sided = m.doubleSided;
        made.emission.loc = at({"materials", index, "emissiveFactor"});
    }
    return made;
}

int Importer::base_color_texture(int material_index, const tinygltf::TextureInfo& info) {
    const std::initializer_list<Key> where = {"materials", material_index, "pbrMetallicRoughness", "baseColorTexture"};
    if (info.texCoord != 0) diag_.warning(at(where), "baseColorTexture uses TEXCOORD_" + std::to_string(info.texCoord) + "; TEXCOORD_0 is used");
    if (info.extensions.count("KHR_texture_transform"))
        diag_.warning(at(where), "KHR_texture_transform is not supported; the texture is mapped untransformed");
    if (info.index < 0 || size_t(info.index) >= model_.textures.size()) {
        diag_.error(at(where), "texture " + std::to_string(info.index) + " does not exist");
        return -1;
    }
    const tinygltf::Texture& t = model_.textures[size_t(info.index)];
    if (t.sampler >= 0 && size_t(t.sampler) < model_.samplers.size()) {
        const tinygltf::Sampler& s = model_.samplers[size_t(t.sampler)];
        if (s.wrapS != TINYGLTF_TEXTURE_WRAP_REPEAT || s.wrapT != TINYGLTF_TEXTURE_WRAP_REPEAT)
            diag_.warning(at({"samplers", t.sampler}), "sampler " + std::to_string(t.sampler) +
                                                           ": wrap modes other than REPEAT are not supported; the texture repeats");
    }
    if (t.source < 0 || size_t(t.source) >= model_.images.size()) {
        diag_.error(at({"textures", info.index, "source"}), "texture " + std::to_string(info.index) + " has no image");
        return -1;
    }
    if (auto it = texture_cache_.find(t.source); it != texture_cache_.end()) return it->second;
    const tinygltf::Image& image = model_.images[size_t(t.source)];
    auto bytes = image_bytes_.find(t.source);
    if (bytes == image_bytes_.end() || bytes->second.empty()) {
        diag_.error(at({"images", t.source}), "image " + std::to_string(t.source) + (image.uri.empty() ? "" : " '" + image.uri + "'") +
                                                  " could not be read");
        return -1;
    }
    std::string error;
    const std::string ext = image.mimeType == "image/jpeg" ? "jpg" : "png";  // stb tells them apart by content anyway
    auto img = decode_image(bytes->second, ext, true, error);  // baseColor is sRGB-encoded
    if (!img) {
        diag_.error(at({"images", t.source}), "cannot decode image " + std::to_string(t.source) + ": " + error);
        return -1;
    }
    scene_.textures.push_back(Texture{std::move(*img), image.uri.empty() ? name_ + "#image" + std::to_string(t.source) : image.uri});
    const int id = int(scene_.textures.size() - 1);
    texture_cache_[t.source] = id;
    return id;
}

}  // namespace neumann::gltf
