// Smooth metal: specular reflection weighted by the conductor Fresnel term of eta + i k.
#pragma once
#include <optional>
#include "materials/bsdf_common.h"

namespace neumann {

struct Conductor {
    Spectrum eta{0.2f}, k{3.0f};
    bool use_fresnel = true;      // false: F = reflectance
    Spectrum reflectance{1.f};    // multiplies F when use_fresnel

    /// The reflectance at incidence cos_theta (>= 0).
    Spectrum fresnel(float cos_theta) const;
    Spectrum eval(const Vec3f&, const Vec3f&, Transport) const { return {}; }
    float pdf(const Vec3f&, const Vec3f&, Transport) const { return 0; }
    static constexpr bool uses_lobe_sample = false;
    std::optional<BsdfSample> sample(const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) const;
    bool is_delta() const { return true; }
    bool has_delta_lobe() const { return true; }
    bool has_transmission() const { return false; }
    Spectrum albedo_color() const { return fresnel(1); }
};

}  // namespace neumann
