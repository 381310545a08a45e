// Isotropic point light: a delta position emitting intensity I (W/sr) equally in all directions
// (pbrt-v3 12.2).
#pragma once
#include "lights/light_sample.h"
#include "math/bounds.h"

namespace neumann {

struct PointLight {
    Vec3f position;
    Spectrum intensity;  // W/sr

    static constexpr bool is_delta = true;
    static constexpr bool is_infinite = false;

    LightSample sample_Li(const Vec3f& ref_p, Vec2f u) const;
    float pdf_Li(const Vec3f&, const Vec3f&, const Vec3f&, const Vec3f&) const { return 0; }
    Spectrum L_emitted(const Vec3f&, const Vec3f&) const { return {}; }
    Spectrum Le_infinite(const Vec3f&) const { return {}; }
    EmitSample sample_Le(Vec2f u_pos, Vec2f u_dir) const;
    void pdf_Le(const Ray& ray, const Vec3f& n_light, float& pdf_pos_a, float& pdf_dir_w) const;
    /// 4 pi I.
    Spectrum power() const { return intensity * four_pi; }
    void preprocess(const Bounds3f&) {}
};

}  // namespace neumann
