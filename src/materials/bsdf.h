// The closed set of BSDFs as one std::variant, with free functions that dispatch to the member
// functions (the contract is in materials/bsdf_common.h). Adding a BSDF: a header + cpp and one
// entry in the variant.
#pragma once
#include <optional>
#include <variant>

#include "materials/bsdf_common.h"
#include "materials/conductor.h"
#include "materials/dielectric.h"
#include "materials/lambert.h"
#include "materials/mirror.h"
#include "materials/phong.h"
#include "materials/plastic.h"
#include "materials/rough_conductor.h"
#include "materials/rough_dielectric.h"

namespace neumann {

using Bsdf = std::variant<Lambert, Mirror, Dielectric, RoughDielectric, Conductor, RoughConductor, Phong, Plastic>;

/// f(wo, wi) |cos theta_i| of the non-delta lobes (local frame).
inline Spectrum bsdf_eval(const Bsdf& b, const Vec3f& wo, const Vec3f& wi, Transport mode) {
    return std::visit([&](const auto& x) { return x.eval(wo, wi, mode); }, b);
}
/// Solid-angle density with which bsdf_sample returns wi (non-delta lobes only).
inline float bsdf_pdf(const Bsdf& b, const Vec3f& wo, const Vec3f& wi, Transport mode) {
    return std::visit([&](const auto& x) { return x.pdf(wo, wi, mode); }, b);
}
/// u_lobe picks a lobe, u the direction within it; nothing when no direction could be sampled.
inline std::optional<BsdfSample> bsdf_sample(const Bsdf& b, const Vec3f& wo, float u_lobe, Vec2f u, Transport mode) {
    return std::visit([&](const auto& x) { return x.sample(wo, u_lobe, u, mode); }, b);
}
/// Whether bsdf_sample reads u_lobe: when not, a caller may skip drawing it. (It reads u unless
/// the BSDF is a delta, whose directions wo fixes.)
inline bool bsdf_uses_lobe_sample(const Bsdf& b) {
    return std::visit([](const auto& x) { return std::decay_t<decltype(x)>::uses_lobe_sample; }, b);
}
/// Every lobe is a Dirac delta (eval and pdf are always zero).
inline bool bsdf_is_delta(const Bsdf& b) {
    return std::visit([](const auto& x) { return x.is_delta(); }, b);
}
/// At least one lobe is a Dirac delta (smooth plastic has a delta and a diffuse lobe).
inline bool bsdf_has_delta_lobe(const Bsdf& b) {
    return std::visit([](const auto& x) { return x.has_delta_lobe(); }, b);
}
inline bool bsdf_has_transmission(const Bsdf& b) {
    return std::visit([](const auto& x) { return x.has_transmission(); }, b);
}
/// A representative colour (albedo AOV, photon and VPL heuristics); not an exact albedo.
inline Spectrum bsdf_albedo(const Bsdf& b) {
    return std::visit([](const auto& x) { return x.albedo_color(); }, b);
}

}  // namespace neumann
