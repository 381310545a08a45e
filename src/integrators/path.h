// Path tracing with next-event estimation and MIS; the reference every other integrator must match.
#pragma once
#include "integrators/pixel_integrator.h"

namespace neumann {

class PathIntegrator : public PixelIntegrator {
  public:
    const char* name() const override { return "path"; }

  protected:
    Spectrum Li(const Scene& scene, const Ray& ray, Sampler& sampler, const RenderOptions& options,
                PathCounters& counters) const override;
};

}  // namespace neumann
