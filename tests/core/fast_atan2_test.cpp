// Tests of fast_atan2 (math/fast_atan2.h) against std::atan2 in double: the stated error bound over
// every quadrant and over ratios from 1e-7 to 1e7, and std::atan2's results on the axes and zeros.
#include <gtest/gtest.h>
#include <cmath>
#include <limits>
#include "math/fast_atan2.h"
#include "math/rng.h"

namespace neumann {
namespace {

TEST(FastAtan2, WithinItsBoundOfTheExactValue) {
    Pcg32 rng(11, 0);
    double worst_abs = 0, worst_rel = 0;
    for (int k = 0; k < 2000000; ++k) {
        // Both signs, and magnitudes spread over fourteen decades so that the ratio reaches the
        // range reduction's edges (y / x near 0, 1 and infinity).
        // One draw a statement, so that every compiler tests the same numbers.
        const float ys = rng.next_float() - 0.5f, ye = rng.next_float() - 0.5f;
        const float xs = rng.next_float() - 0.5f, xe = rng.next_float() - 0.5f;
        const float y = ys * std::pow(10.0f, 7 * ye), x = xs * std::pow(10.0f, 7 * xe);
        const double exact = std::atan2(double(y), double(x));
        const double err = std::abs(double(fast_atan2(y, x)) - exact);
        worst_abs = std::max(worst_abs, err);
        if (std::abs(exact) > 0) worst_rel = std::max(worst_rel, err / std::abs(exact));
    }
    EXPECT_LT(worst_abs, 3.6e-7) << "largest error in radians";
    EXPECT_LT(worst_rel, 3e-7) << "largest relative error";
}

TEST(FastAtan2, AxesZerosAndNaNAsStdAtan2) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (float y : {0.0f, -0.0f, 1.0f, -1.0f, 3e-30f, -2.5e20f})
        for (float x : {0.0f, -0.0f, 1.0f, -1.0f, 7e-25f, -4e15f}) {
            const float exact = std::atan2(y, x), ours = fast_atan2(y, x);
            EXPECT_NEAR(ours, exact, 3.6e-7f) << "atan2(" << y << ", " << x << ")";
            EXPECT_EQ(std::signbit(ours), std::signbit(exact)) << "atan2(" << y << ", " << x << ")";
        }
    EXPECT_EQ(fast_atan2(0.0f, -1.0f), pi);
    EXPECT_EQ(fast_atan2(-0.0f, -1.0f), -pi);
    EXPECT_EQ(fast_atan2(0.0f, 1.0f), 0.0f);
    EXPECT_TRUE(std::isnan(fast_atan2(nan, 1.0f)));
    EXPECT_TRUE(std::isnan(fast_atan2(1.0f, nan)));
}

}  // namespace
}  // namespace neumann
