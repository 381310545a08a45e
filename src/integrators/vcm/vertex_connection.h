// The subpath walks of vertex connection and merging with the recursive MIS quantities of
// Georgiev's technical report (dVCM, dVC, dVM; section 4), at constant cost per vertex: a light
// subpath stored vertex by vertex, its connection to the lens (light tracing), and a camera
// subpath that connects to the lights (next-event estimation), to a light subpath's vertices
// (BDPT's connections) and, through a callback, merges. vcm/bpm and bdpt run them on their
// per-pixel streams, the Metropolis integrators on a chain's primary-sample-space streams.
#pragma once
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "integrators/direct_light.h"
#include "integrators/subpath.h"
#include "integrators/surface.h"
#include "scene/scene.h"

namespace neumann::vc {

/// The power heuristic's exponent on every density ratio (Georgiev's Mis(x) = x^beta, beta = 2).
inline float mis(float x) { return x * x; }

/// a b, with 0 whenever either is 0: a partial weight may overflow to infinity (a density near
/// zero), and a technique that is off multiplies it by 0, which must not make a NaN.
inline float mul(float a, float b) { return a == 0 || b == 0 ? 0.0f : a * b; }

/// The recursive MIS quantities of a subpath at its last vertex: dVCM for the vertex's own
/// density, dVC and dVM for the connection and merging techniques further back.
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

/// What the walks of one pass share.
struct WalkSettings {
    int max_segments = 1;   // max_depth + 1
    float mis_vm = 0;       // Mis(eta), eta = pi r^2 N_light (0: merging off)
    float mis_vc = 0;       // Mis(1 / eta) (0: connections off)
    bool connect = true;    // the connection techniques (light tracing, NEE, emitters hit, s, t > 1)
    bool drop_vm = false;   // test only: the merging term left out of the dVC recursion
    float n_light = 1;      // light subpaths traced per pass
    float pixels = 1;       // the camera's pixel count
};

/// Russian roulette by the BSDF's albedo, as a density factor both ways through the vertex.
inline float continuation(const SurfaceBsdf& bsdf) { return std::min(1.0f, bsdf_albedo(bsdf.bsdf).max_component()); }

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
                               const Vec3f& receiver, const Vec3f& wi, float dist2);

// ---- The recursion and the weights, one function per step, so that the walks below and the test
// that sums every technique's weight over a path (tests/integrators/vcm_weights_test.cpp) run
// the same formulas. Densities are those of the technique's own direction at a vertex (pdf) and
// the reverse one (rev), both times the vertex's Russian-roulette continuation.

/// A light subpath's start: the densities of choosing its origin by next-event estimation
/// (direct_a) and of emitting it (emission_w), and the cosine at the origin (finite lights).
inline PartialMis light_start(float direct_a, float emission_w, float cos_light, bool finite, bool delta,
                              const WalkSettings& ws) {
    PartialMis m;
    m.dvcm = mis(direct_a / emission_w);
    m.dvc = delta ? 0.0f : mis((finite ? cos_light : 1.0f) / emission_w);
    m.dvm = mul(m.dvc, ws.mis_vc);
    return m;
}

/// A camera subpath's start, from the camera ray's solid-angle density.
inline PartialMis camera_start(float cam_dir, const WalkSettings& ws) {
    PartialMis m;
    m.dvcm = mis(ws.n_light / (cam_dir * ws.pixels));
    return m;
}

/// Arriving at a vertex over a segment of squared length dist2 (area_density: whether the
/// segment's density is turned into an area one, i.e. not the first one from an infinite light),
/// with cosine cos_in there.
inline void arrive(PartialMis& m, float dist2, bool area_density, float cos_in) {
    if (area_density) m.dvcm *= mis(dist2);
    m.dvcm /= mis(cos_in);
    m.dvc /= mis(cos_in);
    m.dvm /= mis(cos_in);
}

/// Leaving a vertex in a sampled non-delta direction of cosine cos_out.
inline PartialMis scatter(const PartialMis& m, float cos_out, float pdf, float rev, const WalkSettings& ws) {
    const float g = mis(cos_out / pdf);
    const float dvc = mul(g, mul(m.dvc, mis(rev)) + m.dvcm + (ws.drop_vm ? 0.0f : ws.mis_vm));
    const float dvm = mul(g, mul(m.dvm, mis(rev)) + mul(m.dvcm, ws.mis_vc) + 1);
    return {mis(1 / pdf), dvc, dvm};
}

/// Leaving a vertex through a delta lobe: no technique can end a subpath here.
inline PartialMis scatter_delta(const PartialMis& m, float cos_out) {
    return {0, mul(m.dvc, mis(cos_out)), mul(m.dvm, mis(cos_out))};
}

/// Light tracing (t = 1): camera_a is the camera's area density of the light vertex (pixel count
/// included), rev the light vertex's density back toward its predecessor from the lens.
inline float lens_weight(const PartialMis& light, float camera_a, float rev, const WalkSettings& ws) {
    const float w_light = mul(mis(camera_a / ws.n_light), ws.mis_vm + light.dvcm + mul(light.dvc, mis(rev)));
    return 1 / (w_light + 1);
}

/// An emitter hit by the camera subpath (s = 0): the densities of next-event estimation choosing
/// that point (direct_a) and of emitting toward the camera path (emission_w), light choice included.
inline float emitter_hit_weight(const PartialMis& camera, float direct_a, float emission_w) {
    return 1 / (1 + mul(mis(direct_a), camera.dvcm) + mul(mis(emission_w), camera.dvc));
}

/// Next-event estimation (s = 1) from a camera vertex: dir_pdf is the BSDF's density toward the
/// light point, rev_pdf its density back along the camera path from there, cos_here the cosine at
/// the camera vertex toward the light; pick the light choice's probability.
inline float nee_weight(const PartialMis& camera, const LightDensities& d, float pick, float dir_pdf, float rev_pdf,
                        float cos_here, const WalkSettings& ws) {
    const float w_light = d.delta ? 0.0f : mis(dir_pdf / (pick * d.direct_w));
    const float w_camera = d.direct_w > 0
        ? mul(mis(d.emission_w * cos_here / (d.direct_w * d.cos_light)), ws.mis_vm + camera.dvcm + mul(camera.dvc, mis(rev_pdf)))
        : 0.0f;
    return 1 / (w_light + 1 + w_camera);
}

/// A connection of a light vertex and a camera vertex (s, t > 1): cam_dir_a / light_dir_a are the
/// area densities with which each side would have sampled the other's vertex, cam_rev /
/// light_rev each vertex's density back along its own subpath from the other.
inline float connection_weight(const PartialMis& light, const PartialMis& camera, float cam_dir_a, float cam_rev,
                               float light_dir_a, float light_rev, const WalkSettings& ws) {
    const float w_light = mul(mis(cam_dir_a), ws.mis_vm + light.dvcm + mul(light.dvc, mis(light_rev)));
    const float w_camera = mul(mis(light_dir_a), ws.mis_vm + camera.dvcm + mul(camera.dvc, mis(cam_rev)));
    return 1 / (w_light + 1 + w_camera);
}

/// Merging a light vertex at a camera vertex: cam_dir is the camera vertex's density toward the
/// light vertex's predecessor, cam_rev its density back along the camera path from there.
inline float merge_weight(const PartialMis& light, const PartialMis& camera, float cam_dir, float cam_rev,
                          const WalkSettings& ws) {
    const float w_light = mul(light.dvcm, ws.mis_vc) + mul(light.dvm, mis(cam_dir));
    const float w_camera = mul(camera.dvcm, ws.mis_vc) + mul(camera.dvm, mis(cam_rev));
    return 1 / (w_light + 1 + w_camera);
}

/// One light subpath from `rng`, its non-delta vertices appended to `out`.
template <class Stream>
void trace_light_path(const Scene& scene, const WalkSettings& ws, Stream& rng, std::vector<LightVertex>& out,
                      uint64_t& rays) {
    const std::optional<LightPathStart> start = start_light_path(scene, rng);
    if (!start) return;
    const EmitSample& e = start->emit;
    const bool finite = !start->infinite;
    const bool delta = is_delta_light(scene.lights[size_t(start->light)]);
    const float emission_w = start->pick * e.pdf_pos_a * e.pdf_dir_w;
    // The density with which next-event estimation is taken to choose this origin.
    const float direct_a = start->pick * (start->infinite ? (delta ? 1.0f : e.pdf_dir_w) : e.pdf_pos_a);
    const float cos_light = e.n_light == Vec3f(0) ? 1.0f : std::abs(dot(e.n_light, e.ray.d));
    PartialMis m = light_start(direct_a, emission_w, cos_light, finite, delta, ws);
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
        arrive(m, distance_squared(ray.o, hit.p), segments > 1 || finite, cos_in);
        const float cont = continuation(bsdf);
        if (!bsdf.is_delta()) out.push_back(LightVertex{{hit.p, hit.p_error, hit.ng}, bsdf, wo, beta, m, cont, segments});
        if (segments >= ws.max_segments - 1) break;  // no longer path can use what follows
        const float u_lobe = rng.get_1d();
        const Vec2f u = rng.get_2d();
        auto bs = bsdf.sample(wo, u_lobe, u, Transport::Importance);
        if (!bs || !(cont > 0) || rng.get_1d() >= cont) break;
        const float cos_out = abs_cos(bsdf, bs->wi);
        m = bs->is_delta ? scatter_delta(m, cos_out)
                         : scatter(m, cos_out, bs->pdf * cont, bsdf.pdf(bs->wi, wo, Transport::Radiance) * cont, ws);
        beta *= bs->weight / cont;
        if (beta.is_black() || !beta.is_valid()) break;
        ray = spawn_ray(hit, bs->wi);
    }
}

/// Light tracing (t = 1): each vertex of [begin, end) joined to a point on the lens, weighted and
/// handed to splat(raster, L) where visible.
template <class Stream, class Splat>
void connect_to_lens(const Scene& scene, const WalkSettings& ws, const LightVertex* begin, const LightVertex* end,
                     Stream& rng, Splat&& splat, uint64_t& rays) {
    for (const LightVertex* v = begin; v != end; ++v) {
        if (v->segments + 1 > ws.max_segments) continue;
        auto cs = scene.camera.sample_Wi(v->hit.p, rng.get_2d());
        if (!cs || !(cs->pdf_w > 0)) continue;
        const Vec3f to_cam = cs->wi;
        const Spectrum f = v->bsdf.eval(v->wo, to_cam, Transport::Importance);
        if (f.is_black()) continue;
        float pos = 0, dir = 0;
        scene.camera.pdf_We(-to_cam, pos, dir);
        const float cos_here = abs_cos(v->bsdf, to_cam);
        const float camera_a = dir * ws.pixels * cos_here / (cs->distance * cs->distance);
        const float rev = v->bsdf.pdf(to_cam, v->wo, Transport::Radiance) * v->cont;
        const float weight = lens_weight(v->mis, camera_a, rev, ws);
        Spectrum L = v->beta * f * (cs->importance / cs->pdf_w) * weight;
        if (L.is_black()) continue;
        ++rays;
        Ray shadow = spawn_ray_to(v->hit.as_hit(), cs->p_lens);
        if (scene.occluded(shadow)) continue;
        splat(cs->raster, L);
    }
}

/// No merging (bdpt, vcm with merging off, the Metropolis integrators).
struct NoMerging {
    Spectrum operator()(const SurfaceHit&, const SurfaceBsdf&, const Vec3f&, int, const PartialMis&, float,
                        const Spectrum&) const {
        return {};
    }
};

/// The camera subpath from `ray` (its first segment already counted in rays): the estimate of
/// every technique but light tracing, MIS-weighted. The camera stream takes the BSDF samples,
/// `rng` the light choices and Russian roulette. merge(hit, bsdf, wo, segments, partial MIS,
/// continuation, beta) returns the merged contribution at a non-delta vertex (added to L and to
/// *L_merged where given). light_begin/end: the vertices this path connects to.
template <class CameraStream, class Stream, class Merge>
Spectrum camera_walk(const Scene& scene, const WalkSettings& ws, Ray ray, CameraStream& sampler, Stream& rng,
                     const LightVertex* light_begin, const LightVertex* light_end, Merge&& merge, uint64_t& rays,
                     Spectrum* L_merged = nullptr) {
    const bool connect = ws.connect;
    float cam_pos = 0, cam_dir = 0;
    scene.camera.pdf_We(ray.d, cam_pos, cam_dir);
    PartialMis m = camera_start(cam_dir, ws);
    Spectrum L(0.0f), beta(1.0f);
    bool specular_path = true;
    for (int segments = 1;; ++segments) {
        SurfaceHit hit;
        if (!scene.intersect(ray, hit)) {
            // The environment, hit by chance: weighted against choosing its direction (next-event
            // estimation) and against light paths starting there.
            for (int li : scene.infinite_lights) {
                const Spectrum Le = Le_infinite(scene.lights[size_t(li)], ray.d);
                if (Le.is_black()) continue;
                if (segments == 1 || (connect && !specular_path)) {
                    float w = 1;
                    if (segments > 1) {
                        const float pick = scene.light_sampler.pmf(li);
                        float pos = 0, dir = 0;
                        pdf_Le(scene.lights[size_t(li)], Ray{ray.o + ray.d, -ray.d}, -ray.d, pos, dir);
                        const float direct_a = pick * pdf_Li(scene.lights[size_t(li)], ray.o, ray.d, {}, {});
                        const float emission_w = pick * pos * dir;
                        w = emitter_hit_weight(m, direct_a, emission_w);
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
        arrive(m, distance_squared(ray.o, hit.p), true, cos_in);

        // ---- an emitter hit by chance (s = 0)
        if (hit.light >= 0) {
            const Light& light = scene.lights[size_t(hit.light)];
            const Spectrum Le = L_emitted(light, hit.ng, wo);
            if (!Le.is_black()) {
                if (segments == 1 || specular_path) {
                    L += beta * Le;
                } else if (connect) {
                    const float pick = scene.light_sampler.pmf(hit.light);
                    float pos = 0, dir = 0;
                    pdf_Le(light, Ray{hit.p, wo}, hit.ng, pos, dir);
                    const float direct_a = pick * pos, emission_w = pick * pos * dir;
                    L += beta * Le * emitter_hit_weight(m, direct_a, emission_w);
                }
            }
        }
        if (segments >= ws.max_segments) break;
        const float cont = continuation(bsdf);

        if (!bsdf.is_delta()) {
            // ---- next-event estimation (s = 1)
            if (connect && scene.light_sampler.size() > 0) {
                int li;
                float pick;
                // Drawn in their own statements: a call's arguments are evaluated in an unspecified
                // order, so inside one call GCC and clang would draw the two in opposite orders.
                const float u_pick = rng.get_1d();
                const Vec2f u_light = rng.get_2d();
                const LightSample ls = sample_light(scene, hit.p, u_pick, u_light, li, pick);
                if (usable(ls)) {
                    const Spectrum f = bsdf.eval(wo, ls.wi, Transport::Radiance);
                    if (!f.is_black()) {
                        const float dist2 = std::isinf(ls.distance) ? 1.0f : ls.distance * ls.distance;
                        const LightDensities d = light_densities(scene, li, ls.p_light, ls.n_light, hit.p, ls.wi, dist2);
                        const float dir_pdf = bsdf.pdf(wo, ls.wi, Transport::Radiance) * cont;
                        const float rev_pdf = bsdf.pdf(ls.wi, wo, Transport::Importance) * cont;
                        const float w = nee_weight(m, d, pick, dir_pdf, rev_pdf, abs_cos(bsdf, ls.wi), ws);
                        const Spectrum c = beta * f * ls.radiance * (w / (ls.pdf_w * pick));
                        if (!c.is_black()) {
                            const Ray shadow = std::isinf(ls.distance) ? spawn_ray(hit, ls.wi) : spawn_ray_to(hit, ls.p_light);
                            ++rays;
                            if (!scene.occluded(shadow)) L += c;
                        }
                    }
                }
            }
            // ---- connections to the vertices of the light subpath (s > 1, t > 1)
            if (connect) {
                for (const LightVertex* v = light_begin; v != light_end; ++v) {
                    if (segments + v->segments + 1 > ws.max_segments) continue;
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
                    const float w = connection_weight(v->mis, m, cam_dir_a, cam_rev, light_dir_a, light_rev, ws);
                    const Spectrum c = beta * fc * fl * v->beta * (w / dist2);
                    if (c.is_black()) continue;
                    ++rays;
                    Ray shadow = spawn_ray_to(hit, v->hit.p);
                    const float len = length(v->hit.p - shadow.o);
                    const float margin = (dot(abs(v->hit.ng), v->hit.p_error) + max_component(v->hit.p_error)) * 2;
                    if (len > 0) shadow.tmax = std::min(shadow.tmax, std::max(0.0f, 1 - margin / len));
                    if (!scene.occluded(shadow)) L += c;
                }
            }
            // ---- merging
            const Spectrum merged = merge(hit, bsdf, wo, segments, m, cont, beta);
            if (!merged.is_black()) {
                L += merged;
                if (L_merged) *L_merged += merged;
            }
        }

        // ---- continue the camera path
        const float u_lobe = sampler.get_1d();
        const Vec2f u_dir = sampler.get_2d();
        auto bs = bsdf.sample(wo, u_lobe, u_dir, Transport::Radiance);
        if (!bs || !(cont > 0) || rng.get_1d() >= cont) break;
        const float cos_out = abs_cos(bsdf, bs->wi);
        m = bs->is_delta ? scatter_delta(m, cos_out)
                         : scatter(m, cos_out, bs->pdf * cont, bsdf.pdf(bs->wi, wo, Transport::Importance) * cont, ws);
        specular_path = specular_path && bs->is_delta;
        beta *= bs->weight / cont;
        if (beta.is_black() || !beta.is_valid()) break;
        ray = spawn_ray(hit, bs->wi);
        ++rays;
    }
    return L;
}

}  // namespace neumann::vc
