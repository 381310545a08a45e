// Progressive photon mapping (Hachisuka, Ogaki & Jensen 2008) and stochastic progressive photon
// mapping (Hachisuka & Jensen 2009): each iteration traces a batch of photons, and every pixel's
// visible point gathers those within the pixel's radius, which shrinks by alpha as photons
// accumulate. SPPM traces a new camera path per pixel every iteration (antialiasing, glossy
// surfaces and depth of field converge); PPM keeps the first iteration's camera paths, so each
// pixel has one fixed hit point. Both are consistent: the bias of the density estimate vanishes as
// the radii shrink. docs/photon_mapping.md.
#pragma once
#include <memory>
#include "integrators/params.h"
#include "integrators/pixel_integrator.h"

namespace neumann {

/// Deliberate defects for negative-control tests only (never reachable from the command line).
struct PhotonTestHooks {
    float area_exponent = 2;        // the estimate divides by pi r^area_exponent
    double photon_count_scale = 1;  // ... and by the light paths traced times this
};

class SppmIntegrator : public PixelIntegrator {
  public:
    /// fixed_hit_points: PPM (one camera path per pixel, replayed every iteration).
    SppmIntegrator(const ParamSet& params, bool fixed_hit_points);
    static ParamSpec params();

    RenderResult render(const Scene& scene, const RenderOptions& options) const override;
    const char* name() const override { return fixed_ ? "ppm" : "sppm"; }

    PhotonTestHooks test_hooks;

  protected:
    Spectrum sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const override;
    void begin_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const override;
    void end_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const override;
    int max_pass_samples() const override { return 1; }
    std::string pass_status() const override;
    void complete_image(Image& image) const override;
    void save_state(StateWriter& w) const override;
    bool load_state(StateReader& r) const override;
    void save_pixel_state(StateWriter& w, int x0, int y0, int x1, int y1) const override;
    bool load_pixel_state(StateReader& r, int x0, int y0, int x1, int y1) const override;

  private:
    struct State;
    int64_t photons_;  // per iteration; 0 = the image's pixel count
    float radius_;     // initial radius; 0 = auto
    float alpha_;
    bool fixed_;
    // The state of the render under way (render() is not re-entrant per integrator object).
    mutable State* state_ = nullptr;
};

/// The initial radius when none is given: twice the width of a pixel at the distance of the
/// camera's look-at point (the footprint of two pixels there).
float auto_photon_radius(const Scene& scene);

}  // namespace neumann
