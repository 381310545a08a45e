// The counting entry points of the kernel in bvh_kernel_avx512.h (Accel::intersect_counted),
// compiled apart from the plain ones in bvh_traverse_avx512.cpp.
#include "accel/bvh_kernel_avx512.h"

namespace neumann::detail {

bool bvh8_intersect_avx512_counted(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalCounts& c) {
    return bvh_avx512::traverse<false>(bvh, ray, hit, Counts{c});
}
bool bvh8_occluded_avx512_counted(const Bvh8& bvh, const Ray& ray, TraversalCounts& c) {
    Hit unused;
    return bvh_avx512::traverse<true>(bvh, ray, unused, Counts{c});
}

}  // namespace neumann::detail
