// Directional (distant) light: a delta direction delivering irradiance E (W/m^2) to a surface that
// faces it; emitted rays start on a disk that covers the scene's bounding sphere (pbrt-v3 12.4).
#pragma once
#include "lights/light_sample.h"
#include "math/bounds.h"

namespace neumann {

struct DirectionalLight {
    Vec3f direction;      // the way the light travels, unit
    Spectrum irradiance;  // W/m^2 on a surface perpendicular to direction
    Vec3f scene_center;   // set by preprocess()
    float scene_radius = 1;

    static constexpr bool is_delta = true;
    static constexpr bool is_infinite = true;

    LightSample sample_Li(const Vec3f& ref_p, Vec2f u) const;
    float pdf_Li(const Vec3f&, const Vec3f&, const Vec3f&, const Vec3f&) const { return 0; }
    Spectrum L_emitted(const Vec3f&, const Vec3f&) const { return {}; }
    Spectrum Le_infinite(const Vec3f&) const { return {}; }
    /// A parallel ray through a uniform point of the disk of radius scene_radius, perpendicular to
    /// direction and tangent to the scene's bounding sphere on the side the light comes from, so
    /// every ray starts outside the scene; pdf_pos_a = 1 / (pi R^2).
    EmitSample sample_Le(Vec2f u_pos, Vec2f u_dir) const;
    void pdf_Le(const Ray& ray, const Vec3f& n_light, float& pdf_pos_a, float& pdf_dir_w) const;
    /// E pi R^2: the flux through the disk that sample_Le starts from.
    Spectrum power() const { return irradiance * (pi * sqr(scene_radius)); }
    void preprocess(const Bounds3f& scene_bounds);
};

namespace detail {
/// Bounding sphere of the scene bounds, made safe for empty or degenerate bounds.
void scene_sphere(const Bounds3f& bounds, Vec3f& center, float& radius);
}  // namespace detail

}  // namespace neumann
