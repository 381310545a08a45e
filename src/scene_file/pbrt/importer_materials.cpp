// pbrt-v4 materials and textures mapped to neumann's BSDFs: diffuse -> Lambert, conductor ->
// (rough) conductor with named metals' eta and k, dielectric -> (rough) dielectric, coateddiffuse
// -> plastic. Roughness becomes GGX alpha as pbrt-v4 does: alpha = sqrt(roughness) unless
// remaproughness is false.
#include <cmath>

#include "film/io/image_io.h"
#include "scene_file/pbrt/importer.h"
#include "scene_file/pbrt/spectra.h"

namespace neumann::pbrt {

namespace {

}  // namespace

int load_texture_image(Scene& scene, std::map<std::string, int>& cache, const std::string& path, bool srgb,
                       const SourceLoc& at, Diagnostics& diag) {
    const std::string key = path + (srgb ? "" : "\n(linear)");
    if (auto it = cache.find(key); it != cache.end()) return it->second;
    Diagnostics local;
    auto img = srgb ? read_image(path, local) : read_image_raw_ldr(path, local);
    if (!img) {
        diag.error(at, "cannot read image '" + path + "': " + (local.entries().empty() ? "unreadable" : local.entries().front().message));
        return -1;
    }
    scene.textures.push_back(Texture{std::move(*img), path});
    const int id = int(scene.textures.size() - 1);
    cache[key] = id;
    return id;
}

int Importer::load_image(const std::string& file, bool srgb, const SourceLoc& at) {
    return load_texture_image(scene_, image_cache_, resolve(file), srgb, at, diag_);
}

Spectrum Importer::spectrum_param(ParamSet& ps, const std::string& name, Spectrum def, SpectrumUse use, TextureRef* image) {
    Param* p = ps.find(name);
    if (!p) return def;
    if (p->type == "rgb") {
        const Spectrum s(float(p->numbers[0]), float(p->numbers[1]), float(p->numbers[2]));
        if (s.r < 0 || s.g < 0 || s.b < 0) { diag_.error(p->loc, "'" + name + "' must not be negative"); return def; }
        if (use == SpectrumUse::Reflectance && s.max_component() > 1)
            diag_.warning(p->loc, "'" + name + "' above 1 reflects more light than it receives");
        return s;
    }
    if (p->type == "blackbody") {
        if (use != SpectrumUse::Illuminant) { diag_.error(p->loc, "a blackbody spectrum is only meaningful for emission"); return def; }
        if (!(p->numbers[0] > 0)) { diag_.error(p->loc, "a blackbody temperature must be positive"); return def; }
        return blackbody_rgb(float(p->numbers[0]));
    }
    if (p->type == "spectrum") {
        SampledSpectrum s;
        if (!p->strings.empty()) {
            const std::string& n = p->strings[0];
            if (auto metal = named_metal_spectrum(n)) return *metal;
            if (auto glass = named_glass_ior(n)) return Spectrum(*glass);
            if (n == "stdillum-D65") return Spectrum(1.0f);
            if (n == "stdillum-A") return blackbody_rgb(2856);
            if (n == "stdillum-D50") return blackbody_rgb(5003);
            if (n.rfind("metal-", 0) == 0 || n.rfind("glass-", 0) == 0 || n.rfind("stdillum-", 0) == 0 || n.rfind("illum-", 0) == 0 ||
                n.rfind("canon", 0) == 0 || n.rfind("nikon", 0) == 0 || n.rfind("sony", 0) == 0) {
                std::string msg = "named spectrum \"" + n + "\" is not known to neumann";
                const std::string near = closest_match(n, named_spectrum_names());
                if (!near.empty()) msg += " (did you mean \"" + near + "\"?)";
                diag_.warning(p->loc, msg + "; using " + fmt(def.r) + " " + fmt(def.g) + " " + fmt(def.b));
                return def;
            }
            std::string error;
            if (!read_spd_file(resolve(n), s, error)) { diag_.error(p->loc, "spectrum '" + name + "': " + error); return def; }
        } else {
            for (size_t i = 0; i + 1 < p->numbers.size(); i += 2) {
                if (i > 0 && p->numbers[i] <= p->numbers[i - 2]) {
                    diag_.error(p->loc, "spectrum '" + name + "': wavelengths must increase");
                    return def;
                }
                s.lambda.push_back(float(p->numbers[i]));
                s.value.push_back(float(p->numbers[i + 1]));
            }
        }
        switch (use) {
            case SpectrumUse::Unbounded: return sampled_at_rgb_wavelengths(s);
            case SpectrumUse::Illuminant: return illuminant_rgb(s);
            case SpectrumUse::Reflectance:
                diag_.warning(p->loc, "reflectance spectrum '" + name + "' is converted to RGB under a 6504 K white; "
                                      "pbrt renders it spectrally");
                return reflectance_rgb(s);
        }
    }
    if (p->type == "texture") {
        const std::string& tex = p->strings[0];
        auto it = spectrum_textures_.find(tex);
        if (it == spectrum_textures_.end()) {
            std::string msg = "spectrum texture \"" + tex + "\" is not defined";
            if (float_textures_.count(tex)) msg += " (there is a float texture of that name)";
            diag_.error(p->loc, msg);
            return def;
        }
        if (it->second.image.present()) {
            if (image) { *image = it->second.image; return it->second.constant; }
            diag_.warning(p->loc, "an image texture for '" + name + "' is not supported; using " + fmt(def.r) + " " + fmt(def.g) + " " + fmt(def.b));
            return def;
        }
        return it->second.constant;
    }
    diag_.error(p->loc, "parameter '" + name + "' must be a spectrum (rgb, spectrum, blackbody or texture), not " + p->type);
    return def;
}

float Importer::float_param(ParamSet& ps, const std::string& name, float def) {
    Param* p = ps.find(name);
    if (!p) return def;
    if (p->type == "float") {
        if (p->numbers.size() != 1) { diag_.error(p->loc, "parameter '" + name + "' takes one value"); return def; }
        return float(p->numbers[0]);
    }
    if (p->type == "texture") {
        auto it = float_textures_.find(p->strings[0]);
        if (it == float_textures_.end()) { diag_.error(p->loc, "float texture \"" + p->strings[0] + "\" is not defined"); return def; }
        if (it->second.image.present()) {
            diag_.warning(p->loc, "an image texture for '" + name + "' is not supported; using " + fmt(def));
            return def;
        }
        return it->second.constant.r;
    }
    diag_.error(p->loc, "parameter '" + name + "' must be of type float or texture, not " + p->type);
    return def;
}

float Importer::roughness_alpha(ParamSet& ps, const std::string& what) {
    const float r = float_param(ps, "roughness", 0);
    const float u = float_param(ps, "uroughness", r), v = float_param(ps, "vroughness", r);
    const bool remap = ps.get_bool("remaproughness", true, diag_);
    if (u < 0 || v < 0) { diag_.error(ps.params.front().loc, what + ": roughness must not be negative"); return 0; }
    float au = remap ? std::sqrt(u) : u, av = remap ? std::sqrt(v) : v;
    if (au != av) {
        const Param* p = ps.peek("uroughness") ? ps.peek("uroughness") : ps.peek("vroughness");
        diag_.warning(p->loc, what + ": anisotropic roughness is not supported; using the isotropic alpha " +
                                  fmt(std::sqrt(au * av)) + " (the geometric mean)");
    }
    // pbrt treats alpha below 1e-3 as perfectly smooth, as our readers do.
    const float alpha = std::sqrt(au * av);
    return alpha < 1e-3f ? 0 : std::min(alpha, 1.0f);
}

uint32_t Importer::make_material(const std::string& type, ParamSet& ps, const SourceLoc& at, const std::string& name,
                                 bool& interface) {
    interface = false;
    Material m;
    m.name = name;
    const std::string what = "material \"" + type + "\"";
    if (type == "diffuse") {
        TextureRef tex;
        const Spectrum albedo = spectrum_param(ps, "reflectance", Spectrum(0.5f), SpectrumUse::Reflectance, &tex);
        m.bsdf = Lambert{.albedo = albedo};
        m.albedo_texture = tex;
    } else if (type == "conductor" || type == "coatedconductor") {
        const char* eta_key = type == "conductor" ? "eta" : "conductor.eta";
        const char* k_key = type == "conductor" ? "k" : "conductor.k";
        const float alpha = roughness_alpha(ps, what);
        Spectrum eta = spectrum_param(ps, eta_key, *named_metal_spectrum("metal-Cu-eta"), SpectrumUse::Unbounded);
        Spectrum k = spectrum_param(ps, k_key, *named_metal_spectrum("metal-Cu-k"), SpectrumUse::Unbounded);
        if (ps.peek("reflectance")) {
            // pbrt-v4's artist-friendly mode: eta = 1 and the k that gives this normal-incidence reflectance.
            const Spectrum r = spectrum_param(ps, "reflectance", Spectrum(1.0f), SpectrumUse::Reflectance);
            auto k_of = [](float x) { x = std::clamp(x, 0.0f, 0.9999f); return 2 * std::sqrt(x) / std::sqrt(1 - x); };
            eta = Spectrum(1.0f);
            k = Spectrum(k_of(r.r), k_of(r.g), k_of(r.b));
        }
        if (eta.r <= 0 || eta.g <= 0 || eta.b <= 0) { diag_.error(at, what + ": eta must be positive"); eta = Spectrum(1.0f); }
        if (alpha == 0) m.bsdf = Conductor{.eta = eta, .k = k, .use_fresnel = true};
        else m.bsdf = RoughConductor{.alpha = alpha, .eta = eta, .k = k, .use_fresnel = true};
        if (type == "coatedconductor") {
            for (const char* key : {"interface.eta", "interface.roughness", "interface.uroughness", "interface.vroughness",
                                    "thickness", "albedo", "g", "maxdepth", "nsamples"})
                ps.find(key);
            diag_.warning(at, "material \"coatedconductor\" is rendered as its conductor without the dielectric coating");
        }
    } else if (type == "dielectric" || type == "thindielectric") {
        float eta = 1.5f;
        if (const Param* p = ps.peek("eta")) {
            if (p->type == "float") eta = ps.get_float("eta", 1.5f, diag_);
            else {
                eta = spectrum_param(ps, "eta", Spectrum(1.5f), SpectrumUse::Unbounded).g;
                if (!(p->type == "spectrum" && !p->strings.empty() && named_glass_ior(p->strings[0])))
                    diag_.warning(p->loc, what + ": dispersion is not rendered; eta is taken at 550 nm (" + fmt(eta) + ")");
            }
        }
        if (!(eta > 0)) { diag_.error(ps.peek("eta") ? ps.peek("eta")->loc : at, what + ": eta must be positive"); eta = 1.5f; }
        const float alpha = type == "dielectric" ? roughness_alpha(ps, what) : 0.0f;
        if (type == "thindielectric")
            diag_.warning(at, "material \"thindielectric\" is rendered as a solid \"dielectric\" (neumann has no thin-sheet BSDF)");
        if (eta == 1) diag_.warning(at, what + " with eta 1 is an invisible interface; rendered as glass of eta 1");
        if (alpha == 0) m.bsdf = Dielectric{.eta = eta};
        else m.bsdf = RoughDielectric{.eta = eta, .alpha = alpha};
    } else if (type == "coateddiffuse") {
        TextureRef tex;
        const Spectrum albedo = spectrum_param(ps, "reflectance", Spectrum(0.5f), SpectrumUse::Reflectance, &tex);
        const float alpha = roughness_alpha(ps, what);
        float eta = 1.5f;
        if (const Param* p = ps.peek("eta")) eta = p->type == "float" ? ps.get_float("eta", 1.5f, diag_)
                                                                     : spectrum_param(ps, "eta", Spectrum(1.5f), SpectrumUse::Unbounded).g;
        if (!(eta > 0)) { diag_.error(at, what + ": eta must be positive"); eta = 1.5f; }
        for (const char* key : {"thickness", "maxdepth", "nsamples", "g"}) ps.find(key);
        const Spectrum medium_albedo = spectrum_param(ps, "albedo", Spectrum(0.0f), SpectrumUse::Reflectance);
        diag_.warning(at, std::string("material \"coateddiffuse\" is approximated by neumann's plastic (a ") +
                              (alpha == 0 ? "smooth" : "GGX") + " dielectric coating over a Lambertian base" +
                              (medium_albedo.is_black() ? "" : "; the coating's medium 'albedo' is ignored") + ")");
        m.bsdf = Plastic{.albedo = albedo, .eta = eta, .alpha = alpha};
        m.albedo_texture = tex;
    } else if (type == "mix") {
        const float amount = float_param(ps, "amount", 0.5f);
        const Param* p = ps.find("materials");
        if (!p || !ParamSet::expect_type(*p, "string", diag_) || p->strings.size() != 2) {
            diag_.error(p ? p->loc : at, "material \"mix\" needs \"string materials\" with two named materials");
            return default_material_;
        }
        // pbrt picks materials[1] with probability amount at each hit; neumann has one BSDF per
        // material, so the likelier one stands for both.
        const std::string& chosen = p->strings[amount > 0.5f ? 1 : 0];
        auto it = named_materials_.find(chosen);
        if (it == named_materials_.end()) {
            diag_.error(p->loc, "material \"mix\": named material \"" + chosen + "\" is not defined");
            return default_material_;
        }
        if (amount != 0 && amount != 1)
            diag_.warning(at, "material \"mix\" (amount " + fmt(amount) + ") is not supported as a blend; using \"" + chosen + "\" alone");
        ps.warn_unused(what, diag_);
        interface = named_interfaces_[chosen];
        return it->second;
    } else if (type == "interface") {
        interface = true;
        ps.warn_unused(what, diag_);
        return default_material_;
    } else if (type == "measured" || type == "hair" || type == "subsurface" || type == "diffusetransmission") {
        for (Param& p : ps.params) p.used = true;
        diag_.warning(at, what + " is not supported; a grey diffuse (0.5) stands in for it");
        m.bsdf = Lambert{.albedo = Spectrum(0.5f)};
    } else {
        const std::vector<std::string> known = {"diffuse", "conductor", "dielectric", "thindielectric", "coateddiffuse",
                                                "coatedconductor", "mix", "interface", "measured", "hair", "subsurface",
                                                "diffusetransmission"};
        std::string msg = "unknown material type \"" + type + "\"";
        const std::string near = closest_match(type, known);
        if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
        diag_.error(at, msg);
        return default_material_;
    }
    if (const Param* p = ps.find("normalmap"); p && ParamSet::expect_type(*p, "string", diag_)) {
        m.normal_texture = load_image(p->strings[0], false, p->loc);
    }
    if (const Param* p = ps.find("displacement")) diag_.warning(p->loc, "displacement is not supported; it is ignored");
    ps.warn_unused(what, diag_);
    scene_.materials.push_back(std::move(m));
    return uint32_t(scene_.materials.size() - 1);
}

void Importer::material(const std::string& type, ParamSet& ps, const SourceLoc& at) {
    bool interface = false;
    gs_.material = make_material(type, ps, at, "", interface);
    gs_.interface_material = interface;
}

void Importer::make_named_material(const std::string& name, ParamSet& ps, const SourceLoc& at) {
    if (named_materials_.count(name)) {
        diag_.error(at, "named material \"" + name + "\" is defined twice");
        return;
    }
    const Param* t = ps.find("type");
    if (!t || !ParamSet::expect_type(*t, "string", diag_) || t->strings.size() != 1) {
        if (!t) diag_.error(at, "MakeNamedMaterial \"" + name + "\" needs \"string type\"");
        return;
    }
    bool interface = false;
    uint32_t index = make_material(t->strings[0], ps, at, name, interface);
    if (auto it = pending_materials_.find(name); it != pending_materials_.end()) {
        // Shapes that named it before the definition already hold the placeholder's index.
        Material m = scene_.materials[index];
        m.name = name;
        scene_.materials[it->second.index] = m;
        index = it->second.index;
        if (interface) diag_.warning(at, "named material \"" + name + "\" is an interface but shapes used it before; they stay visible");
        pending_materials_.erase(it);
    }
    named_materials_[name] = index;
    named_interfaces_[name] = interface;
}

void Importer::named_material(const std::string& name, const SourceLoc& at) {
    if (auto it = named_materials_.find(name); it != named_materials_.end()) {
        gs_.material = it->second;
        gs_.interface_material = named_interfaces_[name];
        return;
    }
    // pbrt-v4 resolves names once the whole file is read: keep a placeholder to fill in later.
    auto it = pending_materials_.find(name);
    if (it == pending_materials_.end()) {
        scene_.materials.push_back(Material{name, Bsdf(Lambert{.albedo = Spectrum(0.5f)})});
        it = pending_materials_.emplace(name, PendingMaterial{uint32_t(scene_.materials.size() - 1), at}).first;
    }
    gs_.material = it->second.index;
    gs_.interface_material = false;
}

void Importer::texture(const std::string& name, const std::string& kind, const std::string& cls, ParamSet& ps, const SourceLoc& at) {
    if (kind != "spectrum" && kind != "float" && kind != "color" && kind != "rgb") {
        diag_.error(at, "texture \"" + name + "\": type must be \"spectrum\" or \"float\", not \"" + kind + "\"");
        return;
    }
    const bool is_float = kind == "float";
    auto& table = is_float ? float_textures_ : spectrum_textures_;
    if (table.count(name)) diag_.warning(at, "texture \"" + name + "\" is defined again; the new definition replaces it");
    const std::string what = "texture class \"" + cls + "\"";
    TextureValue t;
    const std::string mapping = ps.get_string("mapping", "uv", diag_);
    if (mapping != "uv") diag_.warning(ps.peek("mapping")->loc, "texture mapping \"" + mapping + "\" is not supported; using uv");
    auto value_of = [&](const std::string& key, float def) -> TextureValue {
        TextureValue v;
        if (is_float) v.constant = Spectrum(float_param(ps, key, def));
        else v.constant = spectrum_param(ps, key, Spectrum(def), SpectrumUse::Reflectance, &v.image);
        return v;
    };
    if (cls == "constant") {
        t = value_of("value", 1);
    } else if (cls == "imagemap") {
        const std::string file = ps.get_string("filename", "", diag_);
        if (file.empty()) { diag_.error(at, "texture \"" + name + "\": imagemap needs \"string filename\""); return; }
        const std::string encoding = ps.get_string("encoding", "sRGB", diag_);
        bool srgb = encoding == "sRGB";
        if (encoding != "sRGB" && encoding != "linear") {
            diag_.warning(ps.peek("encoding")->loc, "encoding \"" + encoding + "\" is not supported; using sRGB");
            srgb = true;
        }
        t.image = load_image(file, srgb, ps.peek("filename")->loc);
        t.image.scale = {ps.get_float("uscale", 1, diag_), ps.get_float("vscale", 1, diag_)};
        t.image.offset = {ps.get_float("udelta", 0, diag_), ps.get_float("vdelta", 0, diag_)};
        t.constant = Spectrum(ps.get_float("scale", 1, diag_));
        if (ps.get_bool("invert", false, diag_)) diag_.warning(ps.peek("invert")->loc, "imagemap 'invert' is not supported");
        const std::string wrap = ps.get_string("wrap", "repeat", diag_);
        if (wrap != "repeat") diag_.warning(ps.peek("wrap")->loc, "imagemap wrap \"" + wrap + "\" is not supported; using repeat");
        ps.find("filter");  // the lookup filter (bilinear here) blurs differently but converges to the same
        ps.find("maxanisotropy");
    } else if (cls == "scale") {
        TextureValue a = value_of("tex", 1);
        TextureValue b;
        b.constant = Spectrum(float_param(ps, "scale", 1));
        t.constant = a.constant * b.constant;
        t.image = a.image;
    } else {
        for (Param& p : ps.params) p.used = true;
        t.constant = Spectrum(0.5f);
        diag_.warning(at, what + " is not supported; texture \"" + name + "\" is the constant 0.5");
    }
    ps.warn_unused(what, diag_);
    table[name] = t;
}

}  // namespace neumann::pbrt
