// Debug views: ambient occlusion, shading normals and albedo at the first hit.
#pragma once
#include "integrators/params.h"
#include "integrators/pixel_integrator.h"

namespace neumann {

/// Fraction of the cosine-weighted hemisphere unoccluded within a distance (scene diagonal / 10 by default).
class AoIntegrator : public CameraPathIntegrator {
  public:
    static ParamSpec params();
    explicit AoIntegrator(const ParamSet& p = ParamSet(params()));
    const char* name() const override { return "ao"; }
  protected:
    Spectrum Li(const Scene&, const Ray&, Sampler&, const RenderOptions&, PathCounters&) const override;
  private:
    float distance_;  // 0 = a tenth of the scene diagonal
};

/// Shading normal mapped from [-1, 1] to [0, 1].
class NormalsIntegrator : public CameraPathIntegrator {
  public:
    const char* name() const override { return "normals"; }
  protected:
    Spectrum Li(const Scene&, const Ray&, Sampler&, const RenderOptions&, PathCounters&) const override;
};

/// The BSDF's albedo at the first hit (emission for emitters, black for misses).
class AlbedoIntegrator : public CameraPathIntegrator {
  public:
    const char* name() const override { return "albedo"; }
  protected:
    Spectrum Li(const Scene&, const Ray&, Sampler&, const RenderOptions&, PathCounters&) const override;
};

}  // namespace neumann
