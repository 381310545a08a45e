// Spot light: a point light whose intensity is confined to a cone, with a smoothstep falloff in
// cos(theta) between the falloff start and the cutoff (pbrt-v3 12.2.1, smoothstep as in pbrt-v4).
#pragma once
#include "lights/light_sample.h"
#include "math/bounds.h"

namespace neumann {

struct SpotLight {
    Vec3f position;
    Vec3f direction;          // cone axis, unit
    float cos_cutoff;         // cos of the half-angle outside which nothing is emitted
    float cos_falloff_start;  // cos of the half-angle inside which the full intensity is emitted
    Spectrum intensity;       // W/sr on the axis

    static constexpr bool is_delta = true;
    static constexpr bool is_infinite = false;

    /// Fraction of the axis intensity emitted at cos(theta) from the axis: 1 inside the falloff
    /// start, smoothstep between start and cutoff, 0 outside the cutoff.
    float falloff(float cos_theta) const;

    LightSample sample_Li(const Vec3f& ref_p, Vec2f u) const;
    float pdf_Li(const Vec3f&, const Vec3f&, const Vec3f&, const Vec3f&) const { return 0; }
    Spectrum L_emitted(const Vec3f&, const Vec3f&) const { return {}; }
    Spectrum Le_infinite(const Vec3f&) const { return {}; }
    /// Emits uniformly within the cutoff cone; Le carries the falloff.
    EmitSample sample_Le(Vec2f u_pos, Vec2f u_dir) const;
    void pdf_Le(const Ray& ray, const Vec3f& n_light, float& pdf_pos_a, float& pdf_dir_w) const;
    /// 2 pi I (1 - (cos_falloff_start + cos_cutoff) / 2): the smoothstep integrates to half its width.
    Spectrum power() const;
    void preprocess(const Bounds3f&) {}
};

/// Spot light from the scene description: angle_deg is the half-angle of the cone (the cutoff);
/// falloff_start_deg < 0 (or >= angle_deg) gives a hard edge at the cutoff.
SpotLight make_spot(const Vec3f& position, const Vec3f& direction, float angle_deg, float falloff_start_deg,
                    const Spectrum& intensity);

}  // namespace neumann
