// The frame shared by the many-light integrators (vpl, lightcuts): each pass traces a new set of
// virtual lights (virtual_lights.h); each camera path follows delta bounces to its first non-delta
// vertex and there sums the light of the set (how: the derived class's gather), with light
// sampling for direct light when asked, and, with a clamped geometry term, bias compensation
// (Kollig & Keller 2004) by a path-traced estimate of what the clamp removed. docs/many_lights.md.
#pragma once
#include <memory>
#include "integrators/many_lights/virtual_lights.h"
#include "integrators/params.h"
#include "integrators/pixel_integrator.h"

namespace neumann {

/// Deliberate defects for negative-control tests only (never reachable from the command line).
struct ManyLightsTestHooks {
    float vpl_weight_scale = 1;  // every Surface VPL's throughput times this
};

/// Per-thread counters of the gathers, padded against false sharing.
struct alignas(64) GatherCounters {
    uint64_t receivers = 0;    // points that summed the light set
    uint64_t shadow_rays = 0;  // shadow rays toward virtual lights (light sampling not included)
    uint64_t cut_nodes = 0;    // lightcuts: clusters in the final cuts
    uint64_t full_cuts = 0;    // lightcuts: cuts that stopped at max_cut
};

class ManyLightsIntegrator : public CameraPathIntegrator {
  public:
    ~ManyLightsIntegrator() override;
    RenderResult render(const Scene& scene, const RenderOptions& options) const override;

    ManyLightsTestHooks test_hooks;

  protected:
    /// The parameters every many-light integrator reads, with its own default for `direct`.
    static ParamSpec common_params(const std::string& default_direct, int default_paths);
    explicit ManyLightsIntegrator(const ParamSet& p);

    Spectrum Li(const Scene& scene, const Ray& ray, Sampler& sampler, const RenderOptions& options,
                PathCounters& counters) const override;
    void begin_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const override;
    /// A pass is one set of virtual lights and one sample per pixel: --spp N averages N sets.
    int max_pass_samples() const override { return 1; }
    std::string pass_status() const override;

    /// The light of the first set.usable(max_events) lights of the set arriving at x and leaving
    /// toward wo (not yet times the camera path's throughput), shadowed, with the geometry term
    /// clamped to clamp_.
    virtual Spectrum gather(const Scene& scene, const VirtualLightSet& set, const SurfaceHit& x, const SurfaceBsdf& bx,
                            const Vec3f& wo, int max_events, PathCounters& counters, GatherCounters& gc) const = 0;
    /// After each pass's set is traced (lightcuts builds its trees here).
    virtual void prepare(const Scene& scene, const VirtualLightSet& set, const RenderOptions& options,
                         const PassInfo& pass) const;
    /// Statistics of the derived class for --stats, after the render.
    virtual void add_stats(RenderResult& result, const GatherCounters& total) const;

    int64_t light_paths_;
    float clamp_;
    bool compensate_;
    DirectLight direct_;
    int light_points_;

  private:
    /// The light leaving receiver x toward wo that the estimate gathers there: light sampling
    /// (direct = nee), the light set, and bias compensation; `events_before` scattering events
    /// precede x on the camera side.
    Spectrum shade(const Scene& scene, const SurfaceHit& x, const SurfaceBsdf& bx, const Vec3f& wo, int events_before,
                   Sampler& sampler, const RenderOptions& options, PathCounters& counters) const;

    struct State;
    // The state of the render under way (render() is not re-entrant per integrator object).
    mutable std::unique_ptr<State> state_;
};

}  // namespace neumann
