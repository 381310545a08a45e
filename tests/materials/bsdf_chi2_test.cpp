// Chi-square tests of every non-delta BSDF's sample() against its pdf() (docs/TESTING.md), for
// wo at cos(theta) in {0.999, 0.7, 0.2, 0.02}; Holm-corrected within each BSDF family at 0.01.
// Negative controls: the same routine must reject a wrongly scaled, a wrongly shaped and a
// mismatched-roughness density.
#include <gtest/gtest.h>

#include "materials/bsdf_test_configs.h"

using namespace neumann;
using namespace neumann::test;

namespace {

constexpr double family_alpha = 0.01;

Chi2Options options(uint64_t seed, int samples = 200'000, int theta_bins = 30) {
    // 30 x 60 cells: dof >= 50 for all but the sharpest lobe, and fast enough for the whole suite.
    return {.samples = samples, .theta_bins = theta_bins, .phi_bins = 2 * theta_bins, .alpha = family_alpha, .tests = 1,
            .seed = test_seed(seed)};
}

// Runs the family of configurations whose name starts with prefix over all test cosines.
void run_family(const std::string& prefix, uint64_t seed, const std::vector<float>& cosines = test_cosines()) {
    Chi2Family family(family_alpha);
    for (const NamedBsdf& nb : glossy_configs()) {
        if (nb.name.rfind(prefix, 0) != 0) continue;
        for (float c : cosines) {
            const Vec3f wo = wo_from_cos(c);
            // The n = 200 lobe covers few cells: a finer grid and more samples keep its dof above 50.
            const bool sharp = nb.name.find("n=200 spec") != std::string::npos;
            Chi2Result r = chi2_sphere(chi2_sampler(nb.bsdf, wo, Transport::Radiance), chi2_pdf(nb.bsdf, wo, Transport::Radiance),
                                       sharp ? options(seed++, 1'000'000, 80) : options(seed++));
            EXPECT_GE(r.dof, 50) << nb.name << " cos " << c << "\n" << r.summary;
            EXPECT_LE(r.pdf_integral, 1 + 1e-3) << nb.name << " cos " << c;
            family.add(nb.name + " cos=" + std::to_string(c), std::move(r));
        }
    }
    ASSERT_GT(family.size(), 0u);
    EXPECT_TRUE(family.all_passed()) << family.summary();
    std::printf("%s", family.summary().c_str());
}

}  // namespace

TEST(BsdfChi2, Lambert) { run_family("lambert", 100); }
TEST(BsdfChi2, Phong) { run_family("phong", 200); }
TEST(BsdfChi2, RoughConductor) { run_family("rough conductor", 320); }
TEST(BsdfChi2, RoughDielectric) { run_family("rough dielectric", 400); }
TEST(BsdfChi2, Plastic) { run_family("rough plastic", 500); }
// Smooth plastic: the delta lobe's probability appears as the missing mass of the diffuse pdf.
TEST(BsdfChi2, SmoothPlasticMixture) { run_family("smooth plastic", 600); }

TEST(BsdfChi2, TwoSidedReflectorsBelowTheSurface) {
    Chi2Family family(family_alpha);
    uint64_t seed = 700;
    for (const NamedBsdf& nb : glossy_configs()) {
        if (bsdf_has_transmission(nb.bsdf)) continue;
        const Vec3f wo = -wo_from_cos(0.7f);
        family.add(nb.name, chi2_sphere(chi2_sampler(nb.bsdf, wo, Transport::Radiance),
                                        chi2_pdf(nb.bsdf, wo, Transport::Radiance), options(seed++)));
    }
    EXPECT_TRUE(family.all_passed()) << family.summary();
}

TEST(BsdfChi2, ImportanceModeTransmission) {
    // The pdf does not depend on the transport mode; the sampler must not either.
    Chi2Family family(family_alpha);
    uint64_t seed = 800;
    for (float c : {0.7f, -0.4f}) {
        const Bsdf b = RoughDielectric{.eta = 1.5f, .alpha = 0.3f};
        const Vec3f wo = c > 0 ? wo_from_cos(c) : -wo_from_cos(-c);
        family.add("rough dielectric importance cos=" + std::to_string(c),
                   chi2_sphere(chi2_sampler(b, wo, Transport::Importance), chi2_pdf(b, wo, Transport::Importance), options(seed++)));
    }
    EXPECT_TRUE(family.all_passed()) << family.summary();
}

// ---- negative controls: each must be rejected at the strictest family level used above ----

namespace {
Chi2Options control_options(uint64_t seed) {
    Chi2Options o = options(seed);
    o.tests = 24;  // as strict as the largest family (Phong)
    return o;
}
}  // namespace

TEST(BsdfChi2NegativeControl, LambertPdfScaled) {
    const Lambert lambert{.albedo = Spectrum(0.5f)};
    const Vec3f wo = wo_from_cos(0.7f);
    Chi2Result r = chi2_sphere(
        [&](Vec2f u, float ul) -> std::optional<Vec3f> {
            auto s = lambert.sample(wo, ul, u, Transport::Radiance);
            return s ? std::optional<Vec3f>(s->wi) : std::nullopt;
        },
        [&](Vec3f wi) { return 1.05f * lambert.pdf(wo, wi, Transport::Radiance); }, control_options(900));
    EXPECT_FALSE(r.passed) << r.summary;
    // The chi-square statistic alone must reject it too, not only the integral check.
    EXPECT_LT(r.p_value, 0.01 / 24) << r.summary;
}

TEST(BsdfChi2NegativeControl, PhongPdfWithoutCosine) {
    // The diffuse part of the mixture pdf claims uniform-hemisphere density instead of cos/pi: still
    // normalised, so only the histogram can tell.
    const Phong phong{.kd = Spectrum(0.5f), .ks = Spectrum(0.3f), .exponent = 20};
    const Vec3f wo = wo_from_cos(0.7f);
    const float pd = 0.5f / 0.8f;
    Chi2Result r = chi2_sphere(
        [&](Vec2f u, float ul) -> std::optional<Vec3f> {
            auto s = phong.sample(wo, ul, u, Transport::Radiance);
            return s ? std::optional<Vec3f>(s->wi) : std::nullopt;
        },
        [&](Vec3f wi) {
            if (wi.z <= 0) return 0.f;
            const Vec3f r = Vec3f(-wo.x, -wo.y, wo.z);
            const float ca = dot(wi, r);
            const float spec = ca > 0 ? 21 * inv_two_pi * std::pow(ca, 20.f) : 0;
            return pd * inv_two_pi + (1 - pd) * spec;
        },
        control_options(901));
    EXPECT_FALSE(r.passed) << r.summary;
    // Sanity of the control itself: with the cosine restored it must pass.
    Chi2Result ok = chi2_sphere(
        [&](Vec2f u, float ul) -> std::optional<Vec3f> {
            auto s = phong.sample(wo, ul, u, Transport::Radiance);
            return s ? std::optional<Vec3f>(s->wi) : std::nullopt;
        },
        [&](Vec3f wi) { return phong.pdf(wo, wi, Transport::Radiance); }, control_options(902));
    EXPECT_TRUE(ok.passed) << ok.summary;
}

TEST(BsdfChi2NegativeControl, GgxSampledWithWrongAlpha) {
    for (float a : {0.05f, 0.3f}) {
        const RoughConductor claimed{.alpha = a, .eta = gold_eta, .k = gold_k};
        const RoughConductor sampled{.alpha = a * 1.1f, .eta = gold_eta, .k = gold_k};
        const Vec3f wo = wo_from_cos(0.7f);
        Chi2Result r = chi2_sphere(
            [&](Vec2f u, float ul) -> std::optional<Vec3f> {
                auto s = sampled.sample(wo, ul, u, Transport::Radiance);
                return s ? std::optional<Vec3f>(s->wi) : std::nullopt;
            },
            [&](Vec3f wi) { return claimed.pdf(wo, wi, Transport::Radiance); }, control_options(903));
        EXPECT_FALSE(r.passed) << "alpha " << a << "\n" << r.summary;
    }
    // The same for refraction through a rough dielectric.
    const RoughDielectric claimed{.eta = 1.5f, .alpha = 0.3f}, sampled{.eta = 1.5f, .alpha = 0.33f};
    const Vec3f wo = wo_from_cos(0.7f);
    Chi2Result r = chi2_sphere(
        [&](Vec2f u, float ul) -> std::optional<Vec3f> {
            auto s = sampled.sample(wo, ul, u, Transport::Radiance);
            return s ? std::optional<Vec3f>(s->wi) : std::nullopt;
        },
        [&](Vec3f wi) { return claimed.pdf(wo, wi, Transport::Radiance); }, control_options(904));
    EXPECT_FALSE(r.passed) << r.summary;
}
