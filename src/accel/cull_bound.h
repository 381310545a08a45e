// The distances a BVH traversal culls against, one definition for every kernel (scalar, AVX2,
// AVX-512) and the instance BVH: they must cull alike to find the same hits.
#pragma once
#include <cmath>
#include "math/constants.h"

namespace neumann::detail {

/// Robust slab test (Ize 2013): a box's exit distance widened by 1 + 2 gamma(3) covers the rounding
/// of (p - o) / d.
inline constexpr float k_tfar_scale = 1 + 2 * gamma_bound(3);
/// The triangle test rounds t too: boxes are culled against tmax widened by a few ulps, so that a
/// triangle whose computed t equals tmax (an inclusive bound) is still reached.
inline constexpr float k_tmax_slack = 0x1p-17f;

/// The far end of the slab interval for a ray whose closest hit so far is at tmax.
inline float widened_tmax(float tmax) { return tmax + std::abs(tmax) * k_tmax_slack; }
/// The entry distance beyond which a stacked child cannot hold a hit before tmax.
inline float cull_bound(float tmax) { return widened_tmax(tmax) * k_tfar_scale; }

}  // namespace neumann::detail
