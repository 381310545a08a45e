// Densities between path vertices in the area measure (Veach 1997, 10.2; pbrt-v3 16.3.1).
#include "integrators/path_vertex.h"

namespace neumann {

PathVertex make_camera_vertex(const Vec3f& p_lens, const Spectrum& beta) {
    PathVertex v;
    v.type = VertexType::Camera;
    v.p = p_lens;
    v.beta = beta;
    return v;
}

PathVertex make_surface_vertex(const Scene& scene, const SurfaceHit& hit, const Vec3f& d, const Spectrum& beta) {
    PathVertex v;
    v.type = VertexType::Surface;
    v.p = hit.p;
    v.ng = hit.ng;
    v.wo = -d;
    v.beta = beta;
    v.light = hit.light;
    v.hit = hit;
    v.bsdf.emplace(scene, hit);
    return v;
}

bool is_delta_light_vertex(const Scene& scene, const PathVertex& v) {
    return v.type == VertexType::Light && v.light >= 0 && is_delta_light(scene.lights[size_t(v.light)]);
}

float convert_density(const PathVertex& from, float pdf_w, const PathVertex& to) {
    if (to.infinite) return pdf_w;
    Vec3f w = to.p - from.p;
    float d2 = length_squared(w);
    if (!(d2 > 0)) return 0;
    if (to.on_surface()) pdf_w *= std::abs(dot(to.ng, w)) / std::sqrt(d2);
    return pdf_w / d2;
}

float infinite_light_density(const Scene& scene, const Vec3f& dir_to_sky) {
    float pdf = 0;
    for (int li : scene.infinite_lights)
        pdf += pdf_Li(scene.lights[size_t(li)], Vec3f(0), dir_to_sky, {}, {}) * scene.light_sampler.pmf(li);
    return pdf;
}

float pdf_light(const Scene& scene, const PathVertex& v, const PathVertex& next) {
    if (v.infinite) {
        // Rays from infinite lights start on a disk of the scene's radius perpendicular to them:
        // the density at `next` is the disk's planar density times the cosine there.
        if (scene.infinite_lights.empty()) return 0;
        int li = v.light >= 0 ? v.light : scene.infinite_lights[0];
        float pos = 0, dir = 0;
        pdf_Le(scene.lights[size_t(li)], Ray{next.p - v.ng, v.ng}, v.ng, pos, dir);
        if (next.on_surface()) pos *= std::abs(dot(next.ng, v.ng));
        return pos;
    }
    if (v.light < 0) return 0;
    Vec3f w = next.p - v.p;
    float d2 = length_squared(w);
    if (!(d2 > 0)) return 0;
    w = w / std::sqrt(d2);
    float pos = 0, dir = 0;
    pdf_Le(scene.lights[size_t(v.light)], Ray{v.p, w}, v.ng, pos, dir);
    float pdf = dir / d2;
    if (next.on_surface()) pdf *= std::abs(dot(next.ng, w));
    return pdf;
}

float pdf_light_origin(const Scene& scene, const PathVertex& v, const PathVertex& next) {
    if (v.infinite) return infinite_light_density(scene, -v.ng);
    if (v.light < 0) return 0;
    Vec3f w = normalize(next.p - v.p);
    float pos = 0, dir = 0;
    pdf_Le(scene.lights[size_t(v.light)], Ray{v.p, w}, v.ng, pos, dir);
    return pos * scene.light_sampler.pmf(v.light);
}

float vertex_pdf(const Scene& scene, const PathVertex& v, const PathVertex* prev, const PathVertex& next, Transport mode) {
    if (v.type == VertexType::Light) return pdf_light(scene, v, next);
    Vec3f wn = next.infinite ? -next.ng : normalize(next.p - v.p);
    float pdf_w = 0;
    if (v.type == VertexType::Camera) {
        float pos = 0;
        scene.camera.pdf_We(wn, pos, pdf_w);
    } else {
        if (!prev || !v.bsdf) return 0;
        Vec3f wp = prev->infinite ? -prev->ng : normalize(prev->p - v.p);
        pdf_w = v.bsdf->pdf(wp, wn, mode);
    }
    return convert_density(v, pdf_w, next);
}

Spectrum vertex_f(const PathVertex& v, const PathVertex& next, Transport mode) {
    if (v.type != VertexType::Surface || !v.bsdf) return {};
    Vec3f wi = next.infinite ? -next.ng : normalize(next.p - v.p);
    return v.bsdf->eval(v.wo, wi, mode);
}

Spectrum vertex_Le(const Scene& scene, const PathVertex& v, const PathVertex& toward) {
    if (v.infinite) {
        Spectrum L;
        if (v.light >= 0) return Le_infinite(scene.lights[size_t(v.light)], -v.ng);
        for (int li : scene.infinite_lights) L += Le_infinite(scene.lights[size_t(li)], -v.ng);
        return L;
    }
    if (v.light < 0) return {};
    Vec3f w = normalize(toward.p - v.p);
    return L_emitted(scene.lights[size_t(v.light)], v.ng, w);
}

}  // namespace neumann
