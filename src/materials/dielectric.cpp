// Smooth dielectric: reflect with probability F, refract otherwise (pbrt-v4 9.5.2). Radiance
// transport divides refracted throughput by eta'^2 (radiance compression across the interface).
#include "materials/dielectric.h"

#include "materials/bsdf_local.h"

namespace neumann {

std::optional<BsdfSample> Dielectric::sample(const Vec3f& wo, float u_lobe, Vec2f, Transport mode) const {
    if (wo.z == 0) return std::nullopt;
    const float R = fresnel_dielectric(wo.z, eta);
    const float T = 1 - R;
    BsdfSample s;
    s.is_delta = true;
    if (u_lobe < R || T <= 0) {
        s.wi = detail::reflect_z(wo);
        s.pdf = R;
        s.weight = Spectrum(1.f);
        return s;
    }
    // eta' = eta_t / eta_i seen from wo's side.
    const float etap = wo.z > 0 ? eta : 1 / eta;
    Vec3f wi;
    if (!refract(wo, Vec3f(0, 0, wo.z > 0 ? 1.f : -1.f), etap, wi) || wi.z == 0) return std::nullopt;
    s.wi = normalize(wi);
    s.pdf = T;
    s.eta = etap;
    s.is_transmission = true;
    s.weight = Spectrum(mode == Transport::Radiance ? 1 / (etap * etap) : 1.f);
    return s;
}

}  // namespace neumann
