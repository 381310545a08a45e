// Bidirectional path tracing (Veach 1997, ch. 10; pbrt-v3 16.3): a camera subpath and a light
// subpath per pixel sample, joined by every connection strategy (s, t) and combined with power-
// heuristic MIS computed from the forward and reverse area densities stored on the vertices.
// docs/bdpt.md.
#pragma once
#include <memory>
#include <span>
#include <vector>
#include "integrators/params.h"
#include "integrators/path_vertex.h"
#include "integrators/pixel_integrator.h"
#include "integrators/subpath.h"

namespace neumann {

/// Deliberate defects for negative-control tests only (never reachable from the command line).
struct BdptTestHooks : SubpathTestHooks {
    float light_side_mis_power = 0;  // > 0: exponent used for the light half of the MIS ratios
    float splat_scale = 1;           // multiplies every splat (t = 1 contributions)
};

/// MIS weight of strategy (s, t) for the path made of light[0..s) and camera[0..t); `sampled`
/// replaces light[0] (s = 1) or camera[0] (t = 1) when that vertex was resampled by the connection.
/// power is the power heuristic's exponent (1 = balance heuristic).
float mis_weight(const Scene& scene, std::span<const PathVertex> light, std::span<const PathVertex> camera,
                 const PathVertex* sampled, int s, int t, float power = 2, const BdptTestHooks* hooks = nullptr);

/// The weights of every strategy s = 0..n-1 (t = n - s) that could have produced the full path
/// full[0..n) (full[0] on a light, full[n-1] the camera vertex), with every density recomputed from
/// the geometry; they sum to 1 over the strategies that can sample the path (a test of the MIS).
std::vector<float> strategy_weights(const Scene& scene, std::span<const PathVertex> full, float power = 2,
                                    const BdptTestHooks* hooks = nullptr);

/// Unweighted contribution of strategy (s, t); weight receives its MIS weight and raster the film
/// position for t = 1. Zero when the strategy does not apply or the connection is blocked.
/// weighted = false skips the MIS computation (weight = 1). The lens and light points are drawn
/// from `connection` (instantiated for RngStream, PssSampler and MetropolisStream).
template <SampleStream Connection>
Spectrum connect_bdpt(const Scene& scene, std::span<const PathVertex> light, std::span<const PathVertex> camera, int s,
                      int t, Connection& connection, Vec2f& raster, float& weight, uint64_t& rays, const BdptTestHooks* hooks = nullptr,
                      bool weighted = true);

/// One (s, t) strategy's image, weighted by MIS and unweighted (each alone estimates the paths of
/// s + t vertices it can sample).
struct StrategyImage {
    int s = 0, t = 0;
    Image weighted, unweighted;
};

class VcmIntegrator;

class BdptIntegrator : public PixelIntegrator {
  public:
    static ParamSpec params();
    /// The parameters' defaults with weights = full_path.
    static ParamSet full_path_params();
    /// Made without parameters (as tests make their reference): the full-path form, the one the
    /// test hooks and the strategy images act on.
    BdptIntegrator();
    /// weights = recursive (the default of `--integrator bdpt`) renders with VCM's connections and
    /// their recursive weights, merging off: the same estimator at constant cost per vertex.
    explicit BdptIntegrator(const ParamSet& p);
    ~BdptIntegrator() override;
    const char* name() const override { return "bdpt"; }
    /// Also writes write_strategies/s<S>_t<T>_{weighted,unweighted}.exr when that parameter is set.
    RenderResult render(const Scene& scene, const RenderOptions& options) const override;
    /// Renders and returns every strategy's images as well.
    RenderResult render_with_strategies(const Scene& scene, const RenderOptions& options,
                                        std::vector<StrategyImage>& strategies) const;
    BdptTestHooks test_hooks;

  protected:
    Spectrum sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const override;
    std::vector<Film*> extra_splat_films() const override;

  private:
    std::string write_strategies_dir_;  // "" = none
    std::unique_ptr<VcmIntegrator> recursive_;  // weights = recursive: the estimator that renders
    struct StrategyFilms;
    // Set only for the duration of render_with_strategies (one render at a time per object).
    mutable StrategyFilms* strategy_films_ = nullptr;
};

/// Seed of the light-subpath sampler: a stream of its own beside the camera's, keyed by the same
/// (pixel, sample index), so the light path does not depend on the camera path's length.
inline uint64_t light_path_seed(uint64_t seed) { return hash_combine(seed, 0x6c696768747061ull); }

}  // namespace neumann
