// Diffuse emitting triangle: constant radiance on the front face (both faces if two-sided),
// sampled uniformly by area and converted to solid angle (pbrt-v3 12.5, 14.2.2).
#pragma once
#include <cstdint>
#include "lights/light_sample.h"
#include "math/bounds.h"
#include "math/warps.h"

namespace neumann {

/// Solid-angle density of an area-sampled point: 0 whenever the Jacobian is not a finite number
/// (a point seen exactly edge-on, a zero distance, a zero area).
inline float area_to_solid_angle(float dist2, float abs_cos_light, float area) {
    const float denom = abs_cos_light * area;
    if (!(denom > 0) || !(dist2 > 0)) return 0;
    const float pdf = dist2 / denom;
    return std::isfinite(pdf) ? pdf : 0.0f;
}

struct TriangleLight {
    Vec3f p0, p1, p2;
    Vec3f n;             // normalize((p1 - p0) x (p2 - p0)): the emitting side
    float area = 0;      // 0 for a degenerate triangle, which then never yields a sample
    Spectrum radiance;   // W/(m^2 sr)
    bool two_sided = false;
    uint32_t prim = 0;   // triangle id in the scene

    static constexpr bool is_delta = false;
    static constexpr bool is_infinite = false;

    /// Uniform point by area; pdf_w = d^2 / (|cos theta_light| area). Points seen from behind a
    /// one-sided triangle keep their density but carry zero radiance.
    LightSample sample_Li(const Vec3f& ref_p, Vec2f u) const {
        LightSample s;
        if (!(area > 0)) return s;
        const Vec3f p = point(square_to_triangle(u));
        const Vec3f d = p - ref_p;
        const float dist2 = length_squared(d);
        if (!(dist2 > 0)) return s;
        const float dist = std::sqrt(dist2);
        const Vec3f wi = d / dist;
        const float cos_light = -dot(wi, n);
        s.pdf_w = area_to_solid_angle(dist2, std::abs(cos_light), area);
        if (s.pdf_w == 0) return s;
        s.wi = wi;
        s.distance = dist;
        s.p_light = p;
        s.n_light = n;
        s.radiance = (cos_light > 0 || two_sided) ? radiance : Spectrum{};
        return s;
    }
    /// Density of sample_Li for a direction wi that hits the triangle at p_light. The triangle's own
    /// normal is used; n_light (the hit normal) only matters through its sign, which is ignored.
    float pdf_Li(const Vec3f& ref_p, const Vec3f& wi, const Vec3f& p_light, const Vec3f&) const {
        if (!(area > 0)) return 0;
        return area_to_solid_angle(distance_squared(ref_p, p_light), abs_dot(wi, n), area);
    }
    /// Radiance leaving the triangle toward w; zero behind unless two-sided. Uses the triangle's n.
    Spectrum L_emitted(const Vec3f&, const Vec3f& w) const { return (two_sided || dot(n, w) > 0) ? radiance : Spectrum{}; }
    Spectrum Le_infinite(const Vec3f&) const { return {}; }
    /// Uniform point, cosine-weighted direction about the emitting side (a random side if two-sided).
    EmitSample sample_Le(Vec2f u_pos, Vec2f u_dir) const;
    void pdf_Le(const Ray& ray, const Vec3f& n_light, float& pdf_pos_a, float& pdf_dir_w) const;
    /// L pi area (twice that when two-sided).
    Spectrum power() const { return radiance * (pi * area * (two_sided ? 2.0f : 1.0f)); }
    void preprocess(const Bounds3f&) {}
    Vec3f point(Vec2f b) const { return p0 * b.x + p1 * b.y + p2 * (1 - b.x - b.y); }
};

/// Triangle light with n and area computed from the vertices; a degenerate or non-finite triangle
/// gets area 0 (and n = +z) so that it never produces a sample.
TriangleLight make_triangle_light(const Vec3f& p0, const Vec3f& p1, const Vec3f& p2, const Spectrum& radiance,
                                  bool two_sided, uint32_t prim);

}  // namespace neumann
