// The counting entry points of the kernel in bvh_kernel_scalar.h (Accel::intersect_counted), compiled
// apart from the plain ones in bvh_traverse_scalar.cpp.
#include "accel/bvh_kernel_scalar.h"

namespace neumann::detail {

bool bvh8_intersect_scalar_counted(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalCounts& c) {
    return bvh_scalar::traverse<false>(bvh, ray, hit, Counts{c});
}
bool bvh8_occluded_scalar_counted(const Bvh8& bvh, const Ray& ray, TraversalCounts& c) {
    Hit unused;
    return bvh_scalar::traverse<true>(bvh, ray, unused, Counts{c});
}

}  // namespace neumann::detail
