// Primary sample space MLT (Kelemen, Szirmay-Kalos, Antal & Csonka 2002) over bidirectional path
// tracing: a state is the vector of uniforms one BDPT sample reads (camera raster and lens, camera
// subpath, light subpath, connections), and its value every MIS-weighted strategy's contribution
// together, so the chain spends its mutations where the image is bright. docs/mlt.md.
#pragma once
#include "integrators/mlt/markov_chain.h"

namespace neumann {

/// How a whole BDPT sample is weighted and walked: recursively (Georgiev's partial MIS sums,
/// constant cost per vertex, subpaths ended by Russian roulette on the BSDF's albedo, as bdpt's
/// default) or from every vertex's stored densities (the full-path form: subpaths that run to the
/// maximum depth, every strategy's weight a walk over the path).
enum class SampleWeights { Recursive, FullPath };

/// The `weights` parameter pssmlt and erpt declare, and its value.
ParamDecl sample_weights_param();
SampleWeights read_sample_weights(const ParamSet& p);

/// The value of a state that is a whole BDPT sample (pssmlt's and erpt's): every strategy's
/// MIS-weighted contribution, those of light tracing (t = 1) where they land, the others at the
/// state's raster position.
void evaluate_bdpt_sample(const Scene& scene, int max_depth, MetropolisStreams& streams, PathSample& out,
                          uint64_t& rays, SampleWeights weights = SampleWeights::Recursive);

class PssmltIntegrator : public MarkovChainIntegrator {
  public:
    static ParamSpec params();
    explicit PssmltIntegrator(const ParamSet& p = ParamSet(params()));
    const char* name() const override { return "pssmlt"; }

  protected:
    int target_count(const RenderOptions&) const override { return 1; }
    void evaluate(const Scene& scene, const RenderOptions& options, int k, MetropolisStreams& streams, PathSample& out,
                  uint64_t& rays) const override;

  private:
    SampleWeights weights_;
};

}  // namespace neumann
