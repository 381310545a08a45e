// Front-to-back kD-tree traversal (Havran's recursive scheme made iterative, as in pbrt-v3 4.5.3):
// descend towards the near child, keep the far child with its [tmin, tmax] on a fixed-size stack,
// stop when the closest hit lies before the next cell's entry. Leaves are runs of TriBlock8 with a
// box per block; the leaf test is a parameter, so the same loop serves the scalar kernel
// (kdtree_traverse.cpp) and the AVX2 kernel (kdtree_traverse_avx2.cpp), picked at run time.
#pragma once
#include "accel/kdtree.h"
#include "accel/traversal_counter.h"

namespace neumann::detail {

// Cell intervals are widened by a few ulps so rounding of the plane distances never skips a cell
// the triangle test would still hit; both children are visited in the uncertain band.
inline constexpr float k_kd_widen = 0x1p-20f;

// Block boxes are culled as the BVH culls its boxes (Ize 2013): the far distance is widened by
// 1 + 2 gamma(3), which covers the rounding of (p - o) / d.
inline constexpr float k_kd_box_scale = 1 + 2 * gamma_bound(3);
// The triangle test rounds t as well, so the closest hit so far is widened by a few ulps before it
// culls a box: a triangle whose computed t equals an inclusive tmax is still reached.
inline constexpr float k_kd_best_slack = 0x1p-17f;

/// The far end of the ray segment a leaf's block boxes are tested against: the cell's exit, or
/// the closest hit so far if that comes first.
inline float kd_box_tfar(float cell_tmax, float best) {
    const float b = best + std::abs(best) * k_kd_best_slack;
    return cell_tmax < b ? cell_tmax : b;
}

/// test_leaf(first, count, cell_tmin, cell_tmax, best, hit): tests the leaf's blocks
/// [first, first + count) whose boxes the ray enters inside the cell [cell_tmin, cell_tmax],
/// for t in [ray.tmin, best]; narrows best and fills hit on a closer hit (closest hit), or
/// returns true at the first hit (any hit). Hits outside the cell are accepted: they are as valid
/// as the ones inside. count: no counter, or one (traversal_counter.h).
template <bool AnyHit, class LeafTest, class... Counter>
bool kd_traverse(const KdTree& kd, const Ray& ray, Hit& hit, const LeafTest& test_leaf, const Counter&... count) {
    if (!ray_is_traceable(ray) || kd.nodes.empty()) return false;
    (count.boxes(1), ...);  // the root box
    const float o[3] = {ray.o.x, ray.o.y, ray.o.z}, d[3] = {ray.d.x, ray.d.y, ray.d.z};
    // 1 / +-0 = +-inf: a plane parallel to the ray then lies at +-inf (NaN when the origin lies in
    // it, which visits both sides), so the inner loop needs no zero-direction branch.
    const float inv[3] = {1.0f / d[0], 1.0f / d[1], 1.0f / d[2]};
    // Sign of d per axis: the below child is entered first unless d points down the axis.
    const uint32_t flip[3] = {std::signbit(d[0]) ? ~0u : 0u, std::signbit(d[1]) ? ~0u : 0u, std::signbit(d[2]) ? ~0u : 0u};
    // Clip the ray to the root box first: cells outside it are never entered.
    float t0 = ray.tmin, t1 = ray.tmax;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) {  // parallel slab: inside or not at all (avoids 0 * inf)
            if (o[a] < kd.bounds.lo[a] || o[a] > kd.bounds.hi[a]) return false;
            continue;
        }
        const float tn = (kd.bounds.lo[a] - o[a]) * inv[a], tf = (kd.bounds.hi[a] - o[a]) * inv[a];
        t0 = std::max(t0, std::min(tn, tf));
        t1 = std::min(t1, std::max(tn, tf));
    }
    t0 -= std::abs(t0) * k_kd_widen;
    t1 += std::abs(t1) * k_kd_widen;
    if (!(t0 <= t1)) return false;
    struct Entry {
        uint32_t node;
        float tmin, tmax;
    };
    Entry stack[k_kd_stack];
    int sp = 0;
    const KdNode* nodes = kd.nodes.data();
    uint32_t cur = 0;
    float tmin = t0, tmax = t1;
    float best = ray.tmax;
    bool found = false;
    for (;;) {
        KdNode n = nodes[cur];
        while (!n.is_leaf()) {
            (count.node(), ...);
            // The plane distance is widened to [tp_lo, tp_hi] by k_kd_widen; products with
            // positive constants keep the +-inf of a plane parallel to the ray and the NaN of one
            // holding its origin (which visits both sides). Branches, not selects: they predict
            // well for coherent rays and a branch-free step measured slower overall.
            const int a = n.axis();
            const float oa = o[a];
            const float tp = (n.split - oa) * inv[a];
            const float p1 = tp * (1 - k_kd_widen), p2 = tp * (1 + k_kd_widen);
            const float tp_lo = std::min(p1, p2), tp_hi = std::max(p1, p2);
            const uint32_t below = cur + 1, above = n.above();
            if constexpr (AnyHit) {
                // `first` holds the origin (on the plane: the side d points into); grouping
                // "plane beyond" with "plane behind" measured faster for shadow rays.
                const bool below_first = oa < n.split || (oa == n.split && d[a] <= 0);
                const uint32_t first = below_first ? below : above, second = below_first ? above : below;
                if (tp_lo > tmax || tp <= 0) {
                    // An origin exactly on the plane may touch triangles lying in it on the other side.
                    if (tp == 0) [[unlikely]] stack[sp++] = {second, tmin, tmin};
                    cur = first;
                } else if (tp_hi < tmin) {
                    cur = second;
                } else {
                    stack[sp++] = {second, tp_lo > tmin ? tp_lo : tmin, tmax};  // NaN -> tmin
                    cur = first;
                    tmax = tp_hi < tmax ? tp_hi : tmax;
                }
            } else {
                // `near` is the child the direction enters first; measured faster for closest hit.
                const uint32_t near = below ^ ((below ^ above) & flip[a]), far = below ^ above ^ near;
                if (tp_lo > tmax) {
                    cur = near;  // the plane lies beyond the cell
                } else if (tp_hi < tmin && tp != 0.0f) {
                    cur = far;  // before the cell (tp == 0: the origin lies on the plane, see both sides)
                } else {
                    // The far cell is only worth a stack entry while it may hold a closer hit.
                    const float far_tmin = tp_lo > tmin ? tp_lo : tmin;  // NaN -> tmin
                    if (far_tmin <= best) stack[sp++] = {far, far_tmin, tmax};
                    cur = near;
                    tmax = tp_hi < tmax ? tp_hi : tmax;
                }
            }
            n = nodes[cur];
        }
        (count.node(), ...);
        (count.cell(), ...);
        if (n.count() != 0 && test_leaf(n.first, n.count(), tmin, tmax, best, hit)) {
            if constexpr (AnyHit) return true;
            found = true;
        }
        // Early termination: the next cell starts beyond the closest hit found so far.
        for (;;) {
            if (sp == 0) return found;
            const Entry e = stack[--sp];
            if (AnyHit || e.tmin <= best) { cur = e.node; tmin = e.tmin; tmax = e.tmax; break; }
        }
    }
}

}  // namespace neumann::detail
