// Lambertian reflection with cosine-weighted hemisphere sampling (Malley's method, pbrt-v4 A.5.3).
#include "materials/lambert.h"

#include "materials/bsdf_local.h"
#include "math/warps.h"

namespace neumann {

Spectrum Lambert::eval(const Vec3f& wo, const Vec3f& wi, Transport) const {
    if (!same_hemisphere(wo, wi)) return {};
    return albedo * (inv_pi * abs_cos_theta(wi));
}

float Lambert::pdf(const Vec3f& wo, const Vec3f& wi, Transport) const {
    if (!same_hemisphere(wo, wi)) return 0;
    return abs_cos_theta(wi) * inv_pi;
}

std::optional<BsdfSample> Lambert::sample(const Vec3f& wo, float, Vec2f u, Transport) const {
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

}  // namespace neumann
