// The grid's build: a counting sort of the points by the bucket of their cell, done as a stable
// radix sort of (bucket, index) pairs, so points of a bucket stay in index order and the layout
// (and so every query's order) is a function of the input alone.
#include "range_search/hash_grid.h"

#include <bit>
#include <stdexcept>
#include "range_search/finite_points.h"
#include "range_search/radix_sort.h"

namespace neumann {

void HashGrid::build(const Vec3f* positions, size_t count, float radius) {
    if (!(radius >= 0) || !std::isfinite(radius))
        throw std::invalid_argument("HashGrid: the radius must be finite and non-negative");
    if (count > k_range_search_max_points) throw std::length_error("HashGrid: more than 2^32 - 1 points");

    radius_ = radius;
    radius_squared_ = radius * radius;
    reach_ = double(radius) * (1 + 0x1p-10) + 1e-18;
    inverse_cell_size_ = 1 / (2 * reach_);
    if (!std::isfinite(radius_squared_)) {
        // radius^2 overflows (radius > 1.8e19): every finite point passes the float test, so one
        // cell holds them all and no query may stop early at the bounds.
        reach_ = 1e300;
        inverse_cell_size_ = 0;
    }

    const FinitePoints finite = find_finite_points(positions, count);
    const size_t n = finite.count;
    bounds_ = finite.bounds;
    for (int axis = 0; axis < 3; ++axis) origin_[axis] = n ? double(bounds_.lo[axis]) : 0.0;
    // A power of two at least the point count (at least 2): one bucket per point on average.
    const int bits = std::max(1, int(std::bit_width(std::max<size_t>(n, 2) - 1)));
    bucket_shift_ = 64 - bits;
    const size_t buckets = size_t(1) << bits;

    sort_items_.resize(n);
    for_each_finite_point(positions, count, finite, [&](size_t slot, size_t i) {
        sort_items_[slot] = uint64_t(bucket_of_point(positions[i])) << 32 | i;
    });
    radix_sort_by_high_word(sort_items_, sort_scratch_, bits);

    // Bucket b starts at the first item whose bucket is >= b: the item where the bucket changes
    // writes the starts of the buckets from the previous item's bucket + 1 up to its own.
    bucket_start_.resize(buckets + 1);
    uint32_t* start = bucket_start_.data();
    const uint64_t* items = sort_items_.data();
    for_each_chunk(n, [&](size_t begin, size_t end) {
        for (size_t s = begin; s < end; ++s) {
            const uint64_t b = items[s] >> 32;
            for (uint64_t x = s == 0 ? 0 : (items[s - 1] >> 32) + 1; x <= b; ++x) start[x] = uint32_t(s);
        }
    });
    std::fill(bucket_start_.begin() + ptrdiff_t(n ? (items[n - 1] >> 32) + 1 : 0), bucket_start_.end(), uint32_t(n));

    points_.resize(n);
    for_each_chunk(n, [&](size_t begin, size_t end) {
        for (size_t s = begin; s < end; ++s) {
            const uint32_t i = uint32_t(items[s]);
            points_[s] = {positions[i], i};
        }
    });
}

size_t HashGrid::memory_bytes() const {
    return sizeof(*this) + bucket_start_.capacity() * sizeof(uint32_t) + points_.capacity() * sizeof(StoredPoint) +
           (sort_items_.capacity() + sort_scratch_.capacity()) * sizeof(uint64_t);
}

}  // namespace neumann
