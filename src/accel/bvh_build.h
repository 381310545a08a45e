// Binary BVH construction: binned SAH (Wald 2007) with leaves sized by the SAH cost model, and
// optional spatial splits with reference unsplitting (SBVH, Stich, Friedrich and Dietrich 2009).
// Builds in parallel on the task pool; the tree does not depend on the number of threads.
#pragma once
#include <memory>
#include <span>
#include <vector>
#include "accel/accel.h"

namespace neumann::detail {

struct BvhBuildOptions {
    bool spatial_splits = false;
    int max_leaf_size = 16;         // triangles; larger nodes are always split
    float traversal_cost = 1.0f;    // one (wide) node visit, relative to one 8-triangle block test
    float block_cost = 1.0f;        // one SIMD test of up to 8 triangles
    float spatial_alpha = 1e-5f;    // try spatial splits when child overlap exceeds alpha * root area
    float duplication_budget = 1.0f;  // at most this many extra references per input triangle
};

/// The options of the scene's BVHs (bvh and bvh-sbvh). With spatial splits, leaves of one block
/// at most: in Sponza's atrium that made diffuse rays 2-3 % and any hit 2-3 % faster (an SAH that
/// keeps two-block leaves misjudges them there), Sponza's any hit from outside 5 % slower and the
/// build about 10 % slower (docs/PERFORMANCE.md, "Like for like").
inline BvhBuildOptions scene_bvh_options(bool spatial_splits) {
    BvhBuildOptions o;
    o.spatial_splits = spatial_splits;
    if (spatial_splits) o.max_leaf_size = 8;
    return o;
}

/// A node of the build tree: an inner node owns two children, a leaf owns its triangle indices.
struct BuildNode {
    Bounds3f bounds;
    std::unique_ptr<BuildNode> kid[2];
    std::vector<uint32_t> prims;  // leaves only
    bool is_leaf() const { return !kid[0]; }
};

struct BinaryBvh {
    std::unique_ptr<BuildNode> root;  // null for an empty scene
    size_t references = 0;            // leaf entries, >= triangles with spatial splits
    double sah_cost = 0;              // traversal 1, 1 per triangle, relative to the root area
    int max_depth = 0;
};

BinaryBvh build_binary_bvh(const TriangleInput& in, std::span<const uint32_t> prims, const BvhBuildOptions& options);

}  // namespace neumann::detail
