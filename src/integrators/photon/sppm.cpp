#include "integrators/photon/sppm.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "core/parallel.h"
#include "film/filter.h"
#include "integrators/direct_light.h"
#include "integrators/sample_streams.h"
#include "integrators/photon/photon.h"
#include "range_search/hash_grid.h"

namespace neumann {

namespace {

/// What one pixel keeps from iteration to iteration (Hachisuka & Jensen 2009, eqs. 5-9).
struct PixelStats {
    float radius = 0;
    double n = 0;                 // accumulated photon count N_i (fractional after the alpha cut)
    double tau[3] = {0, 0, 0};    // accumulated flux times the camera throughput, scaled with r^2
};

/// What the pixel's visible point gathered in the pass under way; committed by end_pass only, so
/// that a pass dropped by Ctrl-C leaves every pixel as the last finished pass left it.
struct PixelGather {
    Spectrum phi;     // sum of camera throughput x f x photon throughput
    uint32_t m = 0;   // photons found
};


/// BSDFs without a diffuse part (rough conductors and dielectrics, Phong without kd): the camera
/// path continues through them instead of gathering there.
bool glossy_only(const Bsdf& b) {
    if (std::holds_alternative<RoughConductor>(b) || std::holds_alternative<RoughDielectric>(b)) return true;
    if (const Phong* p = std::get_if<Phong>(&b)) return p->kd.is_black();
    return false;
}

}  // namespace

struct SppmIntegrator::State {
    CropWindow window;
    std::vector<PixelStats> stats;     // per window pixel
    std::vector<PixelGather> gather;   // per window pixel, this pass
    std::vector<uint8_t> sampled;      // per window pixel: rendered here (a distributed render's
                                       // ranks each render their own tiles)
    PhotonSet photons;
    HashGrid grid;
    int64_t paths_per_iteration = 0;
    int64_t paths_traced = 0;          // by finished passes
    uint64_t photons_stored = 0;
    uint64_t photon_rays = 0;          // by finished passes
    double build_ms = 0;               // range search builds, finished passes
    int iterations = 0;
    float max_radius = 0;

    PixelStats& at(int x, int y) { return stats[size_t(y - window.y0) * size_t(window.width()) + size_t(x - window.x0)]; }
    PixelGather& gather_at(int x, int y) {
        return gather[size_t(y - window.y0) * size_t(window.width()) + size_t(x - window.x0)];
    }
};

ParamSpec SppmIntegrator::params() {
    return {int_param("photons", 0, 0, 1 << 30, "light paths traced per iteration (0 = the image's pixel count)"),
            float_param("radius", 0, 0, infinity,
                        "initial gather radius in scene units (0 = two pixel widths at the camera's look-at distance)"),
            float_param("alpha", 2.0f / 3.0f, 1e-3f, 1, "fraction of new photons kept per iteration; radii shrink faster below 1")};
}

SppmIntegrator::SppmIntegrator(const ParamSet& p, bool fixed_hit_points)
    : photons_(p.get_int("photons")), radius_(p.get_float("radius")), alpha_(p.get_float("alpha")), fixed_(fixed_hit_points) {}

float auto_photon_radius(const Scene& scene) {
    const CameraDesc& d = scene.camera.desc();
    const float dist = std::max(length(d.look_at - d.position), 1e-6f);
    const int shorter = std::max(1, std::min(d.width, d.height));
    const float view = d.projection == Projection::Orthographic ? d.ortho_extent : 2 * dist * std::tan(0.5f * d.fov_deg * pi / 180);
    const float pixel = view / float(shorter);
    return 2 * pixel;
}

RenderResult SppmIntegrator::render(const Scene& scene, const RenderOptions& options) const {
    State state;
    state.window = render_window(options.crop, scene.camera.width(), scene.camera.height());
    const size_t pixels = size_t(state.window.width()) * size_t(state.window.height());
    const float r0 = radius_ > 0 ? radius_ : auto_photon_radius(scene);
    state.stats.assign(pixels, PixelStats{r0, 0, {0, 0, 0}});
    state.gather.assign(pixels, PixelGather{});
    state.sampled.assign(pixels, uint8_t(0));
    state.paths_per_iteration = photons_ > 0 ? photons_ : int64_t(scene.camera.width()) * scene.camera.height();
    state.max_radius = r0;
    state_ = &state;
    RenderResult result = PixelIntegrator::render(scene, options);
    state_ = nullptr;

    result.rays += state.photon_rays;
    result.extra_stats = {{"iterations", double(state.iterations)},
                          {"photon_paths", double(state.paths_traced)},
                          {"photons_stored", double(state.photons_stored)},
                          {"range_search_build_ms", state.build_ms},
                          {"final_max_radius", double(state.max_radius)}};
    return result;
}

void SppmIntegrator::begin_pass(const Scene& scene, const RenderOptions& options, const PassInfo& pass) const {
    State& st = *state_;
    PhotonTracing t;
    t.paths = st.paths_per_iteration;
    t.seed = options.seed;
    t.cancel = options.cancel;
    t.iteration = pass.first_sample;
    // A photon after k bounces merged at a visible point behind d delta bounces of the camera
    // path makes a path of k + 1 + d scattering events; d >= 0, and direct light (k = 0) is
    // sampled at the visible point instead.
    t.max_bounces = std::max(0, options.max_depth - 1);
    t.min_bounces = 1;
    trace_photons(scene, t, st.photons);
    // The grid's cells fit the largest radius of the image. A distributed render's ranks keep
    // the statistics of their own pixels only: the largest over the pixels each has rendered, then
    // over the ranks (the order the grid visits photons in, and so every sum, depends on it).
    float r_max = 0;
    if (distributed(options.group)) {
        bool any = false;
        for (size_t i = 0; i < st.stats.size(); ++i)
            if (st.sampled[i]) { r_max = std::max(r_max, st.stats[i].radius); any = true; }
        if (!any) r_max = 0;
        r_max = float(options.group->max(double(r_max)));
        if (!(r_max > 0)) r_max = st.stats.empty() ? 0 : st.stats[0].radius;  // the first pass: all at r0
    } else {
        for (const PixelStats& s : st.stats) r_max = std::max(r_max, s.radius);
    }
    st.max_radius = r_max;
    const auto t0 = std::chrono::steady_clock::now();
    st.grid.build(st.photons.positions, std::max(r_max, 1e-30f));
    st.build_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Spectrum SppmIntegrator::sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const {
    State& st = *state_;
    const Scene& scene = ctx.scene;
    const int max_depth = ctx.options.max_depth;
    st.sampled[size_t(y - st.window.y0) * size_t(st.window.width()) + size_t(x - st.window.x0)] = 1;
    // PPM replays the first iteration's camera path (its ray and delta bounces); the light
    // sampling at the hit point still draws new numbers every iteration.
    if (fixed_) sampler.start_pixel_sample(x, y, 0);
    RngStream direct_rng{Pcg32::stream(hash_combine(ctx.options.seed, 0x70706d64ull), (uint64_t(uint32_t(y)) << 32) | uint32_t(x),
                                       uint64_t(uint32_t(index)))};
    const Vec2f offset = ctx.filter.sample_offset(sampler.get_pixel_2d());
    const Vec2f lens = sampler.get_2d();
    Ray ray = scene.camera.generate_ray({float(x) + 0.5f + offset.x, float(y) + 0.5f + offset.y}, lens);
    ++ctx.counters.rays;
    Spectrum L(0.0f), beta(1.0f);
    bool specular_bounce = true;  // the last vertex was the camera or a delta lobe: no MIS for emitters
    float prev_pdf_w = 0;         // of the glossy BSDF sample that made the ray (otherwise unused)
    Vec3f prev_p = ray.o;
    for (int depth = 0;; ++depth) {
        SurfaceHit hit;
        if (!scene.intersect(ray, hit)) {
            for (int li : scene.infinite_lights) {
                const Light& light = scene.lights[size_t(li)];
                if (specular_bounce) { L += beta * Le_infinite(light, ray.d); continue; }
                float light_pdf = 0;
                const Spectrum Le = Le_infinite(light, ray.d, light_pdf);
                if (Le.is_black()) continue;
                L += beta * Le * power_heuristic(prev_pdf_w, light_pdf * scene.light_sampler.pmf(li));
            }
            return L;
        }
        if (hit.light >= 0) {
            const Light& light = scene.lights[size_t(hit.light)];
            const Spectrum Le = L_emitted(light, hit.ng, -ray.d);
            if (!Le.is_black()) {
                const float w = specular_bounce ? 1.0f
                    : power_heuristic(prev_pdf_w, pdf_Li(light, prev_p, ray.d, hit.p, hit.ng) *
                                                      scene.light_sampler.pmf(hit.light));
                L += beta * Le * w;
            }
        }
        if (depth >= max_depth) return L;
        const SurfaceBsdf bsdf(scene, hit);
        const Vec3f wo = -ray.d;
        const bool gather_here = !bsdf.is_delta() && (!glossy_only(bsdf.bsdf) || depth + 1 >= max_depth);
        if (gather_here) {
            // The visible point: light sampled directly, photons of at most max_depth - depth - 1
            // bounces gathered within the pixel's radius.
            const float u_light = fixed_ ? direct_rng.get_1d() : sampler.get_1d();
            const Vec2f u_pos = fixed_ ? direct_rng.get_2d() : sampler.get_2d();
            L += beta * sampled_direct_light(scene, hit, bsdf, wo, u_light, u_pos, ctx.counters.rays);
            const float r = st.at(x, y).radius;
            const float r2 = r * r;
            const int max_bounces = max_depth - depth - 1;
            Spectrum phi(0.0f);
            uint32_t m = 0;
            const std::vector<Photon>& photons = st.photons.photons;
            st.grid.for_each_in_radius(hit.p, [&](uint32_t i) {
                const Photon& ph = photons[i];
                if (distance_squared(ph.p, hit.p) > r2 || int(ph.bounces) > max_bounces) return;
                ++m;
                phi += merge_f(bsdf, wo, ph) * ph.beta;
            });
            PixelGather& g = st.gather_at(x, y);
            g.phi = beta * phi;
            g.m = m;
            return L;
        }
        if (!bsdf.is_delta()) {
            // A glossy-only surface (rough metal or glass): a density estimate with its spiky lobe
            // would be all noise, so the camera path goes on, with next-event estimation and MIS
            // as in the path tracer (pbrt-v4's SPPM does the same).
            const float u_light = fixed_ ? direct_rng.get_1d() : sampler.get_1d();
            const Vec2f u_pos = fixed_ ? direct_rng.get_2d() : sampler.get_2d();
            if (scene.light_sampler.size() > 0) add_direct_light(scene, hit, bsdf, wo, beta, u_light, u_pos, L, ctx.counters.rays);
        }
        const float u_lobe = sampler.get_1d();
        const Vec2f u_dir = sampler.get_2d();
        auto bs = bsdf.sample(wo, u_lobe, u_dir, Transport::Radiance);
        if (!bs) return L;
        beta *= bs->weight;
        if (beta.is_black()) return L;
        specular_bounce = bs->is_delta;
        prev_pdf_w = bs->pdf;
        prev_p = hit.p;
        ray = spawn_ray(hit, bs->wi);
        ++ctx.counters.rays;
    }
}

void SppmIntegrator::end_pass(const Scene&, const RenderOptions&, const PassInfo&) const {
    State& st = *state_;
    const double alpha = alpha_;
    parallel_for(0, int64_t(st.stats.size()), [&](int64_t i) {
        PixelStats& s = st.stats[size_t(i)];
        PixelGather& g = st.gather[size_t(i)];
        if (g.m > 0) {
            // N_{i+1} = N_i + alpha M, R_{i+1} = R_i sqrt(N_{i+1} / (N_i + M)), and the flux so far
            // scaled to the smaller disk (eqs. 5-8).
            const double n_new = s.n + alpha * g.m;
            const double shrink = n_new / (s.n + g.m);
            for (int c = 0; c < 3; ++c) s.tau[c] = (s.tau[c] + double(g.phi[c])) * shrink;
            s.radius = float(double(s.radius) * std::sqrt(shrink));
            s.n = n_new;
        }
        g = PixelGather{};
    }, 1024);
    st.paths_traced += st.photons.paths;
    st.photons_stored += st.photons.photons.size();
    st.photon_rays += st.photons.rays;
    ++st.iterations;
}

// The photon part of each pixel: tau / (N_e pi r^2), N_e the light paths of all iterations
// (eq. 11); the film holds the mean of the emitted and direct light of the iterations.
void SppmIntegrator::complete_image(Image& image) const {
    const State& state = *state_;
    const double emitted = double(state.paths_traced) * test_hooks.photon_count_scale;
    if (!(emitted > 0)) return;
    for (int y = 0; y < state.window.height(); ++y)
        for (int x = 0; x < state.window.width(); ++x) {
            const PixelStats& s = state.stats[size_t(y) * size_t(state.window.width()) + size_t(x)];
            const double area = pi * std::pow(double(s.radius), double(test_hooks.area_exponent));
            if (!(area > 0)) continue;
            Spectrum& out = image.at(x, y);
            for (int c = 0; c < 3; ++c) out[c] += float(s.tau[c] / (emitted * area));
        }
}

void SppmIntegrator::save_state(StateWriter& w) const {
    const State& st = *state_;
    w.tag(fixed_ ? "ppm" : "sppm");
    w.put_vector(st.stats);
    w.put(st.paths_traced);
    w.put(st.photons_stored);
    w.put(st.photon_rays);
    w.put(st.build_ms);
    w.put(int32_t(st.iterations));
}

bool SppmIntegrator::load_state(StateReader& r) const {
    State& st = *state_;
    std::vector<PixelStats> stats;
    if (!r.expect(fixed_ ? "ppm" : "sppm") || !r.get_vector(stats) || stats.size() != st.stats.size()) return false;
    st.stats = std::move(stats);
    st.paths_traced = r.get<int64_t>();
    st.photons_stored = r.get<uint64_t>();
    st.photon_rays = r.get<uint64_t>();
    st.build_ms = r.get<double>();
    st.iterations = r.get<int32_t>();
    return r.ok();
}

void SppmIntegrator::save_pixel_state(StateWriter& w, int x0, int y0, int x1, int y1) const {
    const State& st = *state_;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) w.put(st.stats[size_t(y) * size_t(st.window.width()) + size_t(x)]);
}

bool SppmIntegrator::load_pixel_state(StateReader& r, int x0, int y0, int x1, int y1) const {
    State& st = *state_;
    if (x0 < 0 || y0 < 0 || x1 > st.window.width() || y1 > st.window.height()) return false;
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) st.stats[size_t(y) * size_t(st.window.width()) + size_t(x)] = r.get<PixelStats>();
    return r.ok();
}

std::string SppmIntegrator::pass_status() const {
    if (!state_) return {};
    float r_max = 0;
    double r_sum = 0;
    for (const PixelStats& s : state_->stats) { r_max = std::max(r_max, s.radius); r_sum += s.radius; }
    return fmt::format("iteration {}, radius mean {:.3g} max {:.3g}", state_->iterations,
                       r_sum / double(std::max<size_t>(1, state_->stats.size())), r_max);
}

}  // namespace neumann
