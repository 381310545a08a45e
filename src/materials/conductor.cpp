// Smooth conductor: a delta reflection lobe with the complex Fresnel reflectance (pbrt-v4 9.5).
#include "materials/conductor.h"

#include "materials/bsdf_local.h"

namespace neumann {

Spectrum Conductor::fresnel(float cos_theta) const {
    return use_fresnel ? reflectance * fresnel_conductor(cos_theta, eta, k) : reflectance;
}

std::optional<BsdfSample> Conductor::sample(const Vec3f& wo, float, Vec2f, Transport) const {
    if (wo.z == 0) return std::nullopt;
    BsdfSample s;
    s.wi = detail::reflect_z(wo);
    s.pdf = 1;
    s.weight = fresnel(std::abs(wo.z));
    s.is_delta = true;
    if (!detail::valid_weight(s.weight)) return std::nullopt;
    return s;
}

}  // namespace neumann
