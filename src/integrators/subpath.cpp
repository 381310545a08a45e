// Subpath random walks and the unweighted connection of two vertices (Veach 1997, 10.2;
// pbrt-v3 16.3.2). Equation numbers refer to docs/bdpt.md.
#include "integrators/subpath.h"

#include "samplers/metropolis_sampler.h"
#include "samplers/pss_sampler.h"
#include "samplers/sampler.h"

namespace neumann {

namespace {

Transport other(Transport m) { return m == Transport::Radiance ? Transport::Importance : Transport::Radiance; }

float scene_radius(const Scene& scene) {
    Bounds3f b = scene.bounds();
    return std::max(length(b.hi - b.lo) * 0.5f, 1e-3f);
}

bool drops_correction(const SubpathTestHooks* hooks) { return hooks && hooks->drop_shading_normal_correction; }

}  // namespace

bool unoccluded(const Scene& scene, const PathVertex& a, const PathVertex& b, uint64_t& rays) {
    ++rays;
    const PathVertex& from = a.type == VertexType::Surface ? a : b;
    const PathVertex& to = a.type == VertexType::Surface ? b : a;
    if (from.type != VertexType::Surface) {
        // Neither is a surface (cannot happen for the strategies used: s + t >= 3).
        Ray r{from.p, normalize(to.p - from.p)};
        r.tmax = length(to.p - from.p) * (1 - 1e-4f);
        return !scene.occluded(r);
    }
    Ray r = to.infinite ? spawn_ray(from.hit, -to.ng) : spawn_ray_to(from.hit, to.p);
    if (to.type == VertexType::Surface) {
        // Stop short of the far surface by its own error bound as well as by the relative margin.
        float d = length(to.p - r.o);
        float margin = (dot(abs(to.ng), to.hit.p_error) + max_component(to.hit.p_error)) * 2;
        if (d > 0) r.tmax = std::min(r.tmax, std::max(0.0f, 1 - margin / d));
    }
    return !scene.occluded(r);
}

Spectrum importance_f(const PathVertex& v, const PathVertex& next, const SubpathTestHooks* hooks) {
    Spectrum f = vertex_f(v, next, Transport::Importance);
    if (!drops_correction(hooks) || f.is_black()) return f;
    Vec3f wi = next.infinite ? -next.ng : normalize(next.p - v.p);
    return f / v.bsdf->adjoint_correction(v.wo, wi, Transport::Importance);
}


template <SampleStream Stream>
int random_walk(const Scene& scene, Ray ray, Stream& sampler, Spectrum beta, float pdf_w, int max_vertices,
                Transport mode, PathVertex* path, uint64_t& rays, const SubpathTestHooks* hooks) {
    if (max_vertices <= 0) return 0;
    int n = 0;
    float pdf_fwd = pdf_w;
    for (;;) {
        SurfaceHit hit;
        ++rays;
        PathVertex& prev = path[n - 1];
        if (!scene.intersect(ray, hit)) {
            if (mode == Transport::Radiance) {
                // Escaped: a vertex on "the" infinite light (all of them together), eq. (10).
                PathVertex& v = path[n];
                v = PathVertex{};
                v.type = VertexType::Light;
                v.infinite = true;
                v.ng = -ray.d;
                v.p = ray.o + ray.d * (4 * scene_radius(scene));
                v.beta = beta;
                v.pdf_fwd = pdf_fwd;  // solid angle (convert_density toward an infinite vertex)
                ++n;
            }
            break;
        }
        PathVertex& v = path[n];
        v = make_surface_vertex(scene, hit, ray.d, beta);
        v.pdf_fwd = convert_density(prev, pdf_fwd, v);
        if (++n >= max_vertices) break;
        float u_lobe = sampler.get_1d();
        Vec2f u = sampler.get_2d();
        auto bs = v.bsdf->sample(v.wo, u_lobe, u, mode);
        if (!bs) break;
        if (mode == Transport::Importance && drops_correction(hooks))
            bs->weight = bs->weight / v.bsdf->adjoint_correction(v.wo, bs->wi, mode);
        beta *= bs->weight;
        pdf_fwd = bs->pdf;
        float pdf_rev = v.bsdf->pdf(bs->wi, v.wo, other(mode));
        if (bs->is_delta) {
            v.delta = true;
            pdf_fwd = pdf_rev = 0;
        }
        prev.pdf_rev = convert_density(v, pdf_rev, prev);
        if (beta.is_black() || !beta.is_valid()) break;
        ray = spawn_ray(hit, bs->wi);
    }
    return n;
}

template <SampleStream Stream>
int generate_camera_subpath(const Scene& scene, const Ray& ray, Stream& sampler, int max_vertices, PathVertex* path,
                            uint64_t& rays) {
    if (max_vertices <= 0) return 0;
    // The ray was generated with density proportional to the pixel's importance: beta = We / pdf = 1.
    path[0] = make_camera_vertex(ray.o, Spectrum(1.0f));
    float pdf_pos = 0, pdf_dir = 0;
    scene.camera.pdf_We(ray.d, pdf_pos, pdf_dir);
    path[0].pdf_fwd = pdf_pos;
    return random_walk(scene, ray, sampler, Spectrum(1.0f), pdf_dir, max_vertices - 1, Transport::Radiance, path + 1,
                       rays) + 1;
}

template <SampleStream Stream>
std::optional<LightPathStart> start_light_path(const Scene& scene, Stream& sampler) {
    if (scene.light_sampler.size() == 0) return std::nullopt;
    float u_light = sampler.get_1d();
    Vec2f u_pos = sampler.get_2d(), u_dir = sampler.get_2d();
    LightPathStart s;
    s.light = scene.light_sampler.sample(u_light, s.pick);
    if (s.light < 0 || !(s.pick > 0)) return std::nullopt;
    const Light& light = scene.lights[size_t(s.light)];
    s.emit = sample_Le(light, u_pos, u_dir);
    const EmitSample& e = s.emit;
    if (!(e.pdf_pos_a > 0) || !(e.pdf_dir_w > 0) || e.Le.is_black()) return std::nullopt;
    s.infinite = is_infinite_light(light);
    // Point and spot lights have no surface: no cosine at the origin.
    float cos_l = e.n_light == Vec3f(0) ? 1.0f : std::abs(dot(e.n_light, e.ray.d));
    s.beta = e.Le * (cos_l / (s.pick * e.pdf_pos_a * e.pdf_dir_w));
    s.ray = e.ray;
    if (!s.infinite && !(e.n_light == Vec3f(0))) {
        // The origin lies on the emitting surface: step off it as spawned rays do, with a bound on
        // the rounding of an interpolated point, or the walk would find the emitter itself at t = 0.
        Vec3f p_error = abs(s.ray.o) * gamma_bound(16) + Vec3f(1e-30f);
        s.ray.o = offset_ray_origin(s.ray.o, p_error, e.n_light, s.ray.d);
    }
    return s;
}

template <SampleStream Stream>
int generate_light_subpath(const Scene& scene, Stream& sampler, int max_vertices, PathVertex* path, uint64_t& rays,
                           const SubpathTestHooks* hooks) {
    if (max_vertices <= 0) return 0;
    const std::optional<LightPathStart> start = start_light_path(scene, sampler);
    if (!start) return 0;
    const EmitSample& e = start->emit;
    PathVertex& v0 = path[0];
    v0 = PathVertex{};
    v0.type = VertexType::Light;
    v0.p = e.ray.o;
    v0.ng = e.n_light;
    v0.light = start->light;
    v0.infinite = start->infinite;
    v0.beta = e.Le / (start->pick * e.pdf_pos_a);
    v0.pdf_fwd = start->pick * e.pdf_pos_a;
    int n = random_walk(scene, start->ray, sampler, start->beta, e.pdf_dir_w, max_vertices - 1, Transport::Importance,
                        path + 1, rays, hooks) + 1;
    if (v0.infinite) {
        // For infinite lights the roles swap: the "position" is the direction (solid angle, over all
        // infinite lights), the "direction" the point on the disk, whose planar density becomes an
        // area density at the first hit through its cosine (eq. 11).
        if (n > 1) path[1].pdf_fwd = e.pdf_pos_a * (path[1].on_surface() ? std::abs(dot(e.ray.d, path[1].ng)) : 1.0f);
        v0.pdf_fwd = infinite_light_density(scene, -e.ray.d);
    }
    return n;
}

// The stream types the integrators and tests drive the walks with.
#define NEU_SUBPATH_FOR(S)                                                                                      \
    template int random_walk<S>(const Scene&, Ray, S&, Spectrum, float, int, Transport, PathVertex*, uint64_t&, \
                                const SubpathTestHooks*);                                                       \
    template int generate_camera_subpath<S>(const Scene&, const Ray&, S&, int, PathVertex*, uint64_t&);          \
    template int generate_light_subpath<S>(const Scene&, S&, int, PathVertex*, uint64_t&, const SubpathTestHooks*); \
    template std::optional<LightPathStart> start_light_path<S>(const Scene&, S&);
NEU_SUBPATH_FOR(Sampler)
NEU_SUBPATH_FOR(RngStream)
NEU_SUBPATH_FOR(PssSampler)
NEU_SUBPATH_FOR(MetropolisStream)
#undef NEU_SUBPATH_FOR

}  // namespace neumann
