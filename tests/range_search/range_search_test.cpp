// HashGrid and PointKdTree against the brute-force oracle: the same sets of points (as sorted
// indices), each point once, on uniform, planar, clustered and sparse point sets, far from the
// origin and at huge scales, for radii from zero to beyond the whole set and k from 1 to 16.
// Degenerate inputs (no points, one, NaN and infinite ones, all identical), visit orders that do
// not depend on the thread count, and negative controls showing the comparison does catch wrong
// answers.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include "brute_force_points.h"
#include "core/parallel.h"
#include "math/bounds.h"
#include "math/rng.h"
#include "range_search/hash_grid.h"
#include "range_search/point_kdtree.h"
#include "stat/seed.h"

using namespace neumann;
using namespace neumann::test;

namespace {

// Named once: after `using namespace neumann`, clang finds a bare `stat::` ambiguous with
// POSIX's `struct stat`.
using neumann::stat::test_seed;

using Neighbours = std::vector<std::pair<uint32_t, float>>;

Vec3f random_in(Pcg32& rng, const Bounds3f& b) {
    return {lerp(rng.next_float(), b.lo.x, b.hi.x), lerp(rng.next_float(), b.lo.y, b.hi.y),
            lerp(rng.next_float(), b.lo.z, b.hi.z)};
}

Bounds3f bounds_of(const std::vector<Vec3f>& points) {
    Bounds3f b;
    for (const Vec3f& p : points)
        if (is_finite(p)) b.extend(p);
    return b;
}

// A box straddling the origin, so cell coordinates of both signs occur.
std::vector<Vec3f> uniform_box(size_t n, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(test_seed(seed), 1);
    const Bounds3f box{{-3, -1, -2.5f}, {2, 4, -0.5f}};
    std::vector<Vec3f> points(n);
    for (Vec3f& p : points) p = random_in(rng, box);
    return points;
}

// Every point on z = 0.75: one axis of zero extent.
std::vector<Vec3f> plane_points(size_t n, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(test_seed(seed), 2);
    std::vector<Vec3f> points(n);
    for (Vec3f& p : points) p = {lerp(rng.next_float(), -1.0f, 1.0f), lerp(rng.next_float(), -2.0f, 0.5f), 0.75f};
    return points;
}

// Tight clusters around 25 centres, and a third of the points exact copies of earlier ones.
std::vector<Vec3f> clustered_with_duplicates(size_t n, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(test_seed(seed), 3);
    std::vector<Vec3f> centres(25);
    for (Vec3f& c : centres) c = random_in(rng, {{-1, -1, -1}, {1, 1, 1}});
    std::vector<Vec3f> points;
    points.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        if (i > 0 && rng.next_float() < 1.0f / 3) {
            points.push_back(points[rng.next_bounded(uint32_t(i))]);
            continue;
        }
        const Vec3f& c = centres[rng.next_bounded(uint32_t(centres.size()))];
        const float spread = rng.next_float() < 0.5f ? 1e-3f : 0.05f;
        points.push_back(c + random_in(rng, {Vec3f(-spread), Vec3f(spread)}));
    }
    return points;
}

// Points far apart along a line: many more occupied cells than buckets, so distant cells share
// buckets and a query's buckets hold points nowhere near it.
std::vector<Vec3f> sparse_line(size_t n, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(test_seed(seed), 4);
    std::vector<Vec3f> points(n);
    for (Vec3f& p : points) p = {lerp(rng.next_float(), -1e4f, 1e4f), rng.next_float() * 0.01f, -rng.next_float() * 0.01f};
    return points;
}

// A third of the queries exactly at stored points, a third inside the bounds grown by half, the
// rest well outside them (up to three diagonals away, some on the negative side).
std::vector<Vec3f> queries_for(const std::vector<Vec3f>& points, size_t n, uint64_t seed) {
    Pcg32 rng = Pcg32::stream(test_seed(seed), 5);
    const Bounds3f b = bounds_of(points);
    const Vec3f d = b.diagonal();
    std::vector<Vec3f> queries;
    for (size_t i = 0; i < n; ++i) {
        if (i % 3 == 0 && !points.empty()) {
            queries.push_back(points[rng.next_bounded(uint32_t(points.size()))]);
        } else if (i % 3 == 1) {
            queries.push_back(random_in(rng, {b.lo - d * 0.25f, b.hi + d * 0.25f}));
        } else {
            const Vec3f p = random_in(rng, {b.lo - d * 3.0f, b.hi + d * 3.0f});
            queries.push_back(b.contains(p) ? b.hi + d : p);
        }
    }
    return queries;
}

std::string describe(const Vec3f& v) {
    std::ostringstream s;
    s.precision(9);
    s << "(" << v.x << ", " << v.y << ", " << v.z << ")";
    return s.str();
}

struct Report {
    size_t queries = 0;
    size_t differing = 0;   // queries whose set differs from the oracle's
    size_t duplicates = 0;  // points reported more than once by one query
    size_t found = 0;       // total points the oracle found (to see that the case is not empty)
    std::string first;
    bool clean() const { return differing == 0 && duplicates == 0; }
};

using RadiusQuery = std::function<void(const Vec3f& q, std::vector<uint32_t>& visited)>;

// The visited indices as a set against the oracle's; duplicates counted separately.
Report compare_radius(const std::vector<Vec3f>& points, const std::vector<Vec3f>& queries, float radius,
                      const RadiusQuery& query) {
    Report r;
    std::vector<uint32_t> got;
    for (const Vec3f& q : queries) {
        ++r.queries;
        got.clear();
        query(q, got);
        std::sort(got.begin(), got.end());
        const size_t before = got.size();
        got.erase(std::unique(got.begin(), got.end()), got.end());
        r.duplicates += before - got.size();
        const std::vector<uint32_t> expected = brute_force_in_radius(points, q, radius);
        r.found += expected.size();
        if (got != expected) {
            if (r.differing++ == 0)
                r.first = "query " + describe(q) + " radius " + std::to_string(radius) + ": expected " +
                          std::to_string(expected.size()) + " points, got " + std::to_string(got.size());
        }
    }
    return r;
}

using KNearestQuery = std::function<void(const Vec3f& q, Neighbours& out)>;

Report compare_k_nearest(const std::vector<Vec3f>& points, const std::vector<Vec3f>& queries, int k, float max_radius,
                         const KNearestQuery& query) {
    Report r;
    Neighbours got;
    for (const Vec3f& q : queries) {
        ++r.queries;
        query(q, got);
        const Neighbours expected = brute_force_k_nearest(points, q, k, max_radius);
        r.found += expected.size();
        if (got != expected) {
            if (r.differing++ == 0)
                r.first = "query " + describe(q) + " k " + std::to_string(k) + " max radius " + std::to_string(max_radius) +
                          ": expected " + std::to_string(expected.size()) + " neighbours, got " + std::to_string(got.size());
        }
    }
    return r;
}

RadiusQuery grid_query(const HashGrid& grid) {
    return [&grid](const Vec3f& q, std::vector<uint32_t>& out) { grid.for_each_in_radius(q, [&](uint32_t i) { out.push_back(i); }); };
}
// The slots a query visits, named back as point indices (what VCM's per-slot records rely on).
RadiusQuery grid_slot_query(const HashGrid& grid) {
    return [&grid](const Vec3f& q, std::vector<uint32_t>& out) {
        grid.for_each_slot_in_radius(q, [&](uint32_t slot, float) { out.push_back(grid.point_index(slot)); });
    };
}
RadiusQuery tree_query(const PointKdTree& tree, float radius) {
    return [&tree, radius](const Vec3f& q, std::vector<uint32_t>& out) {
        tree.for_each_in_radius(q, radius, [&](uint32_t i) { out.push_back(i); });
    };
}
KNearestQuery tree_k_nearest(const PointKdTree& tree, int k, float max_radius) {
    return [&tree, k, max_radius](const Vec3f& q, Neighbours& out) { tree.k_nearest(q, k, max_radius, out); };
}

// Length of the set's diagonal, in double: for the huge sets its float square would overflow.
float diagonal_length(const std::vector<Vec3f>& points) {
    const Vec3f d = bounds_of(points).diagonal();
    return float(std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z));
}

// Radii relative to the set's diagonal: zero, tiny, a few points, many, and beyond the whole set.
std::vector<float> radii_for(const std::vector<Vec3f>& points) {
    const float d = diagonal_length(points);
    return {0.0f, 1e-6f * d, 3e-3f * d, 0.02f * d, 0.1f * d, 2.0f * d};
}

void expect_agrees_with_brute_force(const std::vector<Vec3f>& points, uint64_t seed, std::vector<float> radii = {}) {
    if (radii.empty()) radii = radii_for(points);
    const std::vector<Vec3f> queries = queries_for(points, 240, seed);
    PointKdTree tree;
    tree.build(points);
    HashGrid grid;
    size_t found = 0;
    const float d = diagonal_length(points);
    // The large radii find much of the set per query, so they get a quarter of the queries.
    const std::vector<Vec3f> few_queries(queries.begin(), queries.begin() + ptrdiff_t(queries.size() / 4));
    for (float radius : radii) {
        const std::vector<Vec3f>& asked = radius > 0.05f * d ? few_queries : queries;
        grid.build(points, radius);
        const Report g = compare_radius(points, asked, radius, grid_query(grid));
        EXPECT_TRUE(g.clean()) << "hash grid: " << g.differing << " of " << g.queries << " queries differ, "
                               << g.duplicates << " duplicates; first: " << g.first;
        const Report gs = compare_radius(points, asked, radius, grid_slot_query(grid));
        EXPECT_TRUE(gs.clean()) << "hash grid by slot: " << gs.differing << " of " << gs.queries << " queries differ, "
                                << gs.duplicates << " duplicates; first: " << gs.first;
        const Report t = compare_radius(points, asked, radius, tree_query(tree, radius));
        EXPECT_TRUE(t.clean()) << "kd-tree: " << t.differing << " of " << t.queries << " queries differ, "
                               << t.duplicates << " duplicates; first: " << t.first;
        found += g.found;
    }
    EXPECT_GT(found, queries.size()) << "the cases found almost nothing";
    for (float max_radius : {infinity, 0.01f * d})
        for (int k : {1, 2, 5, 16}) {
            const Report t = compare_k_nearest(points, queries, k, max_radius, tree_k_nearest(tree, k, max_radius));
            EXPECT_TRUE(t.clean()) << "kd-tree k-nearest: " << t.differing << " of " << t.queries
                                   << " queries differ; first: " << t.first;
        }
}

constexpr size_t k_points = 50000;

TEST(Agreement, UniformBoxAcrossTheOrigin) { expect_agrees_with_brute_force(uniform_box(k_points, 10), 11); }
TEST(Agreement, AllPointsOnOnePlane) { expect_agrees_with_brute_force(plane_points(k_points, 20), 21); }
TEST(Agreement, ClustersWithExactDuplicates) { expect_agrees_with_brute_force(clustered_with_duplicates(k_points, 30), 31); }
TEST(Agreement, SparseCellsCollideInTheTable) { expect_agrees_with_brute_force(sparse_line(3000, 40), 41); }

// Points on a lattice of exactly representable coordinates, radii that are multiples of its step:
// many points at exactly the radius (the test is <=), and points exactly on cell boundaries.
TEST(Agreement, LatticeWithPointsAtExactlyTheRadius) {
    std::vector<Vec3f> points;
    for (int i = -10; i < 10; ++i)
        for (int j = -10; j < 10; ++j)
            for (int k = -10; k < 10; ++k) points.push_back(Vec3f(float(i), float(j), float(k)) * 0.25f);
    expect_agrees_with_brute_force(points, 45, {0.25f, 0.5f, 0.75f, 1.0f, std::sqrt(2.0f) * 0.25f, 2.5f});
}

// In reals the point at x = 2 is 1 + 2^-24 from the query, beyond the radius 1, but the float
// difference rounds to 1 and the test accepts it; an unpadded cell of size 2 starting at the
// point at 0 would put it in a cell the query does not read. Far points make the table large, so
// that the cells of the query rarely share its bucket by chance.
TEST(Agreement, APointBeyondTheRadiusInRealsButWithinInFloat) {
    std::vector<Vec3f> points = {{0, 0, 0}, {2, 0, 0}};
    for (int i = 0; i < 4000; ++i) points.push_back({float(i % 20) * 7, 1000 + float(i / 20) * 7, 0});
    const Vec3f q(1 - 0x1p-24f, 0, 0);
    ASSERT_EQ(distance_squared(points[1], q), 1.0f);
    HashGrid grid;
    grid.build(points, 1.0f);
    std::vector<uint32_t> found;
    grid.for_each_in_radius(q, [&](uint32_t i) { found.push_back(i); });
    std::sort(found.begin(), found.end());
    EXPECT_EQ(found, (std::vector<uint32_t>{0, 1}));
}

// A handful of points makes a table of a few buckets, so a query's eight cells share buckets:
// a bucket read twice would report its points twice.
TEST(Agreement, FewPointsEveryQuerysCellsShareBuckets) {
    const std::vector<Vec3f> points = uniform_box(5, 46);
    std::vector<Vec3f> queries = queries_for(uniform_box(2000, 47), 600, 48);
    for (float radius : {0.6f, 1.5f, 3.0f}) {
        HashGrid grid;
        grid.build(points, radius);
        const Report g = compare_radius(points, queries, radius, grid_query(grid));
        EXPECT_TRUE(g.clean()) << g.differing << " differ, " << g.duplicates << " duplicates; first: " << g.first;
        EXPECT_GT(g.found, 0u);
    }
}

// Far from the origin the float grid of coordinates is coarse relative to the radius.
TEST(Agreement, FarFromTheOrigin) {
    std::vector<Vec3f> points = uniform_box(20000, 50);
    for (Vec3f& p : points) p = p * 10.0f + Vec3f(3e6f, -7e5f, 1e6f);  // coordinates 0.25 apart
    expect_agrees_with_brute_force(points, 51);
}

TEST(Agreement, HugeCoordinates) {
    std::vector<Vec3f> points = uniform_box(10000, 60);
    for (Vec3f& p : points) p = p * 1e18f;  // squared distances reach 1e37, still finite
    expect_agrees_with_brute_force(points, 61);
    // Beyond 1e19 squares overflow to infinity: two such points are within a radius only when its
    // square overflows too, and then every point is (the float test, which both structures keep).
    std::vector<Vec3f> huge = uniform_box(5000, 62);
    for (Vec3f& p : huge) p = p * 1e37f;
    expect_agrees_with_brute_force(huge, 63);
}

TEST(Agreement, TinyCoordinates) {
    std::vector<Vec3f> points = uniform_box(2000, 70);
    for (Vec3f& p : points) p = p * 1e-30f;  // squares underflow to zero: every point matches
    expect_agrees_with_brute_force(points, 71);
}

TEST(Degenerate, NoPoints) {
    const std::vector<Vec3f> none;
    HashGrid grid;
    grid.build(none, 1.0f);
    PointKdTree tree;
    tree.build(none);
    size_t visits = 0;
    grid.for_each_in_radius({0, 0, 0}, [&](uint32_t) { ++visits; });
    tree.for_each_in_radius({0, 0, 0}, 1e30f, [&](uint32_t) { ++visits; });
    Neighbours out = {{7, 1.0f}};
    tree.k_nearest({0, 0, 0}, 4, infinity, out);
    EXPECT_EQ(visits, 0u);
    EXPECT_TRUE(out.empty());
    EXPECT_EQ(grid.size(), 0u);
    EXPECT_EQ(tree.size(), 0u);
    EXPECT_GT(grid.memory_bytes(), 0u);
}

TEST(Degenerate, OnePoint) {
    const std::vector<Vec3f> one = {{1, -2, 3}};
    HashGrid grid;
    grid.build(one, 0.5f);
    PointKdTree tree;
    tree.build(one);
    for (const Vec3f& q : {Vec3f(1, -2, 3), Vec3f(1.4f, -2, 3), Vec3f(1.6f, -2, 3), Vec3f(-1, 2, -3)}) {
        const std::vector<uint32_t> expected = brute_force_in_radius(one, q, 0.5f);
        std::vector<uint32_t> from_grid, from_tree;
        grid.for_each_in_radius(q, [&](uint32_t i) { from_grid.push_back(i); });
        tree.for_each_in_radius(q, 0.5f, [&](uint32_t i) { from_tree.push_back(i); });
        EXPECT_EQ(from_grid, expected) << describe(q);
        EXPECT_EQ(from_tree, expected) << describe(q);
        Neighbours out;
        tree.k_nearest(q, 3, infinity, out);
        ASSERT_EQ(out.size(), 1u);
        EXPECT_EQ(out[0].first, 0u);
        EXPECT_EQ(out[0].second, distance_squared(one[0], q));
    }
}

TEST(Degenerate, NanAndInfinitePointsAreSkipped) {
    std::vector<Vec3f> points = uniform_box(20000, 80);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Pcg32 rng = Pcg32::stream(test_seed(81), 0);
    size_t broken = 0;
    for (Vec3f& p : points) {
        if (rng.next_float() < 0.1f) {
            p[int(rng.next_bounded(3))] = rng.next_float() < 0.5f ? nan : (rng.next_float() < 0.5f ? infinity : -infinity);
            ++broken;
        }
    }
    HashGrid grid;
    grid.build(points, 0.2f);
    PointKdTree tree;
    tree.build(points);
    EXPECT_EQ(grid.size(), points.size() - broken);
    EXPECT_EQ(tree.size(), points.size() - broken);
    expect_agrees_with_brute_force(points, 82);

    const std::vector<Vec3f> all_nan(100, Vec3f(nan));
    grid.build(all_nan, 1.0f);
    tree.build(all_nan);
    EXPECT_EQ(grid.size(), 0u);
    EXPECT_EQ(tree.size(), 0u);
    size_t visits = 0;
    grid.for_each_in_radius({0, 0, 0}, [&](uint32_t) { ++visits; });
    tree.for_each_in_radius({0, 0, 0}, infinity, [&](uint32_t) { ++visits; });
    EXPECT_EQ(visits, 0u);
}

TEST(Degenerate, NonFiniteQueriesFindNothing) {
    const std::vector<Vec3f> points = uniform_box(1000, 90);
    HashGrid grid;
    grid.build(points, 100.0f);
    PointKdTree tree;
    tree.build(points);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    for (const Vec3f& q : {Vec3f(nan, 0, 0), Vec3f(0, infinity, 0), Vec3f(0, 0, -infinity)}) {
        size_t visits = 0;
        grid.for_each_in_radius(q, [&](uint32_t) { ++visits; });
        tree.for_each_in_radius(q, infinity, [&](uint32_t) { ++visits; });
        Neighbours out;
        tree.k_nearest(q, 5, infinity, out);
        EXPECT_EQ(visits, 0u);
        EXPECT_TRUE(out.empty());
    }
}

TEST(Degenerate, AllPointsIdentical) {
    const std::vector<Vec3f> same(5000, Vec3f(-0.25f, 0.5f, 1e3f));
    expect_agrees_with_brute_force(same, 100);
    PointKdTree tree;
    tree.build(same);
    Neighbours out;
    tree.k_nearest(same[0], 16, 0.0f, out);
    ASSERT_EQ(out.size(), 16u);
    for (uint32_t i = 0; i < 16; ++i) EXPECT_EQ(out[i].first, i) << "ties go to the smaller index";
}

TEST(Degenerate, RadiusZeroFindsExactCopiesOnly) {
    std::vector<Vec3f> points = uniform_box(2000, 110);
    points.push_back(points[17]);
    points.push_back(points[17]);
    HashGrid grid;
    grid.build(points, 0.0f);
    std::vector<uint32_t> found;
    grid.for_each_in_radius(points[17], [&](uint32_t i) { found.push_back(i); });
    EXPECT_EQ(found, (std::vector<uint32_t>{17, 2000, 2001}));
}

TEST(Degenerate, BadRadii) {
    const std::vector<Vec3f> points = uniform_box(100, 120);
    HashGrid grid;
    EXPECT_THROW(grid.build(points, -1.0f), std::invalid_argument);
    EXPECT_THROW(grid.build(points, std::numeric_limits<float>::quiet_NaN()), std::invalid_argument);
    EXPECT_THROW(grid.build(points, infinity), std::invalid_argument);
    PointKdTree tree;
    tree.build(points);
    size_t visits = 0;
    tree.for_each_in_radius(points[0], -1.0f, [&](uint32_t) { ++visits; });
    tree.for_each_in_radius(points[0], std::numeric_limits<float>::quiet_NaN(), [&](uint32_t) { ++visits; });
    Neighbours out;
    tree.k_nearest(points[0], 0, infinity, out);
    EXPECT_TRUE(out.empty());
    tree.k_nearest(points[0], -3, infinity, out);
    EXPECT_TRUE(out.empty());
    tree.k_nearest(points[0], 3, -1.0f, out);
    EXPECT_TRUE(out.empty());
    EXPECT_EQ(visits, 0u);
    // More neighbours asked for than there are points: all of them, in order.
    tree.k_nearest(points[0], 1000, infinity, out);
    EXPECT_EQ(out, brute_force_k_nearest(points, points[0], 1000, infinity));
}

TEST(Visitor, MayTakeTheSquaredDistance) {
    const std::vector<Vec3f> points = uniform_box(5000, 130);
    HashGrid grid;
    grid.build(points, 0.4f);
    PointKdTree tree;
    tree.build(points);
    const Vec3f q = points[3];
    size_t checked = 0, wrong = 0;
    auto check = [&](uint32_t i, float d2) {
        ++checked;
        wrong += d2 != distance_squared(points[i], q);
    };
    grid.for_each_in_radius(q, check);
    tree.for_each_in_radius(q, 0.4f, check);
    EXPECT_GT(checked, 2u);
    EXPECT_EQ(wrong, 0u);
}

// Rebuilding over a smaller set answers for the new set only and keeps the memory it had.
TEST(Rebuild, ReusesMemoryAndForgetsTheOldPoints) {
    const std::vector<Vec3f> big = uniform_box(40000, 140), small = plane_points(3000, 141);
    HashGrid grid;
    PointKdTree tree;
    grid.build(big, 0.1f);
    tree.build(big);
    const size_t grid_bytes = grid.memory_bytes(), tree_bytes = tree.memory_bytes();
    grid.build(small, 0.1f);
    tree.build(small);
    EXPECT_EQ(grid.memory_bytes(), grid_bytes);
    EXPECT_EQ(tree.memory_bytes(), tree_bytes);
    const std::vector<Vec3f> queries = queries_for(small, 200, 142);
    EXPECT_TRUE(compare_radius(small, queries, 0.1f, grid_query(grid)).clean());
    EXPECT_TRUE(compare_radius(small, queries, 0.1f, tree_query(tree, 0.1f)).clean());
}

// The visit order (not just the set) of every query is the same after a build on one thread and
// after one on all of them; the set is large enough for every parallel path of both builds.
TEST(Determinism, VisitOrderDoesNotDependOnTheThreadCount) {
    const std::vector<Vec3f> points = clustered_with_duplicates(300000, 150);
    const std::vector<Vec3f> queries = queries_for(points, 300, 151);
    const float radius = 0.01f;
    auto record = [&](int threads) {
        set_thread_count(threads);
        HashGrid grid;
        grid.build(points, radius);
        PointKdTree tree;
        tree.build(points);
        set_thread_count(0);
        std::vector<uint32_t> order;
        Neighbours nearest;
        for (const Vec3f& q : queries) {
            grid.for_each_in_radius(q, [&](uint32_t i) { order.push_back(i); });
            order.push_back(~0u);
            tree.for_each_in_radius(q, radius, [&](uint32_t i) { order.push_back(i); });
            order.push_back(~0u);
            tree.k_nearest(q, 16, infinity, nearest);
            for (const auto& n : nearest) order.push_back(n.first);
        }
        return order;
    };
    const std::vector<uint32_t> serial = record(1);
    const std::vector<uint32_t> parallel = record(0);
    const std::vector<uint32_t> two = record(2);
    EXPECT_GT(serial.size(), 10 * queries.size());
    EXPECT_TRUE(serial == parallel) << "visit order differs between 1 thread and " << thread_count();
    EXPECT_TRUE(serial == two) << "visit order differs between 1 and 2 threads";
}

// A comparison that cannot fail proves nothing: each wrong answer below must be reported.
TEST(NegativeControl, ARadiusOnePercentTooSmallIsCaught) {
    const std::vector<Vec3f> points = uniform_box(k_points, 160);
    const std::vector<Vec3f> queries = queries_for(points, 240, 161);
    PointKdTree tree;
    tree.build(points);
    const float radius = 0.3f;
    const Report r = compare_radius(points, queries, radius, tree_query(tree, radius * 0.99f));
    EXPECT_GT(r.differing, r.queries / 10) << "a 1 % smaller radius went unnoticed";
    HashGrid grid;
    grid.build(points, radius * 0.99f);
    EXPECT_GT(compare_radius(points, queries, radius, grid_query(grid)).differing, r.queries / 10);
}

TEST(NegativeControl, OnlyTheQuerysOwnCellIsCaught) {
    // A grid that reads only the query's own cell: the points of the same cell, found by brute force.
    const std::vector<Vec3f> points = uniform_box(k_points, 170);
    const std::vector<Vec3f> queries = queries_for(points, 240, 171);
    const float radius = 0.1f, cell = 2 * radius;
    auto own_cell = [&](const Vec3f& q, std::vector<uint32_t>& out) {
        for (uint32_t i : brute_force_in_radius(points, q, radius)) {
            bool same = true;
            for (int a = 0; a < 3; ++a) same &= std::floor(points[i][a] / cell) == std::floor(q[a] / cell);
            if (same) out.push_back(i);
        }
    };
    const Report r = compare_radius(points, queries, radius, own_cell);
    EXPECT_GT(r.differing, r.queries / 10) << "a one-cell grid went unnoticed";
}

TEST(NegativeControl, ReportingAPointTwiceIsCaught) {
    const std::vector<Vec3f> points = uniform_box(k_points, 180);
    const std::vector<Vec3f> queries = queries_for(points, 240, 181);
    PointKdTree tree;
    tree.build(points);
    auto twice = [&](const Vec3f& q, std::vector<uint32_t>& out) {
        tree.for_each_in_radius(q, 0.2f, [&](uint32_t i) { out.push_back(i); });
        if (!out.empty()) out.push_back(out.front());
    };
    const Report r = compare_radius(points, queries, 0.2f, twice);
    EXPECT_EQ(r.differing, 0u);
    EXPECT_GT(r.duplicates, r.queries / 10) << "duplicate reports went unnoticed";
}

TEST(NegativeControl, KNearestOffByOneIsCaught) {
    const std::vector<Vec3f> points = clustered_with_duplicates(k_points, 190);
    const std::vector<Vec3f> queries = queries_for(points, 240, 191);
    PointKdTree tree;
    tree.build(points);
    const Report r = compare_k_nearest(points, queries, 8, infinity, tree_k_nearest(tree, 7, infinity));
    EXPECT_EQ(r.differing, r.queries) << "seven neighbours passed for eight";
    // Ties broken by the larger index instead: the duplicates make such ties common.
    auto reversed_ties = [&](const Vec3f& q, Neighbours& out) {
        tree.k_nearest(q, 64, infinity, out);
        std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
            return a.second < b.second || (a.second == b.second && a.first > b.first);
        });
        out.resize(std::min<size_t>(out.size(), 8));
    };
    const Report ties = compare_k_nearest(points, queries, 8, infinity, reversed_ties);
    EXPECT_GT(ties.differing, 0u) << "ties broken the other way went unnoticed";
}

}  // namespace
