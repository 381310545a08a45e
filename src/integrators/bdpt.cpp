// Bidirectional path tracing: the four kinds of connection (s = 0, s = 1, t = 1, s, t >= 2) on
// the subpaths of subpath.h, and the MIS weight walk over stored densities (Veach 1997, 10.2-10.4;
// pbrt-v3 16.3.2-16.3.4). Equation numbers refer to docs/bdpt.md.
#include "integrators/bdpt.h"

#include <filesystem>

#include "film/film.h"
#include "film/filter.h"
#include "film/io/image_io.h"
#include "integrators/direct_light.h"
#include "integrators/splat_recorder.h"
#include "integrators/vcm/vcm.h"
#include "samplers/metropolis_sampler.h"
#include "samplers/pss_sampler.h"

namespace neumann {

float mis_weight(const Scene& scene, std::span<const PathVertex> light, std::span<const PathVertex> camera,
                 const PathVertex* sampled, int s, int t, float power, const BdptTestHooks* hooks) {
    if (s + t == 2) return 1;
    // Local copies of the three numbers per vertex the walk reads, updated for this strategy.
    thread_local std::vector<float> pdfs;
    thread_local std::vector<char> deltas;
    pdfs.resize(size_t(2 * (s + t)));
    deltas.resize(size_t(s + t));
    float *lf = pdfs.data(), *lr = lf + s, *cf = lr + s, *cr = cf + t;
    char *ld = deltas.data(), *cd = ld + s;
    auto light_v = [&](int i) -> const PathVertex& { return (i == 0 && s == 1 && sampled) ? *sampled : light[size_t(i)]; };
    auto camera_v = [&](int i) -> const PathVertex& { return (i == 0 && t == 1 && sampled) ? *sampled : camera[size_t(i)]; };
    for (int i = 0; i < s; ++i) { lf[i] = light_v(i).pdf_fwd; lr[i] = light_v(i).pdf_rev; ld[i] = light_v(i).delta; }
    for (int i = 0; i < t; ++i) { cf[i] = camera_v(i).pdf_fwd; cr[i] = camera_v(i).pdf_rev; cd[i] = camera_v(i).delta; }

    const PathVertex* qs = s > 0 ? &light_v(s - 1) : nullptr;
    const PathVertex* pt = t > 0 ? &camera_v(t - 1) : nullptr;
    const PathVertex* qs_m = s > 1 ? &light_v(s - 2) : nullptr;
    const PathVertex* pt_m = t > 1 ? &camera_v(t - 2) : nullptr;
    // The connection's end vertices are sampled by this strategy, so they count as non-delta, and
    // the reverse densities around the connection follow from the other subpath (eqs. 14-17).
    if (pt) cd[t - 1] = false;
    if (qs) ld[s - 1] = false;
    if (pt) cr[t - 1] = s > 0 ? vertex_pdf(scene, *qs, qs_m, *pt, Transport::Importance) : pdf_light_origin(scene, *pt, *pt_m);
    if (pt_m) cr[t - 2] = s > 0 ? vertex_pdf(scene, *pt, qs, *pt_m, Transport::Importance) : pdf_light(scene, *pt, *pt_m);
    if (qs) lr[s - 1] = vertex_pdf(scene, *pt, pt_m, *qs, Transport::Radiance);
    if (qs_m) lr[s - 2] = vertex_pdf(scene, *qs, pt, *qs_m, Transport::Radiance);

    // Ratios p_i / p_s of the other strategies' densities, walking outward from the connection
    // (eq. 18); a zero density (delta) is remapped to 1 and its strategies are skipped.
    auto remap0 = [](float f) { return f != 0 ? f : 1.0f; };
    auto ratio = [](float x, float pw) { return pw == 2 ? x * x : (pw == 1 ? x : std::pow(x, pw)); };
    const float light_power = hooks && hooks->light_side_mis_power > 0 ? hooks->light_side_mis_power : power;
    double sum = 0, ri = 1;
    for (int i = t - 1; i > 0; --i) {
        ri *= ratio(remap0(cr[i]) / remap0(cf[i]), power);
        if (!cd[i] && !cd[i - 1]) sum += ri;
    }
    ri = 1;
    for (int i = s - 1; i >= 0; --i) {
        ri *= ratio(remap0(lr[i]) / remap0(lf[i]), light_power);
        bool delta_before = i > 0 ? ld[i - 1] : is_delta_light_vertex(scene, light_v(0));
        if (!ld[i] && !delta_before) sum += ri;
    }
    float w = float(1 / (1 + sum));
    return std::isfinite(w) ? w : 0.0f;
}

std::vector<float> strategy_weights(const Scene& scene, std::span<const PathVertex> full, float power,
                                    const BdptTestHooks* hooks) {
    const int n = int(full.size());
    std::vector<float> weights(size_t(std::max(n, 0)), 0.0f);
    if (n < 2) return weights;
    // Densities from the light end (importance) and from the camera end (radiance), per vertex.
    std::vector<float> from_light(size_t(n), 0), from_camera(size_t(n), 0);
    PathVertex light0 = full[0];
    light0.type = VertexType::Light;  // the emitter as the start of a light subpath
    from_light[0] = pdf_light_origin(scene, light0, full[1]);
    from_light[1] = pdf_light(scene, light0, full[1]);
    for (int j = 2; j < n; ++j) from_light[size_t(j)] = vertex_pdf(scene, full[size_t(j - 1)], &full[size_t(j - 2)], full[size_t(j)], Transport::Importance);
    from_camera[size_t(n - 1)] = 1;
    from_camera[size_t(n - 2)] = vertex_pdf(scene, full[size_t(n - 1)], nullptr, full[size_t(n - 2)], Transport::Radiance);
    for (int j = n - 3; j >= 0; --j) from_camera[size_t(j)] = vertex_pdf(scene, full[size_t(j + 1)], &full[size_t(j + 2)], full[size_t(j)], Transport::Radiance);
    for (int s = 0; s < n; ++s) {
        const int t = n - s;
        std::vector<PathVertex> lp, cp;
        for (int j = 0; j < s; ++j) {
            PathVertex v = j == 0 ? light0 : full[size_t(j)];
            v.pdf_fwd = from_light[size_t(j)];
            v.pdf_rev = from_camera[size_t(j)];
            lp.push_back(v);
        }
        for (int i = 0; i < t; ++i) {
            PathVertex v = full[size_t(n - 1 - i)];
            v.pdf_fwd = from_camera[size_t(n - 1 - i)];
            v.pdf_rev = from_light[size_t(n - 1 - i)];
            cp.push_back(v);
        }
        // Only strategies whose own connection vertices are connectible can sample the path.
        bool possible = true;
        if (s > 0 && t > 0) possible = lp.back().connectible() && cp.back().connectible();
        if (s == 0) possible = cp.back().is_light() && !is_delta_light_vertex(scene, light0);
        if (s == 1 && t == 1) possible = false;
        weights[size_t(s)] = possible ? mis_weight(scene, lp, cp, nullptr, s, t, power, hooks) : 0.0f;
    }
    return weights;
}

template <SampleStream Connection>
Spectrum connect_bdpt(const Scene& scene, std::span<const PathVertex> light, std::span<const PathVertex> camera, int s,
                      int t, Connection& connection, Vec2f& raster, float& weight, uint64_t& rays, const BdptTestHooks* hooks,
                      bool weighted) {
    weight = 0;
    if (t > 1 && s != 0 && camera[size_t(t - 1)].type == VertexType::Light) return {};
    Spectrum L;
    PathVertex sampled;
    bool has_sampled = false;
    if (s == 0) {
        // The camera subpath found an emitter by itself (eq. 12).
        const PathVertex& pt = camera[size_t(t - 1)];
        if (!pt.is_light()) return {};
        L = pt.beta * vertex_Le(scene, pt, camera[size_t(t - 2)]);
    } else if (t == 1) {
        // Connect the light subpath to a point on the lens and splat (eq. 13).
        const PathVertex& qs = light[size_t(s - 1)];
        if (!qs.connectible() || qs.type != VertexType::Surface) return {};
        Vec2f u = connection.get_2d();
        L = connect_to_camera(scene, qs, u, sampled, raster, rays, hooks);
        has_sampled = true;
    } else if (s == 1) {
        // Next-event estimation: a fresh point on a light chosen by power (eq. 12 with sample_Li),
        // chosen as the path tracer chooses it; its f, visibility and weight are BDPT's.
        const PathVertex& pt = camera[size_t(t - 1)];
        if (!pt.connectible() || pt.type != VertexType::Surface) return {};
        float u_light = connection.get_1d();
        Vec2f u = connection.get_2d();
        int li;
        float pick;
        const LightSample ls = sample_light(scene, pt.p, u_light, u, li, pick);
        if (!usable(ls)) return {};
        sampled.type = VertexType::Light;
        sampled.p = ls.p_light;
        sampled.ng = ls.n_light;
        sampled.light = li;
        sampled.infinite = is_infinite_light(scene.lights[size_t(li)]);
        if (sampled.infinite) sampled.ng = -ls.wi;
        sampled.beta = ls.radiance / (ls.pdf_w * pick);
        sampled.pdf_fwd = pdf_light_origin(scene, sampled, pt);
        has_sampled = true;
        L = pt.beta * vertex_f(pt, sampled, Transport::Radiance) * sampled.beta;
        if (L.is_black() || !unoccluded(scene, pt, sampled, rays)) return {};
    } else {
        // Both subpaths end on surfaces.
        L = connect_vertices(scene, light[size_t(s - 1)], camera[size_t(t - 1)], rays, hooks);
    }
    if (L.is_black()) return {};
    if (!weighted) { weight = 1; return L; }
    weight = mis_weight(scene, light.first(size_t(s)), camera.first(size_t(t)), has_sampled ? &sampled : nullptr, s, t, 2,
                        hooks);
    return L;
}

template Spectrum connect_bdpt<RngStream>(const Scene&, std::span<const PathVertex>, std::span<const PathVertex>, int,
                                         int, RngStream&, Vec2f&, float&, uint64_t&, const BdptTestHooks*, bool);
template Spectrum connect_bdpt<PssSampler>(const Scene&, std::span<const PathVertex>, std::span<const PathVertex>, int,
                                          int, PssSampler&, Vec2f&, float&, uint64_t&, const BdptTestHooks*, bool);
template Spectrum connect_bdpt<MetropolisStream>(const Scene&, std::span<const PathVertex>, std::span<const PathVertex>,
                                                int, int, MetropolisStream&, Vec2f&, float&, uint64_t&,
                                                const BdptTestHooks*, bool);

// ---------------------------------------------------------------------------------------------
// The integrator

struct BdptIntegrator::StrategyFilms {
    int max_depth = 0;
    std::vector<std::unique_ptr<Film>> weighted, unweighted;
    std::vector<int> s_of, t_of;
    std::vector<int> index;  // (s, t) -> slot, -1 when unused
    int stride = 0;

    StrategyFilms(int w, int h, int depth) : max_depth(depth), stride(depth + 3) {
        index.assign(size_t(stride * stride), -1);
        for (int n = 3; n <= depth + 2; ++n)  // path vertices; n = 2 is s = 0, t = 2 only
            for (int s = 0; s < n; ++s) add(w, h, s, n - s);
        add(w, h, 0, 2);
    }
    void add(int w, int h, int s, int t) {
        if (s == 1 && t == 1) return;
        index[size_t(s * stride + t)] = int(weighted.size());
        weighted.push_back(std::make_unique<Film>(w, h));
        unweighted.push_back(std::make_unique<Film>(w, h));
        s_of.push_back(s);
        t_of.push_back(t);
    }
    /// Splat targets: the weighted film of slot i is target 1 + 2i, the unweighted one 2 + 2i.
    std::vector<Film*> films() const {
        std::vector<Film*> f;
        for (size_t i = 0; i < weighted.size(); ++i) { f.push_back(weighted[i].get()); f.push_back(unweighted[i].get()); }
        return f;
    }
    void record(SplatRecorder& splats, int s, int t, Vec2f raster, const Spectrum& L, float w) const {
        int i = index[size_t(s * stride + t)];
        if (i < 0) return;
        splats.add(raster, L * w, uint32_t(1 + 2 * i));
        splats.add(raster, L, uint32_t(2 + 2 * i));
    }
};

Spectrum BdptIntegrator::sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const {
    const Scene& scene = ctx.scene;
    const int max_depth = std::max(0, ctx.options.max_depth);
    thread_local std::vector<PathVertex> cam_buf, light_buf;
    if (cam_buf.size() < size_t(max_depth + 2)) cam_buf.resize(size_t(max_depth + 2));
    if (light_buf.size() < size_t(max_depth + 1)) light_buf.resize(size_t(max_depth + 1));

    Vec2f offset = ctx.filter.sample_offset(sampler.get_pixel_2d());
    Vec2f lens = sampler.get_2d();
    Ray ray = scene.camera.generate_ray({float(x) + 0.5f + offset.x, float(y) + 0.5f + offset.y}, lens);
    // The sample's three streams: the pixel sampler for the camera subpath (used as the path tracer
    // uses it), a sampler keyed by the same (pixel, index) and a derived seed for the light
    // subpath, so it does not depend on the camera path's length, and a keyed Pcg32 for the
    // connections' lens and light points.
    Sampler light_sampler(ctx.options.sampler, ctx.sampler_spp, light_path_seed(ctx.options.seed));
    light_sampler.start_pixel_sample(x, y, index);
    RngStream connection{Pcg32::stream(hash_combine(ctx.options.seed, 0x636f6e6e656374ull),
                                       (uint64_t(uint32_t(y)) << 32) | uint32_t(x), uint64_t(uint32_t(index)))};
    SampleStreams streams{sampler, light_sampler, connection};
    const int nc = generate_camera_subpath(scene, ray, streams.camera, max_depth + 2, cam_buf.data(), ctx.counters.rays);
    const int nl =
        generate_light_subpath(scene, streams.light, max_depth + 1, light_buf.data(), ctx.counters.rays, &test_hooks);

    std::span<const PathVertex> cam(cam_buf.data(), size_t(nc)), lig(light_buf.data(), size_t(nl));
    const Vec2f pixel_centre{float(x) + 0.5f, float(y) + 0.5f};
    Spectrum L;
    for (int t = 1; t <= nc; ++t)
        for (int s = 0; s <= nl; ++s) {
            int depth = s + t - 2;
            if ((s == 1 && t == 1) || depth < 0 || depth > max_depth) continue;
            Vec2f raster;
            float w = 0;
            Spectrum c = connect_bdpt(scene, lig, cam, s, t, streams.connection, raster, w, ctx.counters.rays, &test_hooks);
            if (c.is_black()) continue;
            Spectrum cw = c * w;
            if (!cw.is_valid() || !c.is_valid()) { ++ctx.counters.invalid; continue; }
            if (t == 1) { c = c * test_hooks.splat_scale; cw = cw * test_hooks.splat_scale; }
            if (strategy_films_) strategy_films_->record(ctx.splats, s, t, t == 1 ? raster : pixel_centre, c, w);
            if (t == 1) ctx.splats.add(raster, cw);
            else L += cw;
        }
    return L;
}

std::vector<Film*> BdptIntegrator::extra_splat_films() const {
    return strategy_films_ ? strategy_films_->films() : std::vector<Film*>{};
}

RenderResult BdptIntegrator::render_with_strategies(const Scene& scene, const RenderOptions& options,
                                                    std::vector<StrategyImage>& strategies) const {
    const CropWindow window = render_window(options.crop, scene.camera.width(), scene.camera.height());
    StrategyFilms films(window.width(), window.height(), std::max(0, options.max_depth));
    strategy_films_ = &films;
    RenderResult r = PixelIntegrator::render(scene, options);
    strategy_films_ = nullptr;
    strategies.clear();
    for (size_t i = 0; i < films.weighted.size(); ++i) {
        StrategyImage si;
        si.s = films.s_of[i];
        si.t = films.t_of[i];
        // t = 1 strategies splat light paths; the others record at their own pixel.
        const double n = si.t == 1 ? light_splat_samples(scene, options, std::max(r.spp, 1)) : std::max(r.spp, 1);
        si.weighted = films.weighted[i]->develop(n);
        si.unweighted = films.unweighted[i]->develop(n);
        strategies.push_back(std::move(si));
    }
    return r;
}

ParamSpec BdptIntegrator::params() {
    return {string_param("weights", "recursive",
                         "MIS weights: recursive (Georgiev's partial sums, constant cost per vertex) or full_path "
                         "(from every vertex's densities; needed by write_strategies)",
                         {"recursive", "full_path"}),
            string_param("write_strategies", "", "folder to write each (s, t) strategy's weighted and unweighted EXR into (\"\" = none)")};
}

ParamSet BdptIntegrator::full_path_params() {
    ParamSet p(params());
    p.set("weights", std::string("full_path"));
    return p;
}

BdptIntegrator::BdptIntegrator() : BdptIntegrator(full_path_params()) {}

BdptIntegrator::BdptIntegrator(const ParamSet& p) : write_strategies_dir_(p.get_string("write_strategies")) {
    // The strategy images need every strategy's own weight, which only the full-path form has.
    if (p.get_string("weights") == "recursive" && write_strategies_dir_.empty()) {
        ParamSet connections(VcmIntegrator::params());
        connections.set("merging", false);
        recursive_ = std::make_unique<VcmIntegrator>(connections, false);
    }
}

BdptIntegrator::~BdptIntegrator() = default;

RenderResult BdptIntegrator::render(const Scene& scene, const RenderOptions& options) const {
    if (recursive_) {
        RenderResult r = recursive_->render(scene, options);
        r.extra_stats.clear();  // VCM's iterations and radius say nothing here
        return r;
    }
    if (write_strategies_dir_.empty()) return PixelIntegrator::render(scene, options);
    std::vector<StrategyImage> strategies;
    RenderResult r = render_with_strategies(scene, options, strategies);
    if (!writes_results(options.group)) return r;  // a distributed render: rank 0 has the images
    std::error_code ec;
    std::filesystem::create_directories(write_strategies_dir_, ec);
    for (const StrategyImage& si : strategies) {
        std::string base = write_strategies_dir_ + "/s" + std::to_string(si.s) + "_t" + std::to_string(si.t);
        std::string err;
        if (!write_image(base + "_weighted.exr", si.weighted, err) || !write_image(base + "_unweighted.exr", si.unweighted, err))
            r.warnings.push_back(err);
    }
    return r;
}

}  // namespace neumann
