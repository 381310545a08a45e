#include "scene_handle.h"

#include <cmath>

#include "integrators/registry.h"

namespace neumann::python {

namespace {

SceneLoadOptions load_options(const std::string& accel) {
    SceneLoadOptions o;
    if (!parse_accel_kind(accel, o.accel))
        throw ParamError("unknown accel '" + accel + "' (expected bvh, bvh-sbvh, kdtree, embree or bruteforce)");
    return o;
}

const char* bsdf_kind(const Bsdf& b) {
    static const char* const names[] = {"diffuse", "mirror", "dielectric", "rough dielectric",
                                        "conductor", "rough conductor", "phong", "plastic"};
    static_assert(std::variant_size_v<Bsdf> == std::size(names));
    return names[b.index()];
}

}  // namespace

SceneHandle::SceneHandle(SceneHandle&& o) noexcept
    : loaded_(std::move(o.loaded_)),
      load_messages_(std::move(o.load_messages_)),
      integrator_(std::move(o.integrator_)),
      overrides_(std::move(o.overrides_)) {}

SceneHandle SceneHandle::from_loaded(LoadedScene loaded, Diagnostics& diag) {
    // The integrator block is checked now, as `neumann info` does, so that a typo in it fails the
    // load with its location rather than the first render.
    if (loaded)
        if (const IntegratorEntry* own = find_integrator(loaded.settings.integrator)) {
            ParamSet unused(own->params());
            apply_scene_params(own->params(), own->name, loaded.settings.integrator_params, unused, diag);
        }
    if (!loaded || diag.has_errors()) {
        std::string text = diag.to_string();
        while (!text.empty() && text.back() == '\n') text.pop_back();
        throw SceneError(text.empty() ? std::string("the scene did not load") : text);
    }
    SceneHandle h;
    h.integrator_ = loaded.settings.integrator;
    h.loaded_ = std::move(loaded);
    for (const Diagnostics::Entry& e : diag.entries()) h.load_messages_.push_back(e.to_string());
    return h;
}

SceneHandle SceneHandle::load(const std::string& path, const std::string& accel) {
    Diagnostics diag;
    LoadedScene loaded = load_scene(path, diag, load_options(accel));
    return from_loaded(std::move(loaded), diag);
}

SceneHandle SceneHandle::from_json(std::string_view text, const std::string& name, const std::string& base_dir,
                                   const std::string& accel) {
    Diagnostics diag;
    LoadedScene loaded = load_scene_from_string(text, name, base_dir, diag, load_options(accel));
    return from_loaded(std::move(loaded), diag);
}

void SceneHandle::check_not_rendering() const {
    if (rendering.load()) throw std::logic_error("the scene is being rendered; change it once render() has returned");
}

void SceneHandle::set_integrator(const std::string& name) {
    check_not_rendering();
    if (!find_integrator(name)) {
        std::string names;
        for (const auto& n : integrator_names()) names += (names.empty() ? "" : ", ") + n;
        throw ParamError("unknown integrator '" + name + "' (available: " + names + ")");
    }
    integrator_ = name;
    overrides_.clear();
}

void SceneHandle::set_param(const std::string& name, const std::string& text) {
    check_not_rendering();
    const IntegratorEntry* entry = find_integrator(integrator_);
    ParamSet probe(entry->params());
    std::string error;
    const std::string override = name + "=" + text;
    if (!apply_param_override(*entry, override, probe, error)) throw ParamError(error);
    overrides_.push_back(override);
}

std::vector<std::pair<std::string, ParamValue>> SceneHandle::params() const {
    const IntegratorEntry* entry = find_integrator(integrator_);
    Diagnostics diag;
    std::string error;
    const std::optional<ParamSet> p = integrator_params(loaded_.settings, integrator_, *entry, overrides_, diag, error);
    if (!p) throw ParamError(error.empty() ? diag.to_string() : error);
    return param_values(entry->params(), *p);
}

void SceneHandle::set_camera(const CameraDesc& d) {
    check_not_rendering();
    if (d.width < 1 || d.height < 1 || d.width > 16384 || d.height > 16384)
        throw ParamError("the resolution must be WIDTHxHEIGHT with both in [1, 16384], got " + std::to_string(d.width) + "x" +
                         std::to_string(d.height));
    if (!(d.fov_deg > 0 && d.fov_deg < 180)) throw ParamError("'fov' must be in (0, 180) degrees, got " + std::to_string(d.fov_deg));
    const Vec3f f = d.look_at - d.position;
    if (!(length(f) > 0) || !(length(cross(f, d.up)) > 0))
        throw ParamError("the camera needs look_at away from position and an up not along the view direction");
    if (!(d.aperture_radius >= 0) || !(d.focus_distance > 0))
        throw ParamError("the camera needs aperture_radius >= 0 and focus_distance > 0");
    loaded_.scene->camera = Camera(d);
}

std::vector<std::string> SceneHandle::material_names() const {
    std::vector<std::string> names;
    for (const Material& m : loaded_.scene->materials)
        if (!m.name.empty()) names.push_back(m.name);
    return names;
}

const Material& SceneHandle::material(const std::string& name) const {
    for (const Material& m : loaded_.scene->materials)
        if (m.name == name) return m;
    std::string hint = closest_match(name, material_names());
    throw ParamError("unknown material '" + name + "'" + (hint.empty() ? "" : "; did you mean '" + hint + "'?"));
}

Material& SceneHandle::material(const std::string& name) {
    return const_cast<Material&>(std::as_const(*this).material(name));
}

Spectrum SceneHandle::albedo(const std::string& name) const {
    const Bsdf& b = material(name).bsdf;
    if (const auto* l = std::get_if<Lambert>(&b)) return l->albedo;
    if (const auto* p = std::get_if<Plastic>(&b)) return p->albedo;
    if (const auto* p = std::get_if<Phong>(&b)) return p->kd;
    throw ParamError("material '" + name + "' is " + bsdf_kind(b) + ", which has no albedo");
}

void SceneHandle::set_albedo(const std::string& name, Spectrum a) {
    check_not_rendering();
    (void)albedo(name);  // the same errors for unknown materials and BSDFs without an albedo
    for (int i = 0; i < 3; ++i)
        if (!(a[i] >= 0) || !std::isfinite(a[i])) throw ParamError("an albedo must be finite and >= 0");
    Bsdf& b = material(name).bsdf;
    if (auto* l = std::get_if<Lambert>(&b)) l->albedo = a;
    else if (auto* p = std::get_if<Plastic>(&b)) p->albedo = a;
    else if (auto* ph = std::get_if<Phong>(&b)) ph->kd = a;
}

void SceneHandle::set_material(const std::string& name, std::string_view json_text) {
    check_not_rendering();
    Material& m = material(name);  // unknown names: ParamError with "did you mean"
    Diagnostics diag;
    const std::optional<Bsdf> bsdf = read_material_text(json_text, "material " + name, diag);
    if (!bsdf) {
        std::string text = diag.to_string();
        while (!text.empty() && text.back() == '\n') text.pop_back();
        throw SceneError(text);
    }
    m.bsdf = *bsdf;
}

std::string SceneHandle::material_type(const std::string& name) const { return bsdf_kind(material(name).bsdf); }

SceneHandle::Prepared SceneHandle::prepare() const {
    const IntegratorEntry* entry = find_integrator(integrator_);
    Diagnostics diag;
    std::string error;
    const std::optional<ParamSet> params = integrator_params(loaded_.settings, integrator_, *entry, overrides_, diag, error);
    if (!params) throw ParamError(error.empty() ? diag.to_string() : error);
    // The command line's refusal, for integrators that cannot connect to this camera.
    if (const std::string why = camera_support_error(integrator_, loaded_.scene->camera); !why.empty()) throw ParamError(why);
    Prepared p;
    p.integrator = entry->make(*params);
    p.options = render_options(loaded_.settings);
    p.options.clamp = loaded_.settings.clamp;
    for (const Diagnostics::Entry& e : diag.entries()) p.warnings.push_back(e.to_string());
    return p;
}

}  // namespace neumann::python
