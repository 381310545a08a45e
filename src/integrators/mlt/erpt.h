// Energy redistribution path tracing (Cline, Talbot & Egbert 2005) in BDPT's primary sample space:
// every pixel sample is a BDPT sample whose energy f is handed to short Metropolis chains of
// small steps, floor(f / (L e_d) + u) of them with L mutations each, every mutation depositing the
// same energy e_d. The chains spread a bright, rare path over its neighbours in path space, and no
// global normalisation is needed: the deposits already carry the energy. docs/mlt.md.
#pragma once
#include "integrators/mlt/markov_chain.h"
#include <vector>
#include "integrators/mlt/pssmlt.h"
#include "integrators/pixel_integrator.h"

namespace neumann {

class ErptIntegrator : public PixelIntegrator {
  public:
    static ParamSpec params();
    explicit ErptIntegrator(const ParamSet& p = ParamSet(params()));
    const char* name() const override { return "erpt"; }
    RenderResult render(const Scene& scene, const RenderOptions& options) const override;
    /// Negative controls only (never reachable from the command line): multiplies each deposit
    /// without changing the number of chains, as a wrong energy bookkeeping would.
    double test_deposit_scale = 1;

  protected:
    Spectrum sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const override;
    void save_state(StateWriter& w) const override;
    bool load_state(StateReader& r) const override;

  private:
    int chain_length_;
    int bootstrap_;
    Perturbation small_;
    SampleWeights weights_;
    // The deposit e_d of the render in progress (one render at a time per object).
    mutable double deposit_ = 0;
    struct alignas(64) Counts { uint64_t proposed = 0, accepted = 0, chains = 0; };
    mutable std::vector<Counts> counts_;  // per thread (integers: their sum is order-free)
};

}  // namespace neumann
