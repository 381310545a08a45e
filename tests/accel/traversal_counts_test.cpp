// The traversal counters (Accel::intersect_counted): exact counts on scenes where they are known
// by construction, for every structure and kernel, and the counted traversal finds exactly the
// hits of the plain one; the shape statistics of `neumann info --accel-stats` on the same scenes.
#include <gtest/gtest.h>
#include "accel_test_util.h"

using namespace neumann;
using namespace neumann::test;

namespace {

TraversalCounts counts_of(const Accel& a, const Ray& r, bool any_hit = false) {
    TraversalCounts c;
    Hit h;
    if (any_hit) a.occluded_counted(r, c);
    else a.intersect_counted(r, h, c);
    return c;
}

std::string text(const TraversalCounts& c) {
    return "nodes " + std::to_string(c.nodes) + ", boxes " + std::to_string(c.boxes) + ", triangles " +
           std::to_string(c.triangles) + ", cells " + std::to_string(c.cells);
}

/// The closed unit cube [0, 1]^3 moved by `at`: 12 triangles.
void add_cube(Mesh& m, Vec3f at) {
    const uint32_t base = uint32_t(m.positions.size());
    for (int i = 0; i < 8; ++i) m.positions.push_back(at + Vec3f{float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1)});
    const uint32_t faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& f : faces)
        for (uint32_t k : {f[0], f[1], f[2], f[0], f[2], f[3]}) m.indices.push_back(base + k);
}

struct Expected {
    AccelKind kind;
    TraversalCounts hit, miss;
};

class CountsBySubject : public ::testing::TestWithParam<Subject> {};

}  // namespace

// One triangle. The BVH: a root node (a leaf root gets a node above it) with one child box, then
// the leaf and its one triangle. The kD-tree: one leaf cell, tested after the root box, with one
// block box. A ray that misses the root box stops there.
TEST_P(CountsBySubject, OneTriangle) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.indices = {0, 1, 2};
    auto a = build_subject(GetParam(), m.input());
    ASSERT_TRUE(a->can_count());
    const Ray hit_ray{{0.25f, 0.25f, 1}, {0, 0, -1}};
    const Ray miss_ray{{5, 5, 1}, {0, 0, -1}};
    const Expected table[] = {
        {AccelKind::Bvh, {2, 1, 1, 0}, {1, 1, 0, 0}},
        {AccelKind::BvhSpatialSplits, {2, 1, 1, 0}, {1, 1, 0, 0}},
        {AccelKind::KdTree, {1, 2, 1, 1}, {0, 1, 0, 0}},
    };
    for (const Expected& e : table) {
        if (e.kind != GetParam().kind) continue;
        for (bool any : {false, true}) {
            EXPECT_EQ(counts_of(*a, hit_ray, any), e.hit) << text(counts_of(*a, hit_ray, any)) << (any ? " (any hit)" : "");
            EXPECT_EQ(counts_of(*a, miss_ray, any), e.miss) << text(counts_of(*a, miss_ray, any)) << (any ? " (any hit)" : "");
        }
    }
}

// Two closed cubes of 12 triangles, nine units apart on x; the ray goes down z through the first
// one only. The BVH: the root has the two cubes' leaves as children, so it tests two boxes, enters
// one leaf and tests its 12 triangles (two blocks: 8 + 4), never a triangle of the other cube.
// The SBVH keeps leaves to one block (scene_bvh_options): each cube is three leaves, all children
// of the root; the ray tests all six boxes and enters one leaf, the one with the face it hits
// (8 tests): the others it misses or enters only beyond that hit.
// The kD-tree keeps all 24 triangles in its root leaf (a split costs one step, as much as 12 block
// tests at 0.08), ordered into blocks by a median split of the centroids along x: block 0 holds 8
// triangles of the first cube, block 1 its other 4 and 4 of the second cube (so its box spans
// both), block 2 the second cube's other 8. The ray tests the root box and the three block boxes,
// enters blocks 0 and 1 and tests 16 triangles, 4 of them on the other cube.
TEST_P(CountsBySubject, TwoSeparatedBoxesRayHitsOne) {
    Mesh m;
    add_cube(m, {0, 0, 0});
    add_cube(m, {10, 0, 0});
    auto a = build_subject(GetParam(), m.input());
    const Ray r{{0.5f, 0.5f, 5}, {0, 0, -1}};
    Hit h;
    ASSERT_TRUE(a->intersect(r, h));
    EXPECT_FLOAT_EQ(h.t, 4.0f);
    const Expected table[] = {
        {AccelKind::Bvh, {2, 2, 12, 0}, {}},
        {AccelKind::BvhSpatialSplits, {2, 6, 8, 0}, {}},
        {AccelKind::KdTree, {1, 4, 16, 1}, {}},
    };
    for (const Expected& e : table)
        if (e.kind == GetParam().kind) {
            EXPECT_EQ(counts_of(*a, r), e.hit) << text(counts_of(*a, r));
        }
}

// The counted traversal gives the plain traversal's answer on every ray. (The scalar and the AVX2
// kernel of one structure need not count alike: the BVH kernels order children of equal entry
// distance differently, and the AVX2 kD-tree leaf tests eight block boxes against the closest hit
// as it stood before them, the scalar one each against the latest.)
TEST_P(CountsBySubject, CountedTraversalAnswersAsThePlainOne) {
    const Mesh m = icosphere(3);
    auto a = build_subject(GetParam(), m.input());
    const std::vector<Ray> rays = random_rays(m, 4000, 17);
    TraversalCounts total;
    for (const Ray& r : rays) {
        Hit plain, counted;
        const bool hp = a->intersect(r, plain);
        const bool hc = a->intersect_counted(r, counted, total);
        ASSERT_EQ(hp, hc);
        if (hp) {
            EXPECT_EQ(plain.t, counted.t);
            EXPECT_EQ(plain.prim, counted.prim);
        }
        EXPECT_EQ(a->occluded(r), a->occluded_counted(r, total));
    }
    EXPECT_GT(total.triangles, 0u);
    EXPECT_GT(total.boxes, 0u);
    // And the counts are a function of the ray: the same rays again count the same.
    TraversalCounts again;
    for (const Ray& r : rays) {
        Hit h;
        a->intersect_counted(r, h, again);
        a->occluded_counted(r, again);
    }
    EXPECT_EQ(total, again) << text(total) << " vs " << text(again);
}

INSTANTIATE_TEST_SUITE_P(Structures, CountsBySubject, ::testing::ValuesIn(subjects(false)), subject_name);

// Brute force tests every triangle on every closest-hit ray: N triangle tests, nothing else; an
// any-hit ray stops at the first triangle that hits.
TEST(BruteForceCounts, NTrianglesPerRay) {
    const Mesh m = random_soup(137, 5);
    auto a = build_accel(AccelKind::BruteForce, m.input());
    ASSERT_TRUE(a->can_count());
    for (const Ray& r : random_rays(m, 200, 3)) {
        const TraversalCounts c = counts_of(*a, r);
        EXPECT_EQ(c, (TraversalCounts{0, 0, 137, 0})) << text(c);
        const TraversalCounts s = counts_of(*a, r, true);
        EXPECT_LE(s.triangles, 137u);
        if (!a->occluded(r)) {
            EXPECT_EQ(s.triangles, 137u);
        }
    }
    Mesh one;
    one.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    one.indices = {0, 1, 2};
    auto b = build_accel(AccelKind::BruteForce, one.input());
    EXPECT_EQ(counts_of(*b, {{0.25f, 0.25f, 1}, {0, 0, -1}}), (TraversalCounts{0, 0, 1, 0}));
}

// Counts add up across calls, they are not reset.
TEST(TraversalCounts, Accumulate) {
    Mesh m;
    add_cube(m, {0, 0, 0});
    auto a = build_accel(AccelKind::BruteForce, m.input());
    TraversalCounts c;
    Hit h;
    a->intersect_counted({{0.5f, 0.5f, 5}, {0, 0, -1}}, h, c);
    a->intersect_counted({{0.5f, 0.5f, 5}, {0, 0, -1}}, h, c);
    EXPECT_EQ(c.triangles, 24u);
}

#if defined(NEU_HAVE_EMBREE)
// Embree cannot count: it says so, answers the query and leaves the counts alone.
TEST(TraversalCounts, EmbreeCannotCount) {
    Mesh m;
    add_cube(m, {0, 0, 0});
    auto a = build_accel(AccelKind::Embree, m.input());
    ASSERT_TRUE(a);
    EXPECT_FALSE(a->can_count());
    TraversalCounts c;
    Hit h;
    EXPECT_TRUE(a->intersect_counted({{0.5f, 0.5f, 5}, {0, 0, -1}}, h, c));
    EXPECT_EQ(c, TraversalCounts{});
}
#endif

// The shape statistics on the two cubes: the BVH's root with two leaves of 12 triangles, the
// SBVH's with six leaves of at most 8; the kD-tree's single leaf of 24; brute force's one list.
TEST(StructureStats, TwoCubes) {
    Mesh m;
    add_cube(m, {0, 0, 0});
    add_cube(m, {10, 0, 0});
    const AccelStructureStats s = build_accel(AccelKind::Bvh, m.input())->structure_stats();
    EXPECT_EQ(s.inner_nodes, 1u);
    EXPECT_EQ(s.leaves, 2u);
    EXPECT_EQ(s.references, 24u);
    EXPECT_EQ(s.leaves_at_depth, (std::vector<uint64_t>{0, 2}));
    ASSERT_EQ(s.leaves_of_size.size(), 13u);
    EXPECT_EQ(s.leaves_of_size[12], 2u);
    const AccelStructureStats ss = build_accel(AccelKind::BvhSpatialSplits, m.input())->structure_stats();
    EXPECT_EQ(ss.inner_nodes, 1u);
    EXPECT_EQ(ss.leaves, 6u);
    EXPECT_EQ(ss.references, 24u);
    EXPECT_EQ(ss.leaves_at_depth, (std::vector<uint64_t>{0, 6}));
    ASSERT_EQ(ss.leaves_of_size.size(), 9u);  // none above one block of 8
    uint64_t leaves = 0, refs = 0;
    for (size_t k = 0; k < ss.leaves_of_size.size(); ++k) {
        leaves += ss.leaves_of_size[k];
        refs += k * ss.leaves_of_size[k];
    }
    EXPECT_EQ(leaves, 6u);
    EXPECT_EQ(refs, 24u);
    const AccelStructureStats kd = build_accel(AccelKind::KdTree, m.input())->structure_stats();
    EXPECT_EQ(kd.inner_nodes, 0u);
    EXPECT_EQ(kd.leaves, 1u);
    EXPECT_EQ(kd.leaves_at_depth, (std::vector<uint64_t>{1}));
    ASSERT_EQ(kd.leaves_of_size.size(), 25u);
    EXPECT_EQ(kd.leaves_of_size[24], 1u);
    const AccelStructureStats bf = build_accel(AccelKind::BruteForce, m.input())->structure_stats();
    EXPECT_EQ(bf.leaves, 1u);
    EXPECT_EQ(bf.references, 24u);
}

// A larger mesh: every triangle is referenced (no spatial splits: exactly once), the histograms
// add up to the leaf count, and the kD-tree's depths stay within its stack.
TEST(StructureStats, HistogramsAddUp) {
    const Mesh m = icosphere(4);
    for (AccelKind kind : {AccelKind::Bvh, AccelKind::BvhSpatialSplits, AccelKind::KdTree}) {
        auto a = build_accel(kind, m.input());
        const AccelStructureStats s = a->structure_stats();
        uint64_t by_depth = 0, by_size = 0, refs = 0;
        for (uint64_t n : s.leaves_at_depth) by_depth += n;
        for (size_t k = 0; k < s.leaves_of_size.size(); ++k) { by_size += s.leaves_of_size[k]; refs += k * s.leaves_of_size[k]; }
        EXPECT_EQ(by_depth, s.leaves) << accel_kind_name(kind);
        EXPECT_EQ(by_size, s.leaves) << accel_kind_name(kind);
        EXPECT_EQ(refs, s.references) << accel_kind_name(kind);
        if (kind == AccelKind::Bvh) EXPECT_EQ(s.references, m.triangles());
        else EXPECT_GE(s.references, m.triangles()) << accel_kind_name(kind);
        EXPECT_EQ(int(s.leaves_at_depth.size()) - 1, a->stats().max_depth)
            << accel_kind_name(kind);
    }
}
