// The traversal layout of the BVH: eight children per node with their boxes stored per axis, so
// one AVX2 pass tests all eight slabs, and leaves that point at TriBlock8 runs in traversal order.
#pragma once
#include <memory>
#include <vector>
#include "accel/accel.h"
#include "accel/bvh_build.h"
#include "accel/tri_block.h"

namespace neumann::detail {

struct alignas(32) Bvh8Node {
    // b[0] lo_x, b[1] hi_x, b[2] lo_y, b[3] hi_y, b[4] lo_z, b[5] hi_z: near/far rows per axis are
    // picked by the ray's octant. Unused slots hold an empty box (lo = +inf, hi = -inf).
    float b[6][8];
    // >= 0: inner node index; < 0: leaf, ~child = (first block << 4) | block count (1..15).
    int32_t child[8];
};
static_assert(sizeof(Bvh8Node) == 224, "seven 32-byte rows");

inline constexpr int k_bvh8_stack = 1024;  // traversal stack entries; the build checks depth * 7 fits

struct Bvh8 {
    std::vector<Bvh8Node> nodes;     // nodes[0] is the root (empty vector for an empty scene)
    // Per node, how its children's lanes lie along the axis of the binary split they came from:
    // 2 * axis + (1 when the second child lies below the first). Any-hit traversal enters the
    // child on the far side along the ray first (bvh8_far_side_last).
    std::vector<uint8_t> split_order;
    std::vector<TriBlock8> blocks;   // leaf triangles in depth-first order
    int depth = 0;                   // wide levels
};

inline bool bvh8_is_leaf(int32_t c) { return c < 0; }
inline uint32_t bvh8_leaf_first(int32_t c) { return uint32_t(~c) >> 4; }
inline uint32_t bvh8_leaf_count(int32_t c) { return uint32_t(~c) & 15u; }
/// Bit 2 * axis + s set when a ray of direction d, at a node of split order 2 * axis + s, has the
/// far side of that split in the node's last lanes. A shadow ray leaves the surface it starts on
/// through the boxes around it; what can block it lies farther along, so any hit looks there first
/// (measured: the first lane first is 20-50 % slower for rays going one way, the last lane first
/// for rays going the other).
inline unsigned bvh8_far_side_last(const Vec3f& d) {
    unsigned bits = 0;
    for (int a = 0; a < 3; ++a) bits |= (d[a] > 0 ? 1u : 0u) << (2 * a) | (d[a] < 0 ? 1u : 0u) << (2 * a + 1);
    return bits;
}

/// Whether any hit at node `node` enters its last hit lane first (far_last from bvh8_far_side_last).
inline bool bvh8_enter_last(const Bvh8& bvh, int32_t node, unsigned far_last) {
    return (far_last >> bvh.split_order[size_t(node)]) & 1;
}
/// The lane of a non-empty hit mask that any hit enters: the highest when entering last, else the lowest.
inline int bvh8_first_lane(unsigned mask, bool last) { return last ? 31 - __builtin_clz(mask) : __builtin_ctz(mask); }

/// The slots of a node that hold a child (unused ones hold ~0, an empty leaf).
inline uint32_t bvh8_child_count(const Bvh8Node& n) {
    uint32_t k = 0;
    for (int i = 0; i < 8; ++i) k += n.child[i] != ~int32_t(0);
    return k;
}

// Kernels (bvh_traverse_scalar.cpp, bvh_traverse_avx2.cpp, bvh_traverse_avx512.cpp).
bool bvh8_intersect_scalar(const Bvh8& bvh, const Ray& ray, Hit& hit);
bool bvh8_occluded_scalar(const Bvh8& bvh, const Ray& ray);
bool bvh8_intersect_avx2(const Bvh8& bvh, const Ray& ray, Hit& hit);
bool bvh8_occluded_avx2(const Bvh8& bvh, const Ray& ray);
bool bvh8_intersect_avx512(const Bvh8& bvh, const Ray& ray, Hit& hit);
bool bvh8_occluded_avx512(const Bvh8& bvh, const Ray& ray);
// The same kernels counting what they do (traversal_counter.h).
bool bvh8_intersect_scalar_counted(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalCounts& counts);
bool bvh8_occluded_scalar_counted(const Bvh8& bvh, const Ray& ray, TraversalCounts& counts);
bool bvh8_intersect_avx2_counted(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalCounts& counts);
bool bvh8_occluded_avx2_counted(const Bvh8& bvh, const Ray& ray, TraversalCounts& counts);
bool bvh8_intersect_avx512_counted(const Bvh8& bvh, const Ray& ray, Hit& hit, TraversalCounts& counts);
bool bvh8_occluded_avx512_counted(const Bvh8& bvh, const Ray& ray, TraversalCounts& counts);

/// The 8-wide layout of a binary build tree, collapsed so that its SAH cost (the traversal and
/// block costs of `options`) is the least of all collapses whose leaves hold at most
/// `options.max_leaf_size` triangles (bvh_wide.cpp). `leaves` receives the leaf count.
Bvh8 collapse_to_bvh8(const TriangleInput& in, const BuildNode& root, const BvhBuildOptions& options, size_t& leaves);

std::unique_ptr<Accel> build_wide_bvh(const TriangleInput& input, const AccelOptions& options, bool spatial_splits);

}  // namespace neumann::detail
