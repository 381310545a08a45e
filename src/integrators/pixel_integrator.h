// Shared driver for integrators that estimate each pixel from camera paths: progressive passes
// over tiles on the task pool, with every sample keyed by (seed, pixel, sample index) so the image
// is identical for any thread count and any pass schedule.
#pragma once
#include "integrators/integrator.h"

namespace neumann {

/// Per-thread counters, padded to avoid false sharing.
struct alignas(64) PathCounters {
    uint64_t rays = 0;
    uint64_t invalid = 0;
};

class PixelIntegrator : public Integrator {
  public:
    RenderResult render(const Scene& scene, const RenderOptions& options) const override;

  protected:
    /// Radiance estimate along a camera ray (not yet divided by anything: one sample).
    virtual Spectrum Li(const Scene& scene, const Ray& ray, Sampler& sampler, const RenderOptions& options,
                        PathCounters& counters) const = 0;
};

/// Power heuristic with exponent 2 for two strategies (Veach 1997, eq. 9.13).
inline float power_heuristic(float pdf_a, float pdf_b) {
    float a = pdf_a * pdf_a, b = pdf_b * pdf_b;
    if (std::isinf(a)) return 1;
    return a + b > 0 ? a / (a + b) : 0;
}

}  // namespace neumann
