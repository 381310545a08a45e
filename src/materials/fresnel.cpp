// Fresnel equations for dielectric and conductor interfaces, and Snell refraction
// (pbrt-v4 9.3, Born & Wolf 1.5). Unpolarised light: the mean of the s and p reflectances.
#include <complex>

#include "materials/bsdf_common.h"

namespace neumann {

double fresnel_dielectric_precise(double cos_theta_i, double eta) {
    cos_theta_i = clamp(cos_theta_i, -1.0, 1.0);
    // Arriving from inside: swap the media.
    if (cos_theta_i < 0) {
        eta = 1 / eta;
        cos_theta_i = -cos_theta_i;
    }
    const double sin2_t = (1 - cos_theta_i * cos_theta_i) / (eta * eta);
    if (sin2_t >= 1) return 1;  // total internal reflection
    const double cos_t = std::sqrt(std::max(0.0, 1 - sin2_t));
    const double r_parl = (eta * cos_theta_i - cos_t) / (eta * cos_theta_i + cos_t);
    const double r_perp = (cos_theta_i - eta * cos_t) / (cos_theta_i + eta * cos_t);
    return clamp(0.5 * (r_parl * r_parl + r_perp * r_perp), 0.0, 1.0);
}

// Double inside: near the critical angle 1 - sin^2(theta_t) cancels, and float would lose the
// digits that make reflection and refraction reciprocal.
float fresnel_dielectric(float cos_theta_i, float eta) { return float(fresnel_dielectric_precise(cos_theta_i, eta)); }

namespace {
// Complex form of the dielectric equations, valid for an absorbing medium eta + i k.
float fresnel_complex(float cos_theta_i, std::complex<double> eta) {
    const double c = clamp(double(cos_theta_i), 0.0, 1.0);
    const std::complex<double> sin2_t = (1 - c * c) / (eta * eta);
    const std::complex<double> cos_t = std::sqrt(1.0 - sin2_t);
    const std::complex<double> r_parl = (eta * c - cos_t) / (eta * c + cos_t);
    const std::complex<double> r_perp = (c - eta * cos_t) / (c + eta * cos_t);
    return float(clamp(0.5 * (std::norm(r_parl) + std::norm(r_perp)), 0.0, 1.0));
}
}  // namespace

Spectrum fresnel_conductor(float cos_theta_i, const Spectrum& eta, const Spectrum& k) {
    Spectrum out;
    for (int c = 0; c < 3; ++c) out[c] = fresnel_complex(cos_theta_i, std::complex<double>(eta[c], k[c]));
    return out;
}

bool refract(const Vec3f& wi, const Vec3f& n, float eta, Vec3f& wt) {
    const float cos_i = dot(n, wi);
    const float sin2_i = std::max(0.0f, 1 - cos_i * cos_i);
    const float sin2_t = sin2_i / (eta * eta);
    if (sin2_t >= 1) return false;
    const float cos_t = safe_sqrt(1 - sin2_t);
    wt = -wi / eta + (cos_i / eta - cos_t) * n;
    return true;
}

}  // namespace neumann
