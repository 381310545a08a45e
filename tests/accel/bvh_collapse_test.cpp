// The collapse of the binary build tree into 8-wide nodes is the cheapest one under the SAH: its
// cost, added up from the nodes and leaves it emits, equals the least cost found by listing every
// way to collapse the same binary tree (each wide node takes a cut of up to eight binary nodes
// below it; each of those becomes a wide node or, if small enough, one leaf). The control: a
// greedy collapse (open the largest child, the earlier algorithm) costs more on some of the trees,
// so the comparison can tell an optimal collapse from a plausible one.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include "accel/bvh_build.h"
#include "accel/bvh_wide.h"
#include "stat/seed.h"
#include "test_meshes.h"

namespace neumann {
namespace {

using detail::BuildNode;
using detail::Bvh8;
using detail::BvhBuildOptions;

constexpr int k_slots = 8;

size_t triangles_under(const BuildNode& n) {
    return n.is_leaf() ? n.prims.size() : triangles_under(*n.kid[0]) + triangles_under(*n.kid[1]);
}

/// The cost of the emitted tree, read from its nodes: a node visit weighs `traversal_cost`, a leaf
/// `block_cost` per block, each by the area of the box its parent keeps for it.
double emitted_cost(const Bvh8& bvh, int32_t node, double area, const BvhBuildOptions& o) {
    double cost = o.traversal_cost * area;
    const detail::Bvh8Node& n = bvh.nodes[size_t(node)];
    for (int i = 0; i < 8; ++i) {
        if (n.child[i] == ~int32_t(0)) continue;
        Bounds3f b;
        for (int a = 0; a < 3; ++a) b.lo[a] = n.b[2 * a][i], b.hi[a] = n.b[2 * a + 1][i];
        const double child_area = b.surface_area();
        if (detail::bvh8_is_leaf(n.child[i]))
            cost += o.block_cost * double(detail::bvh8_leaf_count(n.child[i])) * child_area;
        else
            cost += emitted_cost(bvh, n.child[i], child_area, o);
    }
    return cost;
}

/// Every collapse listed: the cuts of a subtree are the sets of binary nodes that cover it.
class Exhaustive {
  public:
    explicit Exhaustive(const BvhBuildOptions& o) : o_(o) {}

    /// The least cost of the whole tree, whose root is a wide node in any collapse.
    double root_cost(const BuildNode& root) {
        const double area = root.bounds.surface_area();
        double best = leaf_option(root);
        if (!root.is_leaf()) best = std::min(best, best_cut(root));
        return o_.traversal_cost * area + best;
    }

  private:
    using Cut = std::vector<const BuildNode*>;

    double leaf_option(const BuildNode& n) const {
        const size_t t = triangles_under(n);
        if (t > size_t(o_.max_leaf_size)) return 1e300;
        return o_.block_cost * double(detail::blocks_for(t)) * n.bounds.surface_area();
    }

    std::vector<Cut> cuts(const BuildNode& n) const {
        std::vector<Cut> out{{&n}};
        if (n.is_leaf()) return out;
        for (const Cut& l : cuts(*n.kid[0]))
            for (const Cut& r : cuts(*n.kid[1]))
                if (l.size() + r.size() <= size_t(k_slots)) {
                    Cut c = l;
                    c.insert(c.end(), r.begin(), r.end());
                    out.push_back(std::move(c));
                }
        return out;
    }

    /// The least cost of the children of n's wide node: the best cut below n.
    double best_cut(const BuildNode& n) {
        double best = 1e300;
        for (const Cut& l : cuts(*n.kid[0]))
            for (const Cut& r : cuts(*n.kid[1])) {
                if (l.size() + r.size() > size_t(k_slots)) continue;
                double c = 0;
                for (const BuildNode* k : l) c += in_one_slot(*k);
                for (const BuildNode* k : r) c += in_one_slot(*k);
                best = std::min(best, c);
            }
        return best;
    }

    /// The least cost of n in one slot of its parent: one leaf, or a wide node of its own.
    double in_one_slot(const BuildNode& n) {
        if (const auto it = memo_.find(&n); it != memo_.end()) return it->second;
        double best = leaf_option(n);
        if (!n.is_leaf()) best = std::min(best, o_.traversal_cost * n.bounds.surface_area() + best_cut(n));
        memo_[&n] = best;
        return best;
    }

    BvhBuildOptions o_;
    std::map<const BuildNode*, double> memo_;
};

/// The earlier greedy collapse's cost (open the inner child of largest area until eight), with the
/// binary leaves kept as they are.
double greedy_cost(const BuildNode& n, const BvhBuildOptions& o) {
    if (n.is_leaf()) return o.block_cost * double(detail::blocks_for(n.prims.size())) * n.bounds.surface_area();
    std::vector<const BuildNode*> kids{n.kid[0].get(), n.kid[1].get()};
    while (kids.size() < size_t(k_slots)) {
        auto pick = kids.end();
        for (auto it = kids.begin(); it != kids.end(); ++it)
            if (!(*it)->is_leaf() && (pick == kids.end() || (*it)->bounds.surface_area() > (*pick)->bounds.surface_area()))
                pick = it;
        if (pick == kids.end()) break;
        const BuildNode* opened = *pick;
        pick = kids.erase(pick);
        kids.insert(pick, {opened->kid[0].get(), opened->kid[1].get()});
    }
    double cost = o.traversal_cost * n.bounds.surface_area();
    for (const BuildNode* k : kids) cost += greedy_cost(*k, o);
    return cost;
}

void count_leaf_triangles(const Bvh8& bvh, int32_t node, std::vector<int>& seen, size_t& leaves) {
    const detail::Bvh8Node& n = bvh.nodes[size_t(node)];
    for (int i = 0; i < 8; ++i) {
        const int32_t c = n.child[i];
        if (c == ~int32_t(0)) continue;
        if (!detail::bvh8_is_leaf(c)) {
            count_leaf_triangles(bvh, c, seen, leaves);
            continue;
        }
        ++leaves;
        for (uint32_t b = 0; b < detail::bvh8_leaf_count(c); ++b)
            for (uint32_t prim : bvh.blocks[detail::bvh8_leaf_first(c) + b].prim)
                if (prim != invalid_prim) ++seen[prim];
    }
}

TEST(BvhCollapse, CostIsTheLeastOfEveryCollapseOfTheBinaryTree) {
    // A deep binary tree (cheap binary traversal, leaves of at most two triangles) gives the
    // collapse many choices; two cost models move the optimum between leaves and nodes.
    BvhBuildOptions binary;
    binary.traversal_cost = 0.05f;
    binary.max_leaf_size = 2;
    BvhBuildOptions models[2];
    models[1].traversal_cost = 3.0f;
    models[1].max_leaf_size = 8;
    int greedy_worse = 0, trees = 0;
    for (const size_t n : {1, 2, 5, 9, 14, 20, 26})
        for (uint64_t seed = 0; seed < 3; ++seed) {
            const test::Mesh m = test::random_soup(n, stat::test_seed(900 + 10 * n + seed));
            std::vector<uint32_t> prims(n);
            for (uint32_t i = 0; i < n; ++i) prims[i] = i;
            const detail::BinaryBvh tree = detail::build_binary_bvh(m.input(), prims, binary);
            ASSERT_TRUE(tree.root);
            for (const BvhBuildOptions& o : models) {
                size_t leaves = 0;
                const Bvh8 bvh = detail::collapse_to_bvh8(m.input(), *tree.root, o, leaves);
                const double got = emitted_cost(bvh, 0, tree.root->bounds.surface_area(), o);
                const double least = Exhaustive(o).root_cost(*tree.root);
                EXPECT_NEAR(got, least, 1e-5 * least) << n << " triangles, seed " << seed << ", traversal cost " << o.traversal_cost;
                std::vector<int> seen(n, 0);
                size_t counted = 0;
                count_leaf_triangles(bvh, 0, seen, counted);
                EXPECT_EQ(counted, leaves);
                for (size_t i = 0; i < n; ++i) EXPECT_EQ(seen[i], 1) << "triangle " << i << " of " << n;
                ++trees;
                greedy_worse += greedy_cost(*tree.root, o) > least * (1 + 1e-4);
            }
        }
    EXPECT_GT(greedy_worse, trees / 4) << "the control: a greedy collapse should cost more on many of " << trees << " trees";
}

}  // namespace
}  // namespace neumann
