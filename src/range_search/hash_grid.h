// Fixed-radius search over points with a hashed uniform grid (the idea of SmallVCM's hash grid):
// the cell is as wide as the query ball, so a query reads the points of at most 2x2x2 cells, and
// the cells are hashed into a table about as large as the point count, so memory does not grow
// with the extent of the scene. The hash is never trusted: every candidate is tested by its
// distance, so cells that collide in the table cost time but never change a result.
#pragma once
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>
#include "math/bounds.h"
#include "range_search/stored_point.h"

namespace neumann {

/// A hashed uniform grid over points with one fixed query radius: cell size = 2 * radius (a
/// hair more, see reach_), so a ball touches at most 2x2x2 cells; cells are hashed into a table
/// of about the point count. Build is O(N) and parallel (radix sort by cell hash); the result
/// is the same for any thread count. Points with a NaN or infinite coordinate are skipped.
/// Queries are const and may run concurrently.
class HashGrid {
  public:
    /// positions[i] is point i. radius must be finite and >= 0 (std::invalid_argument otherwise);
    /// at most 2^32 - 1 points (std::length_error). Rebuilding reuses the memory of the last build.
    /// A radius below about 2^-49 of the points' extent (0 included) merges far cells: results
    /// stay exact, queries get slower.
    void build(const std::vector<Vec3f>& positions, float radius) { build(positions.data(), positions.size(), radius); }
    void build(const Vec3f* positions, size_t count, float radius);

    /// The radius of the last build.
    float radius() const { return radius_; }
    /// Number of points stored (the finite ones).
    size_t size() const { return points_.size(); }

    /// Calls visit(uint32_t index) -- or visit(uint32_t index, float squared_distance) if the
    /// visitor takes two arguments -- for every point p with |p - q|^2 <= radius^2 (computed in
    /// float, as math/vec.h's distance_squared), exactly once each. The order depends only on the
    /// points, the radius and q, never on the thread count. A non-finite q finds nothing.
    template <class F> void for_each_in_radius(const Vec3f& q, F&& visit) const;
    /// The same points in the same order, named by their slot: the grid keeps its points sorted
    /// by cell, slot s holding point point_index(s), so data a caller stores per slot (in slot
    /// order) is read from memory the way the query reads the grid, cell by cell, instead of by
    /// point index, which scatters the reads of one query across the whole point set.
    /// visit(uint32_t slot, float squared_distance).
    template <class F> void for_each_slot_in_radius(const Vec3f& q, F&& visit) const;
    /// The point index held in slot s (s < size()).
    uint32_t point_index(size_t slot) const { return points_[slot].index; }

    /// Bytes held by the grid: its arrays' capacity (20-24 bytes per point, and 16 more of build
    /// scratch kept for the next build) and the object itself.
    size_t memory_bytes() const;

  private:
    // Cell coordinates are clamped to +-2^48: far beyond any useful grid, and small enough that
    // a double still resolves fractions of a cell there. Clamping merges far cells, which only
    // costs time, since candidates are filtered by distance.
    static constexpr double k_max_cell = 0x1p48;

    int64_t cell_coordinate(double x, int axis) const {
        const double t = (x - origin_[axis]) * inverse_cell_size_;
        return int64_t(std::floor(t < -k_max_cell ? -k_max_cell : (t > k_max_cell ? k_max_cell : t)));
    }
    uint32_t bucket_of_cell(int64_t x, int64_t y, int64_t z) const {
        const uint64_t h = uint64_t(x) * 0x9e3779b97f4a7c15ull ^ uint64_t(y) * 0xc2b2ae3d27d4eb4full ^
                           uint64_t(z) * 0x165667b19e3779f9ull;
        return uint32_t(h >> bucket_shift_);  // the high bits of a multiplicative hash mix best
    }
    uint32_t bucket_of_point(const Vec3f& p) const {
        return bucket_of_cell(cell_coordinate(p.x, 0), cell_coordinate(p.y, 1), cell_coordinate(p.z, 2));
    }

    float radius_ = 0;
    float radius_squared_ = 0;
    // The radius padded so that every point the float distance test accepts lies inside
    // [q - reach_, q + reach_] on each axis (a relative 2^-10 covers rounding, 1e-18 underflow of
    // tiny squares); the cell size is 2 * reach_.
    double reach_ = 0;
    double inverse_cell_size_ = 0;
    double origin_[3] = {0, 0, 0};  // low corner of the points' bounds: cell coordinates stay small
    Bounds3f bounds_;
    int bucket_shift_ = 63;
    // Points of bucket b are points_[bucket_start_[b] .. bucket_start_[b + 1]), sorted by index.
    std::vector<uint32_t> bucket_start_;
    std::vector<StoredPoint> points_;
    // The build's (bucket << 32 | index) pairs and the radix sort's second buffer, kept so that
    // rebuilding (once per pass in SPPM) allocates nothing.
    std::vector<uint64_t> sort_items_, sort_scratch_;
};

template <class F> void HashGrid::for_each_in_radius(const Vec3f& q, F&& visit) const {
    for_each_slot_in_radius(q, [&](uint32_t slot, float d2) { report_point(visit, points_[slot].index, d2); });
}

template <class F> void HashGrid::for_each_slot_in_radius(const Vec3f& q, F&& visit) const {
    if (points_.empty() || !is_finite(q)) return;
    int64_t first[3], last[3];
    for (int axis = 0; axis < 3; ++axis) {
        const double c = q[axis];
        if (c + reach_ < bounds_.lo[axis] || c - reach_ > bounds_.hi[axis]) return;  // misses every point
        first[axis] = cell_coordinate(c - reach_, axis);
        // 2 * reach_ is one cell, so the span is 2 cells (3 only through rounding); the bound
        // keeps the bucket list below in its array whatever happens.
        last[axis] = std::min(cell_coordinate(c + reach_, axis), first[axis] + 2);
    }
    // Two of the cells may hash to one bucket; reading it twice would report its points twice.
    uint32_t buckets[27];
    int bucket_count = 0;
    for (int64_t x = first[0]; x <= last[0]; ++x)
        for (int64_t y = first[1]; y <= last[1]; ++y)
            for (int64_t z = first[2]; z <= last[2]; ++z) {
                const uint32_t b = bucket_of_cell(x, y, z);
                bool seen = false;
                for (int i = 0; i < bucket_count; ++i) seen |= buckets[i] == b;
                if (!seen) buckets[bucket_count++] = b;
            }
    // All bucket bounds are loaded, and the buckets' first points requested, before any is read:
    // in a large grid each is a cache miss, and so they overlap instead of coming one by one.
    const StoredPoint* points = points_.data();
    uint32_t begin[27], end[27];
    for (int i = 0; i < bucket_count; ++i) {
        begin[i] = bucket_start_[buckets[i]];
        end[i] = bucket_start_[buckets[i] + 1];
    }
    for (int i = 0; i < bucket_count; ++i) __builtin_prefetch(points + begin[i]);
    for (int i = 0; i < bucket_count; ++i)
        for (uint32_t s = begin[i]; s < end[i]; ++s) {
            const float d2 = distance_squared(points[s].position, q);
            if (d2 <= radius_squared_) visit(s, d2);
        }
}

}  // namespace neumann
