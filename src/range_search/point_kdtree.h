// A balanced kD-tree over points for searches whose radius changes per query and for the k
// nearest neighbours. The tree is implicit: the points are reordered so that every subtree is a
// contiguous range whose median slot holds the splitting point, and only the split axis is kept
// per inner node; ranges of at most k_leaf_size points are leaves, scanned linearly.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>
#include "range_search/stored_point.h"

namespace neumann {

/// A balanced kD-tree of points (median splits on the widest axis of the node's box, implicit
/// layout, built in parallel; the tree is the same for any thread count), for radius queries with
/// a per-query radius and for k-nearest-neighbour queries. Points with a NaN or infinite
/// coordinate are skipped. Queries are const and may run concurrently.
class PointKdTree {
  public:
    /// positions[i] is point i; at most 2^32 - 1 points (std::length_error). Rebuilding reuses memory.
    void build(const std::vector<Vec3f>& positions) { build(positions.data(), positions.size()); }
    void build(const Vec3f* positions, size_t count);

    /// Number of points stored (the finite ones).
    size_t size() const { return points_.size(); }

    /// Calls visit(uint32_t index) -- or visit(uint32_t index, float squared_distance) -- for
    /// every point p with |p - q|^2 <= radius^2 (in float, as math/vec.h's distance_squared),
    /// exactly once each, in an order that depends only on the points, q and radius. A negative
    /// or NaN radius, or a non-finite q, finds nothing.
    template <class F> void for_each_in_radius(const Vec3f& q, float radius, F&& visit) const;

    /// The k nearest points to q with |p - q|^2 <= max_radius^2 (fewer if fewer exist), sorted
    /// by squared distance, ties broken by the smaller index, as (index, squared distance) pairs
    /// written to out (cleared first; its memory is reused). max_radius may be infinite; k <= 0,
    /// a negative or NaN max_radius or a non-finite q give nothing.
    void k_nearest(const Vec3f& q, int k, float max_radius, std::vector<std::pair<uint32_t, float>>& out) const;

    /// Bytes held by the tree (its arrays' capacity and the object itself).
    size_t memory_bytes() const;

  private:
    static constexpr uint32_t k_leaf_size = 16;
    // Each level pushes at most two ranges (the far side and the split point) and 2^32 points
    // make at most 32 levels.
    static constexpr int k_stack_size = 66;

    // A subtree still to search, with q's distance per axis to the slab its ancestors' splits
    // confine it to (0 where q is inside): their squares add up to a lower bound on the distance
    // from q to any point of it.
    struct PendingRange {
        uint32_t begin, end;
        float offset[3];
    };

    template <class Search> void search(const Vec3f& q, Search& s) const;

    std::vector<StoredPoint> points_;
    std::vector<uint8_t> split_axis_;  // at the median slot of each inner node's range
};

// Descends to q's side first and leaves the split point and the far side on a stack with their
// slab offsets. Pruning compares the float lower bound (ox^2 + oy^2) + oz^2 with the bound just
// as a point's float distance is compared: a point of the range differs from q on each axis by
// at least that axis's offset (float subtraction is monotone), and float squares and sums are
// monotone too, so a range is skipped only if none of its points could pass. Search supplies
// bound() (the squared radius, which may shrink) and consider(point, d2).
template <class Search> void PointKdTree::search(const Vec3f& q, Search& s) const {
    const StoredPoint* points = points_.data();
    const uint8_t* axes = split_axis_.data();
    auto slab_distance_squared = [](const float* o) { return (o[0] * o[0] + o[1] * o[1]) + o[2] * o[2]; };
    PendingRange stack[k_stack_size];
    int top = 0;
    stack[top++] = {0, uint32_t(points_.size()), {0, 0, 0}};
    while (top > 0) {
        PendingRange range = stack[--top];
        if (slab_distance_squared(range.offset) > s.bound()) continue;
        while (range.end - range.begin > k_leaf_size) {
            const uint32_t mid = range.begin + (range.end - range.begin) / 2;
            const int axis = axes[mid];
            const float diff = q[axis] - points[mid].position[axis];
            // The lower range holds coordinates <= the split's, the upper one >= it.
            PendingRange far = range;
            if (diff <= 0) {
                far.begin = mid + 1;
                range.end = mid;
            } else {
                far.end = mid;
                range.begin = mid + 1;
            }
            far.offset[axis] = std::max(far.offset[axis], std::abs(diff));
            if (slab_distance_squared(far.offset) <= s.bound()) {
                // The split point lies on the plane, as far as the far side; it waits for the near
                // side too, so that a k-nearest search meets close points first and its bound
                // shrinks before the far ones come.
                if (far.end > far.begin) stack[top++] = far;
                stack[top++] = {mid, mid + 1, {far.offset[0], far.offset[1], far.offset[2]}};
            }
        }
        for (uint32_t i = range.begin; i < range.end; ++i) s.consider(points[i], distance_squared(points[i].position, q));
    }
}

namespace detail {

template <class F> struct RadiusSearch {
    float radius_squared;
    F& visit;
    float bound() const { return radius_squared; }
    void consider(const StoredPoint& p, float d2) {
        if (d2 <= radius_squared) report_point(visit, p.index, d2);
    }
};

}  // namespace detail

template <class F> void PointKdTree::for_each_in_radius(const Vec3f& q, float radius, F&& visit) const {
    if (points_.empty() || !is_finite(q) || !(radius >= 0)) return;
    detail::RadiusSearch<std::remove_reference_t<F>> s{radius * radius, visit};
    search(q, s);
}

}  // namespace neumann
