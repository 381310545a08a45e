// The two-level structure (accel/instance_bvh.h) against brute force over the same triangles
// flattened into world space by the test itself: closest t, which (instance, triangle) maps to
// which flattened triangle, any hit, and the memory of 10^4 instances of one mesh.
#include <gtest/gtest.h>
#include <cmath>
#include "accel/instance_bvh.h"
#include "geometry/teapot.h"
#include "test_meshes.h"

namespace neumann::test {
namespace {

Mesh teapot_mesh(int subdivisions) {
    const TriangleMesh t = make_utah_teapot(subdivisions);
    return Mesh{"teapot", t.positions, t.indices};
}

struct Flattened {
    Mesh mesh{"flattened"};
    std::vector<uint32_t> first_prim;  // per instance: its triangles' first index in mesh
};

// Independent of the code under test: each vertex through Transform::point, nothing shared.
Flattened flatten(const std::vector<Mesh>& protos, const std::vector<InstanceInput>& instances) {
    Flattened f;
    for (const InstanceInput& in : instances) {
        const Mesh& m = protos[in.prototype];
        f.first_prim.push_back(uint32_t(f.mesh.triangles()));
        const uint32_t base = uint32_t(f.mesh.positions.size());
        for (const Vec3f& p : m.positions) f.mesh.positions.push_back(in.object_to_world.point(p));
        for (uint32_t i : m.indices) f.mesh.indices.push_back(base + i);
    }
    return f;
}

// Rotation about a random axis, non-uniform scale (mirrored along one axis when asked),
// translation: every part of an affine map the traversal has to undo.
Transform random_transform(Pcg32& rng, float spread, bool mirror) {
    const Vec3f axis = random_direction(rng);
    Vec3f s{0.3f + 1.7f * rng.next_float(), 0.3f + 1.7f * rng.next_float(), 0.3f + 1.7f * rng.next_float()};
    if (mirror) s[int(rng.next_bounded(3))] *= -1;
    const Vec3f t = (Vec3f{rng.next_float(), rng.next_float(), rng.next_float()} * 2.0f - Vec3f(1.0f)) * spread;
    return Transform::translate(t) * Transform::rotate(360 * rng.next_float(), axis) * Transform::scale(s);
}

std::vector<std::unique_ptr<Accel>> build_protos(const std::vector<Mesh>& protos) {
    std::vector<std::unique_ptr<Accel>> built;
    for (const Mesh& m : protos) built.push_back(build_accel(AccelKind::Bvh, m.input()));
    return built;
}

TEST(InstanceBvh, AgreesWithBruteForceOverTheFlattenedTriangles) {
    const std::vector<Mesh> protos = {teapot_mesh(4), icosphere(2), random_soup(300, 7)};
    Pcg32 rng = Pcg32::stream(11, 3);
    std::vector<InstanceInput> instances;
    for (uint32_t i = 0; i < 120; ++i) instances.push_back({i % 3, random_transform(rng, 25, i % 4 == 1)});
    const Flattened flat = flatten(protos, instances);
    const auto oracle = build_accel(AccelKind::BruteForce, flat.mesh.input());
    const auto inst = build_instance_bvh(build_protos(protos), instances);
    ASSERT_EQ(inst->stats().skipped_triangles, 0u);

    size_t hits = 0, wrong_prim = 0, wrong_t = 0, wrong_miss = 0, wrong_any = 0, wrong_short = 0;
    for (const Ray& r : random_rays(flat.mesh, 3000, 5)) {
        Hit ho, hi;
        const bool bo = oracle->intersect(r, ho), bi = inst->intersect(r, hi);
        if (bo != bi) { ++wrong_miss; continue; }
        if (inst->occluded(r) != bo) ++wrong_any;
        if (!bo) continue;
        ++hits;
        ASSERT_LT(hi.instance, instances.size());
        const uint32_t mapped = flat.first_prim[hi.instance] + hi.prim;
        // The object-space test rounds differently: t agrees to a few ulps of the scene's size,
        // and the hit points to the oracle's own precision (its barycentrics on a 1e-3-sized
        // triangle 40 units from the origin are good to about 1e-2).
        const bool same_t = std::abs(ho.t - hi.t) <= 1e-4f * std::max(ho.t, 1.0f);
        if (!same_t) ++wrong_t;
        const Mesh& fm = flat.mesh;
        auto point = [&](uint32_t prim, float u, float v) {
            return fm.positions[fm.indices[3 * prim]] * (1 - u - v) + fm.positions[fm.indices[3 * prim + 1]] * u +
                   fm.positions[fm.indices[3 * prim + 2]] * v;
        };
        if (mapped != ho.prim) {
            if (!same_t) ++wrong_prim;  // another triangle is fine only at a tie
        } else if (length(point(ho.prim, ho.u, ho.v) - point(mapped, hi.u, hi.v)) > 2e-5f * (1 + length(r.o) + length(r.d) * ho.t)) {
            ++wrong_prim;  // the right triangle at the wrong place on it
        }
        // Nothing lies before the closest hit: a shadow ray stopping short of it is unblocked.
        Ray shorter = r;
        shorter.tmax = hi.t * 0.999f;
        if (inst->occluded(shorter)) ++wrong_short;
    }
    EXPECT_GT(hits, 1000u);
    // Rays through an open edge (the random soup has many) within rounding of it may hit on one
    // side and miss on the other: at most one in five hundred.
    EXPECT_LE(wrong_miss + wrong_t, hits / 500);
    EXPECT_LE(wrong_prim, hits / 500);
    EXPECT_EQ(wrong_any, 0u);
    EXPECT_EQ(wrong_short, 0u);
}

TEST(InstanceBvh, CountedQueriesAnswerAsThePlainOnes) {
    const std::vector<Mesh> protos = {icosphere(2)};
    Pcg32 rng = Pcg32::stream(3, 3);
    std::vector<InstanceInput> instances;
    for (int i = 0; i < 50; ++i) instances.push_back({0, random_transform(rng, 10, i % 2 == 0)});
    const auto inst = build_instance_bvh(build_protos(protos), instances);
    const Flattened flat = flatten(protos, instances);
    TraversalCounts c;
    for (const Ray& r : random_rays(flat.mesh, 500, 9)) {
        Hit a, b;
        const bool ha = inst->intersect(r, a), hb = inst->intersect_counted(r, b, c);
        ASSERT_EQ(ha, hb);
        if (ha) { EXPECT_EQ(a.t, b.t); EXPECT_EQ(a.instance, b.instance); EXPECT_EQ(a.prim, b.prim); }
        EXPECT_EQ(inst->occluded(r), inst->occluded_counted(r, c));
    }
    EXPECT_GT(c.nodes, 0u);
    EXPECT_GT(c.triangles, 0u);
}

TEST(InstanceBvh, OneInstanceAndUnusableOnes) {
    std::vector<Mesh> protos = {icosphere(1), Mesh{"empty"}};
    Mat4 singular;
    singular.m[1][1] = 0;
    std::vector<InstanceInput> instances = {{0, Transform::translate({5, 0, 0})}, {1, Transform{}},
                                            {0, Transform(singular, singular)}, {7, Transform{}}};
    const auto inst = build_instance_bvh(build_protos(protos), instances);
    EXPECT_EQ(inst->stats().skipped_triangles, 3u);  // the empty prototype, the singular map, the bad index
    Hit h;
    ASSERT_TRUE(inst->intersect(Ray{{5, 0, -10}, {0, 0, 1}}, h));
    EXPECT_EQ(h.instance, 0u);
    EXPECT_NEAR(h.t, 9.0f, 0.1f);
    EXPECT_FALSE(inst->intersect(Ray{{0, 0, -10}, {0, 0, 1}}, h));
    EXPECT_FALSE(inst->intersect(Ray{{5, 0, -10}, {0, 0, std::nanf("")}}, h));
    const auto none = build_instance_bvh(build_protos(protos), {});
    EXPECT_FALSE(none->intersect(Ray{{5, 0, -10}, {0, 0, 1}}, h));
    EXPECT_FALSE(none->occluded(Ray{{5, 0, -10}, {0, 0, 1}}));
}

// 10^4 teapots: the two-level structure holds one teapot's BVH and a record per instance, the
// flattened one ten thousand teapots' worth of nodes and triangle blocks.
TEST(InstanceBvh, TenThousandInstancesCostOneMeshPlusTheirRecords) {
    const std::vector<Mesh> protos = {teapot_mesh(2)};
    const size_t one_mesh = build_accel(AccelKind::Bvh, protos[0].input())->stats().bytes;
    Pcg32 rng = Pcg32::stream(5, 3);
    std::vector<InstanceInput> instances;
    for (int i = 0; i < 10000; ++i) instances.push_back({0, random_transform(rng, 300, i % 3 == 0)});
    const auto inst = build_instance_bvh(build_protos(protos), instances);
    const Flattened flat = flatten(protos, instances);
    const size_t flat_bytes = build_accel(AccelKind::Bvh, flat.mesh.input())->stats().bytes;
    const size_t inst_bytes = inst->stats().bytes;
    std::printf("one teapot (%zu triangles) %zu B; 10^4 instances %zu B; flattened %zu B (%.0fx)\n",
                protos[0].triangles(), one_mesh, inst_bytes, flat_bytes, double(flat_bytes) / double(inst_bytes));
    // A record (two 4x4 matrices, a pointer, an index) and a top-level node per instance.
    EXPECT_LE(inst_bytes, one_mesh + 10000 * 256);
    EXPECT_GT(flat_bytes, 20 * inst_bytes);
}

}  // namespace
}  // namespace neumann::test
