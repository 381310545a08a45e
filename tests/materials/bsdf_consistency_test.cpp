// Consistency of sample() with eval() and pdf(), reciprocity and adjointness, robustness at grazing
// angles, and energy bounds of every BSDF (docs/TESTING.md). Relative tolerances are float ones.
#include <gtest/gtest.h>

#include "materials/bsdf_test_configs.h"
#include "materials/microfacet.h"
#include "math/warps.h"
#include "stat/ggx_reference.h"

using namespace neumann;
using namespace neumann::test;

namespace {

bool close_rel(float a, float b, float rel, float abs_floor = 1e-7f) {
    return std::abs(a - b) <= rel * std::max(std::abs(a), std::abs(b)) + abs_floor;
}
bool close_rel(const Spectrum& a, const Spectrum& b, float rel, float abs_floor = 1e-7f) {
    return close_rel(a.r, b.r, rel, abs_floor) && close_rel(a.g, b.g, rel, abs_floor) && close_rel(a.b, b.b, rel, abs_floor);
}
std::string str(const Vec3f& v) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "(%.6f, %.6f, %.6f)", v.x, v.y, v.z);
    return buf;
}

std::vector<Vec3f> test_wos() {
    std::vector<Vec3f> w;
    for (float c : test_cosines()) {
        w.push_back(wo_from_cos(c));
        w.push_back(-wo_from_cos(c));
    }
    return w;
}

}  // namespace

TEST(BsdfConsistency, SampleMatchesEvalAndPdf) {
    for (const NamedBsdf& nb : all_configs()) {
        for (Transport mode : {Transport::Radiance, Transport::Importance}) {
            for (const Vec3f& wo : test_wos()) {
                Pcg32 rng = Pcg32::stream(test_seed(1), uint64_t(std::hash<std::string>{}(nb.name)), uint64_t(wo.z * 1e4f));
                int mismatches = 0;
                for (int i = 0; i < 20000; ++i) {
                    const float ul = rng.next_float();
                    const Vec2f u{rng.next_float(), rng.next_float()};
                    std::optional<BsdfSample> s = bsdf_sample(nb.bsdf, wo, ul, u, mode);
                    if (!s) continue;
                    ASSERT_TRUE(s->weight.is_valid()) << nb.name << " wo " << str(wo);
                    ASSERT_NEAR(length(s->wi), 1.0f, 1e-4f) << nb.name;
                    ASSERT_TRUE(s->pdf > 0 && std::isfinite(s->pdf)) << nb.name;
                    ASSERT_EQ(s->is_transmission, s->wi.z * wo.z < 0) << nb.name << " wo " << str(wo) << " wi " << str(s->wi);
                    if (s->is_delta) {
                        ASSERT_LE(s->pdf, 1.0f) << nb.name;
                        continue;
                    }
                    const float p = bsdf_pdf(nb.bsdf, wo, s->wi, mode);
                    const Spectrum f = bsdf_eval(nb.bsdf, wo, s->wi, mode);
                    if (!close_rel(p, s->pdf, 1e-4f) || !close_rel(f / s->pdf, s->weight, 1e-4f)) {
                        if (++mismatches <= 3)
                            ADD_FAILURE() << nb.name << " wo " << str(wo) << " wi " << str(s->wi) << ": pdf " << s->pdf << " vs "
                                          << p << ", weight " << s->weight.r << " vs " << (f / s->pdf).r;
                    }
                }
                EXPECT_EQ(mismatches, 0) << nb.name;
            }
        }
    }
}

TEST(BsdfConsistency, ReciprocityAndAdjoint) {
    // f(wo, wi) = f(wi, wo) for reflection; in general the importance BSDF is the adjoint of the
    // radiance one: f_radiance(wo, wi) = f_importance(wi, wo) (Veach 1997, 5.2), which also covers
    // the eta^2 scaling of refraction.
    Pcg32 rng = Pcg32::stream(test_seed(2), 0);
    for (const NamedBsdf& nb : glossy_configs()) {
        int checked = 0;
        for (int i = 0; i < 20000; ++i) {
            const Vec3f wo = square_to_uniform_sphere(Vec2f{rng.next_float(), rng.next_float()});
            const Vec3f wi = square_to_uniform_sphere(Vec2f{rng.next_float(), rng.next_float()});
            if (std::abs(wo.z) < 1e-3f || std::abs(wi.z) < 1e-3f) continue;
            const Spectrum f_oi = bsdf_eval(nb.bsdf, wo, wi, Transport::Radiance) / std::abs(wi.z);
            const Spectrum f_io_adj = bsdf_eval(nb.bsdf, wi, wo, Transport::Importance) / std::abs(wo.z);
            const float tol = 1e-5f;
            ASSERT_TRUE(close_rel(f_oi, f_io_adj, tol, 1e-6f))
                << nb.name << " wo " << str(wo) << " wi " << str(wi) << ": " << f_oi.r << " vs " << f_io_adj.r;
            if (!bsdf_has_transmission(nb.bsdf)) {
                const Spectrum f_io = bsdf_eval(nb.bsdf, wi, wo, Transport::Radiance) / std::abs(wo.z);
                ASSERT_TRUE(close_rel(f_oi, f_io, 1e-5f, 1e-6f)) << nb.name << ": " << f_oi.r << " vs " << f_io.r;
            }
            if (!f_oi.is_black()) ++checked;
        }
        EXPECT_GT(checked, 100) << nb.name;  // the test must see non-zero values
    }
}

TEST(BsdfConsistency, RadianceTransmissionScaledByEtaSquared) {
    for (float eta : {1.5f, 1 / 1.5f}) {
        const Dielectric glass{.eta = eta};
        for (const Vec3f& wo : {wo_from_cos(0.8f), -wo_from_cos(0.8f)}) {
            // u_lobe close to 1 always picks refraction (R < 1 at this angle).
            auto r = glass.sample(wo, 0.999f, Vec2f(0.5f, 0.5f), Transport::Radiance);
            auto m = glass.sample(wo, 0.999f, Vec2f(0.5f, 0.5f), Transport::Importance);
            ASSERT_TRUE(r && m && r->is_transmission && m->is_transmission);
            const float etap = wo.z > 0 ? eta : 1 / eta;
            EXPECT_FLOAT_EQ(r->eta, etap);
            EXPECT_FLOAT_EQ(m->weight.r, 1.0f);
            EXPECT_FLOAT_EQ(r->weight.r, m->weight.r / (etap * etap));
            // Snell's law for the refracted direction.
            const float sin_o = sin_theta(wo), sin_i = sin_theta(r->wi);
            EXPECT_NEAR(sin_o, etap * sin_i, 1e-5f);
        }
        const RoughDielectric rough{.eta = eta, .alpha = 0.3f};
        Pcg32 rng = Pcg32::stream(test_seed(3), 0);
        int transmitted = 0;
        for (int i = 0; i < 2000; ++i) {
            const float cos_wo = 0.1f + 0.8f * rng.next_float();
            const Vec3f wo = wo_from_cos(cos_wo) * (rng.next_float() < 0.5f ? -1.f : 1.f);
            const Vec3f wi = square_to_uniform_sphere(Vec2f{rng.next_float(), rng.next_float()});
            const Spectrum fr = rough.eval(wo, wi, Transport::Radiance), fi = rough.eval(wo, wi, Transport::Importance);
            const float etap = wo.z * wi.z < 0 ? (wo.z > 0 ? eta : 1 / eta) : 1.f;
            ASSERT_TRUE(close_rel(fr, fi / (etap * etap), 1e-6f, 0)) << fr.r << " vs " << fi.r / (etap * etap);
            if (wo.z * wi.z < 0 && !fi.is_black()) ++transmitted;
        }
        EXPECT_GT(transmitted, 100);
    }
}

TEST(BsdfConsistency, GrazingAndDegenerateDirections) {
    const std::vector<Vec3f> hard = {Vec3f(1, 0, 0), Vec3f(0, 1, 0), normalize(Vec3f(1, 1, 1e-7f)), normalize(Vec3f(1, 0, -1e-7f)),
                                     Vec3f(0, 0, 1), Vec3f(0, 0, -1), normalize(Vec3f(1e-8f, 0, 1))};
    Pcg32 rng = Pcg32::stream(test_seed(4), 0);
    for (const NamedBsdf& nb : all_configs()) {
        for (const Vec3f& wo : hard) {
            for (int i = 0; i < 2000; ++i) {
                const float ul = rng.next_float();
                const Vec2f u{rng.next_float(), rng.next_float()};
                auto s = bsdf_sample(nb.bsdf, wo, ul, u, Transport::Radiance);
                if (wo.z == 0) {
                    ASSERT_FALSE(s.has_value()) << nb.name;
                }
                if (s) {
                    ASSERT_TRUE(s->weight.is_valid() && is_finite(s->wi) && std::isfinite(s->pdf)) << nb.name << " wo " << str(wo);
                }
                for (const Vec3f& wi : hard) {
                    ASSERT_TRUE(bsdf_eval(nb.bsdf, wo, wi, Transport::Radiance).is_valid()) << nb.name;
                    const float p = bsdf_pdf(nb.bsdf, wo, wi, Transport::Radiance);
                    ASSERT_TRUE(std::isfinite(p) && p >= 0) << nb.name << " wo " << str(wo) << " wi " << str(wi);
                }
                // Also the extreme corners of the sample square.
                for (Vec2f c : {Vec2f(0, 0), Vec2f(one_minus_epsilon, one_minus_epsilon), Vec2f(0, one_minus_epsilon)}) {
                    auto t = bsdf_sample(nb.bsdf, wo, ul, c, Transport::Importance);
                    if (t) {
                        ASSERT_TRUE(t->weight.is_valid() && std::isfinite(t->pdf)) << nb.name;
                    }
                }
            }
        }
    }
}

namespace {
struct AlbedoEstimate {
    Spectrum mean, se;
    double reflected_fraction = 0;
};
AlbedoEstimate estimate_albedo(const Bsdf& b, const Vec3f& wo, Transport mode, int n, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(test_seed(seed), 11);
    double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
    int reflected = 0;
    for (int i = 0; i < n; ++i) {
        const float ul = rng.next_float();
        const Vec2f u{rng.next_float(), rng.next_float()};
        auto s = bsdf_sample(b, wo, ul, u, mode);
        if (!s) continue;
        if (!s->is_transmission) ++reflected;
        for (int c = 0; c < 3; ++c) {
            sum[c] += s->weight[c];
            sum2[c] += double(s->weight[c]) * s->weight[c];
        }
    }
    AlbedoEstimate e;
    for (int c = 0; c < 3; ++c) {
        const double m = sum[c] / n, var = std::max(0.0, sum2[c] / n - m * m);
        e.mean[c] = float(m);
        e.se[c] = float(std::sqrt(var / n));
    }
    e.reflected_fraction = double(reflected) / n;
    return e;
}
}  // namespace

TEST(BsdfEnergy, AlbedoAtMostOne) {
    // White variants make the bound tight; Importance mode so refraction carries no eta^2 factor.
    std::vector<NamedBsdf> configs = all_configs();
    configs.push_back({"white lambert", Lambert{.albedo = Spectrum(1.f)}});
    configs.push_back({"white phong n=1", Phong{.kd = Spectrum(0.5f), .ks = Spectrum(0.5f), .exponent = 1}});
    configs.push_back({"white phong n=50", Phong{.kd = Spectrum(0.f), .ks = Spectrum(1.f), .exponent = 50}});
    configs.push_back({"white rough plastic 0.8", Plastic{.albedo = Spectrum(1.f), .eta = 1.5f, .alpha = 0.8f}});
    configs.push_back({"white rough plastic 0.05", Plastic{.albedo = Spectrum(1.f), .eta = 1.5f, .alpha = 0.05f}});
    configs.push_back({"white rough conductor", RoughConductor{.alpha = 0.5f, .use_fresnel = false}});
    uint64_t seed = 100;
    for (const NamedBsdf& nb : configs) {
        for (const Vec3f& wo : test_wos()) {
            AlbedoEstimate a = estimate_albedo(nb.bsdf, wo, Transport::Importance, 50000, seed++);
            // One-sided: the albedo is not known here, only bounded (the two-sided checks against
            // known values are the WhitePhong and GgxConductor tests below).
            for (int c = 0; c < 3; ++c)
                EXPECT_LE(a.mean[c] - 3 * a.se[c], 1.0f) << nb.name << " wo " << str(wo) << " albedo " << a.mean[c] << " +- " << a.se[c];
        }
    }
}

TEST(BsdfEnergy, WhitePhongAtNormalIncidenceReflectsEverything) {
    // eval = (kd / pi + ks (n + 2) / (2 pi) cos^n(alpha)) cos(theta_i) (phong.h). At normal incidence
    // the mirror direction is the normal, alpha = theta_i, and the specular lobe integrates to
    // ks (n + 2) / (2 pi) * 2 pi int_0^1 mu^(n + 1) dmu = ks for every n; the diffuse lobe gives kd.
    // So kd + ks = 1 gives albedo exactly 1. The (n + 1) / (2 pi) normalisation (which is the
    // sampling pdf's) would give (n + 1) / (n + 2) instead; both checks below tell them apart.
    struct Config {
        float kd, ks, n;
    };
    const std::vector<Config> configs = {{0, 1, 0},   {0, 1, 1},     {0, 1, 5},      {0, 1, 20}, {0, 1, 200},
                                         {0, 1, 1000}, {0.5f, 0.5f, 1}, {0.3f, 0.7f, 50}};
    uint64_t seed = 900;
    for (const Config& cf : configs) {
        const Phong ph{.kd = Spectrum(cf.kd), .ks = Spectrum(cf.ks), .exponent = cf.n};
        const Bsdf b = ph;
        const std::string name = "phong kd " + std::to_string(cf.kd) + " ks " + std::to_string(cf.ks) + " n " + std::to_string(int(cf.n));
        // (a) eval alone: at normal incidence it depends on theta_i only, so the albedo is the 1-D
        // integral 2 pi int_0^1 eval(mu) dmu, done by adaptive Gauss-Legendre in double.
        auto f = [&](double mu) {
            const float m = float(mu);
            return double(ph.eval(Vec3f(0, 0, 1), Vec3f(safe_sqrt(1 - m * m), 0, m), Transport::Radiance).r);
        };
        const double quad = 2 * neumann::stat::ggx::pi * neumann::stat::detail::adaptive_1d(f, 0, 1, neumann::stat::detail::gauss_1d(f, 0, 1), 30, 1e-9, 1e-9);
        EXPECT_NEAR(quad, 1.0, 2e-5) << name << ": quadrature of eval at normal incidence";
        // (b) sample(): its weights eval / pdf average to the albedo if pdf is the density of sample().
        for (const Vec3f& wo : {Vec3f(0, 0, 1), Vec3f(0, 0, -1)}) {
            const AlbedoEstimate a = estimate_albedo(b, wo, Transport::Radiance, 200000, seed++);
            const double tol = 4 * double(a.se.r) + 1e-5;
            EXPECT_NEAR(a.mean.r, 1.0, tol) << name << " wo " << str(wo) << ": sampled albedo " << a.mean.r << " +- " << a.se.r;
            // The test has the power to reject the (n + 1) / (2 pi) normalisation of the lobe.
            if (cf.kd == 0) {
                EXPECT_GT(1.0 / (cf.n + 2), tol) << name;
            }
        }
    }
}

TEST(GgxReference, NormalisationsAndClosedForm) {
    // The independent quadrature of stat/ggx_reference.h reproduces what the textbook model must
    // satisfy, so a disagreement in the next test is the project's, not the reference's.
    namespace g = neumann::stat::ggx;
    for (double alpha : {0.01, 0.05, 0.3, 0.8, 1.0}) {
        EXPECT_NEAR(g::integrate_half_vectors(alpha, [&](double, double, double z) { return g::D(z, alpha) * z; }), 1.0, 1e-9)
            << "int D cos dw, alpha " << alpha;
        for (double mu : {1.0, 0.6, 0.25, 0.08}) {
            const double sx = std::sqrt(1 - mu * mu);
            const double visible = g::integrate_half_vectors(alpha, [&](double x, double, double z) {
                const double d = sx * x + mu * z;
                return d > 0 ? g::G1(mu, alpha) * d * g::D(z, alpha) : 0.0;
            });
            EXPECT_NEAR(visible, mu, 1e-7) << "visible normals, alpha " << alpha << " mu " << mu;
            const double e = g::albedo(mu, alpha);
            EXPECT_GT(e, 0.3);
            EXPECT_LE(e, 1.0);
            if (mu == 0.08) {  // the hardest case: the lobe meets the horizon
                EXPECT_NEAR(g::albedo(mu, alpha, g::G2Form::HeightCorrelated, 512, 256), e, 2e-5) << "converged, alpha " << alpha;
            }
        }
    }
    // alpha = 1: D = 1 / pi, and at normal incidence G2 = 2 cos_i / (1 + cos_i), so
    // E = (1 / 2) int_0^1 2 mu / (1 + mu) dmu = 1 - ln 2.
    EXPECT_NEAR(g::albedo(1.0, 1.0), 1 - std::log(2.0), 1e-7);
    EXPECT_GT(g::albedo(1.0, 0.01), 0.9999);  // a smooth surface loses nothing at normal incidence

    // The project's D and Lambda are those formulas (float tolerance).
    Pcg32 rng = Pcg32::stream(test_seed(7), 0);
    for (float alpha : {0.05f, 0.3f, 0.8f}) {
        const Ggx ggx{alpha};
        for (int i = 0; i < 200; ++i) {
            const float z = 0.02f + 0.98f * rng.next_float(), u_phi = rng.next_float();
            const Vec3f w = spherical_direction(safe_sqrt(1 - z * z), z, sin_cos_turn(u_phi));
            EXPECT_NEAR(ggx.D(w), g::D(double(w.z), alpha), 2e-5 * g::D(double(w.z), alpha)) << "alpha " << alpha << " z " << z;
            EXPECT_NEAR(ggx.lambda(w), g::lambda(double(w.z), alpha), 2e-5 * (1 + g::lambda(double(w.z), alpha))) << "alpha " << alpha;
        }
    }
}

TEST(BsdfEnergy, GgxConductorAlbedoMatchesIndependentQuadrature) {
    // An F = 1 rough conductor reflects E(mu) = int D G2 / (4 cos_o cos_i) cos_i dwi (Walter et al.
    // 2007 with Heitz's height-correlated G2, what microfacet.h implements). The Monte Carlo albedo
    // of sample() (weights eval / pdf) must match the independent double-precision quadrature of
    // stat/ggx_reference.h, to z = 4 standard errors (32 comparisons: ~0.2% false alarms per seed).
    // D cancels from those weights (eval and pdf both carry it), so eval's own integral is also
    // compared, by the reference's rule on the same nodes: there the two integrands differ only by
    // float rounding unless eval's D, G2 or Jacobian differ from the textbook ones.
    namespace g = neumann::stat::ggx;
    const double z = 4;
    uint64_t seed = 950;
    int rejects_separable = 0, separable_distinct = 0;
    for (float alpha : {0.05f, 0.3f, 0.8f, 1.0f}) {
        const RoughConductor rc{.alpha = alpha, .use_fresnel = false, .reflectance = Spectrum(1.f)};
        const Bsdf b = rc;
        for (double mu : {1.0, 0.6, 0.25, 0.08}) {
            const double expected = g::albedo(mu, alpha), separable = g::albedo(mu, alpha, g::G2Form::Separable);
            const Vec3f w(float(std::sqrt(1 - mu * mu)), 0, float(mu));
            // int eval dwi = int eval(wo, wi(h)) 4 (wo.h) dwh on the reference's nodes (coarser grid:
            // the quadrature error is common to both sides).
            const double eval_quad = g::integrate_half_vectors(
                alpha,
                [&](double hx, double hy, double hz) {
                    const double o_dot_h = double(w.x) * hx + double(w.z) * hz;
                    const Vec3f wi(float(2 * o_dot_h * hx - w.x), float(2 * o_dot_h * hy), float(2 * o_dot_h * hz - w.z));
                    if (o_dot_h <= 0 || wi.z <= 0) return 0.0;
                    return double(rc.eval(w, wi, Transport::Radiance).r) * 4 * o_dot_h;
                },
                128, 64);
            const double ref_coarse = g::albedo(mu, alpha, g::G2Form::HeightCorrelated, 128, 64);
            EXPECT_NEAR(eval_quad, ref_coarse, 5e-5) << "quadrature of eval, alpha " << alpha << " mu " << mu;
            for (const Vec3f& wo : {w, -w}) {
                const AlbedoEstimate a = estimate_albedo(b, wo, Transport::Radiance, 200000, seed++);
                const std::string where = "alpha " + std::to_string(alpha) + " mu " + std::to_string(mu) + " wo " + str(wo);
                ASSERT_LT(a.se.r, 2e-3f) << where;  // small enough to see a 1% error
                // Float directions and weights: 1e-5 absolute slack on top of the statistics.
                EXPECT_NEAR(a.mean.r, expected, z * a.se.r + 1e-5) << where << ": sampled " << a.mean.r << " +- " << a.se.r
                                                                  << ", quadrature " << expected;
                // Negative control: where the separable G2 gives a visibly different albedo, the
                // same comparison rejects it.
                if (std::abs(separable - expected) > 0.01) {
                    ++separable_distinct;
                    if (std::abs(a.mean.r - separable) > z * a.se.r + 1e-5) ++rejects_separable;
                }
            }
        }
    }
    EXPECT_GE(separable_distinct, 8);
    EXPECT_EQ(rejects_separable, separable_distinct);
}

TEST(BsdfEnergy, LosslessBsdfsConserveEnergy) {
    uint64_t seed = 500;
    const std::vector<NamedBsdf> lossless = {
        {"white lambert", Lambert{.albedo = Spectrum(1.f)}},
        {"mirror", Mirror{}},
        {"glass 1.5", Dielectric{.eta = 1.5f}},
        {"glass 1/1.5", Dielectric{.eta = 1 / 1.5f}},
        // The smooth coating over a white base: E(wo) + (1 - E(wo)) = 1 exactly.
        {"white smooth plastic", Plastic{.albedo = Spectrum(1.f), .eta = 1.5f, .alpha = 0}},
    };
    for (const NamedBsdf& nb : lossless) {
        for (const Vec3f& wo : test_wos()) {
            AlbedoEstimate a = estimate_albedo(nb.bsdf, wo, Transport::Importance, 50000, seed++);
            EXPECT_NEAR(a.mean.r, 1.0f, 3 * a.se.r + 1e-4f) << nb.name << " wo " << str(wo);
            if (std::holds_alternative<Dielectric>(nb.bsdf)) {
                // Reflection is chosen with probability F.
                const double F = fresnel_dielectric(wo.z, std::get<Dielectric>(nb.bsdf).eta);
                EXPECT_NEAR(a.reflected_fraction, F, 4 * std::sqrt(F * (1 - F) / 50000) + 1e-6) << nb.name;
            }
        }
    }
    // The rough coating keeps a safety margin of 1e-3 below 1; it must not lose more than that.
    for (float alpha : {0.05f, 0.3f, 0.8f}) {
        const Bsdf p = Plastic{.albedo = Spectrum(1.f), .eta = 1.5f, .alpha = alpha};
        for (float c : {0.999f, 0.5f}) {
            AlbedoEstimate a = estimate_albedo(p, wo_from_cos(c), Transport::Importance, 100000, seed++);
            EXPECT_GT(a.mean.r + 3 * a.se.r, 0.995f) << "rough plastic alpha " << alpha << " cos " << c;
        }
    }
}

TEST(BsdfPdf, IntegratesToAtMostOne) {
    // The sharp lobes' integrals are checked by the chi-square tests (pdf_integral); quadrature to
    // 1e-4 of them here would cost seconds.
    for (const NamedBsdf& nb : glossy_configs()) {
        if (nb.name.find("0.05") != std::string::npos || nb.name.find("n=200") != std::string::npos ||
            nb.name.find("n=20 ") != std::string::npos || nb.name.find("dielectric alpha=0.3") != std::string::npos)
            continue;
        for (float c : {0.999f, 0.3f}) {
            const Vec3f wo = wo_from_cos(c);
            const double integral =
                integrate_sphere([&](Vec3f wi) { return double(bsdf_pdf(nb.bsdf, wo, wi, Transport::Radiance)); }, 20, 40, 7);
            EXPECT_LE(integral, 1 + 1e-3) << nb.name << " cos " << c;
            if (std::holds_alternative<Lambert>(nb.bsdf)) {
                EXPECT_NEAR(integral, 1.0, 1e-4) << nb.name;
            }
            if (auto* p = std::get_if<Plastic>(&nb.bsdf); p && p->alpha == 0) {
                // Only the diffuse lobe has a density; the delta takes the rest.
                EXPECT_NEAR(integral, 1 - p->specular_prob(wo.z), 1e-4) << nb.name;
            }
        }
    }
}

namespace {

bool same_sample(const std::optional<BsdfSample>& a, const std::optional<BsdfSample>& b) {
    if (a.has_value() != b.has_value()) return false;
    if (!a) return true;
    return a->wi == b->wi && a->pdf == b->pdf && a->weight.r == b->weight.r && a->weight.g == b->weight.g &&
           a->weight.b == b->weight.b && a->is_delta == b->is_delta && a->is_transmission == b->is_transmission;
}

/// How many of `trials` random (wo, u_lobe, u) give a different sample when u_lobe (lobe = true)
/// or u (lobe = false) alone is drawn again.
int samples_moved_by(const Bsdf& b, bool lobe, int trials, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(test_seed(seed), 0);
    int moved = 0;
    for (int i = 0; i < trials; ++i) {
        const Vec3f wo = wo_from_cos(2 * rng.next_float() - 1);
        const float ul = rng.next_float(), ul2 = rng.next_float();
        const Vec2f u{rng.next_float(), rng.next_float()};
        const Vec2f u2{rng.next_float(), rng.next_float()};
        for (Transport mode : {Transport::Radiance, Transport::Importance}) {
            const auto a = bsdf_sample(b, wo, ul, u, mode);
            const auto c = lobe ? bsdf_sample(b, wo, ul2, u, mode) : bsdf_sample(b, wo, ul, u2, mode);
            moved += same_sample(a, c) ? 0 : 1;
        }
    }
    return moved;
}

}  // namespace

// The path tracer skips the numbers a BSDF does not read (u_lobe where uses_lobe_sample is false,
// u where the BSDF is a delta), which is sound only if no value of them changes the sample: checked
// bit for bit. The control: on the BSDFs that read them, the same check sees the samples move.
TEST(BsdfConsistency, SkippedSampleNumbersAreNeverRead) {
    for (const NamedBsdf& nb : all_configs()) {
        const bool lobe = bsdf_uses_lobe_sample(nb.bsdf), dir = !bsdf_is_delta(nb.bsdf);
        const int by_lobe = samples_moved_by(nb.bsdf, true, 4000, 91), by_dir = samples_moved_by(nb.bsdf, false, 4000, 92);
        if (!lobe) {
            EXPECT_EQ(by_lobe, 0) << nb.name << ": says it does not read u_lobe";
        } else if (nb.name.find(" spec") == std::string::npos) {
            // (Phong with ks only never picks its diffuse lobe: it reads u_lobe without being moved.)
            EXPECT_GT(by_lobe, 0) << nb.name << ": the control saw no effect";
        }
        if (!dir) {
            EXPECT_EQ(by_dir, 0) << nb.name << ": says it does not read u";
        } else {
            EXPECT_GT(by_dir, 0) << nb.name << ": the control saw no effect";
        }
    }
}
