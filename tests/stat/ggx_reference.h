// Reference values of the isotropic GGX microfacet model in double precision, written from the
// published formulas and independent of src/materials (no project code is called): the normal
// distribution of Walter et al. 2007 (eq. 33), Smith's Lambda for GGX and the masking-shadowing
// terms of Heitz 2014 "Understanding the Masking-Shadowing Function", and the
// directional albedo of an F = 1 GGX reflector,
//   E(mu) = int_{H^2} D(h) G2(wo, wi) / (4 cos_o cos_i) cos_i dwi,   cos_o = mu,
// by deterministic quadrature. Header-only: the material and integrator tests both use it.
//
// Quadrature: the integral over wi is taken over the half vector h (dwi = 4 (wo.h) dwh, Walter eq. 14),
// so E = int D(h) G2(wo, wi(h)) (wo.h) / mu dwh over the h with wi(h) above the horizon. theta_h is
// reparametrised by u in [0, 1) with tan^2 theta_h = alpha^2 u / (1 - u), which puts the nodes where D
// has its mass at every alpha (the Jacobian is computed explicitly, D is evaluated from eq. 33), and
// composite Gauss-Legendre rules cover u (through u = 1 - (1 - s)^2) and phi_h. The integrand is
// continuous at the horizon cut (G2 -> 0 as cos_i -> 0), so the rule converges quickly: at the default
// resolution, doubling the panels moves the albedo by less than 1e-5 for alpha >= 0.01 and
// mu >= 0.02, and at alpha = 1, mu = 1 it matches the closed form 1 - ln 2 (D = 1 / pi there) to 3e-8.
// The material tests also check the rule against the normalisations int D cos dw = 1 and
// int G1(wo) max(0, wo.h) D dwh = cos_o (Heitz 2014, the normalisations of D and of the visible normals).
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace neumann::stat::ggx {

inline constexpr double pi = 3.14159265358979323846;

/// Walter et al. 2007, eq. 33: D(m) = alpha^2 / (pi cos^4 theta_m (alpha^2 + tan^2 theta_m)^2),
/// zero for cos theta_m <= 0.
inline double D(double cos_m, double alpha) {
    if (cos_m <= 0) return 0;
    const double c2 = cos_m * cos_m, tan2 = (1 - c2) / c2, a2 = alpha * alpha;
    return a2 / (pi * c2 * c2 * (a2 + tan2) * (a2 + tan2));
}

/// Heitz 2014, Smith Lambda of GGX: Lambda(w) = (-1 + sqrt(1 + alpha^2 tan^2 theta)) / 2, for cos theta > 0.
inline double lambda(double cos_t, double alpha) {
    const double c2 = cos_t * cos_t, tan2 = (1 - c2) / c2;
    return (-1 + std::sqrt(1 + alpha * alpha * tan2)) / 2;
}

/// Smith: G1 = 1 / (1 + Lambda) (for a facet facing w).
inline double G1(double cos_t, double alpha) { return 1 / (1 + lambda(cos_t, alpha)); }

enum class G2Form {
    HeightCorrelated,  // Heitz 2014, height-correlated form: 1 / (1 + Lambda(wo) + Lambda(wi))
    Separable,         // Heitz 2014, separable (uncorrelated) form: G1(wo) G1(wi)
};

inline double G2(double cos_o, double cos_i, double alpha, G2Form form = G2Form::HeightCorrelated) {
    if (cos_o <= 0 || cos_i <= 0) return 0;
    return form == G2Form::HeightCorrelated ? 1 / (1 + lambda(cos_o, alpha) + lambda(cos_i, alpha))
                                            : G1(cos_o, alpha) * G1(cos_i, alpha);
}

namespace detail {
// 8-point Gauss-Legendre nodes and weights on [-1, 1] (standard tables).
inline constexpr double gl_x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                                   0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
inline constexpr double gl_w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                                   0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
}  // namespace detail

/// int f(h) dw_h over the upper hemisphere of half vectors h = (x, y, z), with the nodes placed by
/// tan^2 theta_h = alpha^2 u / (1 - u), u = 1 - (1 - s)^2, s on composite Gauss-Legendre panels.
/// f(hx, hy, hz) must be symmetric in hy (phi_h -> -phi_h): only phi_h in [0, pi] is visited and the
/// result doubled, so keep wo in the xz-plane.
template <class F> double integrate_half_vectors(double alpha, const F& f, int u_panels = 256, int phi_panels = 128) {
    const double a2 = alpha * alpha;
    // phi nodes and weights on [0, pi], shared by every theta row.
    std::vector<double> cos_p, sin_p, w_p;
    for (int ip = 0; ip < phi_panels; ++ip) {
        const double p0 = pi * ip / phi_panels, hp = 0.5 * pi / phi_panels;
        for (int b = 0; b < 8; ++b) {
            const double phi = p0 + hp * (1 + detail::gl_x[b]);
            cos_p.push_back(std::cos(phi));
            sin_p.push_back(std::sin(phi));
            w_p.push_back(detail::gl_w[b] * hp);
        }
    }
    double total = 0;
    for (int iu = 0; iu < u_panels; ++iu) {
        const double s0 = double(iu) / u_panels, hs = 0.5 / u_panels;
        for (int a = 0; a < 8; ++a) {
            // u = 1 - (1 - s)^2 (du/ds = 2 (1 - s)) flattens the 1 / cos theta_h growth of integrands
            // such as (wo.h) D(h) as h approaches the horizon (u -> 1).
            const double s = s0 + hs * (1 + detail::gl_x[a]), u = 1 - (1 - s) * (1 - s);
            const double tan2 = a2 * u / (1 - u);
            const double cos_t = 1 / std::sqrt(1 + tan2), sin_t = std::sqrt(tan2) * cos_t;
            // dw = sin theta dtheta dphi; d(tan^2)/du = alpha^2 / (1 - u)^2 and
            // d(tan^2)/dtheta = 2 tan theta / cos^2 theta, so sin theta dtheta/du = alpha^2 cos^3 theta / (2 (1 - u)^2).
            const double jac = a2 * cos_t * cos_t * cos_t / (2 * (1 - u) * (1 - u)) * 2 * (1 - s);
            double row = 0;
            for (size_t k = 0; k < w_p.size(); ++k) row += w_p[k] * f(sin_t * cos_p[k], sin_t * sin_p[k], cos_t);
            total += detail::gl_w[a] * hs * jac * row;
        }
    }
    return 2 * total;
}

/// Directional albedo E(mu) of GGX reflection with F = 1 (single scattering; < 1 by the energy the
/// model loses to masking), for wo at cos theta_o = mu.
inline double albedo(double mu, double alpha, G2Form form = G2Form::HeightCorrelated, int u_panels = 256, int phi_panels = 128) {
    const double wox = std::sqrt(std::max(0.0, 1 - mu * mu)), woz = mu;
    return integrate_half_vectors(
        alpha,
        [&](double hx, double, double hz) {
            const double o_dot_h = wox * hx + woz * hz;
            if (o_dot_h <= 0) return 0.0;
            const double cos_i = 2 * o_dot_h * hz - woz;  // wi = 2 (wo.h) h - wo
            if (cos_i <= 0) return 0.0;
            return D(hz, alpha) * G2(mu, cos_i, alpha, form) * o_dot_h / mu;
        },
        u_panels, phi_panels);
}

}  // namespace neumann::stat::ggx
