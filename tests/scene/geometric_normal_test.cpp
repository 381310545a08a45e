// A hit's geometric normal, read from the table Scene::finalize fills, is the one of the triangle
// that was hit, bit for bit as geometric_normal() computes it from the vertices (a table indexed
// wrongly, or left stale, shows here), on a soup of random triangles of every orientation and on
// a soup 1e-12 in size, whose cross products underflow in float.
#include <gtest/gtest.h>

#include "math/rng.h"
#include "math/warps.h"
#include "scene/scene.h"
#include "stat/seed.h"

namespace neumann {
namespace {

Vec3f random_point(Pcg32& rng, float scale) {
    const float x = rng.next_float(), y = rng.next_float(), z = rng.next_float();
    return Vec3f(x - 0.5f, y - 0.5f, z - 0.5f) * scale;
}

void expect_normals_of_hit_triangles(float size, uint64_t seed) {
    Pcg32 rng(stat::test_seed(seed), 0);
    Scene scene;
    scene.materials.push_back({"m", Bsdf(Lambert{.albedo = Spectrum(0.5f)}), -1});
    constexpr int k_triangles = 300;
    for (int t = 0; t < k_triangles; ++t) {
        const Vec3f c = random_point(rng, 10 * size);
        for (int k = 0; k < 3; ++k) scene.positions.push_back(c + random_point(rng, size));
        for (int k = 0; k < 3; ++k) scene.indices.push_back(uint32_t(3 * t + k));
        scene.tri_material.push_back(0);
        scene.tri_light.push_back(-1);
    }
    scene.normals.assign(scene.positions.size(), Vec3f(0.0f));
    scene.uvs.assign(scene.positions.size(), Vec2f(0, 0));
    scene.finalize(AccelKind::Bvh);
    int hits = 0;
    for (int t = 0; t < k_triangles; ++t) {
        // Aimed at the centroid of triangle t from a random point, so that every triangle is hit
        // (by it or by one in front of it).
        const uint32_t* idx = &scene.indices[size_t(t) * 3];
        const Vec3f target = (scene.positions[idx[0]] + scene.positions[idx[1]] + scene.positions[idx[2]]) / 3.0f;
        const Vec3f o = random_point(rng, 30 * size);
        SurfaceHit hit;
        if (!scene.intersect(Ray{o, target - o}, hit)) continue;
        ASSERT_LT(hit.prim, uint32_t(k_triangles));
        const uint32_t* h = &scene.indices[size_t(hit.prim) * 3];
        const Vec3f ng = geometric_normal(scene.positions[h[0]], scene.positions[h[1]], scene.positions[h[2]]);
        EXPECT_TRUE(hit.ng.x == ng.x && hit.ng.y == ng.y && hit.ng.z == ng.z) << "triangle " << hit.prim << ", size " << size;
        ++hits;
    }
    EXPECT_GT(hits, k_triangles / 2);
}

TEST(GeometricNormal, OfTheHitTriangleBitForBit) {
    expect_normals_of_hit_triangles(1.0f, 61);
    expect_normals_of_hit_triangles(1e-12f, 62);
}

}  // namespace
}  // namespace neumann
