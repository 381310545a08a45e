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

class LightTracerIntegrator : public PixelIntegrator {
  public:
    const char* name() const override { return "light"; }
    LightTracerTestHooks test_hooks;

  protected:
    Spectrum Li(const Scene&, const Ray&, Sampler&, const RenderOptions&, PathCounters&) const override { return {}; }
    /// Traces light path number y * width + x of pass `index` (width x height light paths per
    /// sample per pixel, so the film's division of splats by the samples per pixel is the 1/N of
    /// the estimator) and returns 0 for the pixel itself.
    Spectrum sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const override;
};

}  // namespace neumann
