// The tree's build (median partitions, recursion forked above a size threshold) and its
// k-nearest search (candidates buffered in the caller's output vector, the best k selected).
#include "range_search/point_kdtree.h"

#include <algorithm>
#include <stdexcept>
#include "core/parallel.h"
#include "range_search/finite_points.h"

namespace neumann {

namespace {

constexpr uint32_t k_parallel_subtree = 32768;  // smaller subtrees are built by one task

// Splits [begin, end) at its median on the widest axis of box and recurses. nth_element has no
// randomness, so the layout is a function of the input alone; the children's boxes are the
// parent's cut at the split coordinate (not tight, but free to compute).
void build_subtree(StoredPoint* points, uint8_t* axes, uint32_t begin, uint32_t end, const Bounds3f& box,
                   uint32_t leaf_size) {
    if (end - begin <= leaf_size) return;
    const uint32_t mid = begin + (end - begin) / 2;
    const int axis = max_dimension(box.diagonal());
    std::nth_element(points + begin, points + mid, points + end, [axis](const StoredPoint& a, const StoredPoint& b) {
        return a.position[axis] < b.position[axis];
    });
    axes[mid] = uint8_t(axis);
    const float split = points[mid].position[axis];
    Bounds3f lower = box, upper = box;
    lower.hi[axis] = split;
    upper.lo[axis] = split;
    auto build_lower = [&] { build_subtree(points, axes, begin, mid, lower, leaf_size); };
    auto build_upper = [&] { build_subtree(points, axes, mid + 1, end, upper, leaf_size); };
    if (end - begin > k_parallel_subtree) {
        parallel_invoke(build_lower, build_upper);
    } else {
        build_lower();
        build_upper();
    }
}

using Neighbour = std::pair<uint32_t, float>;

// The order of the result: squared distance, then index. A type rather than a function, so that
// nth_element and sort inline it instead of calling through a pointer.
struct Closer {
    bool operator()(const Neighbour& a, const Neighbour& b) const {
        return a.second < b.second || (a.second == b.second && a.first < b.first);
    }
};
constexpr Closer closer;

// Candidates are appended to a buffer of up to 2k; when it fills, the k best are selected
// (nth_element) and the k-th's distance becomes the bound. Each candidate costs O(1) amortised,
// where a heap of k would pay O(log k) for each of the many early improvements.
struct KNearestSearch {
    std::vector<Neighbour>& buffer;
    size_t k;
    float bound_squared;  // max_radius squared, then the k-th best distance of the last selection
    float bound() const { return bound_squared; }
    void consider(const StoredPoint& p, float d2) {
        if (!(d2 <= bound_squared)) return;
        buffer.push_back({p.index, d2});
        if (buffer.size() == 2 * k) keep_best();
    }
    void keep_best() {
        std::nth_element(buffer.begin(), buffer.begin() + ptrdiff_t(k - 1), buffer.end(), closer);
        buffer.resize(k);
        bound_squared = buffer[k - 1].second;
    }
};

}  // namespace

void PointKdTree::build(const Vec3f* positions, size_t count) {
    if (count > k_range_search_max_points) throw std::length_error("PointKdTree: more than 2^32 - 1 points");
    const FinitePoints finite = find_finite_points(positions, count);
    points_.resize(finite.count);
    for_each_finite_point(positions, count, finite, [&](size_t slot, size_t i) { points_[slot] = {positions[i], uint32_t(i)}; });
    split_axis_.assign(points_.size(), 0);
    build_subtree(points_.data(), split_axis_.data(), 0, uint32_t(points_.size()), finite.bounds, k_leaf_size);
}

void PointKdTree::k_nearest(const Vec3f& q, int k, float max_radius, std::vector<Neighbour>& out) const {
    out.clear();
    if (k <= 0 || points_.empty() || !is_finite(q) || !(max_radius >= 0)) return;
    KNearestSearch s{out, size_t(k), max_radius * max_radius};
    out.reserve(2 * size_t(k));
    search(q, s);
    std::sort(out.begin(), out.end(), closer);
    if (out.size() > size_t(k)) out.resize(size_t(k));
}

size_t PointKdTree::memory_bytes() const {
    return sizeof(*this) + points_.capacity() * sizeof(StoredPoint) + split_axis_.capacity() * sizeof(uint8_t);
}

}  // namespace neumann
