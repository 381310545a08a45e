#include "integrators/vcm/vcm.h"

#include <chrono>
#include <filesystem>
#include <cmath>
#include <fmt/format.h>

#include "core/parallel.h"
#include "film/film.h"
#include "film/filter.h"
#include "film/io/image_io.h"
#include "integrators/direct_light.h"
#include "integrators/photon/photon.h"
#include "integrators/photon/sppm.h"
#include "integrators/sample_streams.h"
#include "integrators/splat_recorder.h"
#include "integrators/subpath.h"
#include "integrators/vcm/vertex_connection.h"
#include "range_search/hash_grid.h"

namespace neumann {

namespace vc {

LightDensities light_densities(const Scene& scene, int li, const Vec3f& p_light, const Vec3f& n_light,
                               const Vec3f& receiver, const Vec3f& wi, float dist2) {
    LightDensities d;
    const Light& light = scene.lights[size_t(li)];
    d.delta = is_delta_light(light);
    float pos = 0, dir = 0;
    if (is_infinite_light(light)) {
        pdf_Le(light, Ray{receiver + wi, -wi}, -wi, pos, dir);
        d.direct_w = d.delta ? 1.0f : pdf_Li(light, receiver, wi, {}, {});
        d.emission_w = pos * dir;
        return d;
    }
    pdf_Le(light, Ray{p_light, -wi}, n_light, pos, dir);
    d.emission_w = pos * dir;
    if (n_light == Vec3f(0)) {  // point and spot lights
        d.direct_w = dist2;
    } else {
        d.cos_light = std::abs(dot(n_light, wi));
        d.direct_w = d.cos_light > 0 ? pos * dist2 / d.cos_light : 0;
    }
    return d;
}

}  // namespace vc

using vc::LightVertex;
using vc::mis;
using vc::mul;

struct VcmIntegrator::State {
    CropWindow window;
    int64_t light_paths = 0;             // per iteration: one per window pixel
    // The light vertices of the iteration, chunk by chunk (path by path within a chunk), kept from
    // one iteration to the next so that their memory is reused, not allocated anew.
    std::vector<std::vector<LightVertex>> chunk_vertices;
    std::vector<uint32_t> path_first, path_count;  // path i's vertices in its chunk's vector
    std::vector<const LightVertex*> merge_vertices;  // merging: every vertex, by the grid's indices
    // What merging reads of each vertex, in the grid's slot order (HashGrid::for_each_slot_in_radius):
    // a query's candidates then lie side by side in memory instead of across the whole iteration's
    // 176-byte vertices, whose cache misses took a fifth of bpm's time.
    struct MergeRecord {
        Vec3f wo, ng;
        Spectrum beta;
        vc::PartialMis mis;
        float cont;
        int segments;
    };
    std::vector<MergeRecord> merge_records;
    std::vector<Vec3f> positions;
    static constexpr int64_t paths_per_chunk = 1024;
    HashGrid grid;
    float radius = 0;
    float mis_vm = 0, mis_vc = 0;        // Mis(eta) and Mis(1 / eta), eta = pi r^2 N (0 when off)
    float vm_normalization = 0;          // 1 / (pi r^2 N)
    uint64_t light_rays = 0;
    double build_ms = 0;
    int iterations = 0;
    float r0 = 0;
};

ParamSpec VcmIntegrator::bpm_params() {
    return {float_param("radius", 0, 0, infinity,
                        "initial merging radius in scene units (0 = two pixel widths at the camera's look-at distance)"),
            float_param("alpha", 0.75f, 1e-3f, 1, "radius reduction: r_i = r_0 i^((alpha - 1) / 2); 1 keeps it fixed"),
            string_param("write_techniques", "", "folder to write connections.exr and merging.exr into, the image's two parts (\"\" = none)")};
}

// The image's parts by technique: splat targets 1 (camera-side connections, at the pixel), 2 (light
// tracing, where it lands) and 3 (merging, at the pixel).
struct VcmIntegrator::TechniqueFilms {
    Film camera_side, light_tracing, merging;
    TechniqueFilms(int w, int h) : camera_side(w, h), light_tracing(w, h), merging(w, h) {}
};

std::vector<Film*> VcmIntegrator::extra_splat_films() const {
    if (!technique_films_) return {};
    return {&technique_films_->camera_side, &technique_films_->light_tracing, &technique_films_->merging};
}

ParamSpec VcmIntegrator::params() {
    ParamSpec p = bpm_params();
    p.push_back(bool_param("connections", true, "vertex connections (BDPT's techniques, light tracing, next-event estimation)"));
    p.push_back(bool_param("merging", true, "vertex merging (density estimation at every camera vertex)"));
    return p;
}

VcmIntegrator::VcmIntegrator(const ParamSet& p, bool bpm)
    : radius_(p.get_float("radius")), alpha_(p.get_float("alpha")),
      connect_(bpm ? false : p.get_bool("connections")), merge_(bpm ? true : p.get_bool("merging")), bpm_(bpm),
      write_techniques_dir_(p.get_string("write_techniques")) {}

RenderResult VcmIntegrator::render_with_techniques(const Scene& scene, const RenderOptions& options, Image& connections,
                                                   Image& merging) const {
    const CropWindow window = render_window(options.crop, scene.camera.width(), scene.camera.height());
    TechniqueFilms films(window.width(), window.height());
    technique_films_ = &films;
    RenderOptions plain = options;
    RenderResult r = render_image(scene, plain);
    technique_films_ = nullptr;
    const double spp = std::max(r.spp, 1);
    connections = films.camera_side.develop(spp);
    const Image lt = films.light_tracing.develop(light_splat_samples(scene, options, std::max(r.spp, 1)));
    for (size_t i = 0; i < connections.pixels.size(); ++i) connections.pixels[i] += lt.pixels[i];
    merging = films.merging.develop(spp);
    return r;
}

RenderResult VcmIntegrator::render(const Scene& scene, const RenderOptions& options) const {
    if (write_techniques_dir_.empty()) return render_image(scene, options);
    Image connections, merging;
    RenderResult r = render_with_techniques(scene, options, connections, merging);
    if (!writes_results(options.group)) return r;  // a distributed render: rank 0 has the images
    std::error_code ec;
    std::filesystem::create_directories(write_techniques_dir_, ec);
    std::string err;
    if (!write_image(write_techniques_dir_ + "/connections.exr", connections, err) ||
        !write_image(write_techniques_dir_ + "/merging.exr", merging, err))
        r.warnings.push_back(err);
    return r;
}

RenderResult VcmIntegrator::render_image(const Scene& scene, const RenderOptions& options) const {
    State st;
    st.window = render_window(options.crop, scene.camera.width(), scene.camera.height());
    st.light_paths = int64_t(st.window.width()) * st.window.height();
    st.r0 = radius_ > 0 ? radius_ : auto_photon_radius(scene);
    state_ = &st;
    RenderResult r = PixelIntegrator::render(scene, options);
    state_ = nullptr;
    r.rays += st.light_rays;
    r.extra_stats = {{"iterations", double(st.iterations)},
                     {"light_paths", double(st.light_paths) * st.iterations},
                     {"range_search_build_ms", st.build_ms},
                     {"final_radius", double(st.radius)}};
    return r;
}

void VcmIntegrator::begin_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const {
    State& st = *state_;
    const int iteration = pass.first_sample;
    st.radius = st.r0 * std::pow(float(iteration + 1), 0.5f * (alpha_ - 1));
    const float eta = pi * st.radius * st.radius * float(st.light_paths);
    st.mis_vm = merge_ ? mis(eta) : 0;
    st.mis_vc = connect_ ? mis(1 / eta) : 0;
    st.vm_normalization = 1 / eta;
    const vc::WalkSettings ws = walk_settings(scene, options);

    // Light subpaths, in chunks traced in parallel; path i lies in chunk i / paths_per_chunk.
    const int64_t per_chunk = State::paths_per_chunk;
    const int64_t chunks = (st.light_paths + per_chunk - 1) / per_chunk;
    st.chunk_vertices.resize(size_t(chunks));
    st.path_first.assign(size_t(st.light_paths), 0);
    st.path_count.assign(size_t(st.light_paths), 0);
    std::vector<uint64_t> chunk_rays(size_t(chunks), 0);
    parallel_for(0, chunks, [&](int64_t c) {
        std::vector<LightVertex>& out = st.chunk_vertices[size_t(c)];
        out.clear();
        if (options.cancel && options.cancel->load(std::memory_order_relaxed)) return;
        uint64_t& rays = chunk_rays[size_t(c)];
        const int64_t end = std::min(st.light_paths, (c + 1) * per_chunk);
        for (int64_t path = c * per_chunk; path < end; ++path) {
            const size_t before = out.size();
            RngStream rng{Pcg32::stream(hash_combine(options.seed, 0x76636d6c69676874ull), uint64_t(uint32_t(iteration)),
                                        uint64_t(path))};
            vc::trace_light_path(scene, ws, rng, out, rays);
            st.path_first[size_t(path)] = uint32_t(before);
            st.path_count[size_t(path)] = uint32_t(out.size() - before);
        }
    });
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
        // The driver drops this pass; leave no light paths behind.
        st.path_count.assign(size_t(st.light_paths), 0);
        st.merge_vertices.clear();
        return;
    }
    for (uint64_t r : chunk_rays) st.light_rays += r;
    st.merge_vertices.clear();
    if (merge_) {
        // The grid's index i is the i-th vertex in path order.
        std::vector<size_t> first(size_t(chunks) + 1, 0);
        for (int64_t c = 0; c < chunks; ++c) first[size_t(c) + 1] = first[size_t(c)] + st.chunk_vertices[size_t(c)].size();
        st.merge_vertices.resize(first.back());
        st.positions.resize(first.back());
        parallel_for(0, chunks, [&](int64_t c) {
            const std::vector<LightVertex>& v = st.chunk_vertices[size_t(c)];
            for (size_t j = 0; j < v.size(); ++j) {
                st.merge_vertices[first[size_t(c)] + j] = &v[j];
                st.positions[first[size_t(c)] + j] = v[j].hit.p;
            }
        });
        const auto t0 = std::chrono::steady_clock::now();
        st.grid.build(st.positions, st.radius);
        st.merge_records.resize(st.grid.size());
        parallel_for(0, int64_t(st.grid.size()), [&](int64_t slot) {
            const LightVertex& v = *st.merge_vertices[st.grid.point_index(size_t(slot))];
            st.merge_records[size_t(slot)] = {v.wo, v.hit.ng, v.beta, v.mis, v.cont, v.segments};
        }, 4096);
        st.build_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    ++st.iterations;  // counted when begun; a dropped last pass is not in the image nor in spp
}

vc::WalkSettings VcmIntegrator::walk_settings(const Scene& scene, const RenderOptions& options) const {
    vc::WalkSettings ws;
    ws.max_segments = options.max_depth + 1;
    ws.mis_vm = state_->mis_vm;
    ws.mis_vc = state_->mis_vc;
    ws.connect = connect_;
    ws.drop_vm = test_hooks.drop_vm_in_dvc;
    ws.n_light = float(state_->light_paths);
    ws.pixels = float(scene.camera.width()) * float(scene.camera.height());
    return ws;
}

Spectrum VcmIntegrator::sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const {
    const State& st = *state_;
    const Scene& scene = ctx.scene;
    const vc::WalkSettings ws = walk_settings(scene, ctx.options);
    const uint64_t path = uint64_t(y - st.window.y0) * uint64_t(st.window.width()) + uint64_t(x - st.window.x0);
    const LightVertex* lv_begin = st.chunk_vertices[size_t(int64_t(path) / State::paths_per_chunk)].data() + st.path_first[size_t(path)];
    const LightVertex* lv_end = lv_begin + st.path_count[size_t(path)];
    RngStream rng{Pcg32::stream(hash_combine(ctx.options.seed, 0x76636d63616d6572ull), path, uint64_t(uint32_t(index)))};

    // ---- light tracing: the light path's vertices joined to the lens (t = 1)
    if (connect_)
        vc::connect_to_lens(scene, ws, lv_begin, lv_end, rng, [&](Vec2f raster, const Spectrum& L) {
            ctx.splats.add(raster, L);
            if (technique_films_) ctx.splats.add(raster, L, 2);
        }, ctx.counters.rays);

    // ---- the camera subpath: connections and merging with the light vertices of every path
    // within the radius
    const Vec2f offset = ctx.filter.sample_offset(sampler.get_pixel_2d());
    const Vec2f lens = sampler.get_2d();
    const Ray ray = scene.camera.generate_ray({float(x) + 0.5f + offset.x, float(y) + 0.5f + offset.y}, lens);
    ++ctx.counters.rays;
    const float merge_scale = st.vm_normalization * test_hooks.merge_scale;
    auto merge = [&](const SurfaceHit& hit, const SurfaceBsdf& bsdf, const Vec3f& wo, int segments,
                     const vc::PartialMis& m, float cont, const Spectrum& beta) -> Spectrum {
        if (!merge_ || st.merge_vertices.empty()) return {};
        const float r2 = st.radius * st.radius;
        Spectrum sum(0.0f);
        st.grid.for_each_slot_in_radius(hit.p, [&](uint32_t slot, float d2) {
            if (d2 > r2) return;
            const State::MergeRecord& v = st.merge_records[slot];
            if (segments + v.segments > ws.max_segments) return;
            const Vec3f wi = merge_direction(bsdf, v.wo, v.ng);
            const Spectrum f = merge_f(bsdf, wo, wi);
            if (f.is_black()) return;
            const float cam_dir = bsdf.pdf(wo, wi, Transport::Radiance) * cont;
            const float cam_rev = bsdf.pdf(wi, wo, Transport::Importance) * v.cont;
            sum += f * v.beta * vc::merge_weight(v.mis, m, cam_dir, cam_rev, ws);
        });
        return beta * sum * merge_scale;
    };
    Spectrum L_merged;  // merging's share of L (the rest is the connections')
    const Spectrum L = vc::camera_walk(scene, ws, ray, sampler, rng, lv_begin, lv_end, merge, ctx.counters.rays,
                                       technique_films_ ? &L_merged : nullptr);
    if (technique_films_) {
        const Vec2f centre{float(x) + 0.5f, float(y) + 0.5f};
        ctx.splats.add(centre, L - L_merged, 1);
        ctx.splats.add(centre, L_merged, 3);
    }
    return L;
}

// The light vertices and the grid are made anew every iteration from (seed, iteration): only the
// counters carry over.
void VcmIntegrator::save_state(StateWriter& w) const {
    w.tag(bpm_ ? "bpm" : "vcm");
    w.put(connect_);
    w.put(merge_);
    w.put(int32_t(state_->iterations));
    w.put(state_->light_rays);
    w.put(state_->build_ms);
}

bool VcmIntegrator::load_state(StateReader& r) const {
    if (!r.expect(bpm_ ? "bpm" : "vcm") || r.get<bool>() != connect_ || r.get<bool>() != merge_) return false;
    state_->iterations = r.get<int32_t>();
    state_->light_rays = r.get<uint64_t>();
    state_->build_ms = r.get<double>();
    return r.ok();
}

std::string VcmIntegrator::pass_status() const {
    return state_ ? fmt::format("iteration {}, radius {:.3g}", state_->iterations, state_->radius) : std::string();
}

}  // namespace neumann
