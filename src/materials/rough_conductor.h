// Rough metal: GGX microfacet reflection with the conductor Fresnel term (Walter et al. 2007),
// sampled by visible normals (Heitz 2018).
#pragma once
#include <optional>
#include "materials/bsdf_common.h"

namespace neumann {

struct RoughConductor {
    float alpha = 0.1f;           // GGX alpha, clamped to >= 1e-3
    Spectrum eta{0.2f}, k{3.0f};
    bool use_fresnel = true;      // false: F = reflectance
    Spectrum reflectance{1.f};    // multiplies F when use_fresnel

    Spectrum fresnel(float cos_theta) const;
    Spectrum eval(const Vec3f& wo, const Vec3f& wi, Transport mode) const;
    float pdf(const Vec3f& wo, const Vec3f& wi, Transport mode) const;
    static constexpr bool uses_lobe_sample = false;
    std::optional<BsdfSample> sample(const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) const;
    bool is_delta() const { return false; }
    bool has_delta_lobe() const { return false; }
    bool has_transmission() const { return false; }
    Spectrum albedo_color() const { return fresnel(1); }
};

}  // namespace neumann
