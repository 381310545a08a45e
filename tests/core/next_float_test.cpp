// next_float_toward (math/constants.h), the branch-free step that pushes ray origins off surfaces,
// against next_float_up and next_float_down bit for bit: zeros of both signs, denormals, the
// largest finite values, infinities, and random bit patterns over the whole float range.
#include <gtest/gtest.h>
#include <cmath>
#include <limits>
#include "math/constants.h"
#include "math/rng.h"

namespace neumann {
namespace {

uint32_t expected_bits(float v, float direction) {
    if (direction > 0) return float_bits(next_float_up(v));
    if (direction < 0) return float_bits(next_float_down(v));
    return float_bits(v);
}

TEST(NextFloatToward, EqualsNextFloatUpAndDownBitForBit) {
    const float inf = std::numeric_limits<float>::infinity();
    const float special[] = {0.0f, -0.0f, bits_float(1), bits_float(0x80000001u), std::numeric_limits<float>::min(),
                             -std::numeric_limits<float>::min(), std::numeric_limits<float>::max(),
                             -std::numeric_limits<float>::max(), inf, -inf, 1.0f, -1.0f, 3e-39f, -3e-39f};
    const float directions[] = {1.0f, -1.0f, 0.0f, -0.0f, 1e-30f, -1e30f, std::nanf("")};
    for (float v : special)
        for (float d : directions)
            EXPECT_EQ(float_bits(next_float_toward(v, d)), expected_bits(v, d)) << v << " toward " << d;
    Pcg32 rng(5, 0);
    int checked = 0;
    for (int k = 0; k < 1000000; ++k) {
        const float v = bits_float(rng.next_u32());
        if (std::isnan(v)) continue;
        const float d = directions[rng.next_bounded(3)];
        ASSERT_EQ(float_bits(next_float_toward(v, d)), expected_bits(v, d)) << std::hexfloat << v << " toward " << d;
        ++checked;
    }
    EXPECT_GT(checked, 990000);
    // A NaN stays a NaN, whichever way.
    for (float d : directions) EXPECT_TRUE(std::isnan(next_float_toward(std::nanf(""), d)));
}

}  // namespace
}  // namespace neumann
