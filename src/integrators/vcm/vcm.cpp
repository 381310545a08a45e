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
#include "range_search/hash_grid.h"

namespace neumann {

namespace {

/// The power heuristic's exponent on every density ratio (Georgiev's Mis(x) = x^beta, beta = 2).
inline float mis(float x) { return x * x; }

/// a b, with 0 whenever either is 0: a partial weight may overflow to infinity (a density near
/// zero), and a technique that is off multiplies it by 0, which must not make a NaN.
inline float mul(float a, float b) { return a == 0 || b == 0 ? 0.0f : a * b; }

/// The recursive MIS quantities of a subpath at its last vertex (Georgiev 2012, technical report,
/// section 4): dVCM for the vertex's own density, dVC and dVM for the connection and merging
/// techniques further back.
struct PartialMis {
    float dvcm = 0, dvc = 0, dvm = 0;
};

/// Where a light vertex is, as much of its SurfaceHit as spawning rays to and from it needs.
struct VertexPoint {
    Vec3f p, p_error, ng;
    SurfaceHit as_hit() const {
        SurfaceHit h;
        h.p = p;
        h.p_error = p_error;
        h.ng = ng;
        return h;
    }
};

/// A light-subpath vertex on a surface with a non-delta lobe.
struct LightVertex {
    VertexPoint hit;
    SurfaceBsdf bsdf;
    Vec3f wo;         // toward the previous vertex of its path
    Spectrum beta;    // path throughput up to here
    PartialMis mis;
    float cont = 1;   // Russian-roulette continuation probability of the BSDF here
    int segments = 0; // path segments from the light to here
};

/// Russian roulette by the BSDF's albedo, as a density factor both ways through the vertex.
float continuation(const SurfaceBsdf& bsdf) { return std::min(1.0f, bsdf_albedo(bsdf.bsdf).max_component()); }

inline float abs_cos(const SurfaceBsdf& b, const Vec3f& w) { return std::abs(dot(b.frame.n, w)); }

/// Densities of a light toward a receiver, without the light choice: the solid-angle density at
/// the receiver with which next-event estimation is taken to pick the light point (an area light
/// by its emission's position density, so that every technique's weight uses the same densities),
/// and the emission's position-times-direction density toward the receiver.
struct LightDensities {
    float direct_w = 0, emission_w = 0, cos_light = 1;
    bool delta = false;
};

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

}  // namespace

struct VcmIntegrator::State {
    CropWindow window;
    int64_t light_paths = 0;             // per iteration: one per window pixel
    std::vector<LightVertex> vertices;   // of every light path of the iteration, path by path
    std::vector<uint32_t> path_begin;    // path i's vertices: [path_begin[i], path_begin[i + 1])
    std::vector<Vec3f> positions;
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
    const int max_segments = options.max_depth + 1;
    const float mis_vm = st.mis_vm, mis_vc = st.mis_vc;
    const bool drop_vm = test_hooks.drop_vm_in_dvc;
    Spectrum L_merged;  // merging's share of L (the rest is the connections')

    // Light subpaths, in chunks traced in parallel and joined in path order.
    constexpr int64_t per_chunk = 1024;
    const int64_t chunks = (st.light_paths + per_chunk - 1) / per_chunk;
    std::vector<std::vector<LightVertex>> chunk_vertices(static_cast<size_t>(chunks));
    std::vector<std::vector<uint32_t>> chunk_counts(static_cast<size_t>(chunks));
    std::vector<uint64_t> chunk_rays(size_t(chunks), 0);
    parallel_for(0, chunks, [&](int64_t c) {
        if (options.cancel && options.cancel->load(std::memory_order_relaxed)) return;
        std::vector<LightVertex>& out = chunk_vertices[size_t(c)];
        std::vector<uint32_t>& counts = chunk_counts[size_t(c)];
        uint64_t& rays = chunk_rays[size_t(c)];
        const int64_t end = std::min(st.light_paths, (c + 1) * per_chunk);
        for (int64_t path = c * per_chunk; path < end; ++path) {
            const size_t before = out.size();
            RngStream rng{Pcg32::stream(hash_combine(options.seed, 0x76636d6c69676874ull), uint64_t(uint32_t(iteration)),
                                        uint64_t(path))};
            const std::optional<LightPathStart> start = start_light_path(scene, rng);
            if (start) {
                const EmitSample& e = start->emit;
                const bool finite = !start->infinite;
                const bool delta = is_delta_light(scene.lights[size_t(start->light)]);
                const float emission_w = start->pick * e.pdf_pos_a * e.pdf_dir_w;
                // The density with which next-event estimation is taken to choose this origin.
                const float direct_a = start->pick * (start->infinite ? (delta ? 1.0f : e.pdf_dir_w) : e.pdf_pos_a);
                const float cos_light = e.n_light == Vec3f(0) ? 1.0f : std::abs(dot(e.n_light, e.ray.d));
                PartialMis m;
                m.dvcm = mis(direct_a / emission_w);
                m.dvc = delta ? 0.0f : mis((finite ? cos_light : 1.0f) / emission_w);
                m.dvm = mul(m.dvc, mis_vc);
                Ray ray = start->ray;
                Spectrum beta = start->beta;
                for (int segments = 1;; ++segments) {
                    SurfaceHit hit;
                    ++rays;
                    if (!scene.intersect(ray, hit)) break;
                    const SurfaceBsdf bsdf(scene, hit);
                    const Vec3f wo = -ray.d;
                    const float cos_in = abs_cos(bsdf, wo);
                    if (!(cos_in > 0)) break;
                    if (segments > 1 || finite) m.dvcm *= mis(distance_squared(ray.o, hit.p));
                    m.dvcm /= mis(cos_in);
                    m.dvc /= mis(cos_in);
                    m.dvm /= mis(cos_in);
                    const float cont = continuation(bsdf);
                    if (!bsdf.is_delta())
                        out.push_back(LightVertex{{hit.p, hit.p_error, hit.ng}, bsdf, wo, beta, m, cont, segments});
                    if (segments >= max_segments - 1) break;  // no longer path can use what follows
                    const float u_lobe = rng.get_1d();
                    const Vec2f u = rng.get_2d();
                    auto bs = bsdf.sample(wo, u_lobe, u, Transport::Importance);
                    if (!bs || !(cont > 0) || rng.get_1d() >= cont) break;
                    const float cos_out = abs_cos(bsdf, bs->wi);
                    if (bs->is_delta) {
                        m.dvcm = 0;
                        m.dvc = mul(m.dvc, mis(cos_out));
                        m.dvm = mul(m.dvm, mis(cos_out));
                    } else {
                        const float pdf = bs->pdf * cont;
                        const float rev = bsdf.pdf(bs->wi, wo, Transport::Radiance) * cont;
                        const float g = mis(cos_out / pdf);
                        const float dvc = mul(g, mul(m.dvc, mis(rev)) + m.dvcm + (drop_vm ? 0.0f : mis_vm));
                        const float dvm = mul(g, mul(m.dvm, mis(rev)) + mul(m.dvcm, mis_vc) + 1);
                        m = {mis(1 / pdf), dvc, dvm};
                    }
                    beta *= bs->weight / cont;
                    if (beta.is_black() || !beta.is_valid()) break;
                    ray = spawn_ray(hit, bs->wi);
                }
            }
            counts.push_back(uint32_t(out.size() - before));
        }
    });
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
        // The driver drops this pass; leave an empty set of light paths behind.
        st.vertices.clear();
        st.path_begin.assign(size_t(st.light_paths) + 1, 0);
        return;
    }
    size_t total = 0;
    for (const auto& v : chunk_vertices) total += v.size();
    st.vertices.clear();
    st.vertices.reserve(total);
    st.path_begin.assign(1, 0);
    st.path_begin.reserve(size_t(st.light_paths) + 1);
    for (int64_t c = 0; c < chunks; ++c) {
        st.vertices.insert(st.vertices.end(), chunk_vertices[size_t(c)].begin(), chunk_vertices[size_t(c)].end());
        for (uint32_t n : chunk_counts[size_t(c)]) st.path_begin.push_back(st.path_begin.back() + n);
        st.light_rays += chunk_rays[size_t(c)];
    }
    // A cancelled trace leaves paths out; the driver drops the pass, so only the indices must hold.
    st.path_begin.resize(size_t(st.light_paths) + 1, st.path_begin.back());
    if (merge_) {
        st.positions.resize(st.vertices.size());
        for (size_t i = 0; i < st.vertices.size(); ++i) st.positions[i] = st.vertices[i].hit.p;
        const auto t0 = std::chrono::steady_clock::now();
        st.grid.build(st.positions, st.radius);
        st.build_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    }
    ++st.iterations;  // counted when begun; a dropped last pass is not in the image nor in spp
}

Spectrum VcmIntegrator::sample_pixel(int x, int y, int index, Sampler& sampler, PixelContext& ctx) const {
    const State& st = *state_;
    const Scene& scene = ctx.scene;
    const RenderOptions& options = ctx.options;
    const int max_segments = options.max_depth + 1;
    const int W = scene.camera.width(), H = scene.camera.height();
    const float pixels = float(W) * float(H);
    const float n_light = float(st.light_paths);
    const uint64_t path = uint64_t(y - st.window.y0) * uint64_t(st.window.width()) + uint64_t(x - st.window.x0);
    const LightVertex* lv_begin = st.vertices.data() + st.path_begin[size_t(path)];
    const LightVertex* lv_end = st.vertices.data() + st.path_begin[size_t(path) + 1];
    RngStream rng{Pcg32::stream(hash_combine(options.seed, 0x76636d63616d6572ull), path, uint64_t(uint32_t(index)))};
    const float mis_vm = st.mis_vm, mis_vc = st.mis_vc;
    const bool drop_vm = test_hooks.drop_vm_in_dvc;
    Spectrum L_merged;  // merging's share of L (the rest is the connections')

    // ---- light tracing: the light path's vertices joined to the lens (t = 1)
    if (connect_) {
        for (const LightVertex* v = lv_begin; v != lv_end; ++v) {
            if (v->segments + 1 > max_segments) continue;
            auto cs = scene.camera.sample_Wi(v->hit.p, rng.get_2d());
            if (!cs || !(cs->pdf_w > 0)) continue;
            const Vec3f to_cam = cs->wi;
            const Spectrum f = v->bsdf.eval(v->wo, to_cam, Transport::Importance);
            if (f.is_black()) continue;
            float pos = 0, dir = 0;
            scene.camera.pdf_We(-to_cam, pos, dir);
            const float cos_here = abs_cos(v->bsdf, to_cam);
            const float camera_a = dir * pixels * cos_here / (cs->distance * cs->distance);
            const float rev = v->bsdf.pdf(to_cam, v->wo, Transport::Radiance) * v->cont;
            const float w_light = mul(mis(camera_a / n_light), mis_vm + v->mis.dvcm + mul(v->mis.dvc, mis(rev)));
            const float weight = 1 / (w_light + 1);
            Spectrum L = v->beta * f * (cs->importance / cs->pdf_w) * weight;
            if (L.is_black()) continue;
            ++ctx.counters.rays;
            Ray shadow = spawn_ray_to(v->hit.as_hit(), cs->p_lens);
            if (scene.occluded(shadow)) continue;
            ctx.splats.add(cs->raster, L);
            if (technique_films_) ctx.splats.add(cs->raster, L, 2);
        }
    }

    // ---- the camera subpath
    const Vec2f offset = ctx.filter.sample_offset(sampler.get_pixel_2d());
    const Vec2f lens = sampler.get_2d();
    Ray ray = scene.camera.generate_ray({float(x) + 0.5f + offset.x, float(y) + 0.5f + offset.y}, lens);
    ++ctx.counters.rays;
    float cam_pos = 0, cam_dir = 0;
    scene.camera.pdf_We(ray.d, cam_pos, cam_dir);
    PartialMis m;
    m.dvcm = mis(n_light / (cam_dir * pixels));
    Spectrum L(0.0f), beta(1.0f);
    bool specular_path = true;
    thread_local std::vector<uint32_t> found;
    for (int segments = 1;; ++segments) {
        SurfaceHit hit;
        if (!scene.intersect(ray, hit)) {
            // The environment, hit by chance: weighted against choosing its direction (next-event
            // estimation) and against light paths starting there.
            for (int li : scene.infinite_lights) {
                const Spectrum Le = Le_infinite(scene.lights[size_t(li)], ray.d);
                if (Le.is_black()) continue;
                if (segments == 1 || (connect_ && !specular_path)) {
                    float w = 1;
                    if (segments > 1) {
                        const float pick = scene.light_sampler.pmf(li);
                        float pos = 0, dir = 0;
                        pdf_Le(scene.lights[size_t(li)], Ray{ray.o + ray.d, -ray.d}, -ray.d, pos, dir);
                        const float direct_a = pick * pdf_Li(scene.lights[size_t(li)], ray.o, ray.d, {}, {});
                        const float emission_w = pick * pos * dir;
                        w = 1 / (1 + mul(mis(direct_a), m.dvcm) + mul(mis(emission_w), m.dvc));
                    }
                    L += beta * Le * w;
                } else if (specular_path) {
                    L += beta * Le;
                }
            }
            break;
        }
        const SurfaceBsdf bsdf(scene, hit);
        const Vec3f wo = -ray.d;
        const float cos_in = abs_cos(bsdf, wo);
        if (!(cos_in > 0)) break;
        m.dvcm *= mis(distance_squared(ray.o, hit.p));
        m.dvcm /= mis(cos_in);
        m.dvc /= mis(cos_in);
        m.dvm /= mis(cos_in);

        // ---- an emitter hit by chance (s = 0)
        if (hit.light >= 0) {
            const Light& light = scene.lights[size_t(hit.light)];
            const Spectrum Le = L_emitted(light, hit.ng, wo);
            if (!Le.is_black()) {
                if (segments == 1 || specular_path) {
                    L += beta * Le;
                } else if (connect_) {
                    const float pick = scene.light_sampler.pmf(hit.light);
                    float pos = 0, dir = 0;
                    pdf_Le(light, Ray{hit.p, wo}, hit.ng, pos, dir);
                    const float direct_a = pick * pos, emission_w = pick * pos * dir;
                    const float w = 1 / (1 + mul(mis(direct_a), m.dvcm) + mul(mis(emission_w), m.dvc));
                    L += beta * Le * w;
                }
            }
        }
        if (segments >= max_segments) break;
        const float cont = continuation(bsdf);

        if (!bsdf.is_delta()) {
            // ---- next-event estimation (s = 1)
            if (connect_ && scene.light_sampler.size() > 0) {
                int li;
                float pick;
                const LightSample ls = sample_light(scene, hit.p, rng.get_1d(), rng.get_2d(), li, pick);
                if (usable(ls)) {
                    const Spectrum f = bsdf.eval(wo, ls.wi, Transport::Radiance);
                    if (!f.is_black()) {
                        const float dist2 = std::isinf(ls.distance) ? 1.0f : ls.distance * ls.distance;
                        const LightDensities d = light_densities(scene, li, ls.p_light, ls.n_light, hit.p, ls.wi, dist2);
                        const float dir_pdf = bsdf.pdf(wo, ls.wi, Transport::Radiance) * cont;
                        const float rev_pdf = bsdf.pdf(ls.wi, wo, Transport::Importance) * cont;
                        const float w_light = d.delta ? 0.0f : mis(dir_pdf / (pick * d.direct_w));
                        const float w_camera = d.direct_w > 0
                            ? mul(mis(d.emission_w * abs_cos(bsdf, ls.wi) / (d.direct_w * d.cos_light)),
                                  mis_vm + m.dvcm + mul(m.dvc, mis(rev_pdf)))
                            : 0.0f;
                        const float w = 1 / (w_light + 1 + w_camera);
                        const Spectrum c = beta * f * ls.radiance * (w / (ls.pdf_w * pick));
                        if (!c.is_black()) {
                            const Ray shadow = std::isinf(ls.distance) ? spawn_ray(hit, ls.wi) : spawn_ray_to(hit, ls.p_light);
                            ++ctx.counters.rays;
                            if (!scene.occluded(shadow)) L += c;
                        }
                    }
                }
            }
            // ---- connections to the vertices of this pixel's light path (s > 1, t > 1)
            if (connect_) {
                for (const LightVertex* v = lv_begin; v != lv_end; ++v) {
                    if (segments + v->segments + 1 > max_segments) continue;
                    Vec3f d = v->hit.p - hit.p;
                    const float dist2 = length_squared(d);
                    if (!(dist2 > 0)) continue;
                    d = d / std::sqrt(dist2);
                    const Spectrum fc = bsdf.eval(wo, d, Transport::Radiance);
                    if (fc.is_black()) continue;
                    const Spectrum fl = v->bsdf.eval(v->wo, -d, Transport::Importance);
                    if (fl.is_black()) continue;
                    const float cam_dir_a = bsdf.pdf(wo, d, Transport::Radiance) * cont * abs_cos(v->bsdf, d) / dist2;
                    const float cam_rev = bsdf.pdf(d, wo, Transport::Importance) * cont;
                    const float light_dir_a = v->bsdf.pdf(v->wo, -d, Transport::Importance) * v->cont * abs_cos(bsdf, d) / dist2;
                    const float light_rev = v->bsdf.pdf(-d, v->wo, Transport::Radiance) * v->cont;
                    const float w_light = mul(mis(cam_dir_a), mis_vm + v->mis.dvcm + mul(v->mis.dvc, mis(light_rev)));
                    const float w_camera = mul(mis(light_dir_a), mis_vm + m.dvcm + mul(m.dvc, mis(cam_rev)));
                    const float w = 1 / (w_light + 1 + w_camera);
                    const Spectrum c = beta * fc * fl * v->beta * (w / dist2);
                    if (c.is_black()) continue;
                    ++ctx.counters.rays;
                    Ray shadow = spawn_ray_to(hit, v->hit.p);
                    const float len = length(v->hit.p - shadow.o);
                    const float margin = (dot(abs(v->hit.ng), v->hit.p_error) + max_component(v->hit.p_error)) * 2;
                    if (len > 0) shadow.tmax = std::min(shadow.tmax, std::max(0.0f, 1 - margin / len));
                    if (!scene.occluded(shadow)) L += c;
                }
            }
            // ---- merging with the light vertices of every path within the radius
            if (merge_ && !st.vertices.empty()) {
                const float r2 = st.radius * st.radius;
                Spectrum sum(0.0f);
                st.grid.for_each_in_radius(hit.p, [&](uint32_t i, float d2) {
                    if (d2 > r2) return;
                    const LightVertex& v = st.vertices[i];
                    if (segments + v.segments > max_segments) return;
                    const Vec3f wi = merge_direction(bsdf, v.wo, v.hit.ng);
                    const Spectrum f = merge_f(bsdf, wo, wi);
                    if (f.is_black()) return;
                    const float cam_dir = bsdf.pdf(wo, wi, Transport::Radiance) * cont;
                    const float cam_rev = bsdf.pdf(wi, wo, Transport::Importance) * v.cont;
                    const float w_light = mul(v.mis.dvcm, mis_vc) + mul(v.mis.dvm, mis(cam_dir));
                    const float w_camera = mul(m.dvcm, mis_vc) + mul(m.dvm, mis(cam_rev));
                    sum += f * v.beta / (w_light + 1 + w_camera);
                });
                const Spectrum merged = beta * sum * (st.vm_normalization * test_hooks.merge_scale);
                L += merged;
                L_merged += merged;
            }
        }

        // ---- continue the camera path
        const float u_lobe = sampler.get_1d();
        const Vec2f u_dir = sampler.get_2d();
        auto bs = bsdf.sample(wo, u_lobe, u_dir, Transport::Radiance);
        if (!bs || !(cont > 0) || rng.get_1d() >= cont) break;
        const float cos_out = abs_cos(bsdf, bs->wi);
        if (bs->is_delta) {
            m.dvcm = 0;
            m.dvc = mul(m.dvc, mis(cos_out));
            m.dvm = mul(m.dvm, mis(cos_out));
        } else {
            const float pdf = bs->pdf * cont;
            const float rev = bsdf.pdf(bs->wi, wo, Transport::Importance) * cont;
            const float g = mis(cos_out / pdf);
            const float dvc = mul(g, mul(m.dvc, mis(rev)) + m.dvcm + (drop_vm ? 0.0f : mis_vm));
            const float dvm = mul(g, mul(m.dvm, mis(rev)) + mul(m.dvcm, mis_vc) + 1);
            m = {mis(1 / pdf), dvc, dvm};
        }
        specular_path = specular_path && bs->is_delta;
        beta *= bs->weight / cont;
        if (beta.is_black() || !beta.is_valid()) break;
        ray = spawn_ray(hit, bs->wi);
        ++ctx.counters.rays;
    }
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
