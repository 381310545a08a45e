// sin and cos in float by polynomials, for the warps that turn sample numbers into directions (the
// concentric disk, the uniform sphere, hemisphere and cone, the Phong and GGX lobes, the sphere
// light's cone): every diffuse bounce takes one, and the library's sincosf took 3.4 % of a
// path-traced render of SmallVCM's diffuse Cornell box. Both functions stay within 1.2e-7 of the
// exact values (tests/core/sin_cos_test.cpp), as sincosf does to within rounding.
#pragma once
#include <algorithm>
#include <bit>
#include <cstdint>
#include "math/constants.h"

namespace neumann {

struct SinCos {
    float sin, cos;
};

/// sin and cos of a for |a| <= pi/4 (and a little beyond) by their Taylor series to degree 9 and
/// 10: the first term left out is below 2e-9 and 1e-10 there, under the rounding of a float
/// result. a * (1 + s P(s)) keeps the relative error of sin small down to a = 0.
inline SinCos sin_cos_quarter(float a) {
    const float s = a * a;
    const float ps = -1.0f / 6 + s * (1.0f / 120 + s * (-1.0f / 5040 + s * (1.0f / 362880)));
    const float pc = 1.0f / 24 + s * (-1.0f / 720 + s * (1.0f / 40320 + s * (-1.0f / 3628800)));
    return {a + a * (s * ps), (1 - 0.5f * s) + (s * s) * pc};
}

/// sin and cos of 2 pi u for u in [0, 1] (u outside is clamped to it, NaN taken as 0, so that the
/// conversion to an integer is always defined). The nearest quarter turn q is taken out exactly
/// (4u - q has no rounding error), what is left is at most an eighth of a turn, and the quarter
/// turn then swaps and negates the two: without branches, since q is as random as u.
inline SinCos sin_cos_turn(float u) {
    const float t = 4 * std::min(std::max(0.0f, u), 1.0f);
    const uint32_t q = uint32_t(int32_t(t + 0.5f));  // t >= 0: truncation is the floor
    const SinCos r = sin_cos_quarter((t - float(int32_t(q))) * (pi / 2));
    const uint32_t swap = 0u - (q & 1u);  // odd quarter turns exchange sin and cos
    const uint32_t sb = std::bit_cast<uint32_t>(r.sin), cb = std::bit_cast<uint32_t>(r.cos);
    uint32_t s = (sb & ~swap) | (cb & swap), c = (cb & ~swap) | (sb & swap);
    s ^= (q & 2u) << 30;          // sin < 0 in the third and fourth quarters
    c ^= ((q + 1) & 2u) << 30;    // cos < 0 in the second and third
    return {std::bit_cast<float>(s), std::bit_cast<float>(c)};
}

}  // namespace neumann
