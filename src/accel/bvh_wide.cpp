// Collapse of the binary build tree into 8-wide nodes, chosen by the SAH over all the ways to do it
// (dynamic programming, see Collapser). Nodes and leaf blocks are laid out depth first, in
// traversal order.
#include "accel/bvh_wide.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <fmt/format.h>
#include "accel/bvh_build.h"
#include "accel/cpu_features.h"

namespace neumann::detail {
namespace {

/// The SAH-optimal collapse of a binary tree into nodes of up to eight children, by dynamic
/// programming over the binary nodes (Ylitie, Karras and Laine 2017, section 3.1). cost(n, i) is
/// the least expected cost of the subtree of n when it fills at most i slots of its wide parent:
/// one slot holds n as a wide node of its own or, when it has few enough triangles, as one leaf;
/// more slots are shared between n's two children. The prices are the binary build's (a node
/// visit, one test of an 8-triangle block, each weighted by surface area); the greedy collapse
/// this replaced opened the largest child first whatever it cost.
class Collapser {
  public:
    Collapser(const TriangleInput& in, const BvhBuildOptions& options, Bvh8& out)
        : in_(in), opt_(options), out_(out) {}

    void collapse_root(const BuildNode& root) {
        const int32_t r = plan(root);
        // The root is a wide node in any case, so its one leaf competes with its children alone.
        Plan& q = plans_[size_t(r)];
        if (!q.node->is_leaf()) {
            const Plan& a = plans_[size_t(q.kid[0])];
            const Plan& b = plans_[size_t(q.kid[1])];
            q.as_leaf = q.prims <= uint32_t(opt_.max_leaf_size) &&
                        leaf_cost(q.node->bounds.surface_area(), q.prims) <= a.cost[q.node_split] + b.cost[k_slots - q.node_split];
        }
        emit_node(r, 0);
    }

    size_t leaves_ = 0;

  private:
    static constexpr int k_slots = 8;
    // Per binary node: the least cost for 1..8 slots and how it is reached. choice[i] for i >= 2:
    // 0 = the best for i - 1 slots, k = k slots to the first child and i - k to the second; for
    // one slot, as_leaf says whether n becomes a leaf or a wide node.
    struct Plan {
        const BuildNode* node;
        int32_t kid[2] = {-1, -1};
        uint32_t prims = 0;  // triangle references under the node
        float cost[k_slots + 1];
        int8_t choice[k_slots + 1];
        int8_t node_split = 1;  // as a wide node: the first child's share of its eight slots
        bool as_leaf = false;
    };

    float leaf_cost(float area, uint32_t prims) const { return area * opt_.block_cost * float(blocks_for(prims)); }

    int32_t plan(const BuildNode& n) {
        Plan p;
        p.node = &n;
        const float area = n.bounds.surface_area();
        if (n.is_leaf()) {
            p.prims = uint32_t(n.prims.size());
            p.as_leaf = true;
            for (int i = 1; i <= k_slots; ++i) p.cost[i] = leaf_cost(area, p.prims), p.choice[i] = 0;
            plans_.push_back(p);
            return int32_t(plans_.size() - 1);
        }
        p.kid[0] = plan(*n.kid[0]);
        p.kid[1] = plan(*n.kid[1]);
        const Plan& a = plans_[size_t(p.kid[0])];
        const Plan& b = plans_[size_t(p.kid[1])];
        p.prims = a.prims + b.prims;
        // distribute[j]: the best split of j slots between the two children.
        float distribute[k_slots + 1];
        int8_t split[k_slots + 1];
        for (int j = 2; j <= k_slots; ++j) {
            distribute[j] = infinity;
            split[j] = 1;
            for (int k = 1; k < j; ++k) {
                const float c = a.cost[k] + b.cost[j - k];
                if (c < distribute[j]) distribute[j] = c, split[j] = int8_t(k);
            }
        }
        p.node_split = split[k_slots];
        const float as_node = area * opt_.traversal_cost + distribute[k_slots];
        p.as_leaf = p.prims <= uint32_t(opt_.max_leaf_size) && leaf_cost(area, p.prims) <= as_node;
        p.cost[1] = p.as_leaf ? leaf_cost(area, p.prims) : as_node;
        p.choice[1] = 0;
        for (int i = 2; i <= k_slots; ++i) {
            if (distribute[i] < p.cost[i - 1]) {
                p.cost[i] = distribute[i];
                p.choice[i] = split[i];
            } else {
                p.cost[i] = p.cost[i - 1];
                p.choice[i] = 0;
            }
        }
        plans_.push_back(p);
        return int32_t(plans_.size() - 1);
    }

    /// The plans that fill the slots of plan `p` given `slots` of them, left to right.
    void gather(int32_t p, int slots, int32_t* out, int& count) const {
        const Plan& q = plans_[size_t(p)];
        while (slots > 1 && q.choice[slots] == 0) --slots;
        if (slots == 1) {
            out[count++] = p;
            return;
        }
        gather(q.kid[0], q.choice[slots], out, count);
        gather(q.kid[1], slots - q.choice[slots], out, count);
    }

    /// Appends the triangles of a plan's subtree, each reference once (spatial splits may have
    /// put pieces of one triangle in two of its leaves).
    void collect(const BuildNode& n, std::vector<uint32_t>& prims) const {
        if (n.is_leaf()) {
            prims.insert(prims.end(), n.prims.begin(), n.prims.end());
            return;
        }
        collect(*n.kid[0], prims);
        collect(*n.kid[1], prims);
    }

    int32_t emit_node(int32_t p, int depth) {
        out_.depth = std::max(out_.depth, depth + 1);
        const Plan& q = plans_[size_t(p)];
        int32_t kids[k_slots];
        int count = 0;
        if (q.as_leaf) {
            kids[count++] = p;  // a leaf root still gets a node above it
        } else {
            gather(q.kid[0], q.node_split, kids, count);
            gather(q.kid[1], k_slots - q.node_split, kids, count);
        }
        const int32_t index = int32_t(out_.nodes.size());
        out_.nodes.emplace_back();
        out_.split_order.push_back(split_order(*q.node));
        {
            Bvh8Node& node = out_.nodes.back();
            for (int i = 0; i < 8; ++i) {
                for (int a = 0; a < 3; ++a) { node.b[2 * a][i] = infinity; node.b[2 * a + 1][i] = -infinity; }
                node.child[i] = ~int32_t(0);
            }
        }
        for (int i = 0; i < count; ++i) {
            const Plan& k = plans_[size_t(kids[i])];
            int32_t c;
            if (k.as_leaf) {
                const std::vector<uint32_t>* prims = &k.node->prims;
                if (!k.node->is_leaf()) {  // binary leaves merged into one
                    merged_.clear();
                    collect(*k.node, merged_);
                    std::sort(merged_.begin(), merged_.end());
                    merged_.erase(std::unique(merged_.begin(), merged_.end()), merged_.end());
                    prims = &merged_;
                }
                const uint32_t first = append_blocks(out_.blocks, in_, prims->data(), prims->size());
                const int nb = blocks_for(prims->size());
                if (nb > 15 || first >= (1u << 27)) throw std::length_error("bvh8 leaf encoding overflow");
                c = ~int32_t((first << 4) | uint32_t(nb));
                ++leaves_;
            } else {
                c = emit_node(kids[i], depth + 1);
            }
            Bvh8Node& node = out_.nodes[size_t(index)];  // re-fetch: the vector may have grown
            node.child[i] = c;
            const Bounds3f& b = k.node->bounds;
            for (int a = 0; a < 3; ++a) { node.b[2 * a][i] = b.lo[a]; node.b[2 * a + 1][i] = b.hi[a]; }
        }
        return index;
    }

    /// The axis along which the node's two binary children lie apart the most, and which way.
    static uint8_t split_order(const BuildNode& n) {
        if (n.is_leaf()) return 0;
        const Vec3f d = n.kid[1]->bounds.center() - n.kid[0]->bounds.center();
        int a = 0;
        for (int k = 1; k < 3; ++k)
            if (std::abs(d[k]) > std::abs(d[a])) a = k;
        return uint8_t(2 * a + (d[a] < 0 ? 1 : 0));
    }

    const TriangleInput& in_;
    const BvhBuildOptions opt_;
    Bvh8& out_;
    std::vector<Plan> plans_;
    std::vector<uint32_t> merged_;
};

class WideBvh final : public Accel {
  public:
    WideBvh(const TriangleInput& in, const AccelOptions& options, bool spatial) : spatial_(spatial) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::vector<uint32_t> prims = usable_triangles(in, stats_.skipped_triangles);
        BinaryBvh tree = build_binary_bvh(in, prims, scene_bvh_options(spatial));
        if (tree.root) {
            bounds_ = tree.root->bounds;
            bvh_ = collapse_to_bvh8(in, *tree.root, scene_bvh_options(spatial), stats_.leaf_count);
        }
        bvh_.nodes.shrink_to_fit();
        bvh_.split_order.shrink_to_fit();
        bvh_.blocks.shrink_to_fit();
        if (bvh_.depth * 7 + 8 > k_bvh8_stack) throw std::length_error("bvh8 deeper than the traversal stack");
        switch (simd_level()) {
            case SimdLevel::Avx512:
                intersect_ = &bvh8_intersect_avx512, occluded_ = &bvh8_occluded_avx512;
                intersect_counted_ = &bvh8_intersect_avx512_counted, occluded_counted_ = &bvh8_occluded_avx512_counted;
                break;
            case SimdLevel::Avx2:
                intersect_ = &bvh8_intersect_avx2, occluded_ = &bvh8_occluded_avx2;
                intersect_counted_ = &bvh8_intersect_avx2_counted, occluded_counted_ = &bvh8_occluded_avx2_counted;
                break;
            case SimdLevel::Scalar:
                intersect_ = &bvh8_intersect_scalar, occluded_ = &bvh8_occluded_scalar;
                intersect_counted_ = &bvh8_intersect_scalar_counted, occluded_counted_ = &bvh8_occluded_scalar_counted;
                break;
        }
        stats_.build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        stats_.node_count = bvh_.nodes.size() + stats_.leaf_count;
        stats_.bytes = bvh_.nodes.size() * sizeof(Bvh8Node) + bvh_.split_order.size() + bvh_.blocks.size() * sizeof(TriBlock8);
        stats_.sah_cost = tree.sah_cost;
        stats_.max_depth = bvh_.depth;
        references_ = tree.references;
    }

    bool intersect(const Ray& ray, Hit& hit) const override { return intersect_(bvh_, ray, hit); }
    bool occluded(const Ray& ray) const override { return occluded_(bvh_, ray); }
    bool intersect_counted(const Ray& ray, Hit& hit, TraversalCounts& c) const override {
        return intersect_counted_(bvh_, ray, hit, c);
    }
    bool occluded_counted(const Ray& ray, TraversalCounts& c) const override { return occluded_counted_(bvh_, ray, c); }
    bool can_count() const override { return true; }
    AccelStats stats() const override { return stats_; }
    AccelStructureStats structure_stats() const override {
        AccelStructureStats s;
        s.depth_unit = "8-wide node";
        const BvhBuildOptions bo = scene_bvh_options(spatial_);
        s.build_cost_model = fmt::format(
            "binned SAH on the binary tree, traversal {:g}, {:g} per started block of 8 triangles, leaves of at most {} "
            "triangles{}; collapsed to 8-wide nodes of least SAH cost",
            bo.traversal_cost, bo.block_cost, bo.max_leaf_size,
            spatial_ ? fmt::format(", spatial splits (alpha {:g}, duplication budget {:g})", bo.spatial_alpha, bo.duplication_budget) : "");
        if (bvh_.nodes.empty()) return s;
        auto bump = [](std::vector<uint64_t>& v, size_t i) {
            if (v.size() <= i) v.resize(i + 1, 0);
            ++v[i];
        };
        std::vector<std::pair<int32_t, int>> todo{{0, 0}};
        while (!todo.empty()) {
            const auto [index, depth] = todo.back();
            todo.pop_back();
            ++s.inner_nodes;
            const Bvh8Node& n = bvh_.nodes[size_t(index)];
            for (int i = 0; i < 8; ++i) {
                const int32_t c = n.child[i];
                if (c == ~int32_t(0)) continue;
                if (!bvh8_is_leaf(c)) { todo.push_back({c, depth + 1}); continue; }
                uint64_t tris = 0;
                for (uint32_t b = 0; b < bvh8_leaf_count(c); ++b)
                    for (int lane = 0; lane < k_block_width; ++lane)
                        tris += bvh_.blocks[bvh8_leaf_first(c) + b].prim[lane] != invalid_prim;
                ++s.leaves;
                s.references += tris;
                bump(s.leaves_at_depth, size_t(depth + 1));
                bump(s.leaves_of_size, size_t(tris));
            }
        }
        return s;
    }
    Bounds3f bounds() const override { return bounds_; }
    const char* name() const override { return spatial_ ? "bvh-sbvh" : "bvh"; }

  private:
    Bvh8 bvh_;
    bool (*intersect_)(const Bvh8&, const Ray&, Hit&) = nullptr;
    bool (*occluded_)(const Bvh8&, const Ray&) = nullptr;
    bool (*intersect_counted_)(const Bvh8&, const Ray&, Hit&, TraversalCounts&) = nullptr;
    bool (*occluded_counted_)(const Bvh8&, const Ray&, TraversalCounts&) = nullptr;
    bool spatial_;
    Bounds3f bounds_;
    AccelStats stats_;
    size_t references_ = 0;
};

}  // namespace

Bvh8 collapse_to_bvh8(const TriangleInput& in, const BuildNode& root, const BvhBuildOptions& options, size_t& leaves) {
    Bvh8 out;
    Collapser c(in, options, out);
    c.collapse_root(root);
    leaves = c.leaves_;
    return out;
}

std::unique_ptr<Accel> build_wide_bvh(const TriangleInput& input, const AccelOptions& options, bool spatial_splits) {
    return std::make_unique<WideBvh>(input, options, spatial_splits);
}

}  // namespace neumann::detail
