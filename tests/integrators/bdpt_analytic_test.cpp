// Light tracing and BDPT in the closed emitting box and the closed two-sided emitting sphere of
// analytic_test.cpp (docs/TESTING.md): walls that emit Le and reflect rho give Le * sum_{k=0..n} rho^k
// at max depth n; light tracing cannot see the emission itself (k = 0). Negative control: a splat
// scale of (1 + 1/W) is rejected.
#include "bdpt_helpers.h"

using namespace neumann;
using namespace neumann::test;

namespace {

const float kLe = 0.5f, kRho = 0.6f;

LoadedScene closed_box() {
    return scene_from_json(closed_emitting_box_json(kLe, kRho));
}

double series(int from, int to) {
    double s = 0;
    for (int k = from; k <= to; ++k) s += kLe * std::pow(double(kRho), k);
    return s;
}

Estimate estimate(const LoadedScene& scene, const Integrator& integ, int spp, int depth, int runs) {
    std::vector<bool> all(size_t(scene.scene->camera.width() * scene.scene->camera.height()), true);
    BlockStats st = block_stats(scene, integ, spp, depth, runs, 1, all, 1000);
    return Estimate{st.image_mean, st.image_se, runs};
}

}  // namespace

TEST(ClosedBoxBidirectional, BdptGivesTheTruncatedNeumannSeries) {
    auto scene = closed_box();
    ASSERT_TRUE(scene);
    BdptIntegrator bdpt;
    for (int n : {0, 1, 2, 5}) {
        Estimate e = estimate(scene, bdpt, 8, n, 8);
        expect_agrees(e, series(0, n), 0.004, "bdpt closed box depth " + std::to_string(n));
        if (n > 0) {
            EXPECT_GT(std::abs(e.mean - series(0, n + 1)), 6 * e.se) << "depth " << n;
        }
    }
}

TEST(ClosedBoxBidirectional, LightTracingGivesTheSeriesWithoutDirectEmission) {
    auto scene = closed_box();
    ASSERT_TRUE(scene);
    LightTracerIntegrator light;
    for (int n : {1, 2, 5}) {
        Estimate e = estimate(scene, light, 192, n, 16);
        expect_agrees(e, series(1, n), 0.006, "light closed box depth " + std::to_string(n));
        EXPECT_GT(std::abs(e.mean - series(1, n + 1)), 6 * e.se) << "depth " << n;
    }
    // Negative control: splats scaled by (1 + 1/W).
    LightTracerIntegrator broken;
    broken.test_hooks.splat_scale = 1 + 1.0f / float(scene.scene->camera.width());
    Estimate b = estimate(scene, broken, 192, 2, 16);
    EXPECT_GT(std::abs(b.mean - series(1, 2)), 4 * b.se) << "the mis-scaled splat must be rejected";
}

// Inside the sphere the light paths start on the inner side (half of sample_Le's rays) and BDPT's
// weights read pdf_Le for either side: a missing 1/2 side probability in either is a bias here.
TEST(ClosedSphereBidirectional, BdptGivesTheTruncatedNeumannSeries) {
    auto scene = scene_from_json(closed_emitting_sphere_json(kLe, kRho));
    ASSERT_TRUE(scene);
    BdptIntegrator bdpt;
    for (int n : {0, 1, 2, 5}) {
        Estimate e = estimate(scene, bdpt, 8, n, 8);
        expect_agrees(e, series(0, n), 0.004, "bdpt closed sphere depth " + std::to_string(n));
        if (n > 0) {
            EXPECT_GT(std::abs(e.mean - series(0, n + 1)), 6 * e.se) << "depth " << n;
        }
    }
}

TEST(ClosedSphereBidirectional, LightTracingGivesTheSeriesWithoutDirectEmission) {
    auto scene = scene_from_json(closed_emitting_sphere_json(kLe, kRho));
    ASSERT_TRUE(scene);
    LightTracerIntegrator light;
    // Depth 0 is the emission itself, which light tracing never sees.
    for (const Spectrum& v : render(scene, "light", 4, 1, 0).image.pixels) EXPECT_TRUE(v.is_black());
    for (int n : {1, 2, 5}) {
        Estimate e = estimate(scene, light, 192, n, 16);
        expect_agrees(e, series(1, n), 0.006, "light closed sphere depth " + std::to_string(n));
        EXPECT_GT(std::abs(e.mean - series(1, n + 1)), 6 * e.se) << "depth " << n;
    }
}
