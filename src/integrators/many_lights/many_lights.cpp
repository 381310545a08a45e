#include "integrators/many_lights/many_lights.h"

#include <fmt/format.h>

#include "core/parallel.h"
#include "integrators/direct_light.h"

namespace neumann {

struct ManyLightsIntegrator::State {
    VirtualLightSet set;                   // the pass under way's
    std::vector<GatherCounters> counters;  // per thread
    uint64_t light_path_rays = 0;
    int64_t light_paths = 0;
    uint64_t virtual_lights = 0, surface_lights = 0;
    int passes = 0;
};

ParamSpec ManyLightsIntegrator::common_params(const std::string& default_direct, int default_paths) {
    return {int_param("light_paths", default_paths, 1, 1 << 26,
                      "light paths traced per pass; each leaves a VPL at every non-delta hit"),
            float_param("clamp", 0, 0, infinity,
                        "bound on the geometry term cos cos / d^2 of a connection (0 = none; biased without compensate)"),
            bool_param("compensate", false, "add back what the clamp removes by path-traced bias compensation"),
            string_param("direct", default_direct,
                         "direct light: light sampling, the light paths' origins as VPLs, or the lights as points",
                         {"nee", "vpl", "points"}),
            int_param("light_points", 256, 1, 1 << 20,
                      "points per pass that area and environment lights are split into (direct = points)")};
}

ManyLightsIntegrator::ManyLightsIntegrator(const ParamSet& p)
    : light_paths_(p.get_int("light_paths")), clamp_(p.get_float("clamp")), compensate_(p.get_bool("compensate")),
      direct_(DirectLight::Nee), light_points_(p.get_int("light_points")) {
    parse_direct_light(p.get_string("direct"), direct_);
}

ManyLightsIntegrator::~ManyLightsIntegrator() = default;

void ManyLightsIntegrator::prepare(const Scene&, const VirtualLightSet&, const RenderOptions&, const PassInfo&) const {}
void ManyLightsIntegrator::add_stats(RenderResult&, const GatherCounters&) const {}

RenderResult ManyLightsIntegrator::render(const Scene& scene, const RenderOptions& options) const {
    state_ = std::make_unique<State>();
    state_->counters.resize(size_t(max_thread_index()) + 1);
    RenderResult r = CameraPathIntegrator::render(scene, options);
    const State& st = *state_;
    r.rays += st.light_path_rays;
    GatherCounters total;
    for (const GatherCounters& c : st.counters) {
        total.receivers += c.receivers;
        total.shadow_rays += c.shadow_rays;
        total.cut_nodes += c.cut_nodes;
        total.full_cuts += c.full_cuts;
    }
    if (distributed(options.group)) {
        // Each rank shaded the pixels of its own tiles.
        uint64_t v[4] = {total.receivers, total.shadow_rays, total.cut_nodes, total.full_cuts};
        options.group->sum_to_root(v, 4);
        total.receivers = v[0];
        total.shadow_rays = v[1];
        total.cut_nodes = v[2];
        total.full_cuts = v[3];
    }
    const double pixels = double(std::max<size_t>(r.image.pixels.size(), 1));
    const double passes = double(std::max(st.passes, 1));
    r.extra_stats = {{"light_paths", double(st.light_paths)},
                     {"virtual_lights_per_pass", double(st.virtual_lights) / passes},
                     {"vpls_per_pass", double(st.surface_lights) / passes},
                     {"shadow_rays_per_pixel", double(total.shadow_rays) / pixels},
                     {"shadow_rays_per_receiver", total.receivers ? double(total.shadow_rays) / double(total.receivers) : 0.0}};
    add_stats(r, total);
    state_.reset();
    return r;
}

void ManyLightsIntegrator::begin_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const {
    State& st = *state_;
    VirtualLightTracing t;
    t.paths = light_paths_;
    t.seed = options.seed;
    t.iteration = pass.first_sample;  // one sample per pass: each sample index has its own set
    t.max_events = options.max_depth - 1;
    t.direct = direct_;
    t.light_points = light_points_;
    t.weight_scale = test_hooks.vpl_weight_scale;
    t.cancel = options.cancel;
    trace_virtual_lights(scene, t, st.set);
    st.light_path_rays += st.set.rays;
    st.light_paths += st.set.paths;
    st.virtual_lights += st.set.lights.size();
    st.surface_lights += st.set.surface_lights;
    ++st.passes;
    prepare(scene, st.set, options, pass);
}

std::string ManyLightsIntegrator::pass_status() const {
    return state_ ? fmt::format("{} virtual lights", state_->set.lights.size()) : std::string();
}

Spectrum ManyLightsIntegrator::shade(const Scene& scene, const SurfaceHit& x, const SurfaceBsdf& bx, const Vec3f& wo,
                                     int events_before, Sampler& sampler, const RenderOptions& options,
                                     PathCounters& counters) const {
    const int max_depth = options.max_depth;
    if (events_before + 1 > max_depth) return {};  // scattering here would exceed the depth
    State& st = *state_;
    GatherCounters& gc = st.counters[size_t(this_thread_index())];
    Spectrum S(0.0f);
    if (direct_ == DirectLight::Nee) {
        const float u_light = sampler.get_1d();
        const Vec2f u_pos = sampler.get_2d();
        S += sampled_direct_light(scene, x, bx, wo, u_light, u_pos, counters.rays);
    }
    // A light with e events joined here makes a path of events_before + 1 + e scattering events.
    S += gather(scene, st.set, x, bx, wo, max_depth - events_before - 1, counters, gc);
    if (!compensate_ || !(clamp_ > 0)) return S;

    // Bias compensation: the clamp removed (1 - b/G)+ of every connection from x to a point y. A
    // direction sampled by the BSDF finds y; that fraction of the radiance leaving y toward x,
    // estimated as at x (the light set, light sampling, and compensation again), is added back.
    const float u_lobe = sampler.get_1d();
    const Vec2f u_dir = sampler.get_2d();
    const auto bs = bx.sample(wo, u_lobe, u_dir, Transport::Radiance);
    if (!bs || bs->is_delta) return S;  // delta lobes never take part in connections
    SurfaceHit y;
    ++counters.rays;
    if (!scene.intersect(spawn_ray(x, bs->wi), y)) return S;
    const float d2 = distance_squared(x.p, y.p);
    if (!(d2 > 0)) return S;
    const float cos_x = abs_dot(bx.frame.n, bs->wi);
    if (direct_ != DirectLight::Nee && y.light >= 0) {
        // Emission at y: the light points and origins on area lights were clamped too.
        const float w = clamp_residual(cos_x * abs_dot(y.ng, bs->wi) / d2, clamp_);
        if (w > 0) S += bs->weight * L_emitted(scene.lights[size_t(y.light)], y.ng, -bs->wi) * w;
    }
    if (events_before + 2 > max_depth) return S;
    const SurfaceBsdf by(scene, y);
    if (by.is_delta()) return S;  // no VPL lies on a delta surface: nothing was clamped there
    const float w = clamp_residual(cos_x * abs_dot(by.frame.n, bs->wi) / d2, clamp_);
    if (w > 0) S += bs->weight * w * shade(scene, y, by, -bs->wi, events_before + 1, sampler, options, counters);
    return S;
}

Spectrum ManyLightsIntegrator::Li(const Scene& scene, const Ray& camera_ray, Sampler& sampler,
                                  const RenderOptions& options, PathCounters& counters) const {
    const int max_depth = options.max_depth;
    Spectrum L(0.0f), beta(1.0f);
    Ray ray = camera_ray;
    for (int depth = 0;; ++depth) {
        SurfaceHit hit;
        if (!scene.intersect(ray, hit)) {
            for (int li : scene.infinite_lights) L += beta * Le_infinite(scene.lights[size_t(li)], ray.d);
            return L;
        }
        if (hit.light >= 0) L += beta * L_emitted(scene.lights[size_t(hit.light)], hit.ng, -ray.d);
        if (depth >= max_depth) return L;
        const SurfaceBsdf bsdf(scene, hit);
        const Vec3f wo = -ray.d;
        if (!bsdf.is_delta()) {
            // The first non-delta vertex, after `depth` delta bounces.
            L += beta * shade(scene, hit, bsdf, wo, depth, sampler, options, counters);
            if (!bsdf_has_delta_lobe(bsdf.bsdf)) return L;
        }
        // A delta lobe: follow it. With a BSDF that also has non-delta lobes (smooth plastic), those
        // were gathered above, and the path goes on only when the sample picks the delta lobe.
        const float u_lobe = sampler.get_1d();
        const Vec2f u_dir = sampler.get_2d();
        const auto bs = bsdf.sample(wo, u_lobe, u_dir, Transport::Radiance);
        if (!bs || !bs->is_delta) return L;
        beta *= bs->weight;
        if (beta.is_black()) return L;
        ray = spawn_ray(hit, bs->wi);
        ++counters.rays;
    }
}

}  // namespace neumann
