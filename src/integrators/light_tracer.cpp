// Light tracing: one light subpath per (pass, index), each vertex connected to the lens (eq. 13
// of docs/bdpt.md, unweighted) and splatted.
#include "integrators/light_tracer.h"

#include "integrators/splat_recorder.h"

namespace neumann {

void LightTracerIntegrator::trace_light_path(uint64_t path, int index, Sampler& sampler, PixelContext& ctx) const {
    const Scene& scene = ctx.scene;
    const int max_depth = std::max(0, ctx.options.max_depth);
    thread_local std::vector<PathVertex> light_buf;
    if (light_buf.size() < size_t(max_depth + 1)) light_buf.resize(size_t(max_depth + 1));
    // The light path is keyed by (seed, path, sample index): the sampler is positioned on that key.
    const int nl = generate_light_subpath(scene, sampler, max_depth + 1, light_buf.data(), ctx.counters.rays, &test_hooks);
    // Lens points come from a stream of their own, keyed by the same (path, sample index).
    RngStream connection{Pcg32::stream(hash_combine(ctx.options.seed, 0x6c74636f6e6eull), path, uint64_t(uint32_t(index)))};
    for (int s = 2; s <= nl; ++s) {
        const PathVertex& qs = light_buf[size_t(s - 1)];
        if (!qs.connectible()) continue;  // no lens point drawn for it
        Vec2f raster;
        PathVertex lens;
        Vec2f u = connection.get_2d();
        Spectrum c = connect_to_camera(scene, qs, u, lens, raster, ctx.counters.rays, &test_hooks);
        if (c.is_black()) continue;
        if (!c.is_valid()) { ++ctx.counters.invalid; continue; }
        ctx.splats.add(raster, c * test_hooks.splat_scale);
    }
}

}  // namespace neumann
