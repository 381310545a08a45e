// Warps from the unit square to common domains, each with its density (Shirley & Chiu; pbrt-v4 A.5).
#pragma once
#include "math/frame.h"

namespace neumann {

/// Concentric map of the square to the unit disk (Shirley & Chiu 1997); area-preserving.
inline Vec2f square_to_disk_concentric(Vec2f u) {
    float ox = 2 * u.x - 1, oy = 2 * u.y - 1;
    if (ox == 0 && oy == 0) return {0, 0};
    // The angle is (pi / 4)(oy / ox), or pi / 2 less (pi / 4)(ox / oy), whose cos and sin are the
    // sin and cos of (pi / 4)(ox / oy): both within the eighth of a turn of sin_cos_quarter.
    if (std::abs(ox) > std::abs(oy)) {
        const SinCos a = sin_cos_quarter((pi / 4) * (oy / ox));
        return {ox * a.cos, ox * a.sin};
    }
    const SinCos a = sin_cos_quarter((pi / 4) * (ox / oy));
    return {oy * a.sin, oy * a.cos};
}
inline float disk_pdf() { return inv_pi; }

/// Cosine-weighted hemisphere about +z; pdf = cos(theta)/pi.
inline Vec3f square_to_cosine_hemisphere(Vec2f u) {
    Vec2f d = square_to_disk_concentric(u);
    float z = safe_sqrt(1 - d.x * d.x - d.y * d.y);
    return {d.x, d.y, z};
}
inline float cosine_hemisphere_pdf(float cos_theta) { return cos_theta > 0 ? cos_theta * inv_pi : 0; }

inline Vec3f square_to_uniform_hemisphere(Vec2f u) {
    float z = u.x;
    float r = safe_sqrt(1 - z * z);
    return spherical_direction(r, z, sin_cos_turn(u.y));
}
inline float uniform_hemisphere_pdf() { return inv_two_pi; }

inline Vec3f square_to_uniform_sphere(Vec2f u) {
    float z = 1 - 2 * u.x;
    float r = safe_sqrt(1 - z * z);
    return spherical_direction(r, z, sin_cos_turn(u.y));
}
inline float uniform_sphere_pdf() { return inv_four_pi; }

/// Uniform over the cone of directions within acos(cos_theta_max) of +z.
inline Vec3f square_to_uniform_cone(Vec2f u, float cos_theta_max) {
    float cos_t = (1 - u.x) + u.x * cos_theta_max;
    float sin_t = safe_sqrt(1 - cos_t * cos_t);
    return spherical_direction(sin_t, cos_t, sin_cos_turn(u.y));
}
inline float uniform_cone_pdf(float cos_theta_max) { return 1 / (two_pi * (1 - cos_theta_max)); }

/// Uniform barycentrics on a triangle (Heitz 2019's low-distortion map); returns (b0, b1).
inline Vec2f square_to_triangle(Vec2f u) {
    float b0, b1;
    if (u.x < u.y) { b0 = u.x / 2; b1 = u.y - b0; }
    else { b1 = u.y / 2; b0 = u.x - b1; }
    return {b0, b1};
}

}  // namespace neumann
