// O(N log N) SAH kD-tree build (Wald and Havran 2006, section 4.3). Each node keeps, per axis, its
// events (start, planar, end of every reference's box) sorted by (position, type), so one sweep
// finds the best plane. After the split the left-only and right-only events are filtered from
// the parent lists in order, the straddling references are clipped to each side, their few new
// events sorted and merged in: no node ever sorts its whole list again.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <fmt/format.h>
#include "accel/clip.h"
#include "accel/cpu_features.h"
#include "accel/kdtree.h"
#include "core/parallel.h"

namespace neumann::detail {
namespace {

// Cost model in units of one inner-node step. A leaf is tested a block of eight triangles at a
// time, so its cost is k_block_cost per started block. Traversal first tests the blocks' boxes
// (eight per AVX2 pass) and runs the triangle test only on the blocks the ray enters, so a block
// costs about a tenth of a kD step (a dependent load and a data-dependent branch): 0.08 was the
// best of 0.05..0.35 on the bunny, dragon and Sponza rays (docs/accel.md).
constexpr float k_traversal_cost = 1.0f;
constexpr float k_block_cost = 0.08f;
constexpr float k_empty_bonus = 0.8f;      // lambda of eq. 4: cutting off empty space is cheaper
constexpr size_t k_parallel_kd_build = 8192;  // subtrees at least this large are built as tasks
constexpr size_t k_parallel_axes = 32768;  // nodes at least this large sweep/filter the 3 axes as tasks

inline float leaf_blocks(size_t n) { return float((n + k_block_width - 1) / k_block_width); }

enum EventType : uint32_t { End = 0, Planar = 1, Start = 2 };  // sort order at equal positions
constexpr uint32_t k_ref_mask = (1u << 30) - 1;

// 8 bytes: position and (type << 30 | reference), so (pos, key) is the total order
// (position, type, reference) that makes every sort deterministic.
struct Event {
    float pos;
    uint32_t key;
    uint32_t ref() const { return key & k_ref_mask; }
    uint32_t type() const { return key >> 30; }
};
inline bool ordered(const Event& a, const Event& b) { return a.pos < b.pos || (a.pos == b.pos && a.key < b.key); }

struct KdRef {
    Bounds3f b;
    uint32_t prim;
};

struct Node {
    Bounds3f voxel;
    int axis = -1;
    float split = 0;
    std::unique_ptr<Node> kid[2];
    std::vector<uint32_t> prims;
};

struct Plane {
    float cost = infinity;
    int axis = -1;
    float pos = 0;
    bool planar_left = true;
};

using EventLists = std::vector<Event>[3];

void add_events(const KdRef& r, uint32_t index, int axis, std::vector<Event>& out) {
    if (r.b.lo[axis] == r.b.hi[axis]) {
        out.push_back({r.b.lo[axis], (Planar << 30) | index});
    } else {
        out.push_back({r.b.lo[axis], (Start << 30) | index});
        out.push_back({r.b.hi[axis], (End << 30) | index});
    }
}

/// Merges the sorted `extra` into the sorted `v` in place, from the back (no scratch buffer).
void merge_into(std::vector<Event>& v, const std::vector<Event>& extra) {
    size_t i = v.size(), j = extra.size(), w = i + j;
    v.resize(w);
    while (j > 0) {
        if (i > 0 && ordered(extra[j - 1], v[i - 1])) v[--w] = v[--i];
        else v[--w] = extra[--j];
    }
}

/// Best plane on one axis: one sweep over the sorted events counting N_left, N_planar, N_right
/// (paper, Algorithm 2); SAH of eqs. 2-4 with the planar references on the cheaper side.
Plane sweep_axis(const std::vector<Event>& e, const Bounds3f& v, int axis, size_t n) {
    Plane best;
    if (!(v.hi[axis] > v.lo[axis])) return best;
    const Vec3f ext = v.diagonal();
    const int b = (axis + 1) % 3, c = (axis + 2) % 3;
    const float cap = ext[b] * ext[c], ring = ext[b] + ext[c];
    const float inv_area = 1.0f / (cap + ext[axis] * ring);  // half areas throughout
    const float lo = v.lo[axis], hi = v.hi[axis];
    auto consider = [&](float pos, size_t nl, size_t np, size_t nr) {
        if (!(pos > lo && pos < hi)) return;  // planes on the boundary cut nothing
        const float pl = (cap + (pos - lo) * ring) * inv_area, pr = (cap + (hi - pos) * ring) * inv_area;
        auto cost = [&](size_t l, size_t r) {
            const float lambda = (l == 0 || r == 0) ? k_empty_bonus : 1.0f;
            return lambda * (k_traversal_cost + k_block_cost * (pl * leaf_blocks(l) + pr * leaf_blocks(r)));
        };
        const float c_left = cost(nl + np, nr), c_right = cost(nl, np + nr);
        if (c_left < best.cost) best = {c_left, axis, pos, true};
        if (c_right < best.cost) best = {c_right, axis, pos, false};
    };
    size_t nl = 0, nr = n;
    for (size_t i = 0; i < e.size();) {
        const float pos = e[i].pos;
        size_t ends = 0, planars = 0, starts = 0;
        while (i < e.size() && e[i].pos == pos && e[i].type() == End) { ++ends; ++i; }
        while (i < e.size() && e[i].pos == pos && e[i].type() == Planar) { ++planars; ++i; }
        while (i < e.size() && e[i].pos == pos && e[i].type() == Start) { ++starts; ++i; }
        nr -= planars + ends;
        consider(pos, nl, planars, nr);
        nl += starts + planars;
    }
    return best;
}

class KdBuilder {
  public:
    KdBuilder(const TriangleInput& in, int max_depth) : in_(in), max_depth_(max_depth) {}

    std::unique_ptr<Node> build(std::vector<KdRef>&& refs, EventLists&& events, const Bounds3f& voxel, int depth,
                                int& depth_out) const {
        auto node = std::make_unique<Node>();
        node->voxel = voxel;
        depth_out = std::max(depth_out, depth);
        const size_t n = refs.size();
        const bool wide = n >= k_parallel_axes;
        Plane p;
        if (depth < max_depth_ && n >= 1 && voxel.surface_area() > 0) {
            Plane per_axis[3];
            auto sweep = [&](int64_t a) { per_axis[a] = sweep_axis(events[a], voxel, int(a), n); };
            if (wide) parallel_for(0, 3, sweep);
            else for (int a = 0; a < 3; ++a) sweep(a);
            for (const Plane& q : per_axis)  // axis order and strict < as in one serial sweep
                if (q.cost < p.cost) p = q;
        }
        if (p.axis < 0 || !(p.cost < k_block_cost * leaf_blocks(n))) {
            node->prims.reserve(n);
            for (const KdRef& r : refs) node->prims.push_back(r.prim);
            return node;
        }
        node->axis = p.axis;
        node->split = p.pos;

        // Classify with one pass over the chosen axis' events (paper, Algorithm 4). map[i] holds
        // the side in its top two bits and the reference's index in that side's list.
        constexpr uint32_t both = 0, left_only = 1u << 30, right_only = 2u << 30, side_mask = 3u << 30;
        std::vector<uint32_t> map(n, both);
        for (const Event& e : events[p.axis]) {
            const uint32_t t = e.type();
            if (t == End && e.pos <= p.pos) map[e.ref()] = left_only;
            else if (t == Start && e.pos >= p.pos) map[e.ref()] = right_only;
            else if (t == Planar) map[e.ref()] = (e.pos < p.pos || (e.pos == p.pos && p.planar_left)) ? left_only : right_only;
        }
        Bounds3f vl = voxel, vr = voxel;
        vl.hi[p.axis] = p.pos;
        vr.lo[p.axis] = p.pos;

        // New reference lists: one-sided references first, then the straddlers clipped to their
        // side's part of the triangle.
        std::vector<KdRef> left, right;
        for (size_t i = 0; i < n; ++i) {
            if (map[i] == left_only) { map[i] |= uint32_t(left.size()); left.push_back(refs[i]); }
            else if (map[i] == right_only) { map[i] |= uint32_t(right.size()); right.push_back(refs[i]); }
        }
        const uint32_t n_left_only = uint32_t(left.size()), n_right_only = uint32_t(right.size());
        for (size_t i = 0; i < n; ++i) {
            if (map[i] != both) continue;
            Vec3f v[3];
            for (int k = 0; k < 3; ++k) v[k] = tri_vertex(in_, refs[i].prim, k);
            Bounds3f bl, br;
            split_triangle_bounds(v, refs[i].b, p.axis, p.pos, bl, br);
            bl = Bounds3f::intersection(bl, vl);
            br = Bounds3f::intersection(br, vr);
            if (!bl.empty()) left.push_back({bl, refs[i].prim});
            if (!br.empty()) right.push_back({br, refs[i].prim});
        }
        std::vector<KdRef>().swap(refs);
        if (left.size() > k_ref_mask || right.size() > k_ref_mask) throw std::length_error("kd-tree node too large");

        EventLists ev_l, ev_r;
        auto split_axis = [&](int64_t a64) {
            const int a = int(a64);
            ev_l[a].reserve(2 * left.size());
            ev_r[a].reserve(2 * right.size());
            for (const Event& e : events[a]) {
                const uint32_t m = map[e.ref()], side = m & side_mask;
                if (side == left_only) ev_l[a].push_back({e.pos, (e.key & ~k_ref_mask) | (m & k_ref_mask)});
                else if (side == right_only) ev_r[a].push_back({e.pos, (e.key & ~k_ref_mask) | (m & k_ref_mask)});
            }
            std::vector<Event>().swap(events[a]);
            std::vector<Event> extra;
            for (uint32_t i = n_left_only; i < left.size(); ++i) add_events(left[i], i, a, extra);
            std::sort(extra.begin(), extra.end(), ordered);
            merge_into(ev_l[a], extra);
            extra.clear();
            for (uint32_t i = n_right_only; i < right.size(); ++i) add_events(right[i], i, a, extra);
            std::sort(extra.begin(), extra.end(), ordered);
            merge_into(ev_r[a], extra);
        };
        if (wide) parallel_for(0, 3, split_axis);
        else for (int a = 0; a < 3; ++a) split_axis(a);
        std::vector<uint32_t>().swap(map);

        int dl = depth, dr = depth;
        auto build_l = [&] { node->kid[0] = build(std::move(left), std::move(ev_l), vl, depth + 1, dl); };
        auto build_r = [&] { node->kid[1] = build(std::move(right), std::move(ev_r), vr, depth + 1, dr); };
        if (n >= k_parallel_kd_build) parallel_invoke(build_l, build_r);
        else { build_l(); build_r(); }
        depth_out = std::max({depth_out, dl, dr});
        return node;
    }

  private:
    const TriangleInput& in_;
    int max_depth_;
};

struct FlattenStats {
    double sah = 0;
    size_t leaves = 0;
};

/// Orders a leaf's triangles so that each run of eight is spatially coherent: median splits of the
/// centroids along their widest axis, at multiples of eight so every block but the last is full.
void order_for_blocks(const TriangleInput& in, uint32_t* prims, size_t n) {
    if (n <= size_t(k_block_width)) return;
    Bounds3f c;
    for (size_t i = 0; i < n; ++i) c.extend(tri_bounds(in, prims[i]).center());
    const int axis = c.max_extent();
    const size_t blocks = (n + k_block_width - 1) / k_block_width;
    const size_t mid = (blocks + 1) / 2 * k_block_width;
    // Ties broken by triangle index: the order, and so the tree, does not depend on the library's sort.
    std::nth_element(prims, prims + mid, prims + n, [&](uint32_t a, uint32_t b) {
        const float ca = tri_bounds(in, a).center()[axis], cb = tri_bounds(in, b).center()[axis];
        return ca < cb || (ca == cb && a < b);
    });
    order_for_blocks(in, prims, mid);
    order_for_blocks(in, prims + mid, n - mid);
}

void flatten(const Node& n, const TriangleInput& in, KdTree& out, double root_area, FlattenStats& st) {
    const uint32_t index = uint32_t(out.nodes.size());
    out.nodes.push_back({});
    const double rel = sah_relative(n.voxel.surface_area(), root_area);
    if (n.axis < 0) {
        std::vector<uint32_t> prims = n.prims;
        order_for_blocks(in, prims.data(), prims.size());
        const uint32_t first = prims.empty() ? 0 : append_blocks(out.blocks, in, prims.data(), prims.size());
        for (size_t base = 0; base < prims.size(); base += k_block_width) {
            Bounds3f box;
            for (size_t i = base; i < std::min(prims.size(), base + k_block_width); ++i) box.extend(tri_bounds(in, prims[i]));
            for (int a = 0; a < 3; ++a) {
                out.box_lo[a].push_back(box.lo[a]);
                out.box_hi[a].push_back(box.hi[a]);
            }
        }
        out.nodes[index].first = first;
        out.nodes[index].bits = (uint32_t(blocks_for(n.prims.size())) << 2) | 3u;
        st.sah += rel * double(n.prims.size());
        ++st.leaves;
        return;
    }
    st.sah += rel;
    out.nodes[index].split = n.split;
    flatten(*n.kid[0], in, out, root_area, st);
    out.nodes[index].bits = (uint32_t(out.nodes.size()) << 2) | uint32_t(n.axis);
    flatten(*n.kid[1], in, out, root_area, st);
}

class KdAccel final : public Accel {
  public:
    explicit KdAccel(const TriangleInput& in) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::vector<uint32_t> prims = usable_triangles(in, stats_.skipped_triangles);
        if (prims.size() > k_ref_mask) throw std::length_error("kd-tree: too many triangles");
        std::vector<KdRef> refs(prims.size());
        Bounds3f root;
        for (size_t i = 0; i < prims.size(); ++i) {
            refs[i] = {tri_bounds(in, prims[i]), prims[i]};
            root.extend(refs[i].b);
        }
        kd_.bounds = root;
        if (!refs.empty()) {
            EventLists events;
            parallel_for(0, 3, [&](int64_t a) {
                events[a].reserve(2 * refs.size());
                for (uint32_t i = 0; i < refs.size(); ++i) add_events(refs[i], i, int(a), events[a]);
                std::sort(events[a].begin(), events[a].end(), ordered);
            });
            // Depth limit of pbrt-v3 (8 + 1.3 log2 N), capped by the traversal stack.
            const int max_depth = std::min(k_kd_stack - 8, int(std::lround(8 + 1.3 * std::log2(double(refs.size())))));
            const KdBuilder builder(in, max_depth);
            int depth = 0;
            auto tree = builder.build(std::move(refs), std::move(events), root, 0, depth);
            FlattenStats st;
            flatten(*tree, in, kd_, root.surface_area(), st);
            stats_.sah_cost = st.sah;
            stats_.leaf_count = st.leaves;
            kd_.depth = depth;
        }
        kd_.nodes.shrink_to_fit();
        kd_.blocks.shrink_to_fit();
        for (int a = 0; a < 3; ++a) {  // padding for the eight-wide loads past a leaf's last block
            kd_.box_lo[a].resize(kd_.blocks.size() + k_block_width, infinity);
            kd_.box_hi[a].resize(kd_.blocks.size() + k_block_width, -infinity);
            kd_.box_lo[a].shrink_to_fit();
            kd_.box_hi[a].shrink_to_fit();
        }
        const bool avx2 = simd_level() >= SimdLevel::Avx2;  // no AVX-512 kD-tree kernel
        intersect_ = avx2 ? &kd_intersect_avx2 : &kd_intersect_scalar;
        occluded_ = avx2 ? &kd_occluded_avx2 : &kd_occluded_scalar;
        intersect_counted_ = avx2 ? &kd_intersect_avx2_counted : &kd_intersect_scalar_counted;
        occluded_counted_ = avx2 ? &kd_occluded_avx2_counted : &kd_occluded_scalar_counted;
        stats_.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        stats_.node_count = kd_.nodes.size();
        stats_.bytes = kd_.nodes.size() * sizeof(KdNode) + kd_.blocks.size() * sizeof(TriBlock8) +
                       6 * kd_.box_lo[0].size() * sizeof(float);
        stats_.max_depth = kd_.depth;
    }

    bool intersect(const Ray& ray, Hit& hit) const override { return intersect_(kd_, ray, hit); }
    bool occluded(const Ray& ray) const override { return occluded_(kd_, ray); }
    bool intersect_counted(const Ray& ray, Hit& hit, TraversalCounts& c) const override {
        return intersect_counted_(kd_, ray, hit, c);
    }
    bool occluded_counted(const Ray& ray, TraversalCounts& c) const override { return occluded_counted_(kd_, ray, c); }
    bool can_count() const override { return true; }
    AccelStats stats() const override { return stats_; }
    AccelStructureStats structure_stats() const override {
        AccelStructureStats s;
        s.depth_unit = "kD split";
        s.build_cost_model = fmt::format(
            "SAH with traversal {:g}, {:g} per started block of 8 triangles, empty-space bonus {:g}; depth limit "
            "8 + 1.3 log2 N",
            k_traversal_cost, k_block_cost, k_empty_bonus);
        if (kd_.nodes.empty()) return s;
        auto bump = [](std::vector<uint64_t>& v, size_t i) {
            if (v.size() <= i) v.resize(i + 1, 0);
            ++v[i];
        };
        std::vector<std::pair<uint32_t, int>> todo{{0u, 0}};
        while (!todo.empty()) {
            const auto [index, depth] = todo.back();
            todo.pop_back();
            const KdNode& n = kd_.nodes[index];
            if (!n.is_leaf()) {
                ++s.inner_nodes;
                todo.push_back({n.above(), depth + 1});
                todo.push_back({index + 1, depth + 1});
                continue;
            }
            uint64_t tris = 0;
            for (uint32_t b = 0; b < n.count(); ++b)
                for (int lane = 0; lane < k_block_width; ++lane) tris += kd_.blocks[n.first + b].prim[lane] != invalid_prim;
            ++s.leaves;
            s.empty_leaves += tris == 0;
            s.references += tris;
            bump(s.leaves_at_depth, size_t(depth));
            bump(s.leaves_of_size, size_t(tris));
        }
        return s;
    }
    Bounds3f bounds() const override { return kd_.bounds; }
    const char* name() const override { return "kdtree"; }

  private:
    KdTree kd_;
    bool (*intersect_)(const KdTree&, const Ray&, Hit&) = nullptr;
    bool (*occluded_)(const KdTree&, const Ray&) = nullptr;
    bool (*intersect_counted_)(const KdTree&, const Ray&, Hit&, TraversalCounts&) = nullptr;
    bool (*occluded_counted_)(const KdTree&, const Ray&, TraversalCounts&) = nullptr;
    AccelStats stats_;
};

}  // namespace

std::unique_ptr<Accel> build_kdtree(const TriangleInput& input, const AccelOptions&) {
    return std::make_unique<KdAccel>(input);
}

}  // namespace neumann::detail
