// Light tracing (particle tracing with connections to the camera): paths start on lights chosen
// by power and every vertex is joined to a point on the lens and splatted onto the film (Veach
// 1997, 10.2 with t = 1 only; pbrt-v3 16.3). It sees neither emitters directly nor anything
// reached from a pinhole camera through a delta BSDF. docs/bdpt.md.
#pragma once
#include "integrators/pixel_integrator.h"
#include "integrators/subpath.h"

namespace neumann {

/// Deliberate defects for negative-control tests only.
struct LightTracerTestHooks : SubpathTestHooks {
    float splat_scale = 1;  // multiplies every splat
};

class LightTracerIntegrator : public LightPathIntegrator {
  public:
    const char* name() const override { return "light"; }
    LightTracerTestHooks test_hooks;

  protected:
    void trace_light_path(uint64_t path, int index, Sampler& sampler, PixelContext& ctx) const override;
};

}  // namespace neumann
