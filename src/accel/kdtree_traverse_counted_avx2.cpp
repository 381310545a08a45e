// The counting entry points of the kernel in kd_kernel_avx2.h (Accel::intersect_counted), compiled
// apart from the plain ones in kdtree_traverse_avx2.cpp.
#include "accel/kd_kernel_avx2.h"

namespace neumann::detail {

bool kd_intersect_avx2_counted(const KdTree& kd, const Ray& ray, Hit& hit, TraversalCounts& c) {
    return kd_avx2::traverse<false>(kd, ray, hit, Counts{c});
}

bool kd_occluded_avx2_counted(const KdTree& kd, const Ray& ray, TraversalCounts& c) {
    Hit unused;
    return kd_avx2::traverse<true>(kd, ray, unused, Counts{c});
}

}  // namespace neumann::detail
