// Ideal mirror: wi is wo reflected about the normal; the delta's weight is the reflectance.
#include "materials/mirror.h"

#include "materials/bsdf_local.h"

namespace neumann {

std::optional<BsdfSample> Mirror::sample(const Vec3f& wo, float, Vec2f, Transport) const {
    if (wo.z == 0) return std::nullopt;
    BsdfSample s;
    s.wi = detail::reflect_z(wo);
    s.pdf = 1;
    s.weight = reflectance;
    s.is_delta = true;
    return s;
}

}  // namespace neumann
