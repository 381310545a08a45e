// Materials of a scene file ("materials" and inline ones) and of OBJ meshes' MTL files, with
// their textures read once per file and meaning.
#include "scene_file/scene_builder.h"

#include "film/io/image_io.h"

namespace neumann {

using json::Value;


uint32_t SceneBuilder::add_material(const std::string& name, const Bsdf& bsdf, int texture) {
    scene_.materials.push_back(Material{name, bsdf, texture});
    return uint32_t(scene_.materials.size() - 1);
}

int SceneBuilder::load_texture(const std::string& file, const Value& at, const std::string& path) {
    std::string resolved = r_.resolve(file);
    if (auto it = texture_cache_.find(resolved); it != texture_cache_.end()) return it->second;
    Diagnostics local;
    auto img = read_image(resolved, local);
    if (!img) {
        std::string why = local.entries().empty() ? "unreadable" : local.entries().front().message;
        r_.error(at, path, "cannot read texture '" + resolved + "': " + why);
        return -1;
    }
    scene_.textures.push_back(Texture{std::move(*img), resolved});
    int id = int(scene_.textures.size() - 1);
    texture_cache_[resolved] = id;
    return id;
}

Spectrum SceneBuilder::read_albedo(const Value& m, const std::string& key, const std::string& path, Spectrum def, int& texture) {
    const Value* v = m.find(key);
    if (!v) return def;
    std::string p = member_path(path, key);
    if (v->is_object()) {
        auto file = r_.get_string(*v, "texture", p, true);
        Spectrum scale = r_.get_spectrum(*v, "scale", p, false).value_or(Spectrum(1.0f));
        r_.check_keys(*v, p, "a texture", {"texture", "scale"});
        if (file) texture = load_texture(*file, *v, member_path(p, "texture"));
        return scale;
    }
    auto s = r_.spectrum(*v, p, key);
    if (!s) return def;
    if (s->max_component() > 1) r_.warning(*v, p, "'" + key + "' above 1 reflects more light than it receives");
    return *s;
}

float SceneBuilder::read_roughness(const Value& m, const std::string& path) {
    return r_.get_float(m, "roughness", path, 0, 0, 1);
}

std::optional<std::pair<Bsdf, int>> SceneBuilder::read_material(const Value& m, const std::string& path) {
    if (!r_.expect_object(m, path, "a material")) return std::nullopt;
    auto type = r_.get_string(m, "type", path, true);
    if (!type) return std::nullopt;
    int texture = -1;
    Bsdf bsdf;
    std::vector<std::string> keys = {"type"};
    if (*type == "diffuse") {
        bsdf = Lambert{.albedo = read_albedo(m, "albedo", path, Spectrum(0.5f), texture)};
        keys.insert(keys.end(), {"albedo"});
    } else if (*type == "mirror") {
        bsdf = Mirror{.reflectance = r_.get_spectrum(m, "reflectance", path, false).value_or(Spectrum(1.0f))};
        keys.insert(keys.end(), {"reflectance"});
    } else if (*type == "dielectric") {
        float eta = r_.get_float(m, "ior", path, 1.5f, 0, infinity, true);
        float rough = read_roughness(m, path);
        if (rough < 1e-3f) bsdf = Dielectric{.eta = eta};
        else bsdf = RoughDielectric{.eta = eta, .alpha = rough};
        keys.insert(keys.end(), {"ior", "roughness"});
    } else if (*type == "conductor") {
        float rough = read_roughness(m, path);
        auto eta = r_.get_spectrum(m, "eta", path, false);
        auto k = r_.get_spectrum(m, "k", path, false);
        auto refl = r_.get_spectrum(m, "reflectance", path, false);
        bool fresnel = eta.has_value() || k.has_value();
        if (fresnel && refl) r_.error(m, path, "give either 'eta'/'k' or 'reflectance' for a conductor, not both");
        Spectrum e = eta.value_or(Spectrum(0.2f)), kk = k.value_or(Spectrum(3.0f)), rf = refl.value_or(Spectrum(1.0f));
        if (fresnel && (e.r <= 0 || e.g <= 0 || e.b <= 0)) r_.error(*m.find("eta"), member_path(path, "eta"), "'eta' must be positive");
        if (rough < 1e-3f) bsdf = Conductor{.eta = e, .k = kk, .use_fresnel = fresnel, .reflectance = rf};
        else bsdf = RoughConductor{.alpha = rough, .eta = e, .k = kk, .use_fresnel = fresnel, .reflectance = rf};
        keys.insert(keys.end(), {"roughness", "eta", "k", "reflectance"});
    } else if (*type == "phong") {
        Spectrum kd = read_albedo(m, "diffuse", path, Spectrum(0.5f), texture);
        Spectrum ks = r_.get_spectrum(m, "specular", path, false).value_or(Spectrum(0.0f));
        float n = r_.get_float(m, "exponent", path, 20, 0);
        if ((kd + ks).max_component() > 1) r_.warning(m, path, "phong 'diffuse' + 'specular' above 1 is not energy conserving");
        bsdf = Phong{.kd = kd, .ks = ks, .exponent = n};
        keys.insert(keys.end(), {"diffuse", "specular", "exponent"});
    } else if (*type == "plastic") {
        Spectrum a = read_albedo(m, "albedo", path, Spectrum(0.5f), texture);
        float eta = r_.get_float(m, "ior", path, 1.5f, 0, infinity, true);
        float rough = read_roughness(m, path);
        bsdf = Plastic{.albedo = a, .eta = eta, .alpha = rough < 1e-3f ? 0.0f : rough};
        keys.insert(keys.end(), {"albedo", "ior", "roughness"});
    } else {
        std::vector<std::string> known = {"diffuse", "mirror", "dielectric", "conductor", "phong", "plastic"};
        std::string msg = "unknown material type '" + *type + "'";
        std::string near = closest_match(*type, known);
        msg += near.empty() ? " (expected one of: " + list_names(known) + ")" : "; did you mean '" + near + "'?";
        r_.error(*m.find("type"), member_path(path, "type"), msg);
        return std::nullopt;
    }
    r_.check_keys(m, path, "a " + *type + " material", keys);
    return std::make_pair(bsdf, texture);
}

void SceneBuilder::read_materials(const Value& v, const std::string& path) {
    if (!r_.expect_object(v, path, "'materials'")) return;
    for (size_t i = 0; i < v.object.size(); ++i) {
        v.key_used[i] = true;
        const auto& [name, m] = v.object[i];
        auto mat = read_material(m, member_path(path, name));
        uint32_t id = mat ? add_material(name, mat->first, mat->second) : default_material_;
        table_.by_name[name] = id;
        table_.names.push_back(name);
    }
}

std::optional<uint32_t> SceneBuilder::shape_material(const Value& shape, const std::string& path) {
    const Value* v = shape.find("material");
    if (!v) return std::nullopt;
    std::string p = member_path(path, "material");
    if (v->is_object()) {
        auto mat = read_material(*v, p);
        return mat ? add_material("", mat->first, mat->second) : default_material_;
    }
    if (!v->is_string()) { r_.error(*v, p, std::string("'material' must be a name or a material object, not ") + v->type_name()); return default_material_; }
    auto it = table_.by_name.find(v->string);
    if (it == table_.by_name.end()) {
        std::string msg = "material '" + v->string + "' is not defined";
        std::string near = closest_match(v->string, table_.names);
        if (!near.empty()) msg += "; did you mean '" + near + "'?";
        msg += " (defined: " + list_names(table_.names) + ")";
        r_.error(*v, p, msg);
        return default_material_;
    }
    return it->second;
}


/// One MTL map as a texture slot, read once per file and meaning (colour maps are sRGB-decoded,
/// data maps are not). An unreadable file is a warning; the slot then stays empty.
TextureRef SceneBuilder::mtl_texture(const ObjTexture& t, TexelData kind, const ObjMaterial& m, const char* fallback,
                       const Value& at, const std::string& path) {
    if (t.empty()) return {};
    // Colour maps share the cache entry of JSON textures; the same file as data is another image.
    const std::string key = kind == TexelData::Colour ? t.file : t.file + (kind == TexelData::Raw ? "\n(raw)" : "\n(coverage)");
    int id = -1;
    if (auto it = texture_cache_.find(key); it != texture_cache_.end()) {
        id = it->second;
    } else {
        Diagnostics local;
        auto img = kind == TexelData::Colour ? read_image(t.file, local)
                 : kind == TexelData::Raw    ? read_image_raw_ldr(t.file, local)
                                             : read_image_coverage(t.file, local);
        if (!img) {
            r_.warning(at, path, "cannot read texture '" + t.file + "' of material '" + m.name + "' (" +
                                     t.loc.to_string() + "); " + fallback);
            return {};
        }
        scene_.textures.push_back(Texture{std::move(*img), t.file});
        id = int(scene_.textures.size() - 1);
        texture_cache_[key] = id;
    }
    TextureRef ref(id);
    ref.scale = t.scale;
    ref.offset = t.offset;
    return ref;
}

Material SceneBuilder::material_from_mtl(const ObjMaterial& m, const Value& at, const std::string& path, float bump_scale) {
    Material out;
    out.name = m.name;
    out.albedo_texture = mtl_texture(m.map_kd, TexelData::Colour, m, "using its Kd colour", at, path);
    const bool glass = m.illum == 7 || m.illum == 4 || m.illum == 6;
    // Glass models its own transparency, which is what d usually says there; elsewhere d is
    // a constant cut-out (no blending).
    out.opacity = glass ? 1.0f : m.d;
    out.alpha_texture = mtl_texture(m.map_d, TexelData::Coverage, m, "the surface stays opaque", at, path);
    out.normal_texture = mtl_texture(m.normal, TexelData::Raw, m, "its normal map is ignored", at, path);
    out.bump_texture = mtl_texture(m.bump, TexelData::Raw, m, "its bump map is ignored", at, path);
    out.bump_scale = m.bump.bump_multiplier * bump_scale;
    if (m.illum == 5) { out.bsdf = Mirror{.reflectance = m.ks.is_black() ? Spectrum(1.0f) : m.ks}; return out; }
    if (glass) { out.bsdf = Dielectric{.eta = m.ni > 0 ? m.ni : 1.5f}; return out; }
    if ((!m.ks.is_black() || !m.map_ks.empty()) && m.ns > 0) {
        out.specular_texture = mtl_texture(m.map_ks, TexelData::Colour, m, "using its Ks colour", at, path);
        out.exponent_texture = mtl_texture(m.map_ns, TexelData::Raw, m, "using its Ns exponent", at, path);
        // map_Ks multiplies Ks; a map with Ks black (or absent) stands for the colour itself.
        Spectrum kd = m.kd, ks = out.specular_texture.present() && m.ks.is_black() ? Spectrum(1.0f) : m.ks;
        // kd + ks <= 1; with a specular map bsdf_at scales per texel instead.
        float total = (kd + ks).max_component();
        if (total > 1 && !out.specular_texture.present()) { kd = kd / total; ks = ks / total; }
        out.bsdf = Phong{.kd = kd, .ks = ks, .exponent = m.ns};
        return out;
    }
    out.bsdf = Lambert{.albedo = out.albedo_texture.present() ? Spectrum(1.0f) : m.kd};
    return out;
}

}  // namespace neumann
