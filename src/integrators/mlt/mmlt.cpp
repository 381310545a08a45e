#include "integrators/mlt/mmlt.h"

#include "integrators/bdpt.h"

namespace neumann {

ParamSpec MmltIntegrator::params() { return markov_chain_params(); }

MmltIntegrator::MmltIntegrator(const ParamSet& p) : MarkovChainIntegrator(read_chain_settings(p)) {}

void MmltIntegrator::evaluate(const Scene& scene, const RenderOptions&, int depth, MetropolisStreams& streams,
                              PathSample& out, uint64_t& rays) const {
    thread_local std::vector<PathVertex> cam_buf, light_buf;
    if (cam_buf.size() < size_t(depth + 2)) cam_buf.resize(size_t(depth + 2));
    if (light_buf.size() < size_t(depth + 2)) light_buf.resize(size_t(depth + 2));
    // The strategies BDPT has for depth + 2 vertices: s = 0 .. depth + 1 (t >= 1), without s = t = 1.
    const int strategies = depth == 0 ? 1 : depth + 2;
    const int s = std::min(int(streams.connection.get_1d() * float(strategies)), strategies - 1);
    const int t = depth + 2 - s;
    Vec2f raster;
    const Ray ray = primary_camera_ray(scene, streams.camera, raster);
    if (generate_camera_subpath(scene, ray, streams.camera, t, cam_buf.data(), rays) != t) return;
    if (s > 0 && generate_light_subpath(scene, streams.light, s, light_buf.data(), rays) != s) return;
    const std::span<const PathVertex> cam(cam_buf.data(), size_t(t)), lig(light_buf.data(), size_t(s));
    Vec2f splat_at;
    float w = 0;
    const Spectrum c = connect_bdpt(scene, lig, cam, s, t, streams.connection, splat_at, w, rays);
    if (c.is_black() || w <= 0) return;
    // One strategy chosen of `strategies`: its weighted contribution over the choice's probability.
    const Spectrum cw = c * (w * float(test_hooks.drop_strategy_count ? 1 : strategies));
    if (!cw.is_valid()) { out.f = std::numeric_limits<float>::quiet_NaN(); return; }
    out.add(t == 1 ? splat_at : raster, cw);
}

}  // namespace neumann
