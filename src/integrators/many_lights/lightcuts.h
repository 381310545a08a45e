// Lightcuts (Walter et al. 2005): the virtual lights of each pass (VPLs, and the scene's lights as
// points by default) are clustered in a light tree; each receiver starts from the root and
// refines the cluster with the largest error bound until every cluster's bound is below
// `threshold` times the estimate of the whole cut (or the cut holds max_cut clusters). A cluster's
// light is its representative's, shadow ray included, scaled by the cluster's intensity.
// docs/many_lights.md.
#pragma once
#include <memory>
#include <mutex>
#include <vector>
#include "integrators/many_lights/light_tree.h"
#include "integrators/many_lights/many_lights.h"

namespace neumann {

class LightcutsIntegrator : public ManyLightsIntegrator {
  public:
    explicit LightcutsIntegrator(const ParamSet& p);
    ~LightcutsIntegrator() override;
    static ParamSpec params();
    const char* name() const override { return "lightcuts"; }

  protected:
    Spectrum gather(const Scene& scene, const VirtualLightSet& set, const SurfaceHit& x, const SurfaceBsdf& bx,
                    const Vec3f& wo, int max_events, PathCounters& counters, GatherCounters& gc) const override;
    /// One tree per prefix of the set that a receiver may use (lights sorted by their events).
    void prepare(const Scene& scene, const VirtualLightSet& set, const RenderOptions& options,
                 const PassInfo& pass) const override;
    void add_stats(RenderResult& result, const GatherCounters& total) const override;

  private:
    /// A tree over the first `count` lights, built by the first receiver that needs it.
    struct LazyTree {
        std::once_flag once;
        LightTree tree;
        size_t count = 0;
        uint64_t key = 0;
        double build_ms = 0;
    };
    const LightTree* tree_for(const Scene& scene, const VirtualLightSet& set, size_t count) const;

    float threshold_;
    int max_cut_;
    // The trees of the pass under way (render() is not re-entrant per integrator object).
    mutable std::vector<std::unique_ptr<LazyTree>> trees_;
    mutable double build_ms_ = 0;  // of the passes before the one under way
};

}  // namespace neumann
