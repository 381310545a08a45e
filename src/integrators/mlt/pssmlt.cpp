#include "integrators/mlt/pssmlt.h"

#include "integrators/bdpt.h"
#include "integrators/vcm/vertex_connection.h"

namespace neumann {

ParamDecl sample_weights_param() {
    return string_param("weights", "recursive",
                        "MIS weights of each BDPT sample: recursive (Georgiev's partial sums, constant cost per vertex, "
                        "Russian roulette) or full_path (from every vertex's densities, subpaths to the maximum depth)",
                        {"recursive", "full_path"});
}

SampleWeights read_sample_weights(const ParamSet& p) {
    return p.get_string("weights") == "full_path" ? SampleWeights::FullPath : SampleWeights::Recursive;
}

ParamSpec PssmltIntegrator::params() {
    ParamSpec p = markov_chain_params();
    p.push_back(sample_weights_param());
    return p;
}

PssmltIntegrator::PssmltIntegrator(const ParamSet& p)
    : MarkovChainIntegrator(read_chain_settings(p)), weights_(read_sample_weights(p)) {}

void PssmltIntegrator::evaluate(const Scene& scene, const RenderOptions& options, int, MetropolisStreams& streams,
                                PathSample& out, uint64_t& rays) const {
    evaluate_bdpt_sample(scene, std::max(0, options.max_depth), streams, out, rays, weights_);
}

namespace {

// The recursive form: vertex connection without merging on the chain's streams, one light subpath
// and one camera subpath per sample, as bdpt's default traces them per pixel sample.
void evaluate_recursive(const Scene& scene, int max_depth, MetropolisStreams& streams, PathSample& out,
                        uint64_t& rays) {
    thread_local std::vector<vc::LightVertex> light;
    light.clear();
    vc::WalkSettings ws;
    ws.max_segments = max_depth + 1;
    ws.pixels = ws.n_light = float(scene.camera.width()) * float(scene.camera.height());
    vc::trace_light_path(scene, ws, streams.light, light, rays);
    bool valid = true;
    const vc::LightVertex* begin = light.data();
    const vc::LightVertex* end = begin + light.size();
    vc::connect_to_lens(scene, ws, begin, end, streams.connection, [&](Vec2f raster, const Spectrum& L) {
        if (!L.is_valid()) valid = false;
        else out.add(raster, L);
    }, rays);
    Vec2f raster;
    const Ray ray = primary_camera_ray(scene, streams.camera, raster);
    ++rays;
    const Spectrum L = vc::camera_walk(scene, ws, ray, streams.camera, streams.connection, begin, end, vc::NoMerging{}, rays);
    if (!valid || !L.is_valid()) { out.f = std::numeric_limits<float>::quiet_NaN(); return; }
    if (!L.is_black()) out.add(raster, L);
}

}  // namespace

void evaluate_bdpt_sample(const Scene& scene, int max_depth, MetropolisStreams& streams, PathSample& out,
                          uint64_t& rays, SampleWeights weights) {
    if (weights == SampleWeights::Recursive) return evaluate_recursive(scene, max_depth, streams, out, rays);
    thread_local std::vector<PathVertex> cam_buf, light_buf;
    if (cam_buf.size() < size_t(max_depth + 2)) cam_buf.resize(size_t(max_depth + 2));
    if (light_buf.size() < size_t(max_depth + 1)) light_buf.resize(size_t(max_depth + 1));
    Vec2f raster;
    const Ray ray = primary_camera_ray(scene, streams.camera, raster);
    const int nc = generate_camera_subpath(scene, ray, streams.camera, max_depth + 2, cam_buf.data(), rays);
    const int nl = generate_light_subpath(scene, streams.light, max_depth + 1, light_buf.data(), rays);
    const std::span<const PathVertex> cam(cam_buf.data(), size_t(nc)), lig(light_buf.data(), size_t(nl));
    // Every strategy of the BDPT sample, in BDPT's order (so the connection numbers are read in
    // the same order): the light-tracing ones (t = 1) where they land, the rest at the raster.
    Spectrum at_raster;
    for (int t = 1; t <= nc; ++t)
        for (int s = 0; s <= nl; ++s) {
            const int depth = s + t - 2;
            if ((s == 1 && t == 1) || depth < 0 || depth > max_depth) continue;
            Vec2f splat_at;
            float w = 0;
            const Spectrum c = connect_bdpt(scene, lig, cam, s, t, streams.connection, splat_at, w, rays);
            if (c.is_black() || w <= 0) continue;
            const Spectrum cw = c * w;
            if (!cw.is_valid()) { out.f = std::numeric_limits<float>::quiet_NaN(); return; }
            if (t == 1) out.add(splat_at, cw);
            else at_raster += cw;
        }
    if (!at_raster.is_black()) out.add(raster, at_raster);
}

}  // namespace neumann
