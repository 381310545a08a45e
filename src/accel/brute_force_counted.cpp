// The counting brute-force loops (Accel::intersect_counted), compiled apart from the plain ones.
#include "accel/brute_force_kernel.h"

namespace neumann::detail {

bool brute_force_intersect_counted(const std::vector<uint32_t>& prims, const std::vector<Vec3f>& verts, const Ray& ray,
                                   Hit& hit, TraversalCounts& counts) {
    return bf_kernel::intersect(prims, verts, ray, hit, Counts{counts});
}

bool brute_force_occluded_counted(const std::vector<Vec3f>& verts, size_t n, const Ray& ray, TraversalCounts& counts) {
    return bf_kernel::occluded(verts, n, ray, Counts{counts});
}

}  // namespace neumann::detail
