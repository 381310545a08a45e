// Tests of sin_cos_quarter and sin_cos_turn (math/sin_cos.h) against std::sin and std::cos in
// double: the stated bound over every quarter of the turn and at its edges, and signs and values
// at the quarter turns themselves.
#include <gtest/gtest.h>
#include <cmath>
#include "math/rng.h"
#include "math/sin_cos.h"

namespace neumann {
namespace {

TEST(SinCos, QuarterWithinItsBoundOfTheExactValues) {
    double worst = 0, worst_rel_sin = 0;
    for (int k = -1000000; k <= 1000000; ++k) {
        const float a = float(k) * (pi / 4) / 1000000;
        const SinCos r = sin_cos_quarter(a);
        const double es = std::sin(double(a)), ec = std::cos(double(a));
        worst = std::max({worst, std::abs(r.sin - es), std::abs(r.cos - ec)});
        if (k != 0) worst_rel_sin = std::max(worst_rel_sin, std::abs(r.sin - es) / std::abs(es));
    }
    // Measured: 7.4e-8 and 6.7e-8 (libm's sinf and cosf: 3.3e-8 and 6.3e-8). Leaving out the last
    // term of sin's series gives 3e-7.
    EXPECT_LT(worst, 1e-7);
    EXPECT_LT(worst_rel_sin, 1e-7) << "sin keeps its relative accuracy near 0";
    for (const float tiny : {1e-30f, -3e-20f, 1e-8f}) {
        EXPECT_EQ(sin_cos_quarter(tiny).sin, tiny);
        EXPECT_EQ(sin_cos_quarter(tiny).cos, 1.0f);
    }
}

TEST(SinCos, TurnWithinItsBoundOfTheExactValues) {
    Pcg32 rng(23, 0);
    double worst = 0;
    auto check = [&](float u) {
        const SinCos r = sin_cos_turn(u);
        const double phi = 2 * 3.14159265358979323846 * double(u);
        const double e = std::max(std::abs(r.sin - std::sin(phi)), std::abs(r.cos - std::cos(phi)));
        worst = std::max(worst, e);
        return e;
    };
    for (int k = 0; k < 2000000; ++k) check(rng.next_float());
    // The edges of each quarter and of the turn, where the reduction changes its quarter turn.
    for (int q = 0; q <= 8; ++q) {
        float u = float(q) / 8;
        for (int step = 0; step < 64 && u <= 1; ++step) { check(u); u = std::nextafter(u, 2.0f); }
        u = float(q) / 8;
        for (int step = 0; step < 64 && u >= 0; ++step) { check(u); u = std::nextafter(u, -1.0f); }
    }
    EXPECT_LT(worst, 1.2e-7);  // measured: 1.06e-7, the rounding of the reduced angle included
    EXPECT_EQ(sin_cos_turn(0).cos, 1.0f);
    EXPECT_EQ(sin_cos_turn(0.25f).sin, 1.0f);
    EXPECT_EQ(sin_cos_turn(0.5f).cos, -1.0f);
    EXPECT_EQ(sin_cos_turn(0.75f).sin, -1.0f);
    EXPECT_EQ(sin_cos_turn(1).cos, 1.0f);
    // Outside [0, 1]: clamped, NaN as 0 (no undefined conversion to an integer).
    EXPECT_EQ(sin_cos_turn(-3).cos, 1.0f);
    EXPECT_EQ(sin_cos_turn(1e30f).cos, 1.0f);
    EXPECT_EQ(sin_cos_turn(std::nanf("")).cos, 1.0f);
}

}  // namespace
}  // namespace neumann
