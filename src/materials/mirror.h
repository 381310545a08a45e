// Ideal specular reflection with a constant reflectance: a single Dirac delta lobe.
#pragma once
#include <optional>
#include "materials/bsdf_common.h"

namespace neumann {

struct Mirror {
    Spectrum reflectance{1.f};

    Spectrum eval(const Vec3f&, const Vec3f&, Transport) const { return {}; }
    float pdf(const Vec3f&, const Vec3f&, Transport) const { return 0; }
    static constexpr bool uses_lobe_sample = false;
    std::optional<BsdfSample> sample(const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) const;
    bool is_delta() const { return true; }
    bool has_delta_lobe() const { return true; }
    bool has_transmission() const { return false; }
    Spectrum albedo_color() const { return reflectance; }
};

}  // namespace neumann
