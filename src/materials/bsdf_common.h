// Types every BSDF shares. BSDFs work in the local shading frame: z is the shading normal, wo and wi
// are unit vectors pointing away from the surface. "Outside" (for dielectrics) is +z.
#pragma once
#include <cstdint>
#include <optional>
#include "math/frame.h"
#include "math/spectrum.h"

namespace neumann {

/// Which quantity flows along the path: radiance (camera paths) or importance (light paths).
enum class Transport { Radiance, Importance };

struct BsdfSample {
    Spectrum weight;      // eval(wo, wi) * |cos theta_i| / pdf; for delta lobes the full throughput factor
    Vec3f wi;             // local frame, unit
    float pdf = 0;        // solid-angle density; for a delta lobe: the probability of picking that lobe
    float eta = 1;        // relative IOR crossed: eta_t / eta_i for refraction, 1 for reflection
    bool is_delta = false;
    bool is_transmission = false;
};

// Every BSDF type T offers (all directions local, unit, pointing away from the surface):
//   Spectrum eval(const Vec3f& wo, const Vec3f& wi, Transport mode) const;  // f(wo, wi) * |cos theta_i|; 0 for delta lobes
//   float pdf(const Vec3f& wo, const Vec3f& wi, Transport mode) const;      // solid angle; 0 for delta lobes
//   std::optional<BsdfSample> sample(const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) const;
//   static constexpr bool uses_lobe_sample;  // whether sample() reads u_lobe at all (false only
//                                   // when no value could change its result: materials_test checks
//                                   // it), so a sampler may skip that draw; u is read unless is_delta()
//   bool is_delta() const;          // every lobe is a Dirac delta (mirror, smooth glass)
//   bool has_transmission() const;
//   bool has_delta_lobe() const;    // at least one lobe is a Dirac delta (smooth plastic)
//   Spectrum albedo_color() const;  // a colour for the albedo AOV and for photon/VPL heuristics
//                                   // (not albedo(): Lambert{.albedo = c} needs the data member name)
// Reflective-only BSDFs are two-sided: for wo.z < 0 they act as if both directions were mirrored
// through the surface (z -> -z). wi on the other side of the surface than wo gives zero for them.
// Transmissive BSDFs treat +z as outside (eta = inside IOR / outside IOR). In Radiance mode,
// transmitted throughput is scaled by (eta_i / eta_t)^2 (radiance compression); in Importance mode not.

/// Exact unpolarised Fresnel reflectance of a dielectric interface; cos_theta_i signed w.r.t. +z,
/// eta = eta_inside / eta_outside. Total internal reflection returns 1.
float fresnel_dielectric(float cos_theta_i, float eta);
/// Fresnel reflectance of a conductor with complex IOR eta + i k (per channel), cos_theta_i >= 0.
Spectrum fresnel_conductor(float cos_theta_i, const Spectrum& eta, const Spectrum& k);
/// Refracts wi (local, pointing away) about n (unit, same side as wi) with eta = eta_t / eta_i;
/// false on total internal reflection.
bool refract(const Vec3f& wi, const Vec3f& n, float eta, Vec3f& wt);

}  // namespace neumann
