// GGX distribution, Smith masking and visible-normal sampling (Heitz 2018, listing 1, rewritten for
// the isotropic case).
#include "materials/microfacet.h"

#include "math/sin_cos.h"

namespace neumann {

float Ggx::D(const Vec3f& wm) const {
    // alpha^2 / (pi ((alpha^2 - 1) cos^2 + 1)^2): the tan-free form stays finite at grazing normals.
    const float a2 = alpha * alpha;
    const float c2 = cos2_theta(wm);
    const float denom = c2 * (a2 - 1) + 1;
    return a2 / (pi * denom * denom);
}

float Ggx::lambda(const Vec3f& w) const {
    const float c2 = cos2_theta(w);
    if (c2 == 0) return infinity;
    const float a2_tan2 = alpha * alpha * sin2_theta(w) / c2;
    // (sqrt(1 + x) - 1) / 2 written as x / (2 (sqrt(1 + x) + 1)) to avoid cancellation for small x.
    return a2_tan2 / (2 * (std::sqrt(1 + a2_tan2) + 1));
}

float Ggx::pdf_visible(const Vec3f& w, const Vec3f& wm) const {
    const float cw = abs_cos_theta(w);
    if (cw == 0) return 0;
    // Only normals facing the viewer are visible; for w below the surface the viewer is -w.
    const float wdm = w.z > 0 ? dot(w, wm) : -dot(w, wm);
    if (wdm <= 0) return 0;
    return G1(w) * wdm * D(wm) / cw;
}

Vec3f Ggx::sample_visible(const Vec3f& w, Vec2f u) const {
    // Stretch the view vector to the configuration of a hemisphere of unit roughness.
    Vec3f wh = normalize(Vec3f(alpha * w.x, alpha * w.y, w.z));
    if (wh.z < 0) wh = -wh;
    // Orthonormal basis around wh (t1 horizontal so the projected disk halves stay aligned).
    const float len2 = wh.x * wh.x + wh.y * wh.y;
    const Vec3f t1 = len2 > 0 ? Vec3f(-wh.y, wh.x, 0) / std::sqrt(len2) : Vec3f(1, 0, 0);
    const Vec3f t2 = cross(wh, t1);
    // Uniform point on the projected disk, warped so that the lower half becomes the ellipse that
    // the hemisphere's visible part projects to.
    const float r = std::sqrt(u.x);
    const SinCos phi = sin_cos_turn(u.y);
    float p1 = r * phi.cos, p2 = r * phi.sin;
    const float s = 0.5f * (1 + wh.z);
    p2 = (1 - s) * safe_sqrt(1 - p1 * p1) + s * p2;
    const Vec3f nh = p1 * t1 + p2 * t2 + safe_sqrt(1 - p1 * p1 - p2 * p2) * wh;
    // Unstretch back to the alpha configuration.
    return normalize(Vec3f(alpha * nh.x, alpha * nh.y, std::max(1e-6f, nh.z)));
}

}  // namespace neumann
