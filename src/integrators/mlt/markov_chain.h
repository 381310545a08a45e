// The driver the Markov chain Monte Carlo integrators share (pssmlt, mmlt): a bootstrap that
// estimates each target function's normalisation b and seeds the chains, then passes in which a
// fixed set of chains each make their share of the mutations, splatting the proposal and the
// current state by their expected values (Veach 1997, 11.3; Kelemen et al. 2002). docs/mlt.md.
//
// Bit-identical for any thread count: every chain has its own random stream keyed by its index,
// chains are given their mutations by index, and splats are added to the image as 64-bit fixed-point
// integers, whose sums do not depend on the order they arrive in.
#pragma once
#include <vector>
#include "integrators/integrator.h"
#include "integrators/params.h"
#include "scene/scene.h"
#include "samplers/metropolis_sampler.h"

namespace neumann {

/// One contribution of a path sample: radiance at a raster position of the whole image.
struct PathContribution {
    Vec2f raster;
    Spectrum L;
};

/// What one point of primary sample space gives: its contributions (several for a BDPT sample,
/// whose light-tracing strategies land elsewhere) and the scalar the chain's stationary density is
/// proportional to, the sum of their luminances.
struct PathSample {
    std::vector<PathContribution> contributions;
    float f = 0;
    void clear() { contributions.clear(); f = 0; }
    void add(Vec2f raster, const Spectrum& L) {
        contributions.push_back({raster, L});
        f += std::max(0.0f, L.luminance());
    }
};

/// The camera ray of a primary-sample-space state: a raster position uniform over the whole image
/// and a lens point, the camera stream's first four numbers (a box pixel filter, as in BDPT).
inline Ray primary_camera_ray(const Scene& scene, MetropolisStream& camera, Vec2f& raster) {
    const Vec2f u = camera.get_2d();
    raster = {u.x * float(scene.camera.width()), u.y * float(scene.camera.height())};
    return scene.camera.generate_ray(raster, camera.get_2d());
}

/// Settings every chain integrator declares (markov_chain_params()).
struct ChainSettings {
    int bootstrap = 100000;       // independent samples per target for b and the start states
    int chains = 1024;            // chains in all, shared among the targets by their b
    float p_large = 0.3f;         // probability of a large step
    Perturbation small;           // the small step
};

/// The parameters of ChainSettings, declared with defaults, ranges and docs.
ParamSpec markov_chain_params();
ChainSettings read_chain_settings(const ParamSet& p);

/// Deliberate defects for negative-control tests only (never reachable from the command line).
struct ChainTestHooks {
    double normalisation_scale = 1;     // multiplies every b
    bool drop_strategy_count = false;   // mmlt: a chosen strategy not divided by its probability
};

class MarkovChainIntegrator : public Integrator {
  public:
    explicit MarkovChainIntegrator(const ChainSettings& s) : settings_(s) {}
    RenderResult render(const Scene& scene, const RenderOptions& options) const override;
    const ChainSettings& settings() const { return settings_; }
    ChainTestHooks test_hooks;

  protected:
    /// How many target functions have chains of their own (MMLT: one per path length).
    virtual int target_count(const RenderOptions& options) const = 0;
    /// Evaluates the path the streams describe for target k (the streams already started);
    /// `rays` counts the rays traced.
    virtual void evaluate(const Scene& scene, const RenderOptions& options, int k, MetropolisStreams& streams,
                          PathSample& out, uint64_t& rays) const = 0;

  private:
    ChainSettings settings_;
};

}  // namespace neumann
