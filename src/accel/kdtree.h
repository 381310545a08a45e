// SAH kD-tree (Wald and Havran 2006, "On building fast kd-trees for ray tracing, and on doing
// that in O(N log N)"): sorted event lists, empty-space bonus, split clipping of straddling
// triangles, stack-based front-to-back traversal with early termination.
#pragma once
#include <memory>
#include <vector>
#include "accel/accel.h"
#include "accel/tri_block.h"

namespace neumann::detail {

// 8 bytes per node. Inner: split position and (above child << 2) | axis; the below child is the
// next node (depth-first layout). Leaf: first TriBlock8 and (block count << 2) | 3; an empty
// leaf has count 0.
struct KdNode {
    union {
        float split;
        uint32_t first;
    };
    uint32_t bits;
    bool is_leaf() const { return (bits & 3u) == 3u; }
    int axis() const { return int(bits & 3u); }
    uint32_t above() const { return bits >> 2; }
    uint32_t count() const { return bits >> 2; }
};
static_assert(sizeof(KdNode) == 8);

inline constexpr int k_kd_stack = 128;  // the build caps depth below this

// Leaves hold their triangles as the BVH's SoA blocks of eight (tri_block.h), copied per leaf in
// traversal order, so a leaf is a few AVX2 passes of the same watertight kernel. Each block has
// the bounding box of its triangles: a leaf orders its triangles into spatially coherent blocks,
// and traversal skips the blocks whose box the ray misses inside the cell.
struct KdTree {
    std::vector<KdNode> nodes;
    std::vector<TriBlock8> blocks;
    // Box of block b: (lo[a][b], hi[a][b]) per axis, stored as flat arrays so the AVX2 kernel
    // loads eight consecutive blocks' boxes at once; padded with k_block_width empty boxes.
    std::vector<float> box_lo[3], box_hi[3];
    Bounds3f bounds;
    int depth = 0;
};

bool kd_intersect_scalar(const KdTree& kd, const Ray& ray, Hit& hit);
bool kd_occluded_scalar(const KdTree& kd, const Ray& ray);
bool kd_intersect_avx2(const KdTree& kd, const Ray& ray, Hit& hit);
bool kd_occluded_avx2(const KdTree& kd, const Ray& ray);
// The same kernels counting what they do (traversal_counter.h).
bool kd_intersect_scalar_counted(const KdTree& kd, const Ray& ray, Hit& hit, TraversalCounts& counts);
bool kd_occluded_scalar_counted(const KdTree& kd, const Ray& ray, TraversalCounts& counts);
bool kd_intersect_avx2_counted(const KdTree& kd, const Ray& ray, Hit& hit, TraversalCounts& counts);
bool kd_occluded_avx2_counted(const KdTree& kd, const Ray& ray, TraversalCounts& counts);

std::unique_ptr<Accel> build_kdtree(const TriangleInput& input, const AccelOptions& options);

}  // namespace neumann::detail
