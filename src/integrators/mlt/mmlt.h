// Multiplexed MLT (Hachisuka, Kaplanyan & Dachsbacher 2014): the chains of one path length each,
// and the state's first connection number picks the BDPT strategy (s, t) too, so one state is one
// connection, weighted by its MIS weight times the number of strategies. Each path length has its
// own normalisation b_d and its own chains, as many as b_d calls for. docs/mlt.md.
#pragma once
#include "integrators/mlt/markov_chain.h"

namespace neumann {

class MmltIntegrator : public MarkovChainIntegrator {
  public:
    static ParamSpec params();
    explicit MmltIntegrator(const ParamSet& p = ParamSet(params()));
    const char* name() const override { return "mmlt"; }

  protected:
    /// One target per path length: scattering events 0..max_depth.
    int target_count(const RenderOptions& options) const override { return std::max(0, options.max_depth) + 1; }
    void evaluate(const Scene& scene, const RenderOptions& options, int depth, MetropolisStreams& streams,
                  PathSample& out, uint64_t& rays) const override;
};

}  // namespace neumann
