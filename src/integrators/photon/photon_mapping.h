// Photon mapping (Jensen 1996; Jensen 2001, "Realistic Image Synthesis Using Photon Mapping"): a
// global and a caustic photon map traced once from the lights, then per camera path direct light
// by light sampling, caustics from the caustic map at the first non-delta hit, and indirect light
// by final gathering (rays from that hit, each reading the global map where it lands) or, without
// gather rays, from the global map at the hit itself. Biased: the density estimates blur light over
// their radius; the bias shrinks as the photon count grows (docs/photon_mapping.md).
#pragma once
#include <memory>
#include "integrators/params.h"
#include "integrators/photon/photon.h"
#include "integrators/pixel_integrator.h"

namespace neumann {

class PhotonMappingIntegrator : public CameraPathIntegrator {
  public:
    explicit PhotonMappingIntegrator(const ParamSet& params);
    ~PhotonMappingIntegrator() override;
    static ParamSpec params();

    RenderResult render(const Scene& scene, const RenderOptions& options) const override;
    const char* name() const override { return "photon"; }

  protected:
    Spectrum Li(const Scene& scene, const Ray& ray, Sampler& sampler, const RenderOptions& options,
                PathCounters& counters) const override;
    void begin_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const override;

  private:
    struct Maps;
    int64_t photons_, caustic_photons_;
    bool knn_;
    int k_;
    float radius_;
    int gather_rays_;
    DensityKernel kernel_;
    // The maps of the render under way, built by the first pass (render() is not re-entrant).
    mutable std::unique_ptr<Maps> maps_;
};

}  // namespace neumann
