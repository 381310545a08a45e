// Ideal diffuse reflection (Lambert 1760): f = albedo / pi, sampled by cosine-weighted directions
// (Malley's method, pbrt-v4 A.5.3).
#pragma once
#include <optional>
#include "materials/bsdf_common.h"
#include "math/warps.h"

namespace neumann {

struct Lambert {
    Spectrum albedo{0.5f};

    // Inline: the most common BSDF, called several times per path vertex.
    Spectrum eval(const Vec3f& wo, const Vec3f& wi, Transport) const {
        if (!same_hemisphere(wo, wi)) return {};
        return albedo * (inv_pi * abs_cos_theta(wi));
    }
    float pdf(const Vec3f& wo, const Vec3f& wi, Transport) const {
        if (!same_hemisphere(wo, wi)) return 0;
        return abs_cos_theta(wi) * inv_pi;
    }
    static constexpr bool uses_lobe_sample = false;
    std::optional<BsdfSample> sample(const Vec3f& wo, float, Vec2f u, Transport) const {
        if (wo.z == 0) return std::nullopt;
        Vec3f wi = square_to_cosine_hemisphere(u);
        if (wi.z <= 0) return std::nullopt;  // the disk's rim maps onto the horizon
        if (wo.z < 0) wi.z = -wi.z;
        BsdfSample s;
        s.wi = wi;
        s.pdf = std::abs(wi.z) * inv_pi;
        s.weight = albedo;  // (albedo / pi) |cos| / (|cos| / pi)
        return s;
    }
    bool is_delta() const { return false; }
    bool has_delta_lobe() const { return false; }
    bool has_transmission() const { return false; }
    Spectrum albedo_color() const { return albedo; }
};

}  // namespace neumann
