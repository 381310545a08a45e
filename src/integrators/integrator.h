// The entry point every light-transport algorithm shares: render(scene, options) with a common
// sample budget, time budget, cancellation, progress report and statistics.
#pragma once
#include <algorithm>
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include "core/image.h"
#include "core/process_group.h"
#include "scene/scene.h"
#include "scene_file/render_settings.h"

namespace neumann {

struct RenderProgress {
    double fraction = 0;          // of the sample budget, or of the time budget when that ends first
    double elapsed_s = 0;
    double eta_s = 0;
    double samples_per_second = 0;
    int spp_done = 0;
    std::string status;           // the integrator's own words (SPPM: "radius 0.012"), or empty
};

/// A window [x0, x1) x [y0, y1) of the image in pixels; an empty one means the whole image.
struct CropWindow {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool empty() const { return x1 <= x0 || y1 <= y0; }
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
};

/// The pixels a render covers: the crop inside the image, or the whole image.
inline CropWindow render_window(const CropWindow& crop, int width, int height) {
    if (crop.empty()) return {0, 0, width, height};
    return {std::max(crop.x0, 0), std::max(crop.y0, 0), std::min(crop.x1, width), std::min(crop.y1, height)};
}

/// Per-pixel layers besides the image, each the mean over the pixel's camera samples.
struct LayerRequest {
    bool alpha = false;     // 1 where the camera ray hits geometry, 0 where it escapes
    bool albedo = false;    // the first hit's BSDF albedo
    bool normal = false;    // the first hit's world-space shading normal
    bool depth = false;     // distance along the camera ray to the first hit (0 on a miss)
    bool variance = false;  // estimated variance of the pixel's mean over its camera-path samples
    bool any() const { return alpha || albedo || normal || depth || variance; }
};

/// Checkpoints: after a finished pass when every_s seconds have passed since the last one (or
/// since the start), after the last pass, and when Ctrl-C stops the render, the driver hands the
/// render's whole state (what a later render needs to continue it bit for bit) to write.
struct Checkpointing {
    double every_s = 0;  // 0: only at the end and on Ctrl-C
    std::function<void(std::string&& state, int spp_done)> write;
};

struct RenderOptions {
    int spp = 16;                 // samples per pixel to reach (with a time budget: a cap, 0 = none)
    double time_budget_s = 0;     // 0 = none; otherwise stop before a pass would end past it
    uint64_t seed = 1;
    int max_depth = 8;            // scattering events (0 = emitters seen directly)
    SamplerKind sampler = SamplerKind::Sobol;  // of the camera samples (and light subpaths)
    FilterKind filter = FilterKind::Box;       // pixel reconstruction filter
    const std::atomic<bool>* cancel = nullptr;   // checked per pixel; an interrupted pass is dropped
    /// Checked between passes: once set, the render ends after the pass under way (never before
    /// the first one has finished), keeping every finished pass; not a cancellation. The live
    /// preview's stop button sets it.
    const std::atomic<bool>* stop = nullptr;
    int max_pass_spp = 4096;      // largest pass; the image does not depend on it (tests vary it)
    std::function<void(const RenderProgress&)> progress;
    /// Called on the rendering thread after every finished pass (never for one dropped by Ctrl-C),
    /// with a function that develops the image as it stands (the crop window's size): for error
    /// logs and partial images. Developing costs a pass over the film, so call it only when needed.
    std::function<void(const RenderProgress&, const std::function<Image()>& develop)> pass_finished;
    float clamp = 0;              // > 0: every camera-path sample and image splat whose largest RGB
                                  // component exceeds it is scaled down to it (biased; 0 = off)
    CropWindow crop;              // render only this window (the image is its size); empty = all
    LayerRequest layers;          // nothing is allocated for layers not asked for
    const Checkpointing* checkpoint = nullptr;
    /// A state written through checkpoint by the same integrator, scene and settings: the render
    /// continues from it (the caller has checked where it came from; a state that does not fit
    /// is refused with RenderResult::error).
    const std::string* resume = nullptr;
    /// The processes rendering this image together (docs/distributed.md); nullptr: this one alone.
    /// Rank 0's result is the image; the others' results hold only their share of the counters.
    const ProcessGroup* group = nullptr;
};

/// True when options.stop asks the render to end now, with spp_done samples per pixel finished.
inline bool stop_requested(const RenderOptions& o, int spp_done) {
    return o.stop && spp_done > 0 && o.stop->load(std::memory_order_relaxed);
}

/// The options a scene file's settings ask for (integrator and its parameters aside); the app then
/// applies the command line on top.
inline RenderOptions render_options(const RenderSettings& s) {
    RenderOptions o;
    o.spp = s.spp;
    o.seed = s.seed;
    o.max_depth = s.max_depth;
    o.sampler = s.sampler;
    o.filter = s.filter;
    return o;
}

struct RenderResult {
    Image image;                  // linear radiance (of the crop window when there is one)
    std::vector<ImageChannel> layers;  // those of options.layers, named as EXR channels, image-sized
    int spp = 0;                  // samples per pixel completed
    double seconds = 0;           // wall time spent rendering
    uint64_t rays = 0;            // closest-hit and shadow rays traced
    uint64_t samples = 0;         // camera samples (pixels x spp)
    uint64_t invalid_samples = 0; // NaN, infinite or negative estimates rejected before the film
    bool cancelled = false;       // stopped by options.cancel (the image holds the finished passes)
    std::vector<std::string> warnings;  // for the user, one line each: the library prints nothing
    std::string error;            // non-empty: nothing was rendered (a resume state that does not fit)
    /// Counters of the integrator's own (photons traced and stored, ...), for --stats.
    std::vector<std::pair<std::string, double>> extra_stats;
};

class Integrator {
  public:
    virtual ~Integrator() = default;
    virtual RenderResult render(const Scene& scene, const RenderOptions& options) const = 0;
    virtual const char* name() const = 0;
    /// True when the image is a false-colour picture (the cost view's heat map), not radiance:
    /// an 8-bit output then shows it as it is, with no exposure or tone curve.
    virtual bool false_color_image() const { return false; }
};

class ParamSet;

/// The integrator with that name ("path", "light", "bdpt", "ao", "normals", "albedo"), or nullptr;
/// with its declared defaults, or with params checked against its declaration (integrators/registry.h).
std::unique_ptr<Integrator> make_integrator(const std::string& name);
std::unique_ptr<Integrator> make_integrator(const std::string& name, const ParamSet& params);
std::vector<std::string> integrator_names();

}  // namespace neumann
