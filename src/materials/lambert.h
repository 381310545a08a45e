// Ideal diffuse reflection (Lambert 1760): f = albedo / pi, sampled by cosine-weighted directions.
#pragma once
#include <optional>
#include "materials/bsdf_common.h"

namespace neumann {

struct Lambert {
    Spectrum albedo{0.5f};

    Spectrum eval(const Vec3f& wo, const Vec3f& wi, Transport mode) const;
    float pdf(const Vec3f& wo, const Vec3f& wi, Transport mode) const;
    std::optional<BsdfSample> sample(const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) const;
    bool is_delta() const { return false; }
    bool has_delta_lobe() const { return false; }
    bool has_transmission() const { return false; }
    Spectrum albedo_color() const { return albedo; }
};

}  // namespace neumann
