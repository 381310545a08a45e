// Pixel samplers: range, determinism, independence of call order, uniformity and cross-dimension
// independence (chi-square, with biased and correlated negative controls), the stratification of
// stratified and Sobol samples, and Sobol's faster convergence on a smooth integrand.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "samplers/sampler.h"
#include "stat/chi2.h"

using namespace neumann;

namespace {

const SamplerKind all_kinds[] = {SamplerKind::Independent, SamplerKind::Stratified, SamplerKind::Sobol};

// Draws, for one pixel sample, the pixel 2-D sample and then the given sequence of 1-D / 2-D requests.
std::vector<float> draw(Sampler& s, int x, int y, int index, int n2d = 4, int n1d = 3) {
    std::vector<float> out;
    s.start_pixel_sample(x, y, index);
    Vec2f p = s.get_pixel_2d();
    out.push_back(p.x);
    out.push_back(p.y);
    for (int k = 0; k < n2d; ++k) {
        Vec2f u = s.get_2d();
        out.push_back(u.x);
        out.push_back(u.y);
        if (k < n1d) out.push_back(s.get_1d());
    }
    return out;
}

// Chi-square uniformity of pairs (a, b) on a bins x bins grid.
Chi2Result uniform_2d(const std::vector<Vec2f>& pts, int bins, int tests) {
    std::vector<double> obs(size_t(bins * bins), 0), exp(size_t(bins * bins), double(pts.size()) / (bins * bins));
    for (Vec2f p : pts) {
        int ix = std::min(bins - 1, int(p.x * bins)), iy = std::min(bins - 1, int(p.y * bins));
        obs[size_t(iy * bins + ix)] += 1;
    }
    return chi2_from_counts(obs, exp, 0.01, tests);
}

}  // namespace

TEST(Sampler, ParseNames) {
    SamplerKind k;
    for (SamplerKind kind : all_kinds) {
        ASSERT_TRUE(parse_sampler_kind(sampler_kind_name(kind), k));
        EXPECT_EQ(k, kind);
    }
    EXPECT_FALSE(parse_sampler_kind("halton", k));
}

TEST(Sampler, ValuesInHalfOpenUnitInterval) {
    for (SamplerKind kind : all_kinds)
        for (int spp : {1, 7, 16, 64}) {
            Sampler s(kind, spp, test_seed(3));
            for (int y = 0; y < 8; ++y)
                for (int x = 0; x < 8; ++x)
                    for (int i : {0, 1, spp - 1, spp, 3 * spp + 1, 1 << 20})
                        for (float v : draw(s, x, y, i, 10, 10)) {
                            ASSERT_GE(v, 0.0f) << sampler_kind_name(kind);
                            ASSERT_LT(v, 1.0f) << sampler_kind_name(kind);
                        }
        }
}

TEST(Sampler, DeterministicAndOrderIndependent) {
    for (SamplerKind kind : all_kinds) {
        Sampler a(kind, 16, test_seed(5)), b(kind, 16, test_seed(5)), c(kind, 16, test_seed(6));
        // Same keys, same values, whatever was computed before.
        std::vector<float> first = draw(a, 3, 4, 7);
        draw(a, 10, 2, 1);
        draw(b, 99, 98, 15);
        EXPECT_EQ(first, draw(a, 3, 4, 7)) << sampler_kind_name(kind);
        EXPECT_EQ(first, draw(b, 3, 4, 7)) << sampler_kind_name(kind);
        EXPECT_NE(first, draw(c, 3, 4, 7)) << sampler_kind_name(kind);
        EXPECT_NE(first, draw(a, 4, 3, 7)) << sampler_kind_name(kind);
        EXPECT_NE(first, draw(a, 3, 4, 8)) << sampler_kind_name(kind);
        // The pixel sample is dimensions 0-1 whenever it is requested.
        a.start_pixel_sample(3, 4, 7);
        a.get_2d();
        a.get_1d();
        Vec2f p = a.get_pixel_2d();
        EXPECT_EQ(p.x, first[0]);
        EXPECT_EQ(p.y, first[1]);
        // Pixels visited in reverse order give the same values.
        std::vector<std::vector<float>> fwd, rev;
        for (int x = 0; x < 16; ++x) fwd.push_back(draw(a, x, 1, 2));
        for (int x = 15; x >= 0; --x) rev.insert(rev.begin(), draw(b, x, 1, 2));
        EXPECT_EQ(fwd, rev) << sampler_kind_name(kind);
    }
}

TEST(Sampler, UniformAndIndependentAcrossDimensions) {
    // Over 64 x 64 pixels at 16 spp: each dimension pair, and pairs formed across different
    // requests (which a shared scramble would correlate), must be uniform on a 16 x 16 grid.
    constexpr int tests = 3 * 4;
    Chi2Family family(0.01);
    for (SamplerKind kind : all_kinds) {
        Sampler s(kind, 16, test_seed(7));
        std::vector<Vec2f> pixel, pair, cross_2d, cross_1d;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x)
                for (int i = 0; i < 16; ++i) {
                    std::vector<float> v = draw(s, x, y, i, 4, 3);
                    // layout: p.x p.y | u0.x u0.y d0 | u1.x u1.y d1 | u2.x u2.y d2 | u3.x u3.y
                    pixel.push_back({v[0], v[1]});
                    pair.push_back({v[5], v[6]});
                    cross_2d.push_back({v[2], v[5]});   // x of one pair against x of the next
                    cross_1d.push_back({v[4], v[7]});   // two consecutive 1-D dimensions
                }
        const std::string name = sampler_kind_name(kind);
        family.add(name + " pixel", uniform_2d(pixel, 16, tests));
        family.add(name + " pair", uniform_2d(pair, 16, tests));
        family.add(name + " cross 2d", uniform_2d(cross_2d, 16, tests));
        family.add(name + " cross 1d", uniform_2d(cross_1d, 16, tests));
    }
    EXPECT_TRUE(family.all_passed()) << family.summary();
}

TEST(Sampler, UniformityTestRejectsBiasAndCorrelation) {
    // Negative controls for the test above, with the same sample count and grid: a generator with
    // a 10% power bias, and two dimensions that repeat each other (what a scramble shared between
    // dimension pairs would produce).
    for (SamplerKind kind : all_kinds) {
        Sampler s(kind, 16, test_seed(8)), t(kind, 16, test_seed(8));
        std::vector<Vec2f> biased, correlated;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x)
                for (int i = 0; i < 16; ++i) {
                    s.start_pixel_sample(x, y, i);
                    const Vec2f u = s.get_2d();
                    biased.push_back({std::pow(u.x, 1.1f), u.y});
                    t.start_pixel_sample(x, y, i);
                    correlated.push_back({u.x, t.get_2d().x});
                }
        Chi2Result b = uniform_2d(biased, 16, 12), c = uniform_2d(correlated, 16, 12);
        EXPECT_FALSE(b.passed) << sampler_kind_name(kind) << "\n" << b.summary;
        EXPECT_FALSE(c.passed) << sampler_kind_name(kind) << "\n" << c.summary;
    }
}

namespace {
// Counts of samples in each box of a (2^a x 2^(k-a)) partition of the square.
bool each_box_once(const std::vector<Vec2f>& pts, int bx, int by) {
    std::vector<int> c(size_t(bx * by), 0);
    for (Vec2f p : pts) ++c[size_t(std::min(by - 1, int(p.y * by)) * bx + std::min(bx - 1, int(p.x * bx)))];
    for (int v : c)
        if (v != 1) return false;
    return true;
}
}  // namespace

TEST(Sampler, SobolIsA02NetInEveryPair) {
    for (int k : {4, 6, 8}) {
        const int spp = 1 << k;
        Sampler s(SamplerKind::Sobol, spp, test_seed(9));
        for (int px = 0; px < 4; ++px) {
            std::vector<std::vector<Vec2f>> pairs(4);
            std::vector<std::vector<Vec2f>> ones(1);
            for (int i = 0; i < spp; ++i) {
                s.start_pixel_sample(px, 2 * px, i);
                pairs[0].push_back(s.get_pixel_2d());
                for (int d = 1; d < 4; ++d) pairs[size_t(d)].push_back(s.get_2d());
                ones[0].push_back({s.get_1d(), 0.5f});
            }
            for (const auto& p : pairs)
                for (int a = 0; a <= k; ++a)
                    ASSERT_TRUE(each_box_once(p, 1 << a, 1 << (k - a))) << "k " << k << " boxes " << (1 << a) << "x" << (1 << (k - a));
            // A 1-D dimension is stratified into spp intervals.
            ASSERT_TRUE(each_box_once(ones[0], spp, 1)) << "1-D, k " << k;
        }
    }
    // Negative control: independent samples are not nets.
    Sampler ind(SamplerKind::Independent, 16, test_seed(9));
    std::vector<Vec2f> p;
    for (int i = 0; i < 16; ++i) {
        ind.start_pixel_sample(0, 0, i);
        p.push_back(ind.get_2d());
    }
    EXPECT_FALSE(each_box_once(p, 4, 4) && each_box_once(p, 16, 1) && each_box_once(p, 1, 16));
}

TEST(Sampler, StratifiedHasOneSamplePerStratum) {
    for (int spp : {16, 12, 7}) {
        Sampler s(SamplerKind::Stratified, spp, test_seed(10));
        int nx = 1;
        for (int d = 1; d * d <= spp; ++d)
            if (spp % d == 0) nx = d;
        const int ny = spp / nx;
        for (int pass = 0; pass < 2; ++pass) {
            std::vector<Vec2f> pix, u2, u1;
            for (int i = pass * spp; i < (pass + 1) * spp; ++i) {
                s.start_pixel_sample(5, 6, i);
                pix.push_back(s.get_pixel_2d());
                u2.push_back(s.get_2d());
                u1.push_back({s.get_1d(), 0.5f});
            }
            EXPECT_TRUE(each_box_once(pix, nx, ny)) << spp;
            EXPECT_TRUE(each_box_once(u2, nx, ny)) << spp;
            EXPECT_TRUE(each_box_once(u1, spp, 1)) << spp;
        }
    }
}

TEST(Sampler, SobolConvergesFasterOnSmoothIntegrand) {
    // f(x, y) = exp(-(x - 0.3)^2 / 0.2 - (y - 0.6)^2 / 0.1), integral from erf; 256 pixels at 256 spp.
    auto axis = [](double a, double s) { return std::sqrt(pi * s) / 2 * (std::erf((1 - a) / std::sqrt(s)) + std::erf(a / std::sqrt(s))); };
    const double exact = axis(0.3, 0.2) * axis(0.6, 0.1);
    auto mean_abs_error = [&](SamplerKind kind, bool use_pixel) {
        Sampler s(kind, 256, test_seed(11));
        double err = 0;
        for (int p = 0; p < 256; ++p) {
            double sum = 0;
            for (int i = 0; i < 256; ++i) {
                s.start_pixel_sample(p % 16, p / 16, i);
                Vec2f u = use_pixel ? s.get_pixel_2d() : (s.get_2d(), s.get_2d());
                sum += std::exp(-sqr(u.x - 0.3) / 0.2 - sqr(u.y - 0.6) / 0.1);
            }
            err += std::abs(sum / 256 - exact);
        }
        return err / 256;
    };
    for (bool use_pixel : {true, false}) {
        const double e_ind = mean_abs_error(SamplerKind::Independent, use_pixel);
        const double e_str = mean_abs_error(SamplerKind::Stratified, use_pixel);
        const double e_sob = mean_abs_error(SamplerKind::Sobol, use_pixel);
        std::printf("mean |error| at 256 spp (%s): independent %.3g, stratified %.3g, sobol %.3g\n",
                    use_pixel ? "pixel dims" : "dims 4-5", e_ind, e_str, e_sob);
        EXPECT_LT(e_sob * 3, e_ind);
        EXPECT_LT(e_str * 3, e_ind);
    }
}
