// atan2 in float by a polynomial, for the environment map's direction -> (u, v) mapping, which
// every light sample and every escaped path evaluates twice: the library's atan2f took 5 % of a
// path-traced render under an environment light. Within 3.4e-7 radians and 2.4e-7 relative
// of the exact value (libm's atan2f: 2.5e-7 radians), far below the 1/1024 of a turn that one
// texel of a 1k map spans.
#pragma once
#include <algorithm>
#include <cmath>
#include "math/constants.h"

namespace neumann {

/// atan(a) for a in [0, 1] as a * P(a^2), P of degree 8: the coefficients are a least-squares fit
/// of atan(a) / a on Chebyshev nodes, reweighted toward the largest errors (1.4e-8 relative in
/// exact arithmetic), so the relative error stays small down to a = 0.
inline float atan_unit(float a) {
    const float s = a * a, s2 = s * s, s4 = s2 * s2, s8 = s4 * s4;
    // Estrin's scheme: four levels of multiply-adds instead of a chain of eight. (The portable
    // build has no fused multiply-add, and std::fma would be a library call there.)
    const float p01 = 0.999999987f - 0.333331018f * s;
    const float p23 = 0.199932141f - 0.142083925f * s;
    const float p45 = 0.106595749f - 0.0754405576f * s;
    const float p67 = 0.0431614528f - 0.0163578627f * s;
    const float p = ((p01 + s2 * p23) + s4 * (p45 + s2 * p67)) + s8 * 0.00292221176f;
    return a * p;
}

/// atan2(y, x) in [-pi, pi] for finite arguments, with the quadrants and signed zeros of
/// std::atan2 (atan2(+-0, -1) is +-pi, atan2(+-0, +1) is +-0, atan2(0, 0) is 0); NaN in, NaN out.
inline float fast_atan2(float y, float x) {
    if (std::isnan(x + y)) return x + y;
    const float ax = std::abs(x), ay = std::abs(y);
    const float hi = std::max(ax, ay), lo = std::min(ax, ay);
    const float a = hi > 0 ? lo / hi : lo;  // lo / hi in [0, 1]; NaN stays NaN
    float r = atan_unit(a);
    if (ay > ax) r = pi * 0.5f - r;
    if (std::signbit(x)) r = pi - r;
    return std::copysign(r, y);
}

}  // namespace neumann
