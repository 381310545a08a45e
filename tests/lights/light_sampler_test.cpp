// Light selection (lights/light_sampler.h): probabilities proportional to the luminance of
// light_power, returned exactly as pmf(); zero-power lights never chosen; uniform when all are dark.
// The chi-square of the choices is a member of the family in light_sampling_chi2_test.cpp.
#include <gtest/gtest.h>
#include "light_test_util.h"
#include "lights/light_sampler.h"

using namespace neumann;
using namespace neumann::test;

TEST(LightSampler, ProbabilitiesFollowPowerExactly) {
    std::vector<Light> lights = {PointLight{{0, 1, 0}, Spectrum(3)},
                                 SphereLight{{0, 0, 0}, 0.2f, Spectrum(0), 0},  // dark
                                 make_triangle_light({0, 0, 0}, {1, 0, 0}, {0, 0, 1}, Spectrum(2, 1, 0), false, 0),
                                 make_triangle_light({0, 0, 0}, {1, 1, 1}, {2, 2, 2}, Spectrum(5), false, 0),  // zero area
                                 make_spot({0, 3, 0}, {0, -1, 0}, 40, 10, Spectrum(7))};
    LightSampler sampler;
    sampler.build(lights);
    ASSERT_EQ(sampler.size(), lights.size());
    double total = 0;
    for (const Light& l : lights) total += double(light_power(l).luminance());
    for (size_t i = 0; i < lights.size(); ++i)
        EXPECT_EQ(sampler.pmf(int(i)), float(double(light_power(lights[i]).luminance()) / total)) << i;
    EXPECT_EQ(sampler.pmf(1), 0.0f);
    EXPECT_EQ(sampler.pmf(3), 0.0f);
    EXPECT_EQ(sampler.pmf(-1), 0.0f);
    EXPECT_EQ(sampler.pmf(99), 0.0f);
    Pcg32 rng(test_seed(51), 0);
    for (int k = 0; k < 100000; ++k) {
        float prob = -1, ur = -1;
        const int i = sampler.sample(rng.next_float(), prob, ur);
        ASSERT_TRUE(i == 0 || i == 2 || i == 4) << "chose light " << i << " of zero power";
        EXPECT_EQ(prob, sampler.pmf(i));  // bitwise
        EXPECT_TRUE(ur >= 0 && ur < 1);
    }
}

TEST(LightSampler, DarkAndEmptySets) {
    std::vector<Light> dark = {PointLight{{0, 1, 0}, Spectrum(0)}, SphereLight{{0, 0, 0}, 1, Spectrum(0), 0}};
    LightSampler sampler;
    sampler.build(dark);
    EXPECT_EQ(sampler.pmf(0), 0.5f);
    EXPECT_EQ(sampler.pmf(1), 0.5f);
    float prob = 0;
    EXPECT_EQ(sampler.sample(0.75f, prob), 1);
    EXPECT_EQ(prob, 0.5f);
    LightSampler none;
    none.build({});
    EXPECT_EQ(none.size(), 0u);
    EXPECT_EQ(none.sample(0.5f, prob), -1);
    EXPECT_EQ(prob, 0.0f);
}
