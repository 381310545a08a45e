// Name -> integrator. New algorithms add one row here.
#include "integrators/registry.h"

#include <fmt/format.h>

#include "integrators/bdpt.h"
#include "integrators/cost_view.h"
#include "integrators/debug_views.h"
#include "integrators/light_tracer.h"
#include "integrators/mlt/erpt.h"
#include "integrators/mlt/mmlt.h"
#include "integrators/mlt/pssmlt.h"
#include "integrators/many_lights/lightcuts.h"
#include "integrators/many_lights/vpl.h"
#include "integrators/path.h"
#include "integrators/photon/photon_mapping.h"
#include "integrators/photon/sppm.h"
#include "integrators/vcm/vcm.h"

namespace neumann {

namespace {

template <class T>
std::unique_ptr<Integrator> make(const ParamSet& p) { return std::make_unique<T>(p); }
template <class T>
std::unique_ptr<Integrator> make_plain(const ParamSet&) { return std::make_unique<T>(); }
ParamSpec no_params() { return {}; }
std::unique_ptr<Integrator> make_ppm(const ParamSet& p) { return std::make_unique<SppmIntegrator>(p, true); }
std::unique_ptr<Integrator> make_sppm(const ParamSet& p) { return std::make_unique<SppmIntegrator>(p, false); }
std::unique_ptr<Integrator> make_vcm(const ParamSet& p) { return std::make_unique<VcmIntegrator>(p, false); }
std::unique_ptr<Integrator> make_bpm(const ParamSet& p) { return std::make_unique<VcmIntegrator>(p, true); }

}  // namespace

const std::vector<IntegratorEntry>& integrator_table() {
    static const std::vector<IntegratorEntry> table = {
        {"path", "path tracing with next-event estimation and MIS (the reference)", make<PathIntegrator>,
         PathIntegrator::params, true},
        {"light", "light tracing: light paths joined to the camera", make_plain<LightTracerIntegrator>, no_params, true, true},
        {"bdpt", "bidirectional path tracing with MIS over all (s, t) strategies", make<BdptIntegrator>,
         BdptIntegrator::params, true, true},
        {"photon", "photon mapping: global and caustic maps, final gathering (biased; --spp: camera samples)",
         make<PhotonMappingIntegrator>, PhotonMappingIntegrator::params, true},
        {"ppm", "progressive photon mapping: one hit point per pixel, shrinking radii (--spp: iterations)", make_ppm,
         SppmIntegrator::params, true},
        {"sppm", "stochastic progressive photon mapping (--spp: iterations)", make_sppm, SppmIntegrator::params, true},
        {"vcm", "vertex connection and merging: BDPT's connections and photon merging under one MIS (--spp: iterations)",
         make_vcm, VcmIntegrator::params, true, true},
        {"bpm", "bidirectional photon mapping: merging at every camera vertex, with MIS (--spp: iterations)", make_bpm,
         VcmIntegrator::bpm_params, true, true},
        {"vpl", "instant radiosity: virtual point lights on light paths, summed at each camera vertex (--spp: VPL sets)",
         make<VplIntegrator>, VplIntegrator::params, true},
        {"lightcuts", "lightcuts: a light tree over VPLs and light points, refined per receiver (--spp: VPL sets)",
         make<LightcutsIntegrator>, LightcutsIntegrator::params, true},
        {"pssmlt", "primary sample space MLT over BDPT: Markov chains of whole BDPT samples (--spp: mutations per pixel)",
         make<PssmltIntegrator>, PssmltIntegrator::params, true, true},
        {"mmlt", "multiplexed MLT: chains per path length that also choose the BDPT strategy (--spp: mutations per pixel)",
         make<MmltIntegrator>, MmltIntegrator::params, true, true},
        {"erpt", "energy redistribution path tracing: BDPT samples' energy spread by short chains (--spp: mutations per pixel)",
         make<ErptIntegrator>, ErptIntegrator::params, true, true},
        {"ao", "ambient occlusion at the first hit", make<AoIntegrator>, AoIntegrator::params, false},
        {"normals", "shading normal at the first hit, mapped to [0, 1]", make_plain<NormalsIntegrator>, no_params, false},
        {"albedo", "BSDF albedo at the first hit (emission on emitters)", make_plain<AlbedoIntegrator>, no_params, false},
        {"cost", "traversal cost: nodes, boxes, triangles, cells per camera ray or path, as a heat map and EXR layers",
         make<CostIntegrator>, CostIntegrator::params, true},
    };
    return table;
}

std::string camera_support_error(const std::string& integrator, const Camera& camera) {
    if (!camera.is_orthographic()) return {};
    const IntegratorEntry* e = find_integrator(integrator);
    if (!e || !e->connects_to_camera) return {};
    // The transport integrators that can (the debug views and the cost view can too).
    std::vector<std::string> can;
    for (const IntegratorEntry& o : integrator_table())
        if (!o.connects_to_camera && o.uses_max_depth && std::string_view(o.name) != "cost") can.push_back(o.name);
    std::string list;
    for (size_t i = 0; i < can.size(); ++i) list += (i == 0 ? "" : i + 1 == can.size() ? " or " : ", ") + can[i];
    return "integrator '" + integrator + "' joins light paths to the camera, which an orthographic camera (a delta in "
           "direction) does not allow; use " + list;
}

const IntegratorEntry* find_integrator(const std::string& name) {
    for (const IntegratorEntry& e : integrator_table())
        if (name == e.name) return &e;
    return nullptr;
}

std::unique_ptr<Integrator> make_integrator(const std::string& name, const ParamSet& params) {
    const IntegratorEntry* e = find_integrator(name);
    return e ? e->make(params) : nullptr;
}

std::unique_ptr<Integrator> make_integrator(const std::string& name) {
    const IntegratorEntry* e = find_integrator(name);
    return e ? e->make(ParamSet(e->params())) : nullptr;
}

std::vector<std::string> integrator_names() {
    std::vector<std::string> names;
    for (const IntegratorEntry& e : integrator_table()) names.emplace_back(e.name);
    return names;
}

bool apply_param_override(const IntegratorEntry& entry, const std::string& p, ParamSet& params, std::string& error) {
    const size_t eq = p.find('=');
    if (eq == std::string::npos || eq == 0) {
        error = "must look like NAME=VALUE, got '" + p + "'";
        return false;
    }
    const std::string name = p.substr(0, eq), text = p.substr(eq + 1);
    const ParamSpec spec = entry.params();
    const ParamDecl* decl = nullptr;
    for (const ParamDecl& d : spec)
        if (d.name == name) decl = &d;
    if (!decl) {
        error = p + ": " + unknown_param_message(spec, entry.name, name, "parameter");
        return false;
    }
    ParamValue v;
    std::string why;
    if (!parse_param_text(*decl, text, v, why)) {
        error = p + ": " + why;
        return false;
    }
    params.set(name, std::move(v));
    return true;
}

std::optional<ParamSet> integrator_params(const RenderSettings& s, const std::string& chosen, const IntegratorEntry& entry,
                                          const std::vector<std::string>& overrides, Diagnostics& diag,
                                          std::string& error) {
    ParamSet params(entry.params());
    if (const IntegratorEntry* own = find_integrator(s.integrator)) {
        ParamSet scene_params(own->params());
        apply_scene_params(own->params(), own->name, s.integrator_params, scene_params, diag);
        if (own == &entry) params = scene_params;
        else if (!s.integrator_params.empty())
            diag.warning(s.integrator_loc, "the parameters of the '" + s.integrator + "' integrator are ignored: --integrator chose '" +
                                               chosen + "'");
    }
    if (diag.has_errors()) return std::nullopt;
    for (const std::string& p : overrides)
        if (!apply_param_override(entry, p, params, error)) return std::nullopt;
    return params;
}

std::vector<std::pair<std::string, ParamValue>> param_values(const ParamSpec& spec, const ParamSet& p) {
    std::vector<std::pair<std::string, ParamValue>> out;
    for (const ParamDecl& d : spec) {
        ParamValue v;
        switch (d.type) {
            case ParamType::Bool: v = p.get_bool(d.name); break;
            case ParamType::Int: v = p.get_int(d.name); break;
            case ParamType::Float: v = p.get_float(d.name); break;
            case ParamType::String: v = p.get_string(d.name); break;
        }
        out.emplace_back(d.name, std::move(v));
    }
    return out;
}

std::string describe_integrators() {
    std::string out;
    for (const IntegratorEntry& e : integrator_table()) {
        out += fmt::format("{:<8} {}\n", e.name, e.description);
        ParamSpec spec = e.params();
        if (e.uses_max_depth)
            spec.insert(spec.begin(), int_param("max_depth", 8, 0, 1 << 16, "most scattering events (--max-depth; every transport integrator, and cost with path=true)"));
        if (spec.empty()) out += "           (no parameters)\n";
        for (const ParamDecl& d : spec) {
            const char* type = d.type == ParamType::String && !d.choices.empty() ? "enum" : param_type_name(d.type);
            out += fmt::format("           {:<17} {:<6} default {:<6} {:<16} {}\n", d.name, type,
                               format_param_value(d.default_value), describe_range(d), d.doc);
        }
    }
    return out;
}

}  // namespace neumann
