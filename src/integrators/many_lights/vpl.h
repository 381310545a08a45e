// Instant radiosity (Keller 1997): every pass traces a set of light paths and leaves a virtual
// point light at each of their non-delta vertices; each camera path's first non-delta vertex sums
// the light of all of them, one shadow ray each. Unbiased with the geometry term unclamped, or
// clamped and compensated; the clamp alone is biased (it only darkens). docs/many_lights.md.
#pragma once
#include "integrators/many_lights/many_lights.h"

namespace neumann {

class VplIntegrator : public ManyLightsIntegrator {
  public:
    explicit VplIntegrator(const ParamSet& p) : ManyLightsIntegrator(p) {}
    static ParamSpec params() { return common_params("nee", 1024); }
    const char* name() const override { return "vpl"; }

  protected:
    /// Every usable light, one shadow ray each where it can send anything.
    Spectrum gather(const Scene& scene, const VirtualLightSet& set, const SurfaceHit& x, const SurfaceBsdf& bx,
                    const Vec3f& wo, int max_events, PathCounters& counters, GatherCounters& gc) const override;
};

}  // namespace neumann
