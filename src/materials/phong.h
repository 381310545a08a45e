// Energy-normalised modified Phong (Lafortune & Willems 1994): kd / pi + ks (n + 2) / (2 pi) cos^n(alpha),
// alpha the angle between wi and the mirror direction of wo. Reflective and two-sided; kd + ks <= 1
// keeps the albedo <= 1.
#pragma once
#include <optional>
#include "materials/bsdf_common.h"

namespace neumann {

struct Phong {
    Spectrum kd{0.5f}, ks{0.2f};
    float exponent = 20;

    Spectrum eval(const Vec3f& wo, const Vec3f& wi, Transport mode) const;
    float pdf(const Vec3f& wo, const Vec3f& wi, Transport mode) const;
    static constexpr bool uses_lobe_sample = true;
    std::optional<BsdfSample> sample(const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) const;
    bool is_delta() const { return false; }
    bool has_delta_lobe() const { return false; }
    bool has_transmission() const { return false; }
    Spectrum albedo_color() const { return kd + ks; }

  private:
    /// Probability of sampling the diffuse lobe (by the lobes' mean albedos).
    float diffuse_prob() const;
};

}  // namespace neumann
