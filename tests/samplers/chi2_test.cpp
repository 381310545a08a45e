// Tests of the chi-square helper itself (tests/stat/chi2.h): the incomplete gamma function against
// closed forms and tabulated quantiles, Holm's procedure, and the tests accepting true densities and
// rejecting deliberately wrong ones.
#include <gtest/gtest.h>

#include "math/warps.h"
#include "stat/chi2.h"

using namespace neumann;

TEST(IncompleteGamma, ClosedForms) {
    for (double x : {0.01, 0.5, 1.0, 3.0, 10.0, 40.0}) {
        EXPECT_NEAR(neumann::stat::regularized_gamma_q(1, x), std::exp(-x), 1e-12 * std::max(1.0, std::exp(-x) * 1e3));
        EXPECT_NEAR(neumann::stat::regularized_gamma_p(0.5, x), std::erf(std::sqrt(x)), 1e-12);
        // Q(2, x) = (1 + x) e^-x.
        EXPECT_NEAR(neumann::stat::regularized_gamma_q(2, x) / ((1 + x) * std::exp(-x)), 1.0, 1e-10);
    }
}

TEST(IncompleteGamma, TabulatedChi2Quantiles) {
    // Upper quantiles of the chi-square distribution (standard statistical tables).
    EXPECT_NEAR(neumann::stat::chi2_survival(23.209, 10), 0.01, 1e-5);
    EXPECT_NEAR(neumann::stat::chi2_survival(3.841, 1), 0.05, 1e-4);
    EXPECT_NEAR(neumann::stat::chi2_survival(135.807, 100), 0.01, 1e-4);
    EXPECT_NEAR(neumann::stat::chi2_survival(124.342, 100), 0.05, 1e-4);
    EXPECT_NEAR(neumann::stat::chi2_survival(2.0, 2), std::exp(-1.0), 1e-12);
}

TEST(Holm, StepDown) {
    // m = 4 at alpha 0.05: thresholds 0.0125, 0.0167, 0.025, 0.05 for the sorted p-values.
    std::vector<bool> r = neumann::stat::holm_bonferroni({0.01, 0.04, 0.03, 0.005}, 0.05);
    EXPECT_TRUE(r[3]);
    EXPECT_TRUE(r[0]);
    EXPECT_FALSE(r[2]);  // 0.03 > 0.025 stops the procedure
    EXPECT_FALSE(r[1]);
    EXPECT_TRUE(neumann::stat::holm_accepts_all({0.5, 0.2, 0.02}, 0.05));
    EXPECT_FALSE(neumann::stat::holm_accepts_all({0.5, 0.2, 0.01}, 0.05));
    EXPECT_FALSE(neumann::stat::holm_accepts_all({0.5, std::nan("")}, 0.05));
}

namespace {
Chi2Options sphere_opts(uint64_t seed) {
    return {.samples = 200'000, .theta_bins = 20, .phi_bins = 40, .alpha = 0.01, .tests = 1, .seed = seed};
}
}  // namespace

TEST(Chi2Sphere, AcceptsCorrectWarps) {
    Chi2Result u = chi2_sphere([](Vec2f s, float) { return std::optional<Vec3f>(square_to_uniform_sphere(s)); },
                               [](Vec3f) { return inv_four_pi; }, sphere_opts(101));
    EXPECT_TRUE(u.passed) << u.summary;
    EXPECT_NEAR(u.pdf_integral, 1.0, 1e-6);
    EXPECT_GE(u.dof, 700);
    Chi2Result c = chi2_sphere([](Vec2f s, float) { return std::optional<Vec3f>(square_to_cosine_hemisphere(s)); },
                               [](Vec3f w) { return cosine_hemisphere_pdf(w.z); }, sphere_opts(2));
    EXPECT_TRUE(c.passed) << c.summary;
    EXPECT_NEAR(c.pdf_integral, 1.0, 1e-6);
    // A cone with half the sphere's samples failing: the failure bucket must be expected.
    Chi2Result half = chi2_sphere(
        [](Vec2f s, float ul) -> std::optional<Vec3f> {
            if (ul < 0.5f) return std::nullopt;
            return square_to_uniform_cone(s, 0.6f);
        },
        [](Vec3f w) { return w.z >= 0.6f ? 0.5f * uniform_cone_pdf(0.6f) : 0.f; }, sphere_opts(3));
    EXPECT_TRUE(half.passed) << half.summary;
    EXPECT_NEAR(half.pdf_integral, 0.5, 1e-3);
}

TEST(Chi2Sphere, RejectsWrongDensities) {
    // Negative controls: the same routine must fail each of these.
    auto cosine = [](Vec2f s, float) { return std::optional<Vec3f>(square_to_cosine_hemisphere(s)); };
    Chi2Result scaled = chi2_sphere(cosine, [](Vec3f w) { return 1.05f * cosine_hemisphere_pdf(w.z); }, sphere_opts(4));
    EXPECT_FALSE(scaled.passed) << scaled.summary;
    Chi2Result flat = chi2_sphere(cosine, [](Vec3f w) { return w.z > 0 ? inv_two_pi : 0.f; }, sphere_opts(5));
    EXPECT_FALSE(flat.passed);
    EXPECT_LT(flat.p_value, 1e-6);
    // pdf claims 5% of the samples fail, but the sampler never fails.
    Chi2Result lost = chi2_sphere(cosine, [](Vec3f w) { return 0.95f * cosine_hemisphere_pdf(w.z); }, sphere_opts(6));
    EXPECT_FALSE(lost.passed);
    // A sampler that lands where the pdf is zero.
    Chi2Result outside = chi2_sphere([](Vec2f s, float) { return std::optional<Vec3f>(square_to_uniform_sphere(s)); },
                                     [](Vec3f w) { return w.z > 0 ? inv_two_pi : 0.f; }, sphere_opts(7));
    EXPECT_FALSE(outside.passed);
    EXPECT_GT(outside.zero_cell_samples, 0);
}

TEST(Chi2Square, AcceptsAndRejects) {
    Chi2GridOptions o{.samples = 200'000, .x_bins = 30, .y_bins = 30, .seed = 11};
    // Density 4 x y on the square, sampled by inversion (x = sqrt(u)).
    auto good = [](Vec2f u, float) { return std::optional<Vec2f>(Vec2f(std::sqrt(u.x), std::sqrt(u.y))); };
    auto pdf = [](Vec2f p) { return 4 * p.x * p.y; };
    Chi2Result r = chi2_square(good, pdf, o);
    EXPECT_TRUE(r.passed) << r.summary;
    EXPECT_NEAR(r.pdf_integral, 1.0, 1e-6);
    auto biased = [](Vec2f u, float) { return std::optional<Vec2f>(Vec2f(std::pow(u.x, 0.52f), std::sqrt(u.y))); };
    EXPECT_FALSE(chi2_square(biased, pdf, o).passed);
}

TEST(Chi2Interval, AcceptsAndRejects) {
    Chi2GridOptions o{.samples = 200'000, .x_bins = 100, .seed = 12};
    auto pdf = [](float x) { return 3 * x * x; };
    Chi2Result r = chi2_interval([](float u, float) { return std::optional<float>(std::cbrt(u)); }, pdf, o);
    EXPECT_TRUE(r.passed) << r.summary;
    EXPECT_NEAR(r.pdf_integral, 1.0, 1e-6);
    EXPECT_FALSE(chi2_interval([](float u, float) { return std::optional<float>(std::pow(u, 0.34f)); }, pdf, o).passed);
}

TEST(Chi2Discrete, AcceptsAndRejects) {
    std::vector<double> pmf = {0.1, 0.2, 0.3, 0.4};
    auto sample = [](float u, float) -> std::optional<int> { return u < 0.1f ? 0 : u < 0.3f ? 1 : u < 0.6f ? 2 : 3; };
    Chi2GridOptions o{.samples = 100'000, .seed = 13};
    EXPECT_TRUE(chi2_discrete(sample, pmf, o).passed);
    auto off = [](float u, float) -> std::optional<int> { return u < 0.11f ? 0 : u < 0.3f ? 1 : u < 0.6f ? 2 : 3; };
    EXPECT_FALSE(chi2_discrete(off, pmf, o).passed);
}

TEST(Chi2Family, HolmOverFamily) {
    Chi2Family fam(0.01);
    for (uint64_t s = 20; s < 24; ++s)
        fam.add("cosine seed " + std::to_string(s),
                chi2_sphere([](Vec2f u, float) { return std::optional<Vec3f>(square_to_cosine_hemisphere(u)); },
                            [](Vec3f w) { return cosine_hemisphere_pdf(w.z); }, sphere_opts(s)));
    EXPECT_TRUE(fam.all_passed()) << fam.summary();
    fam.add("uniform claimed for cosine",
            chi2_sphere([](Vec2f u, float) { return std::optional<Vec3f>(square_to_cosine_hemisphere(u)); },
                        [](Vec3f w) { return w.z > 0 ? inv_two_pi : 0.f; }, sphere_opts(30)));
    EXPECT_FALSE(fam.all_passed());
    EXPECT_EQ(fam.failures().size(), 1u);
}
