// Binned SAH build with optional spatial splits (SBVH). Each node owns its reference list; the
// object split partitions it, the spatial split clips straddling triangles against the plane and
// keeps a reference whole on one side when that is cheaper ("reference unsplitting", Stich et al.
// 2009, section 4.4). Binning is a reduction over fixed chunks and recursion forks above a size
// threshold, so the tree is the same for any thread count.
#include "accel/bvh_build.h"

#include <algorithm>
#include <cfloat>
#include "accel/build_input.h"
#include "accel/clip.h"
#include "accel/tri_block.h"
#include "core/parallel.h"

namespace neumann::detail {
namespace {

constexpr int k_object_bins = 32;
constexpr int k_spatial_bins = 32;
constexpr size_t k_parallel_build = 4096;    // smaller subtrees are built by one task
constexpr size_t k_bin_chunk = 16384;        // references per binning task
constexpr int k_max_spatial_depth = 48;

struct Ref {
    Bounds3f b;
    uint32_t prim;
};

struct Split {
    float cost = infinity;
    int axis = -1;
    int index = 0;  // bin boundary: left side holds bins [0, index)
    bool spatial = false;
    Bounds3f left, right;
    uint32_t n_left = 0, n_right = 0;
    Vec3f map_lo, map_scale;  // centroid -> bin map of an object split
};

struct ObjectBins {
    Bounds3f b[3][k_object_bins];
    uint32_t n[3][k_object_bins] = {};
    void merge(const ObjectBins& o) {
        for (int a = 0; a < 3; ++a)
            for (int i = 0; i < k_object_bins; ++i) { b[a][i].extend(o.b[a][i]); n[a][i] += o.n[a][i]; }
    }
};

struct SpatialBins {
    Bounds3f b[k_spatial_bins];
    uint32_t enter[k_spatial_bins] = {}, exit[k_spatial_bins] = {};
    void merge(const SpatialBins& o) {
        for (int i = 0; i < k_spatial_bins; ++i) { b[i].extend(o.b[i]); enter[i] += o.enter[i]; exit[i] += o.exit[i]; }
    }
};

/// Reduction over fixed chunks of [0, n): the chunking, hence the result, ignores the thread count.
template <class Acc, class Fn>
Acc chunked_reduce(size_t n, Fn&& fn) {
    const size_t chunks = (n + k_bin_chunk - 1) / k_bin_chunk;
    if (chunks <= 1) {
        Acc acc;
        fn(size_t(0), n, acc);
        return acc;
    }
    std::vector<Acc> part(chunks);
    parallel_for(0, int64_t(chunks), [&](int64_t c) {
        fn(size_t(c) * k_bin_chunk, std::min(n, size_t(c + 1) * k_bin_chunk), part[size_t(c)]);
    });
    for (size_t c = 1; c < chunks; ++c) part[0].merge(part[c]);
    return std::move(part[0]);
}

class Builder {
  public:
    Builder(const TriangleInput& in, const BvhBuildOptions& opt, float root_area)
        : in_(in), opt_(opt), root_area_(root_area) {}

    std::unique_ptr<BuildNode> build(std::vector<Ref>&& refs, const Bounds3f& bounds, int depth, double budget,
                                     int& max_depth) const {
        auto node = std::make_unique<BuildNode>();
        node->bounds = bounds;
        max_depth = std::max(max_depth, depth);
        const size_t n = refs.size();
        if (n <= 1) return make_leaf(std::move(node), refs);

        Split best = find_object_split(refs, bounds);
        if (opt_.spatial_splits && depth < k_max_spatial_depth && budget >= 1 && best.axis >= 0) {
            const Bounds3f overlap = Bounds3f::intersection(best.left, best.right);
            if (!overlap.empty() && overlap.surface_area() > opt_.spatial_alpha * root_area_) {
                Split s = find_spatial_split(refs, bounds);
                if (s.cost < best.cost) best = s;
            }
        }
        const float leaf = leaf_cost(n);
        if (int(n) <= opt_.max_leaf_size && !(best.cost < leaf)) return make_leaf(std::move(node), refs);

        std::vector<Ref> left, right;
        bool done = false;
        if (best.spatial) done = spatial_partition(refs, bounds, best, left, right);
        if (!done && best.axis >= 0 && !best.spatial) done = object_partition(refs, best, left, right);
        if (!done && best.spatial) {  // spatial split degenerated: fall back to the best object split
            best = find_object_split(refs, bounds);
            if (best.axis >= 0) done = object_partition(refs, best, left, right);
        }
        if (!done) {
            // Centroids coincide (e.g. stacked copies of one triangle): halve the list by position.
            if (int(n) <= opt_.max_leaf_size) return make_leaf(std::move(node), refs);
            left.assign(refs.begin(), refs.begin() + ptrdiff_t(n / 2));
            right.assign(refs.begin() + ptrdiff_t(n / 2), refs.end());
        }
        const double dup = double(left.size() + right.size()) - double(n);
        const double rest = std::max(0.0, budget - dup);
        const double budget_left = rest * double(left.size()) / double(left.size() + right.size());
        const double budget_right = rest - budget_left;
        std::vector<Ref>().swap(refs);
        const Bounds3f bl = bounds_of(left), br = bounds_of(right);
        int depth_l = depth, depth_r = depth;
        auto build_left = [&] { node->kid[0] = build(std::move(left), bl, depth + 1, budget_left, depth_l); };
        auto build_right = [&] { node->kid[1] = build(std::move(right), br, depth + 1, budget_right, depth_r); };
        if (n >= k_parallel_build) {
            parallel_invoke(build_left, build_right);
        } else {
            build_left();
            build_right();
        }
        max_depth = std::max({max_depth, depth_l, depth_r});
        return node;
    }

  private:
    float leaf_cost(size_t n) const { return opt_.block_cost * float(blocks_for(n)); }

    static std::unique_ptr<BuildNode> make_leaf(std::unique_ptr<BuildNode> node, const std::vector<Ref>& refs) {
        node->prims.reserve(refs.size());
        for (const Ref& r : refs) node->prims.push_back(r.prim);
        return node;
    }

    static Bounds3f bounds_of(const std::vector<Ref>& refs) {
        Bounds3f b;
        for (const Ref& r : refs) b.extend(r.b);
        return b;
    }

    // --- object splits: bin centroids, sweep the 31 boundaries per axis (SAH, leaf costs in blocks)
    struct CentroidMap {
        Vec3f lo, scale;  // bin = (c - lo) * scale, clamped; scale 0 on flat axes
        int bin(const Ref& r, int a) const {
            const float c = (r.b.lo[a] + r.b.hi[a]) * 0.5f;
            return std::min(k_object_bins - 1, std::max(0, int((c - lo[a]) * scale[a])));
        }
    };

    Split find_object_split(const std::vector<Ref>& refs, const Bounds3f& bounds) const {
        Bounds3f cb;
        for (const Ref& r : refs) cb.extend((r.b.lo + r.b.hi) * 0.5f);
        CentroidMap map{cb.lo, Vec3f(0.0f)};
        for (int a = 0; a < 3; ++a) {
            const float ext = cb.hi[a] - cb.lo[a];
            map.scale[a] = ext > 0 ? float(k_object_bins) * (1 - FLT_EPSILON) / ext : 0.0f;
        }
        const ObjectBins bins = chunked_reduce<ObjectBins>(refs.size(), [&](size_t b, size_t e, ObjectBins& acc) {
            for (size_t i = b; i < e; ++i)
                for (int a = 0; a < 3; ++a) {
                    const int k = map.bin(refs[i], a);
                    acc.b[a][k].extend(refs[i].b);
                    ++acc.n[a][k];
                }
        });
        Split best;
        const float inv_area = 1.0f / std::max(bounds.surface_area(), FLT_MIN);
        for (int a = 0; a < 3; ++a) {
            if (map.scale[a] == 0) continue;
            float right_area[k_object_bins];
            uint32_t right_n[k_object_bins];
            Bounds3f right_b[k_object_bins];
            Bounds3f acc;
            uint32_t cnt = 0;
            for (int i = k_object_bins - 1; i > 0; --i) {
                acc.extend(bins.b[a][i]);
                cnt += bins.n[a][i];
                right_area[i] = acc.surface_area();
                right_n[i] = cnt;
                right_b[i] = acc;
            }
            acc = Bounds3f();
            cnt = 0;
            for (int i = 1; i < k_object_bins; ++i) {
                acc.extend(bins.b[a][i - 1]);
                cnt += bins.n[a][i - 1];
                if (cnt == 0 || right_n[i] == 0) continue;
                const float cost = opt_.traversal_cost +
                                   (acc.surface_area() * leaf_cost(cnt) + right_area[i] * leaf_cost(right_n[i])) * inv_area;
                if (cost < best.cost) {
                    best.cost = cost; best.axis = a; best.index = i; best.spatial = false;
                    best.left = acc; best.right = right_b[i]; best.n_left = cnt; best.n_right = right_n[i];
                }
            }
        }
        best.map_lo = map.lo;
        best.map_scale = map.scale;
        return best;
    }

    bool object_partition(std::vector<Ref>& refs, const Split& s, std::vector<Ref>& left, std::vector<Ref>& right) const {
        const CentroidMap map{s.map_lo, s.map_scale};  // the binning's own map, so counts match
        left.reserve(s.n_left);
        right.reserve(s.n_right);
        for (const Ref& r : refs) (map.bin(r, s.axis) < s.index ? left : right).push_back(r);
        return !left.empty() && !right.empty();
    }

    // --- spatial splits: chop every reference into the bins it straddles (Stich et al., section 4.3)
    void split_ref(const Ref& r, int axis, float pos, Bounds3f& l, Bounds3f& rb) const {
        Vec3f v[3];
        for (int k = 0; k < 3; ++k) v[k] = tri_vertex(in_, r.prim, k);
        split_triangle_bounds(v, r.b, axis, pos, l, rb);
    }

    struct PlaneMap {
        float lo = 0, extent = 0, scale = 0;
        int bin(float x) const { return std::min(k_spatial_bins - 1, std::max(0, int((x - lo) * scale))); }
        float plane(int i) const { return lo + extent * (float(i) / float(k_spatial_bins)); }
    };

    Split find_spatial_split(const std::vector<Ref>& refs, const Bounds3f& bounds) const {
        Split best;
        const float inv_area = 1.0f / std::max(bounds.surface_area(), FLT_MIN);
        for (int a = 0; a < 3; ++a) {
            PlaneMap pm{bounds.lo[a], bounds.hi[a] - bounds.lo[a], 0};
            if (!(pm.extent > 0)) continue;
            pm.scale = float(k_spatial_bins) * (1 - FLT_EPSILON) / pm.extent;
            const SpatialBins bins = chunked_reduce<SpatialBins>(refs.size(), [&](size_t b, size_t e, SpatialBins& acc) {
                for (size_t i = b; i < e; ++i) {
                    const Ref& r = refs[i];
                    const int first = pm.bin(r.b.lo[a]), last = pm.bin(r.b.hi[a]);
                    Bounds3f cur = r.b;
                    for (int k = first; k < last; ++k) {
                        Bounds3f l, rr;
                        split_ref(Ref{cur, r.prim}, a, pm.plane(k + 1), l, rr);
                        acc.b[k].extend(l);
                        cur = rr;
                    }
                    acc.b[last].extend(cur);
                    ++acc.enter[first];
                    ++acc.exit[last];
                }
            });
            Bounds3f right_b[k_spatial_bins];
            uint32_t right_n[k_spatial_bins];
            Bounds3f acc;
            uint32_t cnt = 0;
            for (int i = k_spatial_bins - 1; i > 0; --i) {
                acc.extend(bins.b[i]);
                cnt += bins.exit[i];
                right_b[i] = acc;
                right_n[i] = cnt;
            }
            acc = Bounds3f();
            cnt = 0;
            for (int i = 1; i < k_spatial_bins; ++i) {
                acc.extend(bins.b[i - 1]);
                cnt += bins.enter[i - 1];
                if (cnt == 0 || right_n[i] == 0) continue;
                const float cost = opt_.traversal_cost + (acc.surface_area() * leaf_cost(cnt) +
                                                          right_b[i].surface_area() * leaf_cost(right_n[i])) * inv_area;
                if (cost < best.cost) {
                    best.cost = cost; best.axis = a; best.index = i; best.spatial = true;
                    best.left = acc; best.right = right_b[i]; best.n_left = cnt; best.n_right = right_n[i];
                }
            }
        }
        return best;
    }

    bool spatial_partition(const std::vector<Ref>& refs, const Bounds3f& bounds, const Split& s, std::vector<Ref>& left,
                           std::vector<Ref>& right) const {
        const int a = s.axis;
        const PlaneMap pm{bounds.lo[a], bounds.hi[a] - bounds.lo[a], 0};
        const float pos = pm.plane(s.index);
        const float al = s.left.surface_area(), ar = s.right.surface_area();
        const float nl = float(s.n_left), nr = float(s.n_right);
        left.reserve(s.n_left);
        right.reserve(s.n_right);
        for (const Ref& r : refs) {
            if (r.b.hi[a] <= pos) { left.push_back(r); continue; }
            if (r.b.lo[a] >= pos) { right.push_back(r); continue; }
            // Straddles: split, or keep whole on the side where that costs less (unsplitting).
            const float c_split = al * nl + ar * nr;
            const float c_left = Bounds3f::merge(s.left, r.b).surface_area() * nl + ar * (nr - 1);
            const float c_right = al * (nl - 1) + Bounds3f::merge(s.right, r.b).surface_area() * nr;
            if (c_left < c_split && c_left <= c_right) { left.push_back(r); continue; }
            if (c_right < c_split) { right.push_back(r); continue; }
            Bounds3f lb, rb;
            split_ref(r, a, pos, lb, rb);
            if (!lb.empty()) left.push_back({lb, r.prim});
            if (!rb.empty()) right.push_back({rb, r.prim});
        }
        return !left.empty() && !right.empty();
    }

    const TriangleInput& in_;
    BvhBuildOptions opt_;
    float root_area_;
};

void tree_cost(const BuildNode& n, double root_area, double& cost, size_t& refs) {
    const double rel = sah_relative(n.bounds.surface_area(), root_area);
    if (n.is_leaf()) {
        cost += rel * double(n.prims.size());
        refs += n.prims.size();
        return;
    }
    cost += rel;
    tree_cost(*n.kid[0], root_area, cost, refs);
    tree_cost(*n.kid[1], root_area, cost, refs);
}

}  // namespace

BinaryBvh build_binary_bvh(const TriangleInput& in, std::span<const uint32_t> prims, const BvhBuildOptions& options) {
    BinaryBvh out;
    if (prims.empty()) return out;
    std::vector<Ref> refs(prims.size());
    parallel_for(0, int64_t(prims.size()), [&](int64_t i) {
        refs[size_t(i)] = {tri_bounds(in, prims[size_t(i)]), prims[size_t(i)]};
    }, 4096);
    Bounds3f root;
    for (const Ref& r : refs) root.extend(r.b);
    const Builder builder(in, options, root.surface_area());
    const double budget = options.spatial_splits ? double(options.duplication_budget) * double(prims.size()) : 0.0;
    out.root = builder.build(std::move(refs), root, 0, budget, out.max_depth);
    tree_cost(*out.root, out.root->bounds.surface_area(), out.sah_cost, out.references);
    return out;
}

}  // namespace neumann::detail
