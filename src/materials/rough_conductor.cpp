// GGX reflection: f = D(wm) G2(wo, wi) F(wo.wm) / (4 cos_o cos_i), wm the half vector
// (Walter et al. 2007, eq. 20); pdf = D_wo(wm) / (4 wo.wm) under visible-normal sampling.
#include "materials/rough_conductor.h"

#include "materials/bsdf_local.h"
#include "materials/microfacet.h"

namespace neumann {

namespace {
Ggx distribution(float alpha) { return Ggx{std::max(alpha, min_microfacet_alpha)}; }
}  // namespace

Spectrum RoughConductor::fresnel(float cos_theta) const {
    return use_fresnel ? reflectance * fresnel_conductor(cos_theta, eta, k) : reflectance;
}

Spectrum RoughConductor::eval(const Vec3f& wo_in, const Vec3f& wi_in, Transport) const {
    if (!same_hemisphere(wo_in, wi_in)) return {};
    const Vec3f wo = wo_in.z < 0 ? detail::flip_z(wo_in) : wo_in;
    const Vec3f wi = wo_in.z < 0 ? detail::flip_z(wi_in) : wi_in;
    Vec3f wm = wo + wi;
    if (length_squared(wm) == 0) return {};
    wm = normalize(wm);
    const Ggx ggx = distribution(alpha);
    // f * cos_i = D G2 F / (4 cos_o).
    const Spectrum v = fresnel(detail::half_vector_cos(wo, wi)) * (ggx.D(wm) * ggx.G2(wo, wi) / (4 * wo.z));
    return v.is_valid() ? v : Spectrum();
}

float RoughConductor::pdf(const Vec3f& wo_in, const Vec3f& wi_in, Transport) const {
    if (!same_hemisphere(wo_in, wi_in)) return 0;
    const Vec3f wo = wo_in.z < 0 ? detail::flip_z(wo_in) : wo_in;
    const Vec3f wi = wo_in.z < 0 ? detail::flip_z(wi_in) : wi_in;
    Vec3f wm = wo + wi;
    if (length_squared(wm) == 0) return 0;
    wm = normalize(wm);
    const float wo_dot_m = dot(wo, wm);
    if (wo_dot_m <= 0) return 0;
    const float p = distribution(alpha).pdf_visible(wo, wm) / (4 * wo_dot_m);
    return std::isfinite(p) ? p : 0;
}

std::optional<BsdfSample> RoughConductor::sample(const Vec3f& wo_in, float, Vec2f u, Transport mode) const {
    if (wo_in.z == 0) return std::nullopt;
    const bool flipped = wo_in.z < 0;
    const Vec3f wo = flipped ? detail::flip_z(wo_in) : wo_in;
    const Ggx ggx = distribution(alpha);
    const Vec3f wm = ggx.sample_visible(wo, u);
    const Vec3f wi = reflect(wo, wm);
    if (wi.z <= 0) return std::nullopt;  // reflected below the horizon: the lobe loses this energy
    BsdfSample s;
    s.wi = flipped ? detail::flip_z(wi) : wi;
    s.pdf = pdf(wo_in, s.wi, mode);
    if (!(s.pdf > 0) || !std::isfinite(s.pdf)) return std::nullopt;
    s.weight = eval(wo_in, s.wi, mode) / s.pdf;
    if (!detail::valid_weight(s.weight)) return std::nullopt;
    return s;
}

}  // namespace neumann
