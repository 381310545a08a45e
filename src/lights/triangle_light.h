// Diffuse emitting triangle: constant radiance on the front face (both faces if two-sided),
// sampled uniformly by area and converted to solid angle (pbrt-v3 12.5, 14.2.2).
#pragma once
#include <cstdint>
#include "lights/light_sample.h"
#include "math/bounds.h"

namespace neumann {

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
    LightSample sample_Li(const Vec3f& ref_p, Vec2f u) const;
    /// Density of sample_Li for a direction wi that hits the triangle at p_light. The triangle's own
    /// normal is used; n_light (the hit normal) only matters through its sign, which is ignored.
    float pdf_Li(const Vec3f& ref_p, const Vec3f& wi, const Vec3f& p_light, const Vec3f& n_light) const;
    /// Radiance leaving the triangle toward w; zero behind unless two-sided. Uses the triangle's n.
    Spectrum L_emitted(const Vec3f& n_light, const Vec3f& w) const;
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
