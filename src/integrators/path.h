// Path tracing with next-event estimation and MIS; the reference every other integrator must match.
#pragma once
#include "integrators/params.h"
#include "integrators/pixel_integrator.h"

namespace neumann {

class PathIntegrator : public CameraPathIntegrator {
  public:
    static ParamSpec params();
    explicit PathIntegrator(const ParamSet& p = ParamSet(params()));
    const char* name() const override { return "path"; }

  protected:
    Spectrum Li(const Scene& scene, const Ray& ray, Sampler& sampler, const RenderOptions& options,
                PathCounters& counters) const override;

  private:
    bool rr_;       // Russian roulette
    int rr_depth_;  // first scattering event that may be terminated
};

}  // namespace neumann
