// Mitsuba 3 bsdfs and textures mapped to neumann's BSDFs: diffuse -> Lambert, dielectric and
// roughdielectric -> (rough) dielectric with eta = int_ior / ext_ior, conductor and
// roughconductor -> (rough) conductor with the named metals' eta and k (scene_file/pbrt/spectra.h),
// plastic and roughplastic -> plastic, twosided -> its inner bsdf (neumann's surfaces scatter on
// both sides). Mitsuba's alpha is the microfacet alpha, used as the GGX alpha as it is.
#include <cmath>

#include "film/io/image_io.h"
#include "scene_file/mitsuba/importer.h"
#include "scene_file/pbrt/spectra.h"

namespace neumann::mitsuba {

namespace {

/// Mitsuba's table of named indices of refraction.
std::optional<float> named_ior(const std::string& name) {
    static const std::pair<const char*, float> table[] = {
        {"vacuum", 1.0f}, {"helium", 1.000036f}, {"hydrogen", 1.000132f}, {"air", 1.000277f}, {"carbon dioxide", 1.00045f},
        {"water", 1.3330f}, {"acetone", 1.36f}, {"ethanol", 1.361f}, {"carbon tetrachloride", 1.461f}, {"glycerol", 1.4729f},
        {"benzene", 1.501f}, {"silicone oil", 1.52045f}, {"bromine", 1.661f}, {"water ice", 1.31f}, {"fused quartz", 1.458f},
        {"pyrex", 1.470f}, {"acrylic glass", 1.49f}, {"polypropylene", 1.49f}, {"bk7", 1.5046f}, {"sodium chloride", 1.544f},
        {"amber", 1.55f}, {"pet", 1.5750f}, {"diamond", 2.419f}};
    for (const auto& [n, v] : table)
        if (name == n) return v;
    return std::nullopt;
}

std::vector<std::string> named_ior_names() {
    return {"vacuum", "helium", "hydrogen", "air", "carbon dioxide", "water", "acetone", "ethanol", "carbon tetrachloride", "glycerol",
            "benzene", "silicone oil", "bromine", "water ice", "fused quartz", "pyrex", "acrylic glass", "polypropylene", "bk7",
            "sodium chloride", "amber", "pet", "diamond"};
}

const std::vector<std::string>& bsdf_types() {
    static const std::vector<std::string> t = {"diffuse", "dielectric", "roughdielectric", "thindielectric", "conductor", "roughconductor",
                                               "plastic", "roughplastic", "twosided", "principled", "blendbsdf", "mask", "bumpmap",
                                               "normalmap", "null", "measured", "pplastic", "hair", "polarizer", "retarder", "circular"};
    return t;
}

}  // namespace

int Importer::load_image(const std::string& path, bool srgb, const SourceLoc& at) {
    return pbrt::load_texture_image(scene_, image_cache_, path, srgb, at, diag_);
}

TextureValue Importer::texture(const Element& e) {
    if (auto it = texture_cache_.find(e.node.internal_object()); it != texture_cache_.end()) return it->second;
    PropertyList ps(e, sub_);
    const auto type_attr = sub_.attr(e, "type");
    if (!type_attr) return {};
    const std::string& type = *type_attr;
    const std::string what = "texture '" + type + "'";
    TextureValue t;
    if (type == "bitmap") {
        const std::string file = ps.get_string("filename", "");
        if (file.empty()) diag_.error(e.loc(), "texture 'bitmap' needs <string name=\"filename\">");
        else {
            // 8-bit images are sRGB-encoded unless raw; float images are linear either way.
            const bool raw = ps.get_bool("raw", false);
            t.image = load_image(resolve(e, file), !raw, ps.loc_of("filename"));
        }
        bool ok = true;
        const Transform uv = ps.get_transform("to_uv", ok);
        const Mat4& m = uv.matrix();
        if (m.m[0][1] != 0 || m.m[1][0] != 0) diag_.warning(ps.loc_of("to_uv"), "a rotating or shearing 'to_uv' is not supported; only its scale and offset are used");
        // Mitsuba's v runs down the image, ours up: v' = s v + o there is v' = s v + (1 - s - o) here.
        t.image.scale = {m.m[0][0], m.m[1][1]};
        t.image.offset = {m.m[0][3], 1 - m.m[1][1] - m.m[1][3]};
        const std::string wrap = ps.get_string("wrap_mode", "repeat");
        if (wrap != "repeat") diag_.warning(ps.loc_of("wrap_mode"), "bitmap wrap_mode \"" + wrap + "\" is not supported; using repeat");
        ps.find("filter_type");  // bilinear here; nearest converges to a blockier but equal-mean image
        ps.find("format");
    } else {
        for (Property& p : ps.props) p.used = true;
        for (auto& o : ps.objects) o.used = true;
        t.constant = Spectrum(0.5f);
        diag_.warning(e.loc("type"), what + " is not supported; it is the constant 0.5");
    }
    ps.warn_unused(what);
    texture_cache_[e.node.internal_object()] = t;
    return t;
}

Spectrum Importer::color_param(PropertyList& ps, const std::string& name, Spectrum def, bool reflectance, TextureRef* image) {
    if (const Element* o = ps.object(name)) {
        auto target = deref(*o, {"texture"});
        if (!target) return def;
        const TextureValue t = texture(*target);
        if (!t.image.present()) return t.constant;
        if (image) { *image = t.image; return t.constant; }
        diag_.warning(o->loc(), "a texture for '" + name + "' is not supported here; using " + fmt(def.r) + " " + fmt(def.g) + " " + fmt(def.b));
        return def;
    }
    if (!ps.peek(name)) return def;
    auto c = ps.get_color(name);
    if (!c) return def;
    if (c->r < 0 || c->g < 0 || c->b < 0) { diag_.error(ps.loc_of(name), "'" + name + "' must not be negative"); return def; }
    if (reflectance && c->max_component() > 1) diag_.warning(ps.loc_of(name), "'" + name + "' above 1 reflects more light than it receives");
    return *c;
}

float Importer::float_param(PropertyList& ps, const std::string& name, float def) {
    if (const Element* o = ps.object(name)) {
        auto target = deref(*o, {"texture"});
        if (!target) return def;
        const TextureValue t = texture(*target);
        if (t.image.present()) {
            diag_.warning(o->loc(), "a texture for '" + name + "' is not supported; using " + fmt(def));
            return def;
        }
        return t.constant.r;
    }
    return ps.get_float(name, def);
}

float Importer::ior_param(PropertyList& ps, const std::string& name, float def) {
    const Property* p = ps.peek(name);
    if (!p) return def;
    if (p->tag == "string") {
        const std::string s = ps.get_string(name, "");
        if (auto v = named_ior(s)) return *v;
        std::string msg = "unknown index of refraction \"" + s + "\"";
        const std::string near = closest_match(s, named_ior_names());
        if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
        diag_.error(ps.loc_of(name), msg);
        return def;
    }
    const float v = ps.get_float(name, def);
    if (!(v > 0)) { diag_.error(ps.loc_of(name), "'" + name + "' must be positive, got " + fmt(v)); return def; }
    return v;
}

float Importer::roughness(PropertyList& ps, const std::string& what) {
    const std::string dist = ps.get_string("distribution", "beckmann");
    if (dist != "beckmann" && dist != "ggx") {
        diag_.error(ps.loc_of("distribution"), "'distribution' must be \"beckmann\" or \"ggx\", got \"" + dist + "\"");
    } else if (dist == "beckmann") {
        diag_.warning(ps.peek("distribution") ? ps.loc_of("distribution") : ps.plugin.loc(),
                      what + ": the Beckmann distribution (Mitsuba's default) is rendered as GGX of the same alpha");
    }
    const float a = float_param(ps, "alpha", 0.1f);
    const float au = float_param(ps, "alpha_u", a), av = float_param(ps, "alpha_v", a);
    if (au < 0 || av < 0) { diag_.error(ps.plugin.loc(), what + ": alpha must not be negative"); return 0.1f; }
    if (au != av)
        diag_.warning(ps.loc_of("alpha_u"), what + ": anisotropic roughness is not supported; using the isotropic alpha " +
                                                 fmt(std::sqrt(au * av)) + " (the geometric mean)");
    ps.find("sample_visible");
    const float alpha = std::sqrt(au * av);
    return alpha < 1e-3f ? 0 : std::min(alpha, 1.0f);
}

uint32_t Importer::bsdf(const Element& e, bool two_sided) {
    if (auto it = bsdf_cache_.find(e.node.internal_object()); it != bsdf_cache_.end()) return it->second;
    const uint32_t m = make_bsdf(e, two_sided);
    bsdf_cache_[e.node.internal_object()] = m;
    return m;
}

uint32_t Importer::make_bsdf(const Element& e, bool two_sided) {
    PropertyList ps(e, sub_);
    const auto type_attr = sub_.attr(e, "type");
    if (!type_attr) return default_material_;
    const std::string& type = *type_attr;
    const std::string what = "bsdf '" + type + "'";
    const std::string id = e.has("id") ? sub_.attr(e, "id").value_or("") : "";
    Material m;
    m.name = id;
    bool one_sided = true;  // Mitsuba's reflecting bsdfs are black from the back
    if (type == "twosided") {
        std::vector<Element> inner;
        for (PropertyList::Object& o : ps.objects)
            if (auto t = deref(o.el, {"bsdf"})) { inner.push_back(*t); o.used = true; }
        if (inner.empty()) { diag_.error(e.loc(), "bsdf 'twosided' needs a nested <bsdf>"); return default_material_; }
        if (inner.size() > 1) diag_.warning(inner[1].loc(), "a 'twosided' bsdf with a different back side is not supported; the front bsdf is used on both sides");
        ps.warn_unused(what);
        if (bsdf_depth_ >= 16) {
            diag_.error(e.loc(), "bsdf 'twosided' nested more than 16 deep (does it contain itself through a <ref>?)");
            return default_material_;
        }
        // The inner bsdf is made again here (not from the cache) so that it takes the twosided's id.
        ++bsdf_depth_;
        uint32_t index = make_bsdf(inner[0], true);
        --bsdf_depth_;
        if (!id.empty()) scene_.materials[index].name = id;
        return index;
    }
    if (type == "diffuse") {
        TextureRef tex;
        const Spectrum albedo = color_param(ps, "reflectance", Spectrum(0.5f), true, &tex);
        m.bsdf = Lambert{.albedo = albedo};
        m.albedo_texture = tex;
    } else if (type == "dielectric" || type == "roughdielectric" || type == "thindielectric") {
        one_sided = false;
        const float int_ior = ior_param(ps, "int_ior", 1.5046f), ext_ior = ior_param(ps, "ext_ior", 1.000277f);
        const float eta = int_ior / ext_ior;
        for (const char* k : {"specular_reflectance", "specular_transmittance"})
            if (ps.peek(k)) {
                const Spectrum s = color_param(ps, k, Spectrum(1.0f), true, nullptr);
                if (s.r != 1 || s.g != 1 || s.b != 1) diag_.warning(ps.loc_of(k), what + ": '" + k + "' other than 1 is not supported; using 1");
            }
        const float alpha = type == "roughdielectric" ? roughness(ps, what) : 0.0f;
        if (type == "thindielectric")
            diag_.warning(e.loc(), "bsdf 'thindielectric' is rendered as a solid 'dielectric' (neumann has no thin-sheet BSDF)");
        if (alpha == 0) m.bsdf = Dielectric{.eta = eta};
        else m.bsdf = RoughDielectric{.eta = eta, .alpha = alpha};
    } else if (type == "conductor" || type == "roughconductor") {
        const float alpha = type == "roughconductor" ? roughness(ps, what) : 0.0f;
        Spectrum eta(0.0f), k(1.0f);
        bool mirror = true;  // Mitsuba's default material "none": a perfect mirror
        if (ps.peek("eta") || ps.peek("k")) {
            if (ps.peek("material")) diag_.error(ps.loc_of("material"), what + ": give 'material' or 'eta' and 'k', not both");
            eta = color_param(ps, "eta", Spectrum(0.0f), false, nullptr);
            k = color_param(ps, "k", Spectrum(1.0f), false, nullptr);
            mirror = false;
        } else if (ps.peek("material")) {
            const std::string name = ps.get_string("material", "none");
            auto e_named = pbrt::named_metal_spectrum("metal-" + name + "-eta"), k_named = pbrt::named_metal_spectrum("metal-" + name + "-k");
            if (name == "none") {
            } else if (e_named && k_named) {
                eta = *e_named;
                k = *k_named;
                mirror = false;
            } else {
                diag_.warning(ps.loc_of("material"), what + ": material \"" + name +
                                                         "\" is not known to neumann (known: Ag, Al, Au, Cu, CuZn, MgO, TiO2, none); "
                                                         "using a perfect mirror ('none')");
            }
        }
        const Spectrum spec = color_param(ps, "specular_reflectance", Spectrum(1.0f), true, nullptr);
        if (mirror) {
            // F = specular_reflectance at every angle.
            if (alpha == 0) m.bsdf = Conductor{.use_fresnel = false, .reflectance = spec};
            else m.bsdf = RoughConductor{.alpha = alpha, .use_fresnel = false, .reflectance = spec};
        } else {
            if (eta.r <= 0 || eta.g <= 0 || eta.b <= 0) { diag_.error(ps.loc_of("eta"), what + ": 'eta' must be positive"); eta = Spectrum(1.0f); }
            if (alpha == 0) m.bsdf = Conductor{.eta = eta, .k = k, .use_fresnel = true, .reflectance = spec};
            else m.bsdf = RoughConductor{.alpha = alpha, .eta = eta, .k = k, .use_fresnel = true, .reflectance = spec};
        }
    } else if (type == "plastic" || type == "roughplastic") {
        TextureRef tex;
        const Spectrum albedo = color_param(ps, "diffuse_reflectance", Spectrum(0.5f), true, &tex);
        const float eta = ior_param(ps, "int_ior", 1.49f) / ior_param(ps, "ext_ior", 1.000277f);
        if (ps.peek("specular_reflectance")) {
            const Spectrum s = color_param(ps, "specular_reflectance", Spectrum(1.0f), true, nullptr);
            if (s.r != 1 || s.g != 1 || s.b != 1) diag_.warning(ps.loc_of("specular_reflectance"), what + ": 'specular_reflectance' other than 1 is not supported; using 1");
        }
        if (ps.peek("nonlinear") && ps.get_bool("nonlinear", false))
            diag_.warning(ps.loc_of("nonlinear"), what + ": 'nonlinear' is not supported; the base's colour is not darkened by internal scattering");
        const float alpha = type == "roughplastic" ? roughness(ps, what) : 0.0f;
        m.bsdf = Plastic{.albedo = albedo, .eta = eta, .alpha = alpha};
        m.albedo_texture = tex;
    } else {
        std::string msg = "unknown bsdf type '" + type + "'";
        bool known = false;
        for (const std::string& t : bsdf_types()) known = known || t == type;
        if (known) {
            for (Property& p : ps.props) p.used = true;
            for (auto& o : ps.objects) o.used = true;
            diag_.warning(e.loc("type"), what + " is not supported; a grey diffuse (0.5) stands in for it");
            m.bsdf = Lambert{.albedo = Spectrum(0.5f)};
        } else {
            const std::string near = closest_match(type, bsdf_types());
            if (!near.empty()) msg += "; did you mean '" + near + "'?";
            diag_.error(e.loc("type"), msg);
            return default_material_;
        }
    }
    if (one_sided && !two_sided) one_sided_.push_back({e.loc(), what});  // one warning for all, in finish()
    ps.warn_unused(what);
    scene_.materials.push_back(std::move(m));
    return uint32_t(scene_.materials.size() - 1);
}

}  // namespace neumann::mitsuba
