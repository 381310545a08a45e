// Coated diffuse ("plastic"): a dielectric coating (smooth, or GGX-rough when alpha > 0) over a
// Lambertian base. The base is weighted by (1 - E(wo)) (1 - E(wi)) / (pi (1 - E_avg)), E the
// coating's directional albedo, so the BSDF is reciprocal and its albedo E(wo) + albedo (1 - E(wo))
// never exceeds 1 (the coupling of Kelemen & Szirmay-Kalos 2001, "A Microfacet Based Coupled
// Specular-Matte BRDF Model with Importance Sampling").
#pragma once
#include <optional>
#include "materials/bsdf_common.h"

namespace neumann {

struct Plastic {
    Spectrum albedo{0.5f};
    float eta = 1.5f;    // coating IOR relative to the outside
    float alpha = 0;     // 0: smooth coating (a delta reflection lobe); else GGX alpha (>= 1e-3)

    /// Non-delta part: the diffuse base, plus the GGX coating lobe when rough.
    Spectrum eval(const Vec3f& wo, const Vec3f& wi, Transport mode) const;
    float pdf(const Vec3f& wo, const Vec3f& wi, Transport mode) const;
    static constexpr bool uses_lobe_sample = true;
    /// Picks the coating with probability specular_prob(wo), else the base; for a smooth coating the
    /// coating sample is a delta (pdf = that probability, weight = F / probability).
    std::optional<BsdfSample> sample(const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) const;
    bool is_delta() const { return false; }
    bool has_delta_lobe() const { return alpha <= 0; }
    bool has_transmission() const { return false; }
    Spectrum albedo_color() const { return albedo; }

    /// Directional albedo of the coating alone for cos(theta_o) = cos_o (exact Fresnel when smooth,
    /// a tabulated integral of the GGX lobe when rough).
    float coating_albedo(float cos_o) const;
    /// Probability that sample() picks the coating for this wo (local, z >= 0).
    float specular_prob(float cos_o) const;
};

}  // namespace neumann
