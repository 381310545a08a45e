// Filter importance sampling: sampled pixel offsets follow the filter's own shape.
#include <gtest/gtest.h>

#include "film/filter.h"
#include "stat/chi2.h"

using namespace neumann;

namespace {

// Truncated Gaussian (sigma 0.5, radius 1.5), normalised over [-1.5, 1.5], mapped to [0, 1].
float gaussian_pdf_unit(float x, float sigma_scale) {
    const float r = 1.5f, sigma = 0.5f * sigma_scale;
    auto g = [&](float t) { return std::max(0.0f, std::exp(-t * t / (2 * sigma * sigma)) - std::exp(-r * r / (2 * sigma * sigma))); };
    // The normaliser depends only on sigma_scale; compute it once per value.
    static float cached_scale = -1;
    static double norm = 0;
    if (cached_scale != sigma_scale) {
        norm = 0;
        for (int i = 0; i < 20000; ++i) norm += double(g(-r + 2 * r * (float(i) + 0.5f) / 20000)) * (2 * r / 20000);
        cached_scale = sigma_scale;
    }
    return float(double(g((2 * x - 1) * r)) * (2 * r) / norm);
}

}  // namespace

TEST(PixelFilter, BoxCoversThePixelUniformly) {
    PixelFilter box(FilterKind::Box);
    auto r = chi2_interval([&](float u, float) { return std::optional<float>(box.sample_offset({u, 0.3f}).x + 0.5f); },
                           [](float) { return 1.0f; }, {.samples = 200000, .x_bins = 40, .seed = 3});
    EXPECT_TRUE(r.passed) << r.summary;
}

TEST(PixelFilter, GaussianOffsetsFollowTheGaussian) {
    PixelFilter g(FilterKind::Gaussian);
    auto sample = [&](float u, float) { return std::optional<float>(g.sample_offset({u, 0.5f}).x / 3.0f + 0.5f); };
    auto r = chi2_interval(sample, [](float x) { return gaussian_pdf_unit(x, 1.0f); },
                           {.samples = 200000, .x_bins = 60, .tests = 2, .seed = 5, .parallel = false});
    EXPECT_TRUE(r.passed) << r.summary;
    // Negative control: a Gaussian 10% wider is rejected by the same test.
    auto wrong = chi2_interval(sample, [](float x) { return gaussian_pdf_unit(x, 1.1f); },
                               {.samples = 200000, .x_bins = 60, .tests = 2, .seed = 5, .parallel = false});
    EXPECT_FALSE(wrong.passed) << wrong.summary;
}
