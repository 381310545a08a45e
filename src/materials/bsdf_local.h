// Small helpers shared by the BSDF implementations (not part of the public interface).
#pragma once
#include "materials/bsdf_common.h"

namespace neumann {
/// fresnel_dielectric in double, for callers whose cosine is known to double precision.
double fresnel_dielectric_precise(double cos_theta_i, double eta);
}  // namespace neumann

namespace neumann::detail {

/// Mirror image through the surface plane (z -> -z): how two-sided BSDFs handle wo below.
inline Vec3f flip_z(const Vec3f& w) { return {w.x, w.y, -w.z}; }
/// Specular reflection about +z in the local frame.
inline Vec3f reflect_z(const Vec3f& w) { return {-w.x, -w.y, w.z}; }
/// wo.wm for the half vector wm = normalize(wo + wi) of unit wo, wi: |wo + wi| / 2, symmetric in
/// wo and wi and free of the cancellation in dot(wo, normalize(wo + wi)) near back-scattering.
inline float half_vector_cos(const Vec3f& wo, const Vec3f& wi) { return 0.5f * length(wo + wi); }
/// A weight is usable only when finite and non-negative; anything else drops the sample.
inline bool valid_weight(const Spectrum& s) { return s.is_valid(); }

}  // namespace neumann::detail
