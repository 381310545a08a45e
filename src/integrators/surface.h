// The BSDF at a hit expressed in world space: shading-frame conversion, the geometric-normal
// test that keeps interpolated normals from leaking light through surfaces, and the adjoint
// correction that shading normals need when importance flows (Veach 1997, 5.3).
#pragma once
#include "scene/scene.h"

namespace neumann {

struct SurfaceBsdf {
    Bsdf bsdf;
    Frame frame;   // shading frame (z = ns)
    Vec3f ng;

    SurfaceBsdf(const Scene& scene, const SurfaceHit& hit) : bsdf(scene.bsdf_at(hit)), frame(hit.shading), ng(hit.ng) {}

    /// True when wo and wi are on the same side of the surface geometrically and in the shading frame
    /// (or on opposite sides in both).
    bool consistent(const Vec3f& wo_w, const Vec3f& wi_w, const Vec3f& wo_l, const Vec3f& wi_l) const {
        bool geometric_reflect = dot(wo_w, ng) * dot(wi_w, ng) > 0;
        bool shading_reflect = wo_l.z * wi_l.z > 0;
        return geometric_reflect == shading_reflect;
    }
    /// Importance mode with a shading normal that differs from ng: the adjoint BSDF is not f, but
    /// f |wo.ns| |wi.ng| / (|wo.ng| |wi.ns|) (Veach 1997, eq. 5.20), so that light paths and camera
    /// paths estimate the same integral. 1 in radiance mode and on flat-shaded surfaces.
    float adjoint_correction(const Vec3f& wo_w, const Vec3f& wi_w, Transport mode) const {
        if (mode == Transport::Radiance || frame.n == ng) return 1;
        float num = std::abs(dot(wo_w, frame.n) * dot(wi_w, ng));
        float den = std::abs(dot(wo_w, ng) * dot(wi_w, frame.n));
        return den > 0 ? num / den : 0.0f;
    }
    /// f(wo, wi) * |cos theta_i| (shading cosine), adjoint-corrected in importance mode.
    Spectrum eval(const Vec3f& wo_w, const Vec3f& wi_w, Transport mode) const {
        Vec3f wo = frame.to_local(wo_w), wi = frame.to_local(wi_w);
        if (!consistent(wo_w, wi_w, wo, wi)) return {};
        Spectrum f = bsdf_eval(bsdf, wo, wi, mode);
        return mode == Transport::Radiance ? f : f * adjoint_correction(wo_w, wi_w, mode);
    }
    float pdf(const Vec3f& wo_w, const Vec3f& wi_w, Transport mode) const {
        return bsdf_pdf(bsdf, frame.to_local(wo_w), frame.to_local(wi_w), mode);
    }
    bool uses_lobe_sample() const { return bsdf_uses_lobe_sample(bsdf); }
    /// A sampled direction in world space (wi replaced by its world form); nullopt when inconsistent.
    std::optional<BsdfSample> sample(const Vec3f& wo_w, float u_lobe, Vec2f u, Transport mode) const {
        Vec3f wo = frame.to_local(wo_w);
        auto s = bsdf_sample(bsdf, wo, u_lobe, u, mode);
        if (!s || s->pdf <= 0 || s->weight.is_black()) return std::nullopt;
        Vec3f wi_w = frame.to_world(s->wi);
        if (!consistent(wo_w, wi_w, wo, s->wi)) return std::nullopt;
        s->wi = wi_w;
        if (mode == Transport::Importance) {
            s->weight = s->weight * adjoint_correction(wo_w, wi_w, mode);
            if (s->weight.is_black()) return std::nullopt;
        }
        return s;
    }
    bool is_delta() const { return bsdf_is_delta(bsdf); }
};

}  // namespace neumann
