// Next-event estimation: a light chosen by power, a point on it sampled as seen from a surface
// point, and the MIS-weighted estimate of the light it sends there (Veach 1997, 9.2; pbrt-v4
// 13.4). The path tracer uses all of it, BDPT's s = 1 strategy the light choice (its weight is
// the bidirectional MIS weight); later SPPM and many-light methods.
#pragma once
#include "integrators/pixel_integrator.h"
#include "integrators/surface.h"

namespace neumann {

/// Chooses a light by power with u_light (its index in `light`, its probability in `pick`) and
/// samples a point on it as seen from p with u_pos. The sample has pdf_w = 0 when there is no light
/// to choose. Returned by value, not through a default-built struct: it runs at every vertex.
inline LightSample sample_light(const Scene& scene, const Vec3f& p, float u_light, Vec2f u_pos, int& light,
                                float& pick) {
    light = scene.light_sampler.sample(u_light, pick);
    if (light < 0 || !(pick > 0)) return LightSample{};
    return sample_Li(scene.lights[size_t(light)], p, u_pos);
}

/// The same with the numbers drawn from sampler: the 1-D one for the choice (skipped when there
/// is one light, whose choice no value changes) and the 2-D one for the point (skipped for a light
/// that does not read it, a point, spot or directional light). The sampler moves three dimensions
/// on either way, so the image is the one of drawing all three.
inline LightSample sample_light(const Scene& scene, const Vec3f& p, Sampler& sampler, int& light, float& pick) {
    float u_light = 0;
    if (scene.light_sampler.size() > 1) u_light = sampler.get_1d();
    else sampler.skip(1);
    light = scene.light_sampler.sample(u_light, pick);
    if (light < 0 || !(pick > 0)) {
        sampler.skip(2);
        return LightSample{};
    }
    const Light& chosen = scene.lights[size_t(light)];
    Vec2f u_pos{0, 0};
    if (light_uses_position_sample(chosen)) u_pos = sampler.get_2d();
    else sampler.skip(2);
    return sample_Li(chosen, p, u_pos);
}

/// A light sample that can contribute: a density and radiance.
inline bool usable(const LightSample& ls) { return ls.pdf_w > 0 && !ls.radiance.is_black(); }

/// Adds beta f L w / p for the light sample ls (of a light chosen with probability pick) at `hit`
/// (outgoing direction wo) to L, MIS-weighted against sampling bsdf with the power heuristic;
/// nothing when the light is hidden. Counts the shadow ray. Forced inline and accumulating into
/// L: left to the compiler it stays out of line and costs the path tracer 1% of its instructions.
[[gnu::always_inline]] inline void add_light_sample(const Scene& scene, const SurfaceHit& hit, const SurfaceBsdf& bsdf,
                                                   const Vec3f& wo, const Spectrum& beta, const LightSample& ls,
                                                   float pick, Spectrum& L, uint64_t& rays) {
    if (!usable(ls)) return;
    Spectrum f = bsdf.eval(wo, ls.wi, Transport::Radiance);
    if (f.is_black()) return;
    Ray shadow = std::isinf(ls.distance) ? spawn_ray(hit, ls.wi) : spawn_ray_to(hit, ls.p_light);
    ++rays;
    if (scene.occluded(shadow)) return;
    float light_pdf = ls.pdf_w * pick;
    float w = ls.is_delta ? 1.0f : power_heuristic(light_pdf, bsdf.pdf(wo, ls.wi, Transport::Radiance));
    L += beta * f * ls.radiance * (w / light_pdf);
}

/// Next-event estimation at `hit` with a light chosen and sampled from u_light and u_pos.
[[gnu::always_inline]] inline void add_direct_light(const Scene& scene, const SurfaceHit& hit, const SurfaceBsdf& bsdf,
                                                   const Vec3f& wo, const Spectrum& beta, float u_light, Vec2f u_pos,
                                                   Spectrum& L, uint64_t& rays) {
    int light;
    float pick;
    const LightSample ls = sample_light(scene, hit.p, u_light, u_pos, light, pick);
    add_light_sample(scene, hit, bsdf, wo, beta, ls, pick, L, rays);
}

/// Next-event estimation at `hit` with the light's numbers drawn from sampler (three dimensions).
[[gnu::always_inline]] inline void add_direct_light(const Scene& scene, const SurfaceHit& hit, const SurfaceBsdf& bsdf,
                                                   const Vec3f& wo, const Spectrum& beta, Sampler& sampler, Spectrum& L,
                                                   uint64_t& rays) {
    int light;
    float pick;
    const LightSample ls = sample_light(scene, hit.p, sampler, light, pick);
    add_light_sample(scene, hit, bsdf, wo, beta, ls, pick, L, rays);
}

/// f L / p for one light sample at `hit` (outgoing direction wo), shadowed, without MIS: for
/// vertices whose path does not go on by BSDF sampling (SPPM's visible point, photon mapping's and
/// the many-light methods' first diffuse hit), where a light can only be found by sampling it.
/// Counts the shadow ray. Not multiplied by the path throughput.
inline Spectrum sampled_direct_light(const Scene& scene, const SurfaceHit& hit, const SurfaceBsdf& bsdf, const Vec3f& wo,
                                     float u_light, Vec2f u_pos, uint64_t& rays) {
    if (scene.light_sampler.size() == 0) return {};
    int light;
    float pick;
    const LightSample ls = sample_light(scene, hit.p, u_light, u_pos, light, pick);
    if (!usable(ls)) return {};
    const Spectrum f = bsdf.eval(wo, ls.wi, Transport::Radiance);
    if (f.is_black()) return {};
    const Ray shadow = std::isinf(ls.distance) ? spawn_ray(hit, ls.wi) : spawn_ray_to(hit, ls.p_light);
    ++rays;
    if (scene.occluded(shadow)) return {};
    return f * ls.radiance / (ls.pdf_w * pick);
}

}  // namespace neumann
