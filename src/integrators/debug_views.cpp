#include "integrators/debug_views.h"

#include "math/warps.h"

namespace neumann {

ParamSpec AoIntegrator::params() {
    return {float_param("ao_distance", 0, 0, infinity, "occluders farther than this do not count (0 = a tenth of the scene diagonal)")};
}

AoIntegrator::AoIntegrator(const ParamSet& p) : distance_(p.get_float("ao_distance")) {}

Spectrum AoIntegrator::Li(const Scene& scene, const Ray& ray, Sampler& sampler, const RenderOptions&,
                          PathCounters& counters) const {
    SurfaceHit hit;
    if (!scene.intersect(ray, hit)) return Spectrum(0.0f);
    float dist = distance_ > 0 ? distance_ : 0.1f * length(scene.bounds().diagonal());
    Vec3f n = dot(hit.ns, ray.d) < 0 ? hit.ns : -hit.ns;
    Frame f(n);
    Vec3f w = f.to_world(square_to_cosine_hemisphere(sampler.get_2d()));
    if (dot(w, hit.ng) * dot(n, hit.ng) <= 0) return Spectrum(0.0f);
    Ray r = spawn_ray(hit, w);
    r.tmax = dist;
    ++counters.rays;
    return Spectrum(scene.occluded(r) ? 0.0f : 1.0f);
}

Spectrum NormalsIntegrator::Li(const Scene& scene, const Ray& ray, Sampler&, const RenderOptions&, PathCounters&) const {
    SurfaceHit hit;
    if (!scene.intersect(ray, hit)) return Spectrum(0.0f);
    return Spectrum(hit.ns.x * 0.5f + 0.5f, hit.ns.y * 0.5f + 0.5f, hit.ns.z * 0.5f + 0.5f);
}

Spectrum AlbedoIntegrator::Li(const Scene& scene, const Ray& ray, Sampler&, const RenderOptions&, PathCounters&) const {
    SurfaceHit hit;
    if (!scene.intersect(ray, hit)) return Spectrum(0.0f);
    if (hit.light >= 0) return L_emitted(scene.lights[size_t(hit.light)], hit.ng, -ray.d);
    return bsdf_albedo(scene.bsdf_at(hit));
}

}  // namespace neumann
