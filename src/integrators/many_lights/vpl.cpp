#include "integrators/many_lights/vpl.h"

namespace neumann {

Spectrum VplIntegrator::gather(const Scene& scene, const VirtualLightSet& set, const SurfaceHit& x,
                               const SurfaceBsdf& bx, const Vec3f& wo, int max_events, PathCounters& counters,
                               GatherCounters& gc) const {
    const size_t n = set.usable(max_events);
    ++gc.receivers;
    Spectrum sum(0.0f);
    for (size_t i = 0; i < n; ++i) {
        Ray shadow;
        const Spectrum c = connect_unshadowed(scene, set, set.lights[i], x, bx, wo, clamp_, shadow);
        if (c.is_black()) continue;
        ++gc.shadow_rays;
        ++counters.rays;
        if (!scene.occluded(shadow)) sum += c;
    }
    return sum;
}

}  // namespace neumann
