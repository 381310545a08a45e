// Filter importance sampling: sampled pixel offsets follow the filter's own shape, in both
// coordinates jointly (a 2-D chi-square on the filter's square support, so a sampler whose x and y
// are wrong together, e.g. correlated, fails even when each marginal is right).
#include <gtest/gtest.h>

#include "film/filter.h"
#include "stat/chi2.h"

using namespace neumann;

namespace {

// Truncated Gaussian exp(-t^2 / (2 sigma^2)) - exp(-r^2 / (2 sigma^2)) on [-r, r] (pbrt's form; sigma
// 0.5 sigma_scale, r 1.5), as a density of x = t / (2 r) + 1/2 on [0, 1]. The normaliser is in
// closed form: int_{-r}^{r} = sigma sqrt(2 pi) erf(r / (sigma sqrt 2)) - 2 r exp(-r^2 / (2 sigma^2)).
struct TruncatedGaussian {
    double sigma, r = 1.5, tail, norm;
    explicit TruncatedGaussian(double sigma_scale) : sigma(0.5 * sigma_scale) {
        tail = std::exp(-r * r / (2 * sigma * sigma));
        norm = sigma * std::sqrt(2 * 3.14159265358979323846) * std::erf(r / (sigma * std::sqrt(2.0))) - 2 * r * tail;
    }
    double unit_pdf(double x) const {
        const double t = (2 * x - 1) * r;
        return std::max(0.0, std::exp(-t * t / (2 * sigma * sigma)) - tail) * (2 * r) / norm;
    }
};

// Offsets of the box filter lie in [-0.5, 0.5]^2, of the Gaussian in [-1.5, 1.5]^2; map them to [0, 1]^2.
std::optional<Vec2f> to_unit(Vec2f offset, float radius) {
    return Vec2f(offset.x / (2 * radius) + 0.5f, offset.y / (2 * radius) + 0.5f);
}

const Chi2GridOptions grid{.samples = 1'000'000, .x_bins = 30, .y_bins = 30, .tests = 2, .seed = neumann::stat::test_seed(3)};

}  // namespace

TEST(PixelFilter, BoxCoversThePixelUniformly) {
    const PixelFilter box(FilterKind::Box);
    auto uniform = [](Vec2f) { return 1.0f; };
    auto r = neumann::stat::chi2_square([&](Vec2f u, float) { return to_unit(box.sample_offset(u), 0.5f); }, uniform, grid);
    EXPECT_TRUE(r.passed) << r.summary;
    // Negative control: x and y from the same uniform number have the right marginals (a test of x
    // alone passes them) but lie on the diagonal; the 2-D test rejects them.
    auto diagonal = neumann::stat::chi2_square([&](Vec2f u, float) { return to_unit(box.sample_offset({u.x, u.x}), 0.5f); }, uniform, grid);
    EXPECT_FALSE(diagonal.passed) << diagonal.summary;
}

TEST(PixelFilter, GaussianOffsetsFollowTheGaussian) {
    const PixelFilter g(FilterKind::Gaussian);
    ASSERT_EQ(g.radius(), 1.5f);
    const TruncatedGaussian exact(1.0), wider(1.1);
    auto pdf = [&](const TruncatedGaussian& tg) {
        return [&tg](Vec2f p) { return float(tg.unit_pdf(p.x) * tg.unit_pdf(p.y)); };
    };
    auto sample = [&](Vec2f u, float) { return to_unit(g.sample_offset(u), 1.5f); };
    auto r = neumann::stat::chi2_square(sample, pdf(exact), grid);
    EXPECT_TRUE(r.passed) << r.summary;
    // Negative controls: a Gaussian 10% wider is rejected by the same test, and so are correlated
    // offsets with the right marginals.
    auto wrong = neumann::stat::chi2_square(sample, pdf(wider), grid);
    EXPECT_FALSE(wrong.passed) << wrong.summary;
    auto correlated = neumann::stat::chi2_square([&](Vec2f u, float) { return to_unit(g.sample_offset({u.x, u.x}), 1.5f); },
                                        pdf(exact), grid);
    EXPECT_FALSE(correlated.passed) << correlated.summary;
}
