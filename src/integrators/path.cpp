// Unidirectional path tracing with next-event estimation, MIS between BSDF and light sampling
// (power heuristic), and Russian roulette (Veach 1997, ch. 9; pbrt-v4 13.4). docs/integrators.md.
#include "integrators/path.h"

#include "integrators/direct_light.h"

namespace neumann {

ParamSpec PathIntegrator::params() {
    return {bool_param("russian_roulette", true, "end paths of low throughput at random (unbiased)"),
            int_param("rr_depth", 3, 0, 1 << 16, "first scattering event that Russian roulette may end")};
}

PathIntegrator::PathIntegrator(const ParamSet& p)
    : rr_(p.get_bool("russian_roulette")), rr_depth_(p.get_int("rr_depth")) {}

Spectrum PathIntegrator::Li(const Scene& scene, const Ray& camera_ray, Sampler& sampler, const RenderOptions& options,
                            PathCounters& counters) const {
    Spectrum L(0.0f), beta(1.0f);
    Ray ray = camera_ray;
    bool specular_bounce = true;   // the last vertex was the camera or a delta lobe: no MIS for emitters
    float prev_pdf_w = 0;          // solid-angle pdf of the BSDF sample that produced ray
    Vec3f prev_p = ray.o;
    float eta_scale = 1;           // undoes radiance compression for Russian roulette
    const int max_depth = options.max_depth;

    for (int depth = 0;; ++depth) {
        SurfaceHit hit;
        if (!scene.intersect(ray, hit)) {
            for (int li : scene.infinite_lights) {
                const Light& light = scene.lights[size_t(li)];
                if (specular_bounce) { L += beta * Le_infinite(light, ray.d); continue; }
                float light_pdf = 0;
                const Spectrum Le = Le_infinite(light, ray.d, light_pdf);
                if (Le.is_black()) continue;
                L += beta * Le * power_heuristic(prev_pdf_w, light_pdf * scene.light_sampler.pmf(li));
            }
            break;
        }

        // ---- emission found by the camera ray or by BSDF sampling
        if (hit.light >= 0) {
            const Light& light = scene.lights[size_t(hit.light)];
            Spectrum Le = L_emitted(light, hit.ng, -ray.d);
            if (!Le.is_black()) {
                if (specular_bounce) L += beta * Le;
                else {
                    float light_pdf = pdf_Li(light, prev_p, ray.d, hit.p, hit.ng) * scene.light_sampler.pmf(hit.light);
                    L += beta * Le * power_heuristic(prev_pdf_w, light_pdf);
                }
            }
        }
        if (depth >= max_depth) break;

        SurfaceBsdf bsdf(scene, hit);
        const Vec3f wo = -ray.d;

        // ---- next-event estimation
        // Every vertex takes the same seven dimensions (light 1 + 2, BSDF 1 + 2, roulette 1), so
        // the dimensions stay aligned whatever the BSDF; a number that would not be read is
        // skipped rather than computed, which leaves the image as it is.
        if (!bsdf.is_delta() && scene.light_sampler.size() > 0)
            add_direct_light(scene, hit, bsdf, wo, beta, sampler, L, counters.rays);
        else
            sampler.skip(3);

        // ---- continue the path by BSDF sampling
        float u_lobe = 0;
        if (bsdf.uses_lobe_sample()) u_lobe = sampler.get_1d();
        else sampler.skip(1);
        Vec2f u_dir{0, 0};  // a delta BSDF's directions are fixed by wo
        if (!bsdf.is_delta()) u_dir = sampler.get_2d();
        else sampler.skip(2);
        auto bs = bsdf.sample(wo, u_lobe, u_dir, Transport::Radiance);
        if (!bs) break;
        beta *= bs->weight;
        specular_bounce = bs->is_delta;
        prev_pdf_w = bs->pdf;
        prev_p = hit.p;
        if (bs->is_transmission) eta_scale *= sqr(bs->eta);

        // ---- Russian roulette on the throughput (with radiance compression undone)
        if (rr_ && depth + 1 >= rr_depth_) {
            const float u_rr = sampler.get_1d();
            float q = std::max(0.0f, 1.0f - (beta * eta_scale).max_component());
            if (u_rr < q) break;
            beta = beta / (1 - q);
        } else {
            sampler.skip(1);
        }
        if (beta.is_black()) break;
        ray = spawn_ray(hit, bs->wi);
        ++counters.rays;
    }
    return L;
}

}  // namespace neumann
