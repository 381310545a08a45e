// Diffuse emitting sphere: radiance leaves the outer surface (and the inner one too if two-sided),
// sampled by the cone of directions it subtends from outside and by area from inside (pbrt-v3
// 14.2.2, pbrt-v4 6.2.4).
#pragma once
#include <cstdint>
#include "lights/light_sample.h"
#include "math/bounds.h"

namespace neumann {

struct SphereLight {
    Vec3f center;
    float radius = 0;
    Spectrum radiance;  // W/(m^2 sr), emitted outward (and inward if two-sided)
    uint32_t shape = 0; // shape id in the scene
    bool two_sided = false;

    static constexpr bool is_delta = false;
    static constexpr bool is_infinite = false;

    /// Outside the sphere: a uniform direction in the subtended cone, pdf_w = 1 / (2 pi (1 - cos
    /// theta_max)), p_light the nearest hit. Inside (or on) it: a uniform point by area, which carries
    /// the radiance of the inner side (zero unless two-sided).
    LightSample sample_Li(const Vec3f& ref_p, Vec2f u) const;
    /// Density of sample_Li for a direction wi that hits the sphere at p_light (the caller found the
    /// hit; from outside only the cone density is returned, without re-testing the hit).
    float pdf_Li(const Vec3f& ref_p, const Vec3f& wi, const Vec3f& p_light, const Vec3f& n_light) const;
    /// Radiance toward w from a point with outward normal n_light; zero inward unless two-sided.
    Spectrum L_emitted(const Vec3f& n_light, const Vec3f& w) const;
    Spectrum Le_infinite(const Vec3f&) const { return {}; }
    /// Uniform point on the sphere, cosine-weighted direction about the outward normal; if
    /// two-sided, about either normal with probability 1/2 each (n_light is then the emitting
    /// side's normal, pointing inward for the inner side).
    EmitSample sample_Le(Vec2f u_pos, Vec2f u_dir) const;
    /// n_light is the normal at ray.o, either sign (recomputed from ray.o when zero); one-sided
    /// spheres read the outward side.
    void pdf_Le(const Ray& ray, const Vec3f& n_light, float& pdf_pos_a, float& pdf_dir_w) const;
    /// L pi (4 pi r^2), twice that when two-sided.
    Spectrum power() const { return radiance * (pi * four_pi * sqr(radius) * (two_sided ? 2.0f : 1.0f)); }
    void preprocess(const Bounds3f&) {}
    float surface_area() const { return four_pi * sqr(radius); }
    /// True when ref_p is outside the sphere by a margin, so the cone strategy applies.
    bool sees_cone_from(const Vec3f& ref_p) const;
};

}  // namespace neumann
