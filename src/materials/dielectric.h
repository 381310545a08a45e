// Smooth dielectric interface (glass): exact Fresnel reflection and refraction, each chosen with
// its own probability, so both delta lobes carry weight 1 (before radiance scaling).
#pragma once
#include <optional>
#include "materials/bsdf_common.h"

namespace neumann {

struct Dielectric {
    float eta = 1.5f;  // inside IOR / outside IOR; +z is outside

    Spectrum eval(const Vec3f&, const Vec3f&, Transport) const { return {}; }
    float pdf(const Vec3f&, const Vec3f&, Transport) const { return 0; }
    static constexpr bool uses_lobe_sample = true;
    std::optional<BsdfSample> sample(const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) const;
    bool is_delta() const { return true; }
    bool has_delta_lobe() const { return true; }
    bool has_transmission() const { return true; }
    Spectrum albedo_color() const { return Spectrum(1.f); }
};

}  // namespace neumann
