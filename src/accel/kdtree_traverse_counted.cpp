// The counting entry points of the kernel in kd_kernel_scalar.h (Accel::intersect_counted), compiled
// apart from the plain ones in kdtree_traverse.cpp.
#include "accel/kd_kernel_scalar.h"

namespace neumann::detail {

bool kd_intersect_scalar_counted(const KdTree& kd, const Ray& ray, Hit& hit, TraversalCounts& c) {
    return kd_scalar::traverse<false>(kd, ray, hit, Counts{c});
}

bool kd_occluded_scalar_counted(const KdTree& kd, const Ray& ray, TraversalCounts& c) {
    Hit unused;
    return kd_scalar::traverse<true>(kd, ray, unused, Counts{c});
}

}  // namespace neumann::detail
