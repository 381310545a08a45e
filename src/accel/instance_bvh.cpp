// The top level of two-level acceleration (instance_bvh.h): the binned SAH builder of bvh_build.h
// run over the instances' world boxes (each box handed to it as a triangle spanning the box's
// diagonal, whose bounds are the box), one instance per leaf, flattened into binary nodes that
// hold both children's boxes, and a nearest-first traversal that calls into the prototypes.
#include "accel/instance_bvh.h"

#include <chrono>
#include <climits>
#include <cmath>
#include <stdexcept>
#include <fmt/format.h>
#include "accel/build_input.h"
#include "accel/bvh_build.h"
#include "accel/cull_bound.h"

namespace neumann {

Bounds3f transform_bounds(const Transform& xf, const Bounds3f& b) {
    Bounds3f out;
    if (b.empty()) return out;
    for (int c = 0; c < 8; ++c)
        out.extend(xf.point({c & 1 ? b.hi.x : b.lo.x, c & 2 ? b.hi.y : b.lo.y, c & 4 ? b.hi.z : b.lo.z}));
    // The corners are rounded (three products and sums per axis): widen by that bound so that no
    // ray finds the prototype in object space outside its world box.
    const Vec3f pad = gamma_bound(4) * max(abs(out.lo), abs(out.hi)) + Vec3f(1e-30f);
    out.lo = out.lo - pad;
    out.hi = out.hi + pad;
    return out;
}

namespace detail {
namespace {

struct TlasNode {
    Bounds3f box[2];
    int32_t child[2];  // >= 0: node index; < 0: ~record index (one instance per leaf); k_empty: none
};
constexpr int32_t k_empty = INT32_MIN;  // the root's second slot when there is one instance

// What traversal reads per instance: the world-to-object map and the prototype's structure.
struct InstanceRecord {
    Transform world_to_object;
    const Accel* prototype;
    uint32_t instance;  // index in the build input, reported as Hit::instance
};

struct Entry {
    int32_t node;
    float t;
};

inline float max_keep(float a, float acc) { return a > acc ? a : acc; }
inline float min_keep(float a, float acc) { return a < acc ? a : acc; }

class InstanceBvh final : public Accel {
  public:
    InstanceBvh(std::vector<std::unique_ptr<Accel>> prototypes, std::span<const InstanceInput> instances)
        : prototypes_(std::move(prototypes)) {
        const auto t0 = std::chrono::steady_clock::now();
        // Boxes as triangles (lo, hi, hi): tri_bounds of such a triangle is the box.
        std::vector<Vec3f> corners;
        std::vector<uint32_t> indices;
        for (size_t i = 0; i < instances.size(); ++i) {
            const InstanceInput& in = instances[i];
            if (in.prototype >= prototypes_.size() || !prototypes_[in.prototype]) { ++stats_.skipped_triangles; continue; }
            const Bounds3f ob = prototypes_[in.prototype]->bounds();
            const auto inv = in.object_to_world.matrix().inverse();
            const Bounds3f wb = transform_bounds(in.object_to_world, ob);
            if (ob.empty() || !inv || !is_finite(wb.lo) || !is_finite(wb.hi)) { ++stats_.skipped_triangles; continue; }
            records_.push_back({in.object_to_world.inverse(), prototypes_[in.prototype].get(), uint32_t(i)});
            const uint32_t c = uint32_t(corners.size());
            corners.push_back(wb.lo);
            corners.push_back(wb.hi);
            indices.insert(indices.end(), {c, c + 1, c + 1});
            bounds_.extend(wb);
        }
        std::vector<uint32_t> all(records_.size());
        for (size_t i = 0; i < all.size(); ++i) all[i] = uint32_t(i);
        BvhBuildOptions bo;
        bo.max_leaf_size = 1;
        const BinaryBvh tree = build_binary_bvh(TriangleInput{corners, indices}, all, bo);
        if (tree.root) {
            if (tree.root->is_leaf()) {
                // A single instance: a root whose second slot is empty.
                nodes_.push_back({{tree.root->bounds, Bounds3f{}}, {~int32_t(tree.root->prims[0]), k_empty}});
            } else {
                flatten(*tree.root);
            }
        }
        depth_ = tree.max_depth + 1;
        if (depth_ + 2 > k_stack) throw std::length_error("instance bvh deeper than its traversal stack");
        stats_.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        stats_.node_count = nodes_.size() + records_.size();
        stats_.leaf_count = records_.size();
        stats_.max_depth = depth_;
        stats_.sah_cost = tree.sah_cost;
        stats_.bytes = top_level_bytes();
        for (const auto& p : prototypes_)
            if (p) stats_.bytes += p->stats().bytes;
    }

    bool intersect(const Ray& ray, Hit& hit) const override { return traverse<false>(ray, hit, nullptr); }
    bool occluded(const Ray& ray) const override {
        Hit unused;
        return traverse<true>(ray, unused, nullptr);
    }
    bool intersect_counted(const Ray& ray, Hit& hit, TraversalCounts& c) const override { return traverse<false>(ray, hit, &c); }
    bool occluded_counted(const Ray& ray, TraversalCounts& c) const override {
        Hit unused;
        return traverse<true>(ray, unused, &c);
    }
    bool can_count() const override { return true; }
    AccelStats stats() const override { return stats_; }
    AccelStructureStats structure_stats() const override {
        AccelStructureStats s;
        s.depth_unit = "binary top-level node";
        s.build_cost_model = fmt::format("binned SAH over {} instance boxes, one instance per leaf; {} prototypes "
                                         "below, each its own structure",
                                         records_.size(), prototypes_.size());
        s.inner_nodes = nodes_.size();
        s.leaves = records_.size();
        for (const auto& p : prototypes_)
            if (p) s.references += p->structure_stats().references;
        return s;
    }
    Bounds3f bounds() const override { return bounds_; }
    const char* name() const override { return "instances"; }

    /// The top level's own bytes: nodes and instance records (the prototypes' are apart).
    size_t top_level_bytes() const { return nodes_.size() * sizeof(TlasNode) + records_.size() * sizeof(InstanceRecord); }

  private:
    static constexpr int k_stack = 256;

    int32_t flatten(const BuildNode& n) {
        const int32_t index = int32_t(nodes_.size());
        nodes_.emplace_back();
        for (int k = 0; k < 2; ++k) {
            const BuildNode& kid = *n.kid[k];
            const int32_t c = kid.is_leaf() ? ~int32_t(kid.prims[0]) : flatten(kid);
            nodes_[size_t(index)].box[k] = kid.bounds;
            nodes_[size_t(index)].child[k] = c;
        }
        return index;
    }

    // Entry distance of the ray into b, or a negative-infinity-free miss (returns false).
    static bool slab(const Bounds3f& b, const Ray& ray, const Vec3f& inv, float tmax, float& t_enter) {
        float tn = ray.tmin, tf = widened_tmax(tmax);
        for (int a = 0; a < 3; ++a) {
            const float t0 = (b.lo[a] - ray.o[a]) * inv[a], t1 = (b.hi[a] - ray.o[a]) * inv[a];
            const bool flip = std::signbit(ray.d[a]);
            tn = max_keep(flip ? t1 : t0, tn);
            tf = min_keep(flip ? t0 : t1, tf);
        }
        t_enter = tn;
        return tn <= tf * k_tfar_scale;
    }

    template <bool AnyHit>
    bool traverse(const Ray& ray, Hit& hit, TraversalCounts* counts) const {
        if (!ray_is_traceable(ray) || nodes_.empty()) return false;
        const Vec3f inv{1.0f / ray.d.x, 1.0f / ray.d.y, 1.0f / ray.d.z};
        float tmax = ray.tmax;
        bool found = false;
        Entry stack[k_stack];
        int sp = 0;
        int32_t cur = 0;
        for (;;) {
            if (cur >= 0) {
                const TlasNode& n = nodes_[size_t(cur)];
                if (counts) { ++counts->nodes; counts->boxes += 2; }
                float t0, t1;
                const bool h0 = slab(n.box[0], ray, inv, tmax, t0);
                const bool h1 = n.child[1] != k_empty && slab(n.box[1], ray, inv, tmax, t1);
                if (h0 && h1) {
                    const bool near0 = t0 <= t1;
                    stack[sp++] = near0 ? Entry{n.child[1], t1} : Entry{n.child[0], t0};
                    cur = near0 ? n.child[0] : n.child[1];
                    continue;
                }
                if (h0 || h1) { cur = h0 ? n.child[0] : n.child[1]; continue; }
            } else {
                const InstanceRecord& r = records_[size_t(~cur)];
                if (counts) ++counts->nodes;
                // Object-space ray: the same t on both sides because d is not renormalised.
                Ray local;
                local.o = r.world_to_object.point(ray.o);
                local.d = r.world_to_object.vector(ray.d);
                local.tmin = ray.tmin;
                local.tmax = tmax;
                if constexpr (AnyHit) {
                    if (counts ? r.prototype->occluded_counted(local, *counts) : r.prototype->occluded(local)) return true;
                } else {
                    Hit h;
                    if (counts ? r.prototype->intersect_counted(local, h, *counts) : r.prototype->intersect(local, h)) {
                        if (h.t <= tmax) {
                            hit = h;
                            hit.instance = r.instance;
                            tmax = h.t;
                            found = true;
                        }
                    }
                }
            }
            for (;;) {
                if (sp == 0) return found;
                const Entry e = stack[--sp];
                if (AnyHit || e.t <= cull_bound(tmax)) { cur = e.node; break; }
            }
        }
    }

    std::vector<std::unique_ptr<Accel>> prototypes_;
    std::vector<InstanceRecord> records_;
    std::vector<TlasNode> nodes_;
    int depth_ = 0;
    Bounds3f bounds_;
    AccelStats stats_;
};

}  // namespace
}  // namespace detail

namespace detail {
std::unique_ptr<Accel> build_embree_instances(std::span<const TriangleInput> prototypes, std::span<const InstanceInput> instances);
}

std::unique_ptr<Accel> build_embree_instances(std::span<const TriangleInput> prototypes, std::span<const InstanceInput> instances) {
#if defined(NEU_HAVE_EMBREE)
    return detail::build_embree_instances(prototypes, instances);
#else
    (void)prototypes;
    (void)instances;
    return nullptr;
#endif
}

std::unique_ptr<Accel> build_instance_bvh(std::vector<std::unique_ptr<Accel>> prototypes,
                                          std::span<const InstanceInput> instances, const AccelOptions&) {
    return std::make_unique<detail::InstanceBvh>(std::move(prototypes), instances);
}

}  // namespace neumann
