// Utah teapot tessellation: counts, the documented bounding box, unit outward normals, winding,
// and the patch data checked against the independently tessellated shared teapot.obj.
#include <gtest/gtest.h>
#include <cmath>
#include "geometry/teapot.h"
#include "geometry/triangle.h"
#include "scene/loaders/obj_loader.h"
#include "test_paths.h"

using namespace neumann;

TEST(Teapot, CountsFollowTheSubdivision) {
    for (int n : {1, 3, 8}) {
        const TriangleMesh m = make_utah_teapot(n);
        // One triangle instead of two in each of the n cells along the 8 collapsed pole edges.
        EXPECT_EQ(m.triangle_count(), size_t(32 * n * n * 2 - 8 * n) - (n == 1 ? 4 : 0)) << n;
        EXPECT_EQ(m.positions.size(), size_t(32 * (n + 1) * (n + 1)));
        EXPECT_EQ(m.normals.size(), m.positions.size());
        EXPECT_EQ(m.uvs.size(), m.positions.size());
        for (uint32_t i : m.indices) ASSERT_LT(i, m.positions.size());
    }
}

TEST(Teapot, BoundingBoxIsTheClassicYUpBox) {
    // shared/scenes/README.md: min (-3, 0, -2), max (3.434, 3.15, 2). The spout's maximum lies
    // inside a patch, so a fine tessellation approaches it from below.
    const Bounds3f b = make_utah_teapot(24).bounds();
    EXPECT_NEAR(b.lo.x, -3.0f, 1e-5f);
    EXPECT_NEAR(b.lo.y, 0.0f, 1e-5f);
    EXPECT_NEAR(b.lo.z, -2.0f, 1e-5f);
    EXPECT_NEAR(b.hi.x, 3.434f, 2e-3f);
    EXPECT_NEAR(b.hi.y, 3.15f, 1e-5f);
    EXPECT_NEAR(b.hi.z, 2.0f, 1e-5f);
}

TEST(Teapot, NormalsAreUnitOutwardAndMatchTheWinding) {
    const int n = 8;
    const TriangleMesh m = make_utah_teapot(n);
    for (const Vec3f& nrm : m.normals) ASSERT_NEAR(length(nrm), 1.0f, 1e-5f);
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3f a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        const Vec3f g = cross(b - a, c - a);
        ASSERT_GE(length(g), 1e-7f) << "triangle " << t;  // not even a rounding-noise sliver at the poles
        const Vec3f s = m.normals[m.indices[3 * t]] + m.normals[m.indices[3 * t + 1]] + m.normals[m.indices[3 * t + 2]];
        ASSERT_GT(dot(g, s), 0.0f) << "triangle " << t;
    }
    // The body (patches 5-12) faces away from the vertical axis everywhere.
    const size_t per_patch = size_t(n + 1) * size_t(n + 1);
    for (size_t v = 4 * per_patch; v < 12 * per_patch; ++v)
        ASSERT_GT(m.normals[v].x * m.positions[v].x + m.normals[v].z * m.positions[v].z, 0.0f) << v;
    // Poles: the knob's top faces up, the bottom's centre faces down.
    EXPECT_GT(m.normals[20 * per_patch].y, 0.999f);
    EXPECT_LT(m.normals[28 * per_patch].y, -0.999f);
    EXPECT_NEAR(m.positions[20 * per_patch].y, 3.15f, 1e-6f);
    EXPECT_NEAR(m.positions[28 * per_patch].y, 0.0f, 1e-6f);
}

double surface_area(const std::vector<Vec3f>& p, const std::vector<uint32_t>& idx) {
    double area = 0;
    for (size_t t = 0; t + 2 < idx.size(); t += 3) area += 0.5 * double(length(cross(p[idx[t + 1]] - p[idx[t]], p[idx[t + 2]] - p[idx[t]])));
    return area;
}

TEST(Teapot, NoTriangleIsDegenerateAndOnlyZeroAreaOnesAreLeftOut) {
    for (int n : {1, 2, 8, 10}) {
        const TriangleMesh m = make_utah_teapot(n);
        size_t degenerate = 0;
        for (size_t t = 0; t < m.triangle_count(); ++t)
            degenerate += triangle_is_degenerate(m.positions[m.indices[3 * t]], m.positions[m.indices[3 * t + 1]],
                                                 m.positions[m.indices[3 * t + 2]]);
        EXPECT_EQ(degenerate, 0u) << n;
        // The full grid, two triangles in every cell, on the same vertices: the area is the same.
        std::vector<uint32_t> grid;
        for (uint32_t patch = 0; patch < 32; ++patch)
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const uint32_t a = patch * uint32_t((n + 1) * (n + 1)) + uint32_t(i * (n + 1) + j), b = a + 1;
                    const uint32_t c = a + uint32_t(n + 1), d = c + 1;
                    grid.insert(grid.end(), {a, d, c, a, b, d});
                }
        const double area = surface_area(m.positions, m.indices);
        EXPECT_NEAR(area, surface_area(m.positions, grid), 1e-6 * area) << n;
    }
    // And the area of the tessellation before zero-area triangles were left out (52.5370288 at
    // subdivision 8, with the Bernstein-sum positions of then), 52.9 being about the limit.
    EXPECT_NEAR(surface_area(make_utah_teapot(8).positions, make_utah_teapot(8).indices), 52.5370288, 52.5370288 * 1e-4);
}

TEST(Teapot, UvsAreThePatchParameters) {
    const int n = 4;
    const TriangleMesh m = make_utah_teapot(n);
    for (int patch : {0, 13, 31}) {
        const size_t base = size_t(patch) * 25;
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
                const size_t v = base + size_t(i * (n + 1) + j);
                EXPECT_EQ(m.uvs[v].x, float(i) / n);
                EXPECT_EQ(m.uvs[v].y, float(j) / n);
                const Vec3f p = utah_teapot_point(patch, m.uvs[v].x, m.uvs[v].y);
                EXPECT_EQ(m.positions[v], p);
            }
    }
}

TEST(Teapot, SurfaceIsMirrorSymmetricAboutTheXYPlane) {
    // A mistyped control point almost always breaks the z -> -z symmetry of the pot.
    const TriangleMesh m = make_utah_teapot(6);
    int unmatched = 0;
    for (const Vec3f& p : m.positions) {
        const Vec3f mirrored{p.x, p.y, -p.z};
        float best = infinity;
        for (const Vec3f& o : m.positions) best = std::min(best, distance_squared(o, mirrored));
        unmatched += best > 1e-10f;
    }
    EXPECT_EQ(unmatched, 0);
}

TEST(Teapot, SharedTeapotObjVerticesLieOnOurSurface) {
    // teapot.obj was tessellated from the same patches by other software; each of its vertices
    // must be on one of our patches. Nearest grid vertex first, then Gauss-Newton on (u, v).
    const std::string path = test::shared_scenes_dir() + "/teapot/teapot.obj";
    NEU_REQUIRE_FILE(path);
    Diagnostics d;
    auto obj = load_obj(path, d);
    ASSERT_TRUE(obj) << d.to_string();
    const int n = 16;
    const TriangleMesh m = make_utah_teapot(n);
    const size_t per_patch = size_t(n + 1) * size_t(n + 1);
    double worst = 0;
    for (const Vec3f& q : obj->mesh.positions) {
        float best_d = infinity;
        for (const Vec3f& p : m.positions) best_d = std::min(best_d, distance_squared(q, p));
        // Refine on the patch of the nearest vertex and on any other patch whose grid is as close.
        double nearest = infinity;
        for (size_t v = 0; v < m.positions.size(); ++v) {
            if (distance_squared(q, m.positions[v]) > best_d * 4 + 1e-4f) continue;
            const int patch = int(v / per_patch);
            double u = m.uvs[v].x, w = m.uvs[v].y;
            for (int it = 0; it < 20; ++it) {
                const double h = 1e-4;
                const Vec3f p = utah_teapot_point(patch, float(u), float(w));
                const Vec3f pu = (utah_teapot_point(patch, float(std::min(u + h, 1.0)), float(w)) -
                                  utah_teapot_point(patch, float(std::max(u - h, 0.0)), float(w))) /
                                 float(std::min(u + h, 1.0) - std::max(u - h, 0.0));
                const Vec3f pv = (utah_teapot_point(patch, float(u), float(std::min(w + h, 1.0))) -
                                  utah_teapot_point(patch, float(u), float(std::max(w - h, 0.0)))) /
                                 float(std::min(w + h, 1.0) - std::max(w - h, 0.0));
                const Vec3f r = p - q;
                // Solve the 2x2 normal equations [pu.pu pu.pv; pu.pv pv.pv] delta = -[pu.r; pv.r].
                const double a = dot(pu, pu), b = dot(pu, pv), c = dot(pv, pv);
                const double det = a * c - b * b;
                if (std::fabs(det) < 1e-12) break;
                const double du = -(c * dot(pu, r) - b * dot(pv, r)) / det;
                const double dv = -(a * dot(pv, r) - b * dot(pu, r)) / det;
                u = std::clamp(u + du, 0.0, 1.0);
                w = std::clamp(w + dv, 0.0, 1.0);
            }
            nearest = std::min<double>(nearest, distance(q, utah_teapot_point(patch, float(u), float(w))));
        }
        worst = std::max(worst, nearest);
    }
    std::printf("  worst distance of a teapot.obj vertex to the surface: %.2e\n", worst);
    EXPECT_LT(worst, 1e-3);
}

TEST(Teapot, SharedTeapotObjIsOurTessellationAtTenByTen) {
    // teapot.obj (6,320 triangles = 32 patches x 10 x 10 cells x 2, less the 80 pole cells) is the
    // published patches evaluated by other software at u, v = i/10: its vertices and ours at
    // subdivision 10 must be the same set, compared without our evaluator.
    const std::string path = test::shared_scenes_dir() + "/teapot/teapot.obj";
    NEU_REQUIRE_FILE(path);
    Diagnostics d;
    auto obj = load_obj(path, d);
    ASSERT_TRUE(obj) << d.to_string();
    const TriangleMesh m = make_utah_teapot(10);
    EXPECT_EQ(obj->mesh.triangle_count(), m.triangle_count());
    auto worst_nearest = [](const std::vector<Vec3f>& from, const std::vector<Vec3f>& to) {
        float worst = 0;
        for (const Vec3f& q : from) {
            float best = infinity;
            for (const Vec3f& p : to) best = std::min(best, distance_squared(q, p));
            worst = std::max(worst, best);
        }
        return std::sqrt(worst);
    };
    const float obj_to_ours = worst_nearest(obj->mesh.positions, m.positions);
    const float ours_to_obj = worst_nearest(m.positions, obj->mesh.positions);
    std::printf("  teapot.obj vs subdivision 10: worst %.2e one way, %.2e the other\n", obj_to_ours, ours_to_obj);
    EXPECT_LT(obj_to_ours, 2e-5f);  // the file prints 6 decimals
    EXPECT_LT(ours_to_obj, 2e-5f);
    // Negative control: subdivision 9 is the same surface, but not the same vertices.
    EXPECT_GT(worst_nearest(obj->mesh.positions, make_utah_teapot(9).positions), 1e-3f);
}
