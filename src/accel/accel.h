// The one interface of every ray-tracing acceleration structure: closest hit and any hit over an
// indexed triangle list. Implementations: brute force (oracle), BVH (binned SAH, optional spatial
// splits, collapsed to a wide SIMD BVH), kD-tree (SAH, O(N log N) build) and Embree (yardstick).
#pragma once
#include <memory>
#include <span>
#include <string>
#include <vector>
#include "geometry/hit.h"
#include "math/bounds.h"
#include "math/ray.h"

namespace neumann {

/// Indexed triangles. Triangle i is (positions[indices[3i]], ..[3i+1], ..[3i+2]); Hit::prim = i.
/// The spans must outlive the build call only; structures keep their own leaf-order copies.
struct TriangleInput {
    std::span<const Vec3f> positions;
    std::span<const uint32_t> indices;
    size_t triangle_count() const { return indices.size() / 3; }
};

enum class AccelKind { BruteForce, Bvh, BvhSpatialSplits, KdTree, Embree };

/// Parses "bruteforce", "bvh", "bvh-sbvh", "kdtree", "embree"; false on unknown names.
bool parse_accel_kind(const std::string& name, AccelKind& out);
const char* accel_kind_name(AccelKind kind);

struct AccelStats {
    double build_ms = 0;
    size_t bytes = 0;          // everything the structure allocated, including leaf triangle copies
    size_t node_count = 0;     // inner + leaf nodes (of the traversal layout)
    size_t leaf_count = 0;
    size_t skipped_triangles = 0;  // degenerate or non-finite triangles left out of the build
    double sah_cost = 0;       // SAH cost of the tree (traversal 1, intersection 1 per triangle, root area 1)
    int max_depth = 0;
};

/// The shape of a built structure, walked on demand (neumann info --accel-stats).
struct AccelStructureStats {
    uint64_t inner_nodes = 0;
    uint64_t leaves = 0;
    uint64_t empty_leaves = 0;
    uint64_t references = 0;                  // triangle references in the leaves (>= triangles with splits)
    std::vector<uint64_t> leaves_at_depth;    // [d]: leaves at depth d (the root's depth is 0)
    std::vector<uint64_t> leaves_of_size;     // [n]: leaves holding n triangles
    std::string depth_unit;                   // what one level is ("8-wide node", "kD split")
    std::string build_cost_model;             // the constants the build's SAH used, in words
};

/// What traversals did, counted inside the kernels themselves (Accel::intersect_counted); the
/// kernels are instantiated a second time with the counting on, so intersect() pays nothing.
struct TraversalCounts {
    uint64_t nodes = 0;      // nodes visited: inner nodes and leaves (kD-tree: every node stepped through)
    uint64_t boxes = 0;      // ray-box tests: BVH child boxes, kD-tree root box and leaf block boxes
    uint64_t triangles = 0;  // ray-triangle tests: the triangles of every block tested (8 lanes, one SIMD test)
    uint64_t cells = 0;      // kD-tree leaves (cells) entered, empty ones included; 0 elsewhere
    TraversalCounts& operator+=(const TraversalCounts& o) {
        nodes += o.nodes; boxes += o.boxes; triangles += o.triangles; cells += o.cells;
        return *this;
    }
    bool operator==(const TraversalCounts&) const = default;
};

struct AccelOptions {
    int threads = 0;  // 0 = the pool's setting
};

class Accel {
  public:
    virtual ~Accel() = default;
    /// Closest hit with t in [ray.tmin, ray.tmax]; returns false (hit untouched) on a miss.
    /// Rays with NaN or infinite origin/direction/tmax miss.
    virtual bool intersect(const Ray& ray, Hit& hit) const = 0;
    /// Any hit with t in [ray.tmin, ray.tmax]; exits at the first one found.
    virtual bool occluded(const Ray& ray) const = 0;
    /// intersect() and occluded() with the same result, adding what the traversal did to counts.
    /// Structures that cannot count (Embree) answer the query and leave counts untouched, and
    /// can_count() says so.
    virtual bool intersect_counted(const Ray& ray, Hit& hit, TraversalCounts& counts) const;
    virtual bool occluded_counted(const Ray& ray, TraversalCounts& counts) const;
    virtual bool can_count() const { return false; }
    virtual AccelStats stats() const = 0;
    virtual AccelStructureStats structure_stats() const = 0;
    virtual Bounds3f bounds() const = 0;
    virtual const char* name() const = 0;
};

/// Builds the requested structure. Degenerate (zero-area), non-finite and out-of-range triangles
/// are skipped and counted in stats().skipped_triangles. Returns nullptr only for Embree when the
/// library is unavailable.
std::unique_ptr<Accel> build_accel(AccelKind kind, const TriangleInput& input, const AccelOptions& options = {});

}  // namespace neumann
