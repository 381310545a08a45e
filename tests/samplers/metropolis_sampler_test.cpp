// The primary-sample-space state of the Metropolis integrators (samplers/metropolis_sampler.h):
// large steps are uniform, small steps are symmetric, a rejection restores the state exactly, and
// chains on known targets reproduce them (chi-square), while an asymmetric proposal does not.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "samplers/metropolis_sampler.h"
#include "stat/chi2.h"
#include "stat/seed.h"

using namespace neumann;

namespace {

// Per comparison: each test below makes up to four, so a correct sampler fails one by chance with a
// probability below 0.4 %; every negative control is rejected at p far below it.
constexpr double kAlpha = 1e-3;

Perturbation step(SmallStep kind, float size, float drift = 0) {
    Perturbation p;
    p.kind = kind;
    p.size = size;
    p.test_drift = drift;
    return p;
}

// The signed step y - x on the circle, in [-0.5, 0.5).
double circular_difference(float y, float x) {
    double d = double(y) - double(x);
    return d - std::floor(d + 0.5);
}

// Chi-square of the step's histogram against its mirror image: a symmetric proposal puts as many
// steps into each bin as into the bin reflected about zero.
neumann::stat::Chi2Result mirror_test(const Perturbation& p, int steps_at_once, uint64_t seed) {
    constexpr int bins = 40;
    constexpr int samples = 400000;
    const double range = p.kind == SmallStep::Gaussian ? 4 * p.size * std::sqrt(double(steps_at_once)) : p.size * steps_at_once;
    std::vector<double> h(bins, 0);
    Pcg32 rng = Pcg32::stream(seed, 1);
    float spare = std::numeric_limits<float>::quiet_NaN();  // Box-Muller pairs carried over, as in a chain
    for (int i = 0; i < samples; ++i) {
        const float x = rng.next_float();
        const double d = circular_difference(p.apply(x, steps_at_once, rng, spare), x);
        const int b = int(std::floor((d / range + 1) * 0.5 * bins));
        if (b >= 0 && b < bins) h[size_t(b)] += 1;
    }
    // Pairs (b, bins - 1 - b): under symmetry each count is binomial with p = 1/2 of the pair's total.
    std::vector<double> observed, expected;
    for (int b = 0; b < bins / 2; ++b) {
        const double total = h[size_t(b)] + h[size_t(bins - 1 - b)];
        observed.push_back(h[size_t(b)]);
        expected.push_back(total / 2);
        observed.push_back(h[size_t(bins - 1 - b)]);
        expected.push_back(total / 2);
    }
    neumann::stat::Chi2Result r = neumann::stat::chi2_from_counts(observed, expected, kAlpha, 1);
    // Each pair adds one degree of freedom, not two (its total is given).
    r.dof = bins / 2;
    r.p_value = neumann::stat::chi2_survival(r.chi2, r.dof);
    r.passed = r.p_value > kAlpha;
    return r;
}

// Many short independent chains on the unit square with stationary density proportional to
// target; the final states are independent draws from it when the chains have mixed.
neumann::stat::Chi2Result chain_histogram(const std::function<double(float, float)>& target, const Perturbation& p,
                                 float p_large, uint64_t seed) {
    constexpr int cells = 10, chains = 20000, steps = 200;
    std::vector<double> observed(cells * cells, 0), expected(cells * cells, 0);
    for (int c = 0; c < chains; ++c) {
        MetropolisStreams s(seed, uint64_t(c), p);
        s.start();
        Vec2f x = s.camera.get_2d();
        double fx = target(x.x, x.y);
        s.accept();
        for (int i = 0; i < steps; ++i) {
            const bool large = s.rng().next_float() < p_large;
            s.propose(large);
            s.start();
            const Vec2f y = s.camera.get_2d();
            const double fy = target(y.x, y.y);
            const double a = fx > 0 ? std::min(1.0, fy / fx) : 1.0;
            if (s.rng().next_float() < a) { s.accept(); x = y; fx = fy; }
            else s.reject();
        }
        observed[size_t(std::min(cells - 1, int(x.y * cells)) * cells + std::min(cells - 1, int(x.x * cells)))] += 1;
    }
    // Expected counts from the target's integral over each cell (midpoint rule on a fine grid).
    double total = 0;
    constexpr int sub = 40;
    for (int j = 0; j < cells * sub; ++j)
        for (int i = 0; i < cells * sub; ++i) {
            const double v = target((float(i) + 0.5f) / (cells * sub), (float(j) + 0.5f) / (cells * sub));
            expected[size_t((j / sub) * cells + i / sub)] += v;
            total += v;
        }
    for (double& e : expected) e *= chains / total;
    return neumann::stat::chi2_from_counts(observed, expected, kAlpha, 1);
}

double bumpy(float x, float y) {
    // A smooth ramp with a narrow bright bump: both steps matter.
    const double dx = x - 0.7, dy = y - 0.3;
    return 0.2 + x * y * y + 3 * std::exp(-(dx * dx + dy * dy) / 0.005);
}

}  // namespace

TEST(MetropolisSampler, LargeStepsAreUniform) {
    MetropolisStreams s(neumann::stat::test_seed(11), 0, Perturbation{});
    constexpr int bins = 50, n = 200000;
    std::vector<double> observed(bins, 0), expected(bins, double(n) / bins);
    s.start();
    s.camera.get_1d();
    s.accept();
    for (int i = 0; i < n; ++i) {
        s.propose(true);
        s.start();
        observed[size_t(s.camera.get_1d() * bins)] += 1;
        if (i % 2) s.accept();
        else s.reject();
    }
    const neumann::stat::Chi2Result r = neumann::stat::chi2_from_counts(observed, expected, kAlpha, 1);
    EXPECT_TRUE(r.passed) << r.summary;
}

TEST(MetropolisSampler, SmallStepsAreSymmetric) {
    for (SmallStep kind : {SmallStep::Exponential, SmallStep::Gaussian})
        for (int n : {1, 3}) {
            const Perturbation p = step(kind, kind == SmallStep::Gaussian ? 0.01f : 1.0f / 64);
            const neumann::stat::Chi2Result r = mirror_test(p, n, neumann::stat::test_seed(12) + uint64_t(n));
            EXPECT_TRUE(r.passed) << (kind == SmallStep::Gaussian ? "gaussian" : "exponential") << " x" << n << "\n"
                                  << r.summary;
        }
    // Negative control: a drift of a tenth of the step is seen.
    const neumann::stat::Chi2Result bad = mirror_test(step(SmallStep::Exponential, 1.0f / 64, 0.1f / 64), 1, neumann::stat::test_seed(13));
    EXPECT_FALSE(bad.passed) << "a drifting proposal must be seen as asymmetric";
    EXPECT_LT(bad.p_value, 1e-6) << "the negative control must fail clearly";
}

TEST(MetropolisSampler, GaussianStepsAreStandardNormalsInIndependentPairs) {
    // The normals of the Gaussian small step come in Box-Muller pairs, the second kept for the next
    // step: each must be N(0, 1) (chi-square over 40 bins of equal probability) and consecutive
    // ones uncorrelated (the pair's sine and cosine halves). A spare handed out twice, or a pair
    // made of one angle's cosine twice, fails.
    constexpr int bins = 40, samples = 400000;
    Pcg32 rng = Pcg32::stream(neumann::stat::test_seed(16), 1);
    float spare = std::numeric_limits<float>::quiet_NaN();
    std::vector<double> h(bins, 0);
    double prev = 0, lag1 = 0, sq = 0;
    for (int i = 0; i < samples; ++i) {
        const double z = Perturbation::gaussian(rng, spare);
        const double u = 0.5 * std::erfc(-z / std::sqrt(2.0));  // the normal CDF: uniform if z is N(0, 1)
        h[size_t(std::min(bins - 1, int(u * bins)))] += 1;
        if (i > 0) lag1 += z * prev;
        sq += z * z;
        prev = z;
    }
    const std::vector<double> expected(bins, double(samples) / bins);
    const neumann::stat::Chi2Result r = neumann::stat::chi2_from_counts(h, expected, kAlpha, 1);
    EXPECT_TRUE(r.passed) << r.summary;
    // The lag-1 correlation of independent normals has standard deviation 1/sqrt(n).
    EXPECT_LT(std::abs(lag1 / sq), 5 / std::sqrt(double(samples))) << "consecutive normals are correlated";
}

TEST(MetropolisSampler, RejectionRestoresTheStateAndLazyNumbersCatchUp) {
    MetropolisStreams s(neumann::stat::test_seed(14), 3, step(SmallStep::Exponential, 1.0f / 64));
    s.start();
    std::vector<float> x;
    for (int i = 0; i < 6; ++i) x.push_back(s.camera.get_1d());
    s.accept();
    for (int k = 0; k < 20; ++k) {
        s.propose(k % 3 == 0);
        s.start();
        for (int i = 0; i < 6; ++i) s.camera.get_1d();
        s.reject();
        s.start();
        for (int i = 0; i < 6; ++i) ASSERT_EQ(s.camera.value(size_t(i)), x[size_t(i)]) << "after rejected proposal " << k;
    }
    // Numbers a path stops reading are perturbed once per accepted small step when read again:
    // after 50 accepted steps the distance moved is that of a 50-step walk, not of one step.
    double moved = 0;
    for (int trial = 0; trial < 200; ++trial) {
        MetropolisStreams t(neumann::stat::test_seed(15), uint64_t(trial), step(SmallStep::Gaussian, 0.001f));
        t.start();
        t.camera.get_1d();
        const float far = t.camera.get_1d();
        t.accept();
        for (int k = 0; k < 50; ++k) {
            t.propose(false);
            t.start();
            t.camera.get_1d();  // only the first number is read
            t.accept();
        }
        t.propose(false);
        t.start();
        t.camera.get_1d();
        const double d = circular_difference(t.camera.get_1d(), far);
        moved += d * d;
        t.accept();
    }
    // 51 steps of sigma 0.001: mean square 51e-6 (chi-square with 200 dof: within 30 % easily).
    EXPECT_NEAR(moved / 200, 51e-6, 0.3 * 51e-6);
}

TEST(MetropolisSampler, ChainsReproduceAKnownTarget) {
    for (SmallStep kind : {SmallStep::Exponential, SmallStep::Gaussian}) {
        const Perturbation p = step(kind, kind == SmallStep::Gaussian ? 0.03f : 1.0f / 16);
        const neumann::stat::Chi2Result r = chain_histogram(bumpy, p, 0.3f, neumann::stat::test_seed(16));
        EXPECT_TRUE(r.passed) << (kind == SmallStep::Gaussian ? "gaussian" : "exponential") << "\n" << r.summary;
    }
    // Only small steps (no large ones) still mixes on this target within the chains' length.
    EXPECT_TRUE(chain_histogram(bumpy, step(SmallStep::Gaussian, 0.05f), 0.0f, neumann::stat::test_seed(17)).passed);
    // Negative control: an asymmetric small step (a drift of a fifth of sigma per step) makes the
    // chains' histogram wrong.
    const neumann::stat::Chi2Result bad = chain_histogram(bumpy, step(SmallStep::Gaussian, 0.03f, 0.006f), 0.0f, neumann::stat::test_seed(18));
    EXPECT_FALSE(bad.passed) << "a chain with an asymmetric proposal must miss its target";
    EXPECT_LT(bad.p_value, 1e-6) << "the negative control must fail clearly";
}
