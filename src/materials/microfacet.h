// Isotropic GGX / Trowbridge-Reitz microfacet distribution: D, Smith masking (height-correlated G2)
// and sampling of the visible normals (Walter et al. 2007; Heitz 2014 "Understanding the Masking-
// Shadowing Function"; Heitz 2018 "Sampling the GGX Distribution of Visible Normals").
#pragma once
#include "math/frame.h"

namespace neumann {

/// Smallest alpha the microfacet BSDFs accept; below it the lobe is too sharp for float.
inline constexpr float min_microfacet_alpha = 1e-3f;

struct Ggx {
    float alpha = 0.1f;

    /// Normal distribution D(wm) per unit projected area (integrates cos(theta_m) D to 1); wm in any
    /// hemisphere, the distribution is symmetric in z.
    float D(const Vec3f& wm) const;
    /// Smith Lambda(w); G1 = 1 / (1 + Lambda).
    float lambda(const Vec3f& w) const;
    float G1(const Vec3f& w) const { return 1 / (1 + lambda(w)); }
    /// Height-correlated masking-shadowing 1 / (1 + Lambda(wo) + Lambda(wi)) (Heitz 2014, eq. 99).
    float G2(const Vec3f& wo, const Vec3f& wi) const { return 1 / (1 + lambda(wo) + lambda(wi)); }
    /// Density of the visible normals seen from w: G1(w) max(0, w.wm) D(wm) / |cos theta(w)|, per
    /// solid angle of wm. For w below the surface it is the density seen from -w.
    float pdf_visible(const Vec3f& w, const Vec3f& wm) const;
    /// Samples a visible normal (wm.z >= 0) seen from w (or from -w when w.z < 0).
    Vec3f sample_visible(const Vec3f& w, Vec2f u) const;
};

}  // namespace neumann
