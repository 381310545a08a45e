// Rough dielectric BSDF (Walter et al. 2007, eqs. 20-21 and the generalised half vector of eq. 16;
// pbrt-v4 9.7). For transmission, wm = normalize(wo + eta' wi) with eta' = eta_t / eta_i seen from
// wo; microfacets facing away from wo or wi contribute nothing.
#include "materials/rough_dielectric.h"

#include "materials/bsdf_local.h"
#include "materials/microfacet.h"

namespace neumann {

void RoughDielectric::eval_pdf(const Vec3f& wo, const Vec3f& wi, Transport mode, Spectrum* f_out, float* pdf_out) const {
    *f_out = Spectrum();
    *pdf_out = 0;
    const float cos_o = wo.z, cos_i = wi.z;
    if (cos_o == 0 || cos_i == 0) return;
    const bool reflection = cos_o * cos_i > 0;
    // Half vector and Fresnel term in double, from wo and wi renormalised in double: at the critical
    // angle T = 1 - F changes by percents when cos(theta) moves by 1e-7, which float rounding (and
    // float unit vectors being 1e-7 off unit length) would do, breaking reciprocity.
    const double lo = std::sqrt(double(wo.x) * wo.x + double(wo.y) * wo.y + double(wo.z) * wo.z);
    const double li = std::sqrt(double(wi.x) * wi.x + double(wi.y) * wi.y + double(wi.z) * wi.z);
    const double ox = wo.x / lo, oy = wo.y / lo, oz = wo.z / lo, ix = wi.x / li, iy = wi.y / li, iz = wi.z / li;
    const double etap_d = reflection ? 1.0 : (cos_o > 0 ? double(eta) : 1.0 / double(eta));
    double mx = ix * etap_d + ox, my = iy * etap_d + oy, mz = iz * etap_d + oz;
    const double mlen = std::sqrt(mx * mx + my * my + mz * mz);
    if (mlen == 0) return;
    if (mz < 0) { mx = -mx; my = -my; mz = -mz; }
    mx /= mlen; my /= mlen; mz /= mlen;
    const Vec3f wm{static_cast<float>(mx), static_cast<float>(my), static_cast<float>(mz)};
    const double wo_m_d = ox * mx + oy * my + oz * mz, wi_m_d = ix * mx + iy * my + iz * mz;
    const float wo_m = float(wo_m_d);
    // Back-facing microfacets: the side of the microfacet must match the side of the macro surface.
    if (wo_m_d * cos_o <= 0 || wi_m_d * cos_i <= 0) return;

    const Ggx ggx{std::max(alpha, min_microfacet_alpha)};
    const double R_d = fresnel_dielectric_precise(wo_m_d, eta);
    const float R = float(R_d), T = float(1 - R_d);
    const float D = ggx.D(wm);
    const float G = ggx.G2(wo, wi);
    const float pdf_m = ggx.pdf_visible(wo, wm);
    float value, pdf;
    if (reflection) {
        value = D * G * R / (4 * std::abs(cos_o));           // f |cos_i|
        pdf = pdf_m / (4 * std::abs(wo_m)) * R;             // R / (R + T) with R + T = 1
    } else {
        const double denom = sqr(wi_m_d + wo_m_d / etap_d);
        if (denom == 0) return;
        const float dwm_dwi = float(std::abs(wi_m_d) / denom);  // Jacobian of the refracted half vector
        value = float(T * D * G * std::abs(wi_m_d * wo_m_d) / (std::abs(cos_o) * denom));
        if (mode == Transport::Radiance) value = float(value / sqr(etap_d));
        pdf = pdf_m * dwm_dwi * T;
    }
    if (!std::isfinite(value) || !std::isfinite(pdf) || value < 0 || pdf < 0) return;
    *f_out = Spectrum(value);
    *pdf_out = pdf;
}

Spectrum RoughDielectric::eval(const Vec3f& wo, const Vec3f& wi, Transport mode) const {
    Spectrum f;
    float p;
    eval_pdf(wo, wi, mode, &f, &p);
    return f;
}

float RoughDielectric::pdf(const Vec3f& wo, const Vec3f& wi, Transport mode) const {
    Spectrum f;
    float p;
    eval_pdf(wo, wi, mode, &f, &p);
    return p;
}

std::optional<BsdfSample> RoughDielectric::sample(const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) const {
    if (wo.z == 0) return std::nullopt;
    const Ggx ggx{std::max(alpha, min_microfacet_alpha)};
    const Vec3f wm = ggx.sample_visible(wo, u);  // wm.z >= 0, visible from wo's side
    const float wo_m = dot(wo, wm);
    if (wo_m * wo.z <= 0) return std::nullopt;
    const float R = fresnel_dielectric(wo_m, eta);
    BsdfSample s;
    if (u_lobe < R) {
        s.wi = reflect(wo, wm);
        if (!same_hemisphere(wo, s.wi)) return std::nullopt;
    } else {
        const float etap = wo.z > 0 ? eta : 1 / eta;
        Vec3f wt;
        if (!refract(wo, wo_m > 0 ? wm : -wm, etap, wt)) return std::nullopt;
        s.wi = normalize(wt);
        if (s.wi.z * wo.z >= 0) return std::nullopt;  // refracted to wo's side: no such path
        s.is_transmission = true;
        s.eta = etap;
    }
    Spectrum f;
    eval_pdf(wo, s.wi, mode, &f, &s.pdf);
    if (!(s.pdf > 0)) return std::nullopt;
    s.weight = f / s.pdf;
    if (!detail::valid_weight(s.weight)) return std::nullopt;
    return s;
}

}  // namespace neumann
