// Rough dielectric interface: GGX microfacet reflection and refraction (Walter et al. 2007),
// sampled by visible normals (Heitz 2018), reflection chosen with probability F(wo.wm).
#pragma once
#include <optional>
#include "materials/bsdf_common.h"

namespace neumann {

struct RoughDielectric {
    float eta = 1.5f;    // inside IOR / outside IOR; +z is outside
    float alpha = 0.1f;  // GGX alpha, clamped to >= 1e-3

    Spectrum eval(const Vec3f& wo, const Vec3f& wi, Transport mode) const;
    float pdf(const Vec3f& wo, const Vec3f& wi, Transport mode) const;
    static constexpr bool uses_lobe_sample = true;
    std::optional<BsdfSample> sample(const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) const;
    bool is_delta() const { return false; }
    bool has_delta_lobe() const { return false; }
    bool has_transmission() const { return true; }
    Spectrum albedo_color() const { return Spectrum(1.f); }

  private:
    // f |cos_i| and the pdf together, so sample(), eval() and pdf() cannot drift apart.
    void eval_pdf(const Vec3f& wo, const Vec3f& wi, Transport mode, Spectrum* f, float* pdf) const;
};

}  // namespace neumann
