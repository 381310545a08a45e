// Fresnel reflectance and refraction against closed forms: normal incidence, total internal
// reflection, grazing incidence, Snell's law, and the conductor formula against an independent
// real-arithmetic evaluation (Born & Wolf 14.2; the a^2, b^2 form).
#include <gtest/gtest.h>

#include <cmath>

#include "materials/bsdf_common.h"
#include "materials/microfacet.h"
#include "stat/chi2.h"

using namespace neumann;

TEST(Fresnel, DielectricNormalIncidence) {
    for (float eta : {1.33f, 1.5f, 2.4f, 1 / 1.5f}) {
        const float expected = sqr((eta - 1) / (eta + 1));
        EXPECT_NEAR(fresnel_dielectric(1, eta), expected, 1e-6f) << eta;
        EXPECT_NEAR(fresnel_dielectric(-1, eta), expected, 1e-6f) << eta;  // from inside, same value
    }
    EXPECT_NEAR(fresnel_dielectric(1, 1.5f), 0.04f, 1e-6f);
}

TEST(Fresnel, TotalInternalReflection) {
    const float eta = 1.5f;
    const float cos_critical = std::sqrt(1 - 1 / (eta * eta));
    EXPECT_EQ(fresnel_dielectric(-(cos_critical - 1e-3f), eta), 1.0f);
    EXPECT_EQ(fresnel_dielectric(-0.1f, eta), 1.0f);
    EXPECT_LT(fresnel_dielectric(-(cos_critical + 1e-3f), eta), 1.0f);
    EXPECT_EQ(fresnel_dielectric(0.2f, 1 / eta), 1.0f);  // eta < 1 seen from outside is the same interface
    Vec3f wt;
    EXPECT_FALSE(refract(normalize(Vec3f(0.9f, 0, 0.3f)), Vec3f(0, 0, 1), 1 / eta, wt));
}

TEST(Fresnel, GrazingAndMonotone) {
    EXPECT_NEAR(fresnel_dielectric(0, 1.5f), 1.0f, 1e-6f);
    float prev = 1;
    for (float c = 0.01f; c <= 1; c += 0.01f) {
        // Unpolarised reflectance falls monotonically from grazing to normal for eta > 1.
        const float f = fresnel_dielectric(c, 1.5f);
        EXPECT_LE(f, prev + 1e-6f);
        prev = f;
    }
}

TEST(Fresnel, SnellsLaw) {
    for (float eta : {1.5f, 1 / 1.5f, 2.0f}) {
        for (float c : {0.95f, 0.7f, 0.4f}) {
            const Vec3f wi = normalize(Vec3f(std::sqrt(1 - c * c), 0.2f, c));
            Vec3f wt;
            if (!refract(wi, Vec3f(0, 0, 1), eta, wt)) continue;
            EXPECT_NEAR(length(wt), 1, 1e-5f);
            EXPECT_LT(wt.z, 0);
            EXPECT_NEAR(sin_theta(wi), eta * sin_theta(wt), 1e-5f);
            // In the plane of incidence: the tangential parts point opposite ways.
            EXPECT_NEAR(wi.x * wt.y - wi.y * wt.x, 0, 1e-6f);
            EXPECT_LT(wi.x * wt.x, 0);
        }
    }
}

namespace {
// Independent evaluation with real arithmetic (a^2, b^2 terms), double precision.
double conductor_reference(double cos_i, double n, double k) {
    const double s2 = 1 - cos_i * cos_i, n2 = n * n, k2 = k * k;
    const double t0 = n2 - k2 - s2;
    const double a2b2 = std::sqrt(t0 * t0 + 4 * n2 * k2);
    const double a = std::sqrt(0.5 * (a2b2 + t0));
    const double rs = (a2b2 + cos_i * cos_i - 2 * a * cos_i) / (a2b2 + cos_i * cos_i + 2 * a * cos_i);
    const double t1 = a2b2 * cos_i * cos_i + s2 * s2, t2 = 2 * a * cos_i * s2;
    const double rp = rs * (t1 - t2) / (t1 + t2);
    return 0.5 * (rs + rp);
}
}  // namespace

TEST(Fresnel, Conductor) {
    // Normal incidence: ((n - 1)^2 + k^2) / ((n + 1)^2 + k^2); gold-like n = 0.43, k = 2.45 -> 0.78627.
    const Spectrum F0 = fresnel_conductor(1, Spectrum(0.43f), Spectrum(2.45f));
    EXPECT_NEAR(F0.r, 0.78627f, 1e-4f);
    for (double c : {1.0, 0.8, 0.5, 0.2, 0.05})
        // (0.5, 0.1) puts 1 - sin^2(theta_t) in the left half-plane, the other branch of the square root.
        for (auto nk : {std::pair{0.2, 3.0}, std::pair{1.37, 1.77}, std::pair{2.9, 3.1}, std::pair{0.5, 0.1}})
            EXPECT_NEAR(fresnel_conductor(float(c), Spectrum(float(nk.first)), Spectrum(float(nk.second))).g,
                        conductor_reference(c, nk.first, nk.second), 2e-5)
                << "cos " << c << " n " << nk.first << " k " << nk.second;
    // k = 0 is a dielectric.
    EXPECT_NEAR(fresnel_conductor(0.6f, Spectrum(1.5f), Spectrum(0.f)).r, fresnel_dielectric(0.6f, 1.5f), 1e-5f);
    EXPECT_NEAR(fresnel_conductor(0, Spectrum(0.2f), Spectrum(3.f)).r, 1.0f, 1e-5f);
}

TEST(Microfacet, DistributionNormalised) {
    // int D(wm) cos(theta_m) dwm = 1 and, for every w, int D_w(wm) dwm = 1 (Heitz 2014, eqs. 4, 16).
    for (float a : {0.1f, 0.3f, 0.8f}) {
        const Ggx ggx{a};
        const double d = integrate_sphere([&](Vec3f m) { return m.z > 0 ? double(ggx.D(m)) * m.z : 0.0; }, 20, 40, 7);
        EXPECT_NEAR(d, 1.0, 2e-4) << a;
        for (float c : {0.9f, 0.3f, -0.5f}) {
            const Vec3f w = normalize(Vec3f(std::sqrt(1 - c * c), 0, c));
            const double v = integrate_sphere([&](Vec3f m) { return m.z > 0 ? double(ggx.pdf_visible(w, m)) : 0.0; }, 20, 40, 7);
            EXPECT_NEAR(v, 1.0, 2e-4) << a << " " << c;
        }
    }
}

TEST(Microfacet, VisibleNormalSamplingChi2) {
    // The VNDF sampler against its density, with a mismatched-alpha negative control.
    Chi2Family family(0.01);
    uint64_t seed = 40;
    for (float a : {0.1f, 0.5f})
        for (float c : {0.95f, 0.3f}) {
            const Ggx ggx{a};
            const Vec3f w = normalize(Vec3f(std::sqrt(1 - c * c), 0.1f, c));
            family.add("vndf alpha " + std::to_string(a) + " cos " + std::to_string(c),
                       chi2_sphere([&](Vec2f u, float) { return std::optional<Vec3f>(ggx.sample_visible(w, u)); },
                                   [&](Vec3f m) { return m.z > 0 ? ggx.pdf_visible(w, m) : 0.f; },
                                   {.samples = 200'000, .theta_bins = 40, .phi_bins = 80, .seed = test_seed(seed++)}));
        }
    EXPECT_TRUE(family.all_passed()) << family.summary();
    const Ggx claimed{0.5f}, used{0.55f};
    const Vec3f w = normalize(Vec3f(0.5f, 0.1f, 0.8f));
    Chi2Result bad = chi2_sphere([&](Vec2f u, float) { return std::optional<Vec3f>(used.sample_visible(w, u)); },
                                 [&](Vec3f m) { return m.z > 0 ? claimed.pdf_visible(w, m) : 0.f; },
                                 {.samples = 200'000, .theta_bins = 40, .phi_bins = 80, .tests = 4, .seed = test_seed(50)});
    EXPECT_FALSE(bad.passed) << bad.summary;
}
