#include "integrators/many_lights/virtual_lights.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "core/parallel.h"
#include "integrators/sample_streams.h"
#include "integrators/subpath.h"

namespace neumann {

bool parse_direct_light(const std::string& name, DirectLight& out) {
    if (name == "nee") out = DirectLight::Nee;
    else if (name == "vpl") out = DirectLight::Origins;
    else if (name == "points") out = DirectLight::Points;
    else return false;
    return true;
}

namespace {

constexpr int64_t vpl_paths_per_chunk = 2048;

struct ChunkLights {
    std::vector<VirtualLight> lights;
    std::vector<SurfaceBsdf> bsdfs;  // Surface lights' bsdf index is into this vector until merged
    uint64_t rays = 0;
};

bool emits_both_sides(const Light& light) {
    if (const auto* t = std::get_if<TriangleLight>(&light)) return t->two_sided;
    if (const auto* s = std::get_if<SphereLight>(&light)) return s->two_sided;
    return false;
}

/// A bound on the rounding error of a point computed from a few products and sums (as
/// start_light_path bounds the origin of an emitted ray).
Vec3f point_error(const Vec3f& p) { return abs(p) * gamma_bound(16) + Vec3f(1e-30f); }

/// The origin of a light path as a virtual light.
void store_origin(const Scene& scene, const LightPathStart& s, double inv_n, std::vector<VirtualLight>& out) {
    const Light& light = scene.lights[size_t(s.light)];
    const EmitSample& e = s.emit;
    VirtualLight v;
    v.light = s.light;
    v.events = 0;
    if (s.infinite) {
        // The direction's density: a directional light's is 1 (a delta), an environment's its pdf.
        v.kind = VirtualLightKind::Directional;
        v.n = e.ray.d;
        v.weight = e.Le * float(1.0 / (double(s.pick) * double(e.pdf_dir_w)) * inv_n);
    } else if (e.n_light == Vec3f(0)) {
        v.kind = VirtualLightKind::Point;
        v.p = e.ray.o;
        v.weight = Spectrum(float(1.0 / (double(s.pick) * double(e.pdf_pos_a)) * inv_n));
    } else {
        v.kind = VirtualLightKind::Emitter;
        v.p = e.ray.o;
        v.n = e.n_light;
        v.p_error = point_error(e.ray.o);
        v.two_sided = emits_both_sides(light);
        v.weight = Spectrum(float(1.0 / (double(s.pick) * double(e.pdf_pos_a)) * inv_n));
    }
    if (v.weight.is_valid() && !v.weight.is_black()) out.push_back(v);
}

/// One light path; appends its virtual lights to out.
void trace_path(const Scene& scene, const VirtualLightTracing& opt, int64_t path, double inv_n, ChunkLights& out) {
    RngStream rng{Pcg32::stream(hash_combine(opt.seed, 0x76706c2d70617468ull), uint64_t(uint32_t(opt.iteration)),
                                uint64_t(path))};
    const std::optional<LightPathStart> start = start_light_path(scene, rng);
    if (!start) return;
    if (opt.direct == DirectLight::Origins) store_origin(scene, *start, inv_n, out.lights);
    Ray ray = start->ray;
    Spectrum beta = start->beta;
    // A Surface VPL after k bounces adds k + 1 events to a connection.
    for (int bounces = 0; bounces + 1 <= opt.max_events; ++bounces) {
        SurfaceHit hit;
        ++out.rays;
        if (!scene.intersect(ray, hit)) return;
        const SurfaceBsdf bsdf(scene, hit);
        const Vec3f wo = -ray.d;
        if (!bsdf.is_delta()) {
            VirtualLight v;
            v.kind = VirtualLightKind::Surface;
            v.p = hit.p;
            v.wi = wo;
            v.n = dot(bsdf.frame.n, wo) < 0 ? -bsdf.frame.n : bsdf.frame.n;
            v.p_error = hit.p_error;
            v.weight = beta * float(inv_n * double(opt.weight_scale));
            v.events = uint16_t(bounces + 1);
            v.two_sided = bsdf_has_transmission(bsdf.bsdf);
            v.bsdf = uint32_t(out.bsdfs.size());
            out.bsdfs.push_back(bsdf);
            out.lights.push_back(v);
        }
        if (bounces + 2 > opt.max_events) return;  // no later vertex could be used
        const float u_lobe = rng.get_1d();
        const Vec2f u = rng.get_2d();
        auto bs = bsdf.sample(wo, u_lobe, u, Transport::Importance);
        if (!bs) return;
        const Spectrum next = beta * bs->weight;
        // Russian roulette by the change of throughput: paths that lose flux end early and the
        // survivors carry it on (unbiased), so each VPL carries about the same power.
        const float before = beta.max_component(), after = next.max_component();
        const float q = before > 0 ? std::min(1.0f, after / before) : 0.0f;
        if (!(q > 0) || rng.get_1d() >= q) return;
        beta = next / q;
        if (!beta.is_valid()) return;
        ray = spawn_ray(hit, bs->wi);
    }
}

/// K numbers in [0, 1), one in each stratum [j/K, (j+1)/K), in an order shuffled by rng.
std::vector<float> shuffled_strata(int k, RngStream& rng) {
    std::vector<float> u(static_cast<size_t>(k));
    for (int j = 0; j < k; ++j) u[size_t(j)] = std::min((float(j) + rng.get_1d()) / float(k), one_minus_epsilon);
    for (int j = k - 1; j > 0; --j) std::swap(u[size_t(j)], u[size_t(std::min(j, int(rng.get_1d() * float(j + 1))))]);
    return u;
}

/// The scene's lights as points: point, spot and directional lights once each, and the area and
/// environment lights split into points and directions (Latin-hypercube stratified), shared out by
/// power.
void store_light_points(const Scene& scene, const VirtualLightTracing& opt, std::vector<VirtualLight>& out) {
    double area_power = 0;
    for (const Light& l : scene.lights)
        if (!is_delta_light(l)) area_power += double(light_power(l).average());
    for (size_t li = 0; li < scene.lights.size(); ++li) {
        const Light& light = scene.lights[li];
        VirtualLight v;
        v.light = int32_t(li);
        v.events = 0;
        if (const auto* d = std::get_if<DirectionalLight>(&light)) {
            v.kind = VirtualLightKind::Directional;
            v.n = d->direction;
            v.weight = d->irradiance;
            out.push_back(v);
            continue;
        }
        if (std::holds_alternative<PointLight>(light) || std::holds_alternative<SpotLight>(light)) {
            v.kind = VirtualLightKind::Point;
            v.p = std::holds_alternative<PointLight>(light) ? std::get<PointLight>(light).position
                                                              : std::get<SpotLight>(light).position;
            v.weight = Spectrum(1.0f);
            out.push_back(v);
            continue;
        }
        const double power = double(light_power(light).average());
        if (!(power > 0) || !(area_power > 0)) continue;
        const int k = std::max(1, int(std::lround(double(opt.light_points) * power / area_power)));
        RngStream rng{Pcg32::stream(hash_combine(opt.seed, 0x6c2d706f696e7473ull), uint64_t(uint32_t(opt.iteration)),
                                    uint64_t(li))};
        const std::vector<float> ux = shuffled_strata(k, rng), uy = shuffled_strata(k, rng);
        for (int j = 0; j < k; ++j) {
            const Vec2f u{ux[size_t(j)], uy[size_t(j)]};
            if (const auto* t = std::get_if<TriangleLight>(&light)) {
                if (!(t->area > 0)) break;
                v.kind = VirtualLightKind::Emitter;
                v.p = t->point(square_to_triangle(u));
                v.n = t->n;
                v.two_sided = t->two_sided;
                v.weight = Spectrum(t->area / float(k));
            } else if (const auto* s = std::get_if<SphereLight>(&light)) {
                if (!(s->radius > 0)) break;
                v.kind = VirtualLightKind::Emitter;
                v.n = square_to_uniform_sphere(u);
                v.p = s->center + v.n * s->radius;
                v.two_sided = s->two_sided;
                v.weight = Spectrum(s->surface_area() / float(k));
            } else {
                // An environment light: directions by its own importance sampling.
                const Vec3f c = scene.bounds().center();
                const LightSample ls = sample_Li(light, c, u);
                if (!(ls.pdf_w > 0) || ls.radiance.is_black()) continue;
                v.kind = VirtualLightKind::Directional;
                v.n = -ls.wi;
                v.weight = ls.radiance / (ls.pdf_w * float(k));
            }
            v.p_error = point_error(v.p);
            if (v.weight.is_valid() && !v.weight.is_black()) out.push_back(v);
        }
    }
}

}  // namespace

void trace_virtual_lights(const Scene& scene, const VirtualLightTracing& opt, VirtualLightSet& out) {
    const int64_t paths = std::max<int64_t>(opt.paths, 0);
    const int64_t chunks = opt.max_events >= 0 ? (paths + vpl_paths_per_chunk - 1) / vpl_paths_per_chunk : 0;
    const bool trace = opt.direct == DirectLight::Origins || opt.max_events >= 1;
    std::vector<ChunkLights> per_chunk(size_t(trace ? chunks : 0));
    const double inv_n = paths > 0 ? 1.0 / double(paths) : 0.0;
    parallel_for(0, int64_t(per_chunk.size()), [&](int64_t c) {
        // The driver drops a pass interrupted here, as it drops one interrupted in its pixels.
        if (opt.cancel && opt.cancel->load(std::memory_order_relaxed)) return;
        ChunkLights& ch = per_chunk[size_t(c)];
        const int64_t end = std::min(paths, (c + 1) * vpl_paths_per_chunk);
        for (int64_t i = c * vpl_paths_per_chunk; i < end; ++i) trace_path(scene, opt, i, inv_n, ch);
    });
    std::vector<VirtualLight> points;
    if (opt.direct == DirectLight::Points && opt.max_events >= 0) store_light_points(scene, opt, points);

    // Counting sort by events, stable: within a class, path order (then the light points).
    int max_events = 0;
    size_t total = points.size(), bsdfs = 0;
    for (const ChunkLights& ch : per_chunk) {
        total += ch.lights.size();
        bsdfs += ch.bsdfs.size();
        for (const VirtualLight& v : ch.lights) max_events = std::max(max_events, int(v.events));
    }
    out.lights.clear();
    out.bsdfs.clear();
    out.lights.resize(total);
    out.bsdfs.reserve(bsdfs);
    std::vector<size_t> start(size_t(max_events) + 2, 0);
    for (const ChunkLights& ch : per_chunk)
        for (const VirtualLight& v : ch.lights) ++start[size_t(v.events) + 1];
    start[1] += points.size();
    for (size_t e = 1; e < start.size(); ++e) start[e] += start[e - 1];
    out.events_end.assign(start.begin() + 1, start.end());
    out.rays = 0;
    out.surface_lights = 0;
    for (const ChunkLights& ch : per_chunk) {
        const uint32_t base = uint32_t(out.bsdfs.size());
        out.bsdfs.insert(out.bsdfs.end(), ch.bsdfs.begin(), ch.bsdfs.end());
        for (VirtualLight v : ch.lights) {
            if (v.kind == VirtualLightKind::Surface) {
                v.bsdf += base;
                ++out.surface_lights;
            }
            out.lights[start[v.events]++] = v;
        }
        out.rays += ch.rays;
    }
    for (const VirtualLight& v : points) out.lights[start[0]++] = v;
    out.paths = paths;
}

namespace {

/// A shadow ray from x to a point on another surface, stopping short of it by its error bound as
/// well as by spawn_ray_to's relative margin (as subpath.h's unoccluded does). The bound is along
/// the normal n; a ray that meets the surface at a grazing angle finds it that much farther from p
/// along the ray (1 / |cos|): inside a sphere, chords a few hundredths long would otherwise end on
/// the wall just before the point.
Ray shadow_to_surface(const SurfaceHit& x, const Vec3f& p, const Vec3f& n, const Vec3f& p_error) {
    Ray r = spawn_ray_to(x, p);
    const float d = length(p - r.o);
    if (!(d > 0)) return r;
    const float cos_p = std::max(abs_dot(n, p - r.o) / d, 1e-3f);
    const float margin = (dot(abs(n), p_error) + max_component(p_error)) * 2 / cos_p;
    r.tmax = std::min(r.tmax, std::max(0.0f, 1 - margin / d));
    return r;
}

}  // namespace

Spectrum connect_unshadowed(const Scene& scene, const VirtualLightSet& set, const VirtualLight& v, const SurfaceHit& x,
                            const SurfaceBsdf& bx, const Vec3f& wo, float clamp, Ray& shadow) {
    switch (v.kind) {
        case VirtualLightKind::Surface:
        case VirtualLightKind::Emitter: {
            const Vec3f d = v.p - x.p;
            const float d2 = length_squared(d);
            if (!(d2 > 0)) return {};
            const Vec3f dir = d / std::sqrt(d2);
            const Spectrum fx = bx.eval(wo, dir, Transport::Radiance);
            if (fx.is_black()) return {};
            // What the light sends back along -dir, with its own |cos| (in the BSDF value for a VPL).
            Spectrum emitted;
            float cos_v;
            if (v.kind == VirtualLightKind::Surface) {
                const SurfaceBsdf& bv = set.bsdfs[v.bsdf];
                emitted = bv.eval(v.wi, -dir, Transport::Importance);
                cos_v = abs_dot(bv.frame.n, dir);
            } else {
                cos_v = abs_dot(v.n, dir);
                emitted = L_emitted(scene.lights[size_t(v.light)], v.n, -dir) * cos_v;
            }
            if (emitted.is_black()) return {};
            const float g = abs_dot(bx.frame.n, dir) * cos_v / d2;
            shadow = shadow_to_surface(x, v.p, v.kind == VirtualLightKind::Surface ? set.bsdfs[v.bsdf].ng : v.n, v.p_error);
            return fx * emitted * v.weight * (clamp_scale(g, clamp) / d2);
        }
        case VirtualLightKind::Point: {
            // The light's own intensity toward x over d^2 (a spot light's falloff included).
            const LightSample ls = sample_Li(scene.lights[size_t(v.light)], x.p, Vec2f{0.5f, 0.5f});
            if (!(ls.pdf_w > 0) || ls.radiance.is_black()) return {};
            const Spectrum fx = bx.eval(wo, ls.wi, Transport::Radiance);
            if (fx.is_black()) return {};
            shadow = spawn_ray_to(x, ls.p_light);
            return fx * ls.radiance * v.weight;
        }
        case VirtualLightKind::Directional: {
            const Vec3f dir = -v.n;
            const Spectrum fx = bx.eval(wo, dir, Transport::Radiance);
            if (fx.is_black()) return {};
            shadow = spawn_ray(x, dir);
            return fx * v.weight;
        }
    }
    return {};
}

}  // namespace neumann
