// The oracle of the range-search tests: every question answered by looking at every point, with
// the same float distance (math/vec.h's distance_squared) and the same rules (non-finite points
// never match, ties in k-nearest broken by index) that the structures promise.
#pragma once
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>
#include "math/vec.h"

namespace neumann::test {

/// Indices of the points with |p - q|^2 <= radius^2, ascending; nothing for a negative
/// or NaN radius or a non-finite q.
inline std::vector<uint32_t> brute_force_in_radius(const std::vector<Vec3f>& points, const Vec3f& q, float radius) {
    std::vector<uint32_t> found;
    if (!(radius >= 0) || !is_finite(q)) return found;
    const float r2 = radius * radius;
    for (size_t i = 0; i < points.size(); ++i)
        if (is_finite(points[i]) && distance_squared(points[i], q) <= r2) found.push_back(uint32_t(i));
    return found;
}

/// The k nearest points within max_radius as (index, squared distance), by distance then index:
/// every point is offered to a sorted list of the best k so far.
inline std::vector<std::pair<uint32_t, float>> brute_force_k_nearest(const std::vector<Vec3f>& points, const Vec3f& q,
                                                                     int k, float max_radius) {
    std::vector<std::pair<uint32_t, float>> best;
    if (k <= 0 || !(max_radius >= 0) || !is_finite(q)) return best;
    const float r2 = max_radius * max_radius;
    auto closer = [](const auto& a, const auto& b) { return a.second < b.second || (a.second == b.second && a.first < b.first); };
    for (size_t i = 0; i < points.size(); ++i) {
        if (!is_finite(points[i])) continue;
        const std::pair<uint32_t, float> candidate{uint32_t(i), distance_squared(points[i], q)};
        if (!(candidate.second <= r2)) continue;
        if (best.size() == size_t(k) && !closer(candidate, best.back())) continue;
        best.insert(std::upper_bound(best.begin(), best.end(), candidate, closer), candidate);
        if (best.size() > size_t(k)) best.pop_back();
    }
    return best;
}

}  // namespace neumann::test
