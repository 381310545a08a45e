// Fresnel equations for dielectric and conductor interfaces, and Snell refraction
// (pbrt-v4 9.3, Born & Wolf 1.5). Unpolarised light: the mean of the s and p reflectances.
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
// Complex arithmetic written out in double: std::complex's division and square root go through
// library calls that guard against infinities and cost more than the rest of a rough conductor's
// evaluation. Only norms of the two ratios are needed, so no complex division is left.
struct Cplx {
    double re, im;
};
Cplx operator+(Cplx a, Cplx b) { return {a.re + b.re, a.im + b.im}; }
Cplx operator-(Cplx a, Cplx b) { return {a.re - b.re, a.im - b.im}; }
Cplx operator*(Cplx a, Cplx b) { return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re}; }
Cplx operator*(double s, Cplx a) { return {s * a.re, s * a.im}; }
double norm(Cplx a) { return a.re * a.re + a.im * a.im; }
// Principal square root, computed so that neither part cancels.
Cplx sqrt(Cplx z) {
    const double m = std::sqrt(norm(z));
    if (!(m > 0)) return {0, 0};
    if (z.re >= 0) {
        const double re = std::sqrt(0.5 * (m + z.re));
        return {re, z.im / (2 * re)};
    }
    const double im = std::copysign(std::sqrt(0.5 * (m - z.re)), z.im);
    return {z.im / (2 * im), im};
}

// Complex form of the dielectric equations, valid for an absorbing medium eta + i k.
float fresnel_complex(float cos_theta_i, Cplx eta) {
    const double c = clamp(double(cos_theta_i), 0.0, 1.0);
    // sin^2(theta_t) = (1 - c^2) / eta^2, through the conjugate of eta^2.
    const Cplx eta2 = eta * eta;
    const double s = (1 - c * c) / norm(eta2);
    const Cplx sin2_t{s * eta2.re, -s * eta2.im};
    const Cplx cos_t = sqrt(Cplx{1 - sin2_t.re, -sin2_t.im});
    const Cplx ec = c * eta, ect = eta * cos_t, cc{c, 0};
    const double r_parl = norm(ec - cos_t) / norm(ec + cos_t);
    const double r_perp = norm(cc - ect) / norm(cc + ect);
    return float(clamp(0.5 * (r_parl + r_perp), 0.0, 1.0));
}
}  // namespace

Spectrum fresnel_conductor(float cos_theta_i, const Spectrum& eta, const Spectrum& k) {
    Spectrum out;
    for (int c = 0; c < 3; ++c) out[c] = fresnel_complex(cos_theta_i, Cplx{eta[c], k[c]});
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
