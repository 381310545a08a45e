// The brute-force loops over a packed triangle list (brute_force.cpp), as templates over a pack of
// counters (traversal_counter.h): brute_force.cpp instantiates them without counting,
// brute_force_counted.cpp with counting, in a translation unit of its own.
#pragma once
#include <vector>
#include "accel/build_input.h"
#include "accel/traversal_counter.h"

namespace neumann::detail {
namespace bf_kernel {
namespace {

template <class... Counter>
bool intersect(const std::vector<uint32_t>& prims, const std::vector<Vec3f>& verts, const Ray& ray, Hit& hit,
               const Counter&... count) {
    if (!ray_is_traceable(ray)) return false;
    (count.triangles(prims.size()), ...);
    const RayShear s(ray);
    float tmax = ray.tmax;
    bool found = false;
    for (size_t i = 0; i < prims.size(); ++i) {
        TriangleHit th;
        if (intersect_triangle(s, verts[3 * i], verts[3 * i + 1], verts[3 * i + 2], ray.tmin, tmax, th) &&
            (!found || th.t < tmax)) {
            tmax = th.t;
            hit = {th.t, prims[i], th.u, th.v};
            found = true;
        }
    }
    return found;
}

template <class... Counter>
bool occluded(const std::vector<Vec3f>& verts, size_t n, const Ray& ray, const Counter&... count) {
    if (!ray_is_traceable(ray)) return false;
    const RayShear s(ray);
    for (size_t i = 0; i < n; ++i) {
        TriangleHit th;
        if (intersect_triangle(s, verts[3 * i], verts[3 * i + 1], verts[3 * i + 2], ray.tmin, ray.tmax, th)) {
            (count.triangles(i + 1), ...);
            return true;
        }
    }
    (count.triangles(n), ...);
    return false;
}

}  // namespace
}  // namespace bf_kernel

bool brute_force_intersect_counted(const std::vector<uint32_t>& prims, const std::vector<Vec3f>& verts, const Ray& ray,
                                   Hit& hit, TraversalCounts& counts);
bool brute_force_occluded_counted(const std::vector<Vec3f>& verts, size_t n, const Ray& ray, TraversalCounts& counts);

}  // namespace neumann::detail
