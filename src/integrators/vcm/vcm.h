// Vertex connection and merging (Georgiev, Krivanek, Davidovic & Slusallek 2012; the same
// estimator as unified path sampling, Hachisuka, Pantaleoni & Jensen 2012), and bidirectional
// photon mapping as its merging-only mode. Each iteration traces one light subpath per pixel and
// keeps its vertices in a hash grid; then every pixel connects its light path's vertices to the
// camera (light tracing), traces a camera subpath that connects to the lights (next-event
// estimation), to every vertex of its light path (BDPT's connections) and merges with the light
// vertices of all paths within the iteration's radius (density estimation), and weights all of
// them by MIS computed recursively along the subpaths, at constant cost per vertex (the dVCM, dVC
// and dVM quantities of Georgiev's technical report). The radius shrinks as r0 i^((alpha-1)/2), so
// the estimator is consistent. docs/vcm.md.
#pragma once
#include <memory>
#include "integrators/params.h"
#include "integrators/pixel_integrator.h"

namespace neumann {

namespace vc { struct WalkSettings; }

/// Deliberate defects for negative-control tests only (never reachable from the command line).
struct VcmTestHooks {
    float merge_scale = 1;       // multiplies every merged contribution
    bool drop_vm_in_dvc = false; // leaves the merging term out of the dVC recursion (wrong weights)
};

class VcmIntegrator : public PixelIntegrator {
  public:
    /// bpm: merging only (bidirectional photon mapping), whatever the parameters say.
    VcmIntegrator(const ParamSet& params, bool bpm);
    static ParamSpec params();      // vcm's
    static ParamSpec bpm_params();  // bpm's: no technique switches

    RenderResult render(const Scene& scene, const RenderOptions& options) const override;
    const char* name() const override { return bpm_ ? "bpm" : "vcm"; }
    /// Renders and returns the image's two parts as well: what the connections gave (light
    /// tracing, next-event estimation, emitters hit, vertex connections) and what merging gave,
    /// each MIS-weighted, so that they sum to the image.
    RenderResult render_with_techniques(const Scene& scene, const RenderOptions& options, Image& connections,
                                        Image& merging) const;

    VcmTestHooks test_hooks;

  protected:
    Spectrum sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const override;
    void begin_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const override;
    int max_pass_samples() const override { return 1; }
    std::string pass_status() const override;
    std::vector<Film*> extra_splat_films() const override;
    void save_state(StateWriter& w) const override;
    bool load_state(StateReader& r) const override;

  private:
    RenderResult render_image(const Scene& scene, const RenderOptions& options) const;
    vc::WalkSettings walk_settings(const Scene& scene, const RenderOptions& options) const;
    struct State;
    struct TechniqueFilms;
    float radius_, alpha_;
    bool connect_, merge_, bpm_;
    std::string write_techniques_dir_;  // "" = none
    mutable TechniqueFilms* technique_films_ = nullptr;  // during render_with_techniques only
    mutable State* state_ = nullptr;  // the render under way (render() is not re-entrant)
};

}  // namespace neumann
