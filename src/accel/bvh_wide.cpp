// Collapse of the binary build tree into 8-wide nodes: a node adopts the grandchildren of its
// largest-area inner child until it has eight children (the greedy collapse of Wald et al. 2008,
// "Getting Rid of Packets"). Nodes and leaf blocks are laid out depth first, in traversal order.
#include "accel/bvh_wide.h"

#include <chrono>
#include <stdexcept>
#include <fmt/format.h>
#include "accel/bvh_build.h"
#include "accel/cpu_features.h"

namespace neumann::detail {
namespace {

class Collapser {
  public:
    explicit Collapser(const TriangleInput& in, Bvh8& out) : in_(in), out_(out) {}

    int32_t collapse(const BuildNode& n, int depth) {
        out_.depth = std::max(out_.depth, depth + 1);
        const BuildNode* kids[8];
        int count = 0;
        if (n.is_leaf()) {
            kids[count++] = &n;  // a leaf root still gets a node above it
        } else {
            kids[count++] = n.kid[0].get();
            kids[count++] = n.kid[1].get();
        }
        while (count < 8) {
            int pick = -1;
            float area = -1;
            for (int i = 0; i < count; ++i)
                if (!kids[i]->is_leaf() && kids[i]->bounds.surface_area() > area) {
                    area = kids[i]->bounds.surface_area();
                    pick = i;
                }
            if (pick < 0) break;
            // Keep the left-to-right order of the binary tree: replace pick by its two children.
            const BuildNode* opened = kids[pick];
            for (int i = count; i > pick + 1; --i) kids[i] = kids[i - 1];
            kids[pick] = opened->kid[0].get();
            kids[pick + 1] = opened->kid[1].get();
            ++count;
        }
        const int32_t index = int32_t(out_.nodes.size());
        out_.nodes.emplace_back();
        out_.split_order.push_back(split_order(n));
        {
            Bvh8Node& node = out_.nodes.back();
            for (int i = 0; i < 8; ++i) {
                for (int a = 0; a < 3; ++a) { node.b[2 * a][i] = infinity; node.b[2 * a + 1][i] = -infinity; }
                node.child[i] = ~int32_t(0);
            }
        }
        for (int i = 0; i < count; ++i) {
            const BuildNode& k = *kids[i];
            int32_t c;
            if (k.is_leaf()) {
                const uint32_t first = append_blocks(out_.blocks, in_, k.prims.data(), k.prims.size());
                const int nb = blocks_for(k.prims.size());
                if (nb > 15 || first >= (1u << 27)) throw std::length_error("bvh8 leaf encoding overflow");
                c = ~int32_t((first << 4) | uint32_t(nb));
                ++leaves_;
            } else {
                c = collapse(k, depth + 1);
            }
            Bvh8Node& node = out_.nodes[size_t(index)];  // re-fetch: the vector may have grown
            node.child[i] = c;
            for (int a = 0; a < 3; ++a) { node.b[2 * a][i] = k.bounds.lo[a]; node.b[2 * a + 1][i] = k.bounds.hi[a]; }
        }
        return index;
    }

    size_t leaves_ = 0;

  private:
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
    Bvh8& out_;
};

class WideBvh final : public Accel {
  public:
    WideBvh(const TriangleInput& in, const AccelOptions& options, bool spatial) : spatial_(spatial) {
        const auto t0 = std::chrono::steady_clock::now();
        const std::vector<uint32_t> prims = usable_triangles(in, stats_.skipped_triangles);
        BinaryBvh tree = build_binary_bvh(in, prims, scene_bvh_options(spatial));
        if (tree.root) {
            bounds_ = tree.root->bounds;
            Collapser c(in, bvh_);
            c.collapse(*tree.root, 0);
            stats_.leaf_count = c.leaves_;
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
            "triangles{}; collapsed to 8-wide nodes",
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

std::unique_ptr<Accel> build_wide_bvh(const TriangleInput& input, const AccelOptions& options, bool spatial_splits) {
    return std::make_unique<WideBvh>(input, options, spatial_splits);
}

}  // namespace neumann::detail
