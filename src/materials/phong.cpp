// Modified Phong: the specular lobe is sampled as cos^n around the mirror direction (pdf
// (n + 1) / (2 pi) cos^n alpha; directions below the surface are rejected), the diffuse lobe by
// cosine-weighted directions, and pdf() is the mixture of both (Lafortune & Willems 1994, sec. 4).
#include "materials/phong.h"

#include "materials/bsdf_local.h"
#include "math/warps.h"

namespace neumann {

float Phong::diffuse_prob() const {
    const float d = std::max(0.0f, kd.average()), s = std::max(0.0f, ks.average());
    return d + s > 0 ? d / (d + s) : 0;
}

Spectrum Phong::eval(const Vec3f& wo_in, const Vec3f& wi_in, Transport) const {
    if (!same_hemisphere(wo_in, wi_in)) return {};
    const Vec3f wo = wo_in.z < 0 ? detail::flip_z(wo_in) : wo_in;
    const Vec3f wi = wo_in.z < 0 ? detail::flip_z(wi_in) : wi_in;
    const float cos_alpha = dot(wi, detail::reflect_z(wo));
    const float n = std::max(0.0f, exponent);
    const float spec = cos_alpha > 0 ? (n + 2) * inv_two_pi * std::pow(cos_alpha, n) : 0;
    const Spectrum v = (kd * inv_pi + ks * spec) * wi.z;
    return v.is_valid() ? v : Spectrum();
}

float Phong::pdf(const Vec3f& wo_in, const Vec3f& wi_in, Transport) const {
    if (!same_hemisphere(wo_in, wi_in)) return 0;
    const Vec3f wo = wo_in.z < 0 ? detail::flip_z(wo_in) : wo_in;
    const Vec3f wi = wo_in.z < 0 ? detail::flip_z(wi_in) : wi_in;
    const float pd = diffuse_prob();
    const float cos_alpha = dot(wi, detail::reflect_z(wo));
    const float n = std::max(0.0f, exponent);
    const float spec = cos_alpha > 0 ? (n + 1) * inv_two_pi * std::pow(cos_alpha, n) : 0;
    return pd * wi.z * inv_pi + (1 - pd) * spec;
}

std::optional<BsdfSample> Phong::sample(const Vec3f& wo_in, float u_lobe, Vec2f u, Transport mode) const {
    if (wo_in.z == 0) return std::nullopt;
    const float d = std::max(0.0f, kd.average()), s_avg = std::max(0.0f, ks.average());
    if (d + s_avg <= 0) return std::nullopt;
    const bool flipped = wo_in.z < 0;
    const Vec3f wo = flipped ? detail::flip_z(wo_in) : wo_in;
    Vec3f wi;
    if (u_lobe < diffuse_prob()) {
        wi = square_to_cosine_hemisphere(u);
    } else {
        // cos^n lobe about the mirror direction: cos(alpha) = u^(1 / (n + 1)).
        const float n = std::max(0.0f, exponent);
        const float cos_a = std::pow(u.x, 1 / (n + 1));
        const float sin_a = safe_sqrt(1 - cos_a * cos_a);
        const Frame lobe(detail::reflect_z(wo));
        wi = normalize(lobe.to_world(spherical_direction(sin_a, cos_a, sin_cos_turn(u.y))));
    }
    if (wi.z <= 0) return std::nullopt;  // the lobe's part below the surface is lost
    BsdfSample s;
    s.wi = flipped ? detail::flip_z(wi) : wi;
    s.pdf = pdf(wo_in, s.wi, mode);
    if (!(s.pdf > 0) || !std::isfinite(s.pdf)) return std::nullopt;
    s.weight = eval(wo_in, s.wi, mode) / s.pdf;
    if (!detail::valid_weight(s.weight)) return std::nullopt;
    return s;
}

}  // namespace neumann
