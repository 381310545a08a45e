// relMSE, MAPE and FLIP against values worked out by hand, and the properties FLIP must have:
// zero for equal images, one for the paper's largest colour difference (green against blue),
// the lightness difference of two flat greys, symmetry, and errors that stay where images differ.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "film/image_metrics.h"

using namespace neumann;

namespace {

Image flat(int w, int h, Spectrum c) { return Image(w, h, c); }

// CIE L* of a grey of linear value v (Y = v relative to white).
double lightness(double v) {
    constexpr double d = 6.0 / 29.0;
    const double f = v > d * d * d ? std::cbrt(v) : v / (3 * d * d) + 4.0 / 29.0;
    return 116 * f - 16;
}

}  // namespace

TEST(ImageMetrics, RelMseAndMapeOfTwoPixels) {
    Image ref(2, 1), img(2, 1);
    ref.at(0, 0) = {1, 0, 0.5f};
    ref.at(1, 0) = {0, 2, 0};
    img.at(0, 0) = {2, 0, 0.5f};
    img.at(1, 0) = {0.1f, 2, 0};
    // relMSE: (1 / 1.01 + 0.01 / 0.01) / 6 (the other channels agree).
    EXPECT_NEAR(rel_mse(img, ref), (1 / 1.01 + double(0.1f) * double(0.1f) / 0.01) / 6, 1e-9);
    // MAPE: (1 / 1.01 + 0.1 / 0.01) / 6.
    EXPECT_NEAR(mape(img, ref), (1 / 1.01 + double(0.1f) / 0.01) / 6, 1e-7);
    EXPECT_EQ(rel_mse(ref, ref), 0.0);
    EXPECT_EQ(mape(ref, ref), 0.0);
    const std::vector<float> m = rel_mse_map(img, ref);
    ASSERT_EQ(m.size(), 2u);
    EXPECT_NEAR(m[0], 1 / 1.01 / 3, 1e-6);
    EXPECT_NEAR((double(m[0]) + m[1]) / 2, rel_mse(img, ref), 1e-6);
}

TEST(ImageMetrics, SizeMismatchThrows) {
    EXPECT_THROW(rel_mse(Image(2, 2), Image(2, 3)), std::invalid_argument);
    EXPECT_THROW(mape(Image(3, 2), Image(2, 2)), std::invalid_argument);
    EXPECT_THROW(flip(Image(3, 2), Image(2, 2)), std::invalid_argument);
}

TEST(Flip, EqualImagesHaveNoError) {
    Image a(24, 16);
    for (int y = 0; y < a.height; ++y)
        for (int x = 0; x < a.width; ++x) a.at(x, y) = {float(x) / 24, float(y) / 16, float((x * y) % 7) / 7};
    EXPECT_EQ(flip(a, a), 0.0);
}

TEST(Flip, GreenAgainstBlueIsTheLargestError) {
    // The paper normalises the colour difference by that of green and blue: flat images of the two
    // (no edges or points) give exactly 1 everywhere.
    const std::vector<float> m = flip_map(flat(20, 20, {0, 1, 0}), flat(20, 20, {0, 0, 1}));
    for (float v : m) EXPECT_NEAR(v, 1.0f, 1e-5f);
}

TEST(Flip, FlatGreysDifferByTheirLightness) {
    // Flat greys survive the CSF filters unchanged and have no features, so the error is the
    // HyAB distance |dL*| (a* = b* = 0) through the power 0.7 and the linear part of the mapping.
    const double cmax = [] {
        // Hunt-adjusted L*a*b* of linear green and blue (sRGB primaries, D65).
        auto lab = [](double X, double Y, double Z) {
            const double xn = 0.95047, zn = 1.08883;
            auto f = [](double t) {
                constexpr double d = 6.0 / 29.0;
                return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
            };
            const double L = 116 * f(Y) - 16, a = 500 * (f(X / xn) - f(Y)), b = 200 * (f(Y) - f(Z / zn));
            return std::array<double, 3>{L, 0.01 * L * a, 0.01 * L * b};
        };
        const auto g = lab(0.3575761, 0.7151522, 0.1191920), b = lab(0.1804375, 0.0721750, 0.9503041);
        return std::pow(std::abs(g[0] - b[0]) + std::hypot(g[1] - b[1], g[2] - b[2]), 0.7);
    }();
    const double d = std::pow(lightness(0.6) - lightness(0.5), 0.7);
    ASSERT_LT(d, 0.4 * cmax);
    const double expected = 0.95 / (0.4 * cmax) * d;
    EXPECT_NEAR(flip(flat(16, 16, {0.6f, 0.6f, 0.6f}), flat(16, 16, {0.5f, 0.5f, 0.5f})), expected, 2e-4);
}

TEST(Flip, IsSymmetricAndGrowsWithTheDifference) {
    Image ref(32, 32), small(32, 32), large(32, 32);
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const float v = 0.2f + 0.6f * float((x / 4 + y / 4) % 2);
            const float noise = float(((x * 7919 + y * 104729) % 13) - 6) / 6;
            ref.at(x, y) = Spectrum(v);
            small.at(x, y) = Spectrum(std::clamp(v + 0.02f * noise, 0.0f, 1.0f));
            large.at(x, y) = Spectrum(std::clamp(v + 0.2f * noise, 0.0f, 1.0f));
        }
    const double fs = flip(small, ref), fl = flip(large, ref);
    EXPECT_GT(fs, 0);
    EXPECT_GT(fl, fs);
    EXPECT_LE(fl, 1);
    EXPECT_NEAR(flip(ref, large), fl, 1e-9);
}

TEST(Flip, ErrorStaysNearWhereTheImagesDiffer) {
    // A white square on black, moved by two pixels: the error is at its edges and nowhere far away.
    Image a(64, 64), b(64, 64);
    for (int y = 24; y < 40; ++y)
        for (int x = 24; x < 40; ++x) {
            a.at(x, y) = Spectrum(1);
            b.at(x + 2, y) = Spectrum(1);
        }
    const std::vector<float> m = flip_map(a, b);
    EXPECT_GT(m[size_t(32) * 64 + 25], 0.5f);  // inside a, outside b: near the edge
    EXPECT_EQ(m[size_t(2) * 64 + 2], 0.0f);     // far corner
    for (float v : m) {
        EXPECT_GE(v, 0.0f);
        EXPECT_LE(v, 1.0f);
    }
}
