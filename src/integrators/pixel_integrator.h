// Shared driver for integrators that estimate each pixel from camera paths: progressive passes
// over tiles on the task pool, with every sample keyed by (seed, pixel, sample index) so the image
// is identical for any thread count and any pass schedule.
#pragma once
#include "core/state_io.h"
#include "integrators/integrator.h"

namespace neumann {

class Film;
class PixelFilter;
class SplatRecorder;

/// Per-thread counters, padded to avoid false sharing.
struct alignas(64) PathCounters {
    uint64_t rays = 0;
    uint64_t invalid = 0;
};

/// What one pixel sample may touch besides its own sampler: the splat recorder of its tile (splats
/// develop divided by the samples per pixel done) and the settings of the render.
struct PixelContext {
    const Scene& scene;
    const RenderOptions& options;
    const PixelFilter& filter;
    SplatRecorder& splats;
    PathCounters& counters;
    int sampler_spp;   // the samples per pixel the pixel sampler was built for
    /// The sample's values of the integrator's own layers (sample_layer_names()), zeroed before
    /// each sample; nullptr when it declares none.
    double* sample_layers = nullptr;
};

/// One pass of the driver: samples [first_sample, first_sample + samples) of every pixel.
struct PassInfo {
    int index = 0;          // 0, 1, 2, ... in the order the passes run
    int first_sample = 0;
    int samples = 0;
};

class PixelIntegrator : public Integrator {
  public:
    RenderResult render(const Scene& scene, const RenderOptions& options) const override;

    /// What splats of light paths (light tracing, BDPT's t = 1) are divided by when a film is
    /// developed: the samples per pixel, times the fraction of the image that the crop covers.
    static double light_splat_samples(const Scene& scene, const RenderOptions& options, int spp);

  protected:
    /// The estimate for sample `index` of pixel (x, y), the sampler already positioned there; splats
    /// to other pixels go to ctx.splats. CameraPathIntegrator and LightPathIntegrator below give the
    /// two usual shapes of this work.
    virtual Spectrum sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const = 0;

    /// Called before each pass's pixel work, on the calling thread: the place for work a pass
    /// shares between its pixels (tracing photons, building a point structure). The default does
    /// nothing, as camera-path integrators need nothing there.
    virtual void begin_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const;
    /// Called after a pass has finished and its splats are on the film (never for a pass dropped by
    /// Ctrl-C): the place to update per-pixel statistics such as a progressive radius. The default
    /// does nothing.
    virtual void end_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const;

    /// The most samples per pixel one pass may take. Iteration-based integrators (the photon
    /// family, VCM) return 1: a pass is then one iteration, with its own begin_pass and end_pass.
    virtual int max_pass_samples() const { return 4096; }

    /// Names (EXR channels) of per-sample values the integrator writes to ctx.sample_layers in
    /// sample_pixel; each becomes a layer of the result, the mean over the pixel's samples. The
    /// default declares none.
    virtual std::vector<std::string> sample_layer_names() const { return {}; }

    /// A few words for the progress line after each pass (SPPM: the current radius); empty: none.
    virtual std::string pass_status() const { return {}; }

    /// Extra films that splats may target (SplatRecorder::add's target i + 1 is films[i]); they are
    /// filled in the same fixed order as the image. Asked once per render.
    virtual std::vector<Film*> extra_splat_films() const { return {}; }

    /// What the integrator keeps across passes besides the films (SPPM's per-pixel statistics),
    /// for checkpoints; called between passes. load_state restores it before the first pass of a
    /// resumed render and returns false when the state does not fit. The defaults keep nothing.
    /// Adds to a developed image what the integrator keeps outside the films (SPPM's photon
    /// density per pixel): for the final image and for every image pass_finished develops.
    virtual void complete_image(Image&) const {}

    virtual void save_state(StateWriter&) const {}
    virtual bool load_state(StateReader&) const { return true; }

    /// A distributed render (docs/distributed.md): what the integrator keeps per pixel outside
    /// the films (SPPM's statistics) for the film rectangle [x0, x1) x [y0, y1), written by the
    /// rank that rendered those pixels and read by rank 0 before complete_image. load_pixel_state
    /// returns false when the state does not fit. The defaults keep nothing.
    virtual void save_pixel_state(StateWriter&, int /*x0*/, int /*y0*/, int /*x1*/, int /*y1*/) const {}
    virtual bool load_pixel_state(StateReader&, int /*x0*/, int /*y0*/, int /*x1*/, int /*y1*/) const { return true; }
};

/// Integrators that estimate each pixel from camera paths (path, ao, normals, albedo): the driver's
/// work is a camera ray through a filter-distributed point of the pixel, handed to Li.
class CameraPathIntegrator : public PixelIntegrator {
  protected:
    Spectrum sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const final;
    /// Radiance estimate along a camera ray (not yet divided by anything: one sample).
    virtual Spectrum Li(const Scene& scene, const Ray& ray, Sampler& sampler, const RenderOptions& options,
                        PathCounters& counters) const = 0;
};

/// Integrators that trace paths from the lights and splat what reaches the camera (light
/// tracing): each pass traces as many light paths per sample index as the window has pixels,
/// numbered 0..N-1, so the film's division of splats by the samples per pixel is the 1/N of the
/// estimator. The driver's tiles only schedule them; the paths know nothing of pixels.
class LightPathIntegrator : public PixelIntegrator {
  protected:
    Spectrum sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const final;
    /// Traces light path `path` of sample index `index`, the sampler positioned on that key, and
    /// splats into ctx.splats.
    virtual void trace_light_path(uint64_t path, int index, Sampler& sampler, PixelContext& ctx) const = 0;
};

/// Power heuristic with exponent 2 for two strategies (Veach 1997, eq. 9.13).
inline float power_heuristic(float pdf_a, float pdf_b) {
    float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
    if (std::isinf(a)) return 1;
    return a + b > 0 ? a / (a + b) : 0;
}

}  // namespace neumann
