// Tests of the tabulated distributions (math/distribution.h): chi-square of the 1-D, 2-D and alias
// samplers against their own densities (one Holm family at alpha = 0.01), exactness of the alias
// table's pmf, sample -> pdf round trips, degenerate inputs, and negative controls.
#include <gtest/gtest.h>
#include <cstdlib>
#include <optional>
#include "math/distribution.h"
#include "math/rng.h"
#include "stat/chi2.h"

using namespace neumann;

namespace {

// Weights with zero cells at both ends and inside, a dominant cell and a long tail.
std::vector<float> test_weights_1d() {
    return {0.0f, 1.0f, 3.0f, 0.0f, 0.5f, 7.0f, 0.25f, 0.0f, 0.0f, 2.0f, 0.125f, 4.0f, 1.5f, 0.0f};
}

// 16 x 8 grid: a zero row, a zero column, a bright cell and a smooth gradient.
std::vector<float> test_weights_2d(int nu, int nv) {
    std::vector<float> w(size_t(nu) * size_t(nv));
    for (int v = 0; v < nv; ++v)
        for (int u = 0; u < nu; ++u) {
            float x = 0.2f + float(u) / nu + 0.5f * float(v) / nv;
            if (v == 2 || u == 5) x = 0;
            if (u == 11 && v == 6) x = 40;
            w[size_t(v) * size_t(nu) + size_t(u)] = x;
        }
    return w;
}

double sum_of(const std::vector<float>& w) {
    double s = 0;
    for (float x : w) s += x;
    return s;
}

// Exact probability of each index under an alias table, recomputed from its bins in double.
std::vector<double> alias_probabilities(const AliasTable& t) {
    const size_t n = t.size();
    std::vector<double> p(n, 0.0);
    for (size_t i = 0; i < n; ++i) {
        const AliasTable::Bin& b = t.bins()[i];
        p[i] += double(b.q) / double(n);
        p[b.alias] += (1 - double(b.q)) / double(n);
    }
    return p;
}

Chi2GridOptions grid(int x_bins, int y_bins, uint64_t seed, int samples = 400'000) {
    Chi2GridOptions o;
    o.samples = samples;
    o.x_bins = x_bins;
    o.y_bins = y_bins;
    o.seed = test_seed(seed);
    return o;
}

struct Chi2Cases {
    Distribution1D d1 = Distribution1D(test_weights_1d());
    std::vector<float> w2 = test_weights_2d(16, 8);
    Distribution2D d2 = Distribution2D(w2, 16, 8);
    AliasTable alias = AliasTable(test_weights_1d());
};

}  // namespace

// ------------------------------------------------------------------------------------------------
// Chi-square family: every sampler against the density it reports.

TEST(DistributionChi2, SamplersMatchTheirDensities) {
    Chi2Cases c;
    Chi2Family family(0.01);
    const int n1 = int(c.d1.size());

    // 1-D continuous: 4 bins per cell also checks uniformity inside each cell.
    family.add("Distribution1D continuous",
               chi2_interval([&](float u, float) -> std::optional<float> { return c.d1.sample_continuous(u); },
                             [&](float x) { return c.d1.pdf(x); }, grid(4 * n1, 1, 11)));
    // 1-D discrete.
    std::vector<double> pmf1(c.d1.size());
    for (int i = 0; i < n1; ++i) pmf1[size_t(i)] = c.d1.pmf(i);
    family.add("Distribution1D discrete",
               chi2_discrete([&](float u, float) -> std::optional<int> { return c.d1.sample_discrete(u); }, pmf1,
                             grid(1, 1, 12)));
    // The remapped u of a discrete choice must again be uniform on [0, 1).
    family.add("Distribution1D remapped u",
               chi2_interval([&](float u, float) -> std::optional<float> {
                   float r = 0;
                   c.d1.sample_discrete(u, nullptr, &r);
                   return r;
               }, [](float) { return 1.0f; }, grid(50, 1, 13)));
    // 2-D: 2 x 2 bins per cell.
    family.add("Distribution2D",
               chi2_square([&](Vec2f u, float) -> std::optional<Vec2f> { return c.d2.sample(u).point; },
                           [&](Vec2f p) { return c.d2.pdf(p); }, grid(32, 16, 14)));
    // Alias table against the weights themselves (not its own pmf), and its remapped u.
    std::vector<double> pmf_w(c.alias.size());
    const std::vector<float> w1 = test_weights_1d();
    for (size_t i = 0; i < w1.size(); ++i) pmf_w[i] = double(w1[i]) / sum_of(w1);
    family.add("AliasTable",
               chi2_discrete([&](float u, float) -> std::optional<int> { return c.alias.sample(u); }, pmf_w,
                             grid(1, 1, 15)));
    family.add("AliasTable remapped u",
               chi2_interval([&](float u, float) -> std::optional<float> {
                   float r = 0;
                   c.alias.sample(u, nullptr, &r);
                   return r;
               }, [](float) { return 1.0f; }, grid(50, 1, 16)));
    // The remapped u must also be uniform conditionally on the index: check the dominant index.
    family.add("AliasTable remapped u | index 5",
               chi2_interval([&](float u, float) -> std::optional<float> {
                   float r = 0;
                   if (c.alias.sample(u, nullptr, &r) != 5) return std::nullopt;
                   return r;
               }, [&](float) { return float(pmf_w[5]); }, grid(20, 1, 17)));

    EXPECT_TRUE(family.all_passed()) << family.summary();
    std::printf("%s", family.summary().c_str());
    for (size_t i = 0; i < family.size(); ++i) EXPECT_TRUE(family[i].checks_passed) << family[i].summary;
}

// Negative controls: the same test code must reject a pmf or pdf that is 5% off in one cell
// (renormalised, so only the shape is wrong), at the strictest Holm level of the family above.
TEST(DistributionChi2, RejectsDensitiesOffByFivePercent) {
    Chi2Cases c;
    const double strict = 0.01 / 7;
    const int n1 = int(c.d1.size());

    std::vector<double> pmf(c.d1.size());
    for (int i = 0; i < n1; ++i) pmf[size_t(i)] = c.d1.pmf(i);
    pmf[2] *= 1.05;  // a cell holding 15% of the mass
    double s = 0;
    for (double p : pmf) s += p;
    for (double& p : pmf) p /= s;
    Chi2Result r1 = chi2_discrete([&](float u, float) -> std::optional<int> { return c.d1.sample_discrete(u); }, pmf,
                                  grid(1, 1, 21));
    EXPECT_LT(r1.p_value, strict) << r1.summary;

    Chi2Result r2 = chi2_discrete([&](float u, float) -> std::optional<int> { return c.alias.sample(u); }, pmf,
                                  grid(1, 1, 22));
    EXPECT_LT(r2.p_value, strict) << r2.summary;

    // Continuous: cell 5 (7/19.375 of the mass) claimed 5% denser, the rest renormalised.
    const float bump = 1.05f, w5 = c.d1.pmf(5);
    const float norm = 1 / (1 + (bump - 1) * w5);
    Chi2Result r3 = chi2_interval([&](float u, float) -> std::optional<float> { return c.d1.sample_continuous(u); },
                                  [&](float x) {
                                      float p = c.d1.pdf(x) * norm;
                                      return c.d1.cell(x) == 5 ? p * bump : p;
                                  }, grid(4 * n1, 1, 23));
    EXPECT_LT(r3.p_value, strict) << r3.summary;
    std::printf("negative controls: p = %.3g (1-D pmf), %.3g (alias), %.3g (1-D pdf); threshold %.3g\n", r1.p_value,
                r2.p_value, r3.p_value, strict);
}

// ------------------------------------------------------------------------------------------------
// Exactness and round trips.

TEST(AliasTable, PmfIsExactAndMatchesTheTable) {
    Pcg32 rng(test_seed(5), 1);
    for (int trial = 0; trial < 20; ++trial) {
        const int n = 1 + int(rng.next_bounded(300));
        std::vector<float> w(static_cast<size_t>(n));
        for (float& x : w) {
            float r = rng.next_float();
            x = r < 0.2f ? 0.0f : std::exp(12 * (rng.next_float() - 0.5f));  // zeros and 5 decades
        }
        if (sum_of(w) == 0) w[0] = 1;
        AliasTable t(w);
        ASSERT_EQ(t.size(), size_t(n));
        EXPECT_FALSE(t.is_zero());
        const double total = sum_of(w);
        std::vector<double> implied = alias_probabilities(t);
        for (int i = 0; i < n; ++i) {
            const double target = double(w[size_t(i)]) / total;
            EXPECT_EQ(t.pmf(i), float(target)) << "pmf(" << i << ") is not the rounded weight share";
            EXPECT_NEAR(implied[size_t(i)], target, 1e-6 * target + 1e-12) << "table probability of " << i << ", n " << n;
            if (w[size_t(i)] == 0) {
                EXPECT_EQ(implied[size_t(i)], 0.0) << "zero weight " << i << " reachable";
            }
        }
        for (int k = 0; k < 2000; ++k) {
            float pmf = -1, ur = -1;
            const int i = t.sample(rng.next_float(), &pmf, &ur);
            ASSERT_GE(i, 0);
            ASSERT_LT(i, n);
            EXPECT_EQ(pmf, t.pmf(i));  // bitwise
            EXPECT_GT(pmf, 0.0f);
            EXPECT_GE(ur, 0.0f);
            EXPECT_LT(ur, 1.0f);
        }
    }
}

TEST(Distribution1D, RoundTripsAreExact) {
    Pcg32 rng(test_seed(6), 2);
    for (int trial = 0; trial < 10; ++trial) {
        const int n = 1 + int(rng.next_bounded(5000));
        std::vector<float> w(static_cast<size_t>(n));
        for (float& x : w) x = rng.next_float() < 0.3f ? 0.0f : std::exp(10 * (rng.next_float() - 0.5f));
        Distribution1D d(w);
        if (d.is_zero()) continue;
        EXPECT_NEAR(d.integral(), sum_of(w) / n, 1e-5 * d.integral());
        for (int k = 0; k < 5000; ++k) {
            float pdf = 0, pmf = 0, ur = 0;
            int offset = -1;
            const float u = rng.next_float();
            const float x = d.sample_continuous(u, &pdf, &offset);
            ASSERT_GE(x, 0.0f);
            ASSERT_LT(x, 1.0f);
            EXPECT_EQ(d.cell(x), offset);
            EXPECT_EQ(d.pdf(x), pdf);  // bitwise: the density of the returned point
            EXPECT_GT(pdf, 0.0f);
            EXPECT_GT(w[size_t(offset)], 0.0f);
            const int i = d.sample_discrete(u, &pmf, &ur);
            EXPECT_EQ(i, offset);
            EXPECT_EQ(d.pmf(i), pmf);
            EXPECT_GE(ur, 0.0f);
            EXPECT_LT(ur, 1.0f);
        }
        // Extreme and invalid random numbers still give valid cells of positive weight.
        for (float u : {0.0f, one_minus_epsilon, 1.0f, -0.5f, 2.0f, std::numeric_limits<float>::quiet_NaN()}) {
            float pdf = 0;
            int offset = -1;
            const float x = d.sample_continuous(u, &pdf, &offset);
            EXPECT_TRUE(x >= 0 && x < 1) << u;
            EXPECT_GT(pdf, 0.0f) << u;
            EXPECT_GT(w[size_t(offset)], 0.0f) << u;
        }
    }
}

// The cell sample_discrete picks is the last one whose CDF start is <= u, found with the guide
// table for large n: it must be the cell a plain binary search over the same CDF finds, for every
// u, including u on the CDF's own values, next to them, and in runs of empty cells.
TEST(Distribution1D, GuidedSearchFindsTheCellOfAPlainBinarySearch) {
    Pcg32 rng(test_seed(7), 3);
    for (int trial = 0; trial < 12; ++trial) {
        const int n = trial < 4 ? 31 + trial : 1 + int(rng.next_bounded(3000));
        std::vector<float> w(static_cast<size_t>(n));
        // Long runs of zeros, and a few cells that dwarf the rest (steep CDF steps).
        for (float& x : w) x = rng.next_float() < 0.5f ? 0.0f : std::exp(16 * (rng.next_float() - 0.5f));
        Distribution1D d(w);
        if (d.is_zero()) continue;
        // The CDF as the distribution rounds it: its starts are reached by sampling u = cdf[i].
        std::vector<float> cdf(size_t(n) + 1);
        {
            double sum = 0, total = 0;
            for (float x : w) total += double(x);
            for (int i = 0; i < n; ++i) { cdf[size_t(i)] = float(sum / total); sum += double(w[size_t(i)]); }
            cdf[0] = 0;
            cdf[size_t(n)] = 1;
        }
        auto plain = [&](float u) {
            size_t i = size_t(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
            return int(std::min(i == 0 ? 0 : i - 1, size_t(n) - 1));
        };
        std::vector<float> us;
        for (int k = 0; k < 4000; ++k) us.push_back(rng.next_float());
        for (float c : cdf)
            for (float u : {c, next_float_down(c), next_float_up(c)})
                if (u >= 0 && u < 1) us.push_back(u);
        // The borders of the cells and of the guide's buckets.
        for (int m : {n, std::max(1, n / int(Distribution1D::k_cells_per_guide_bucket))})
            for (int j = 0; j <= m; ++j) {
                const float b = float(double(j) / double(m));
                for (float u : {b, next_float_down(b), next_float_up(b)})
                    if (u >= 0 && u < 1) us.push_back(u);
            }
        for (float u : us) ASSERT_EQ(d.sample_discrete(u), plain(u)) << "n " << n << " u " << u;
    }
}

TEST(Distribution2D, RoundTripsAreExact) {
    const std::vector<float> w = test_weights_2d(16, 8);
    Distribution2D d(w, 16, 8);
    EXPECT_NEAR(d.integral(), sum_of(w) / (16 * 8), 1e-5);
    Pcg32 rng(test_seed(7), 3);
    for (int k = 0; k < 20000; ++k) {
        const Distribution2DSample s = d.sample({rng.next_float(), rng.next_float()});
        ASSERT_TRUE(s.point.x >= 0 && s.point.x < 1 && s.point.y >= 0 && s.point.y < 1);
        EXPECT_EQ(d.pdf(s.point), s.pdf);
        const int iu = std::min(int(s.point.x * 16), 15), iv = std::min(int(s.point.y * 8), 7);
        EXPECT_GT(w[size_t(iv) * 16 + size_t(iu)], 0.0f) << "sampled a zero cell";
        // Density of a piecewise-constant 2-D table: weight / integral.
        EXPECT_NEAR(s.pdf, w[size_t(iv) * 16 + size_t(iu)] / d.integral(), 1e-5f * s.pdf);
    }
    EXPECT_EQ(d.pdf({1.0f, 0.5f}), 0.0f);
    EXPECT_EQ(d.pdf({0.5f, -0.1f}), 0.0f);
}

TEST(Distributions, DegenerateInputs) {
    // All zero: uniform, flagged.
    std::vector<float> zeros(7, 0.0f);
    Distribution1D z(zeros);
    EXPECT_TRUE(z.is_zero());
    EXPECT_EQ(z.integral(), 0.0f);
    float pdf = 0;
    float x = z.sample_continuous(0.3f, &pdf);
    EXPECT_NEAR(x, 0.3f, 1e-6f);
    EXPECT_EQ(pdf, 1.0f);
    EXPECT_EQ(z.pdf(0.9f), 1.0f);
    EXPECT_FLOAT_EQ(z.pmf(3), 1.0f / 7);
    AliasTable za(zeros);
    EXPECT_TRUE(za.is_zero());
    float pmf = 0;
    EXPECT_EQ(za.sample(0.5f, &pmf), 3);
    EXPECT_FLOAT_EQ(pmf, 1.0f / 7);
    // Negative and non-finite weights count as zero.
    std::vector<float> bad = {-1.0f, std::numeric_limits<float>::quiet_NaN(), 2.0f, std::numeric_limits<float>::infinity()};
    Distribution1D b(bad);
    EXPECT_FALSE(b.is_zero());
    EXPECT_EQ(b.pmf(2), 1.0f);
    EXPECT_EQ(b.sample_discrete(0.01f), 2);
    AliasTable ba(bad);
    for (float u : {0.0f, 0.2f, 0.5f, 0.8f, one_minus_epsilon}) EXPECT_EQ(ba.sample(u), 2);
    // Empty.
    Distribution1D e;
    EXPECT_TRUE(e.empty());
    EXPECT_EQ(e.sample_discrete(0.5f), -1);
    EXPECT_EQ(e.pdf(0.5f), 0.0f);
    AliasTable ea;
    EXPECT_EQ(ea.sample(0.5f), -1);
    Distribution2D e2;
    EXPECT_EQ(e2.sample({0.5f, 0.5f}).pdf, 0.0f);
    EXPECT_EQ(e2.pdf({0.5f, 0.5f}), 0.0f);
    // A single huge weight among tiny ones: the tiny cells stay reachable with their share.
    std::vector<float> skew(1000, 1e-6f);
    skew[500] = 1e6f;
    AliasTable st(skew);
    std::vector<double> implied = alias_probabilities(st);
    EXPECT_NEAR(implied[0], 1e-6 / (1e6 + 999e-6), 1e-18);
}
