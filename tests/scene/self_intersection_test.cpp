// Rays spawned from a hit never hit the surface they leave (docs/TESTING.md). 1000 hit points, half
// on a triangle and half on an analytic sphere, at distances from the origin spread log-uniformly
// over 1e-8 .. 1e8, sizes up to 1e4 times smaller, randomly rotated; from each, 1000 rays in random
// directions (spawn_ray) and 1000 shadow rays to random points (spawn_ray_to), both sides.
// Controls: a fixed offset of 1e-4 instead of the error bounds gives about 67,000 self-hits here,
// and a float (not double) geometric normal, whose squared length underflows on 1e-12-sized
// triangles, gave 343.
#include <gtest/gtest.h>

#include <cmath>

#include "math/frame.h"
#include "math/rng.h"
#include "math/warps.h"
#include "scene/scene.h"
#include "stat/seed.h"

using namespace neumann;

namespace {

constexpr int k_points = 1000, k_rays = 1000;

float log_uniform(Pcg32& rng, float lo_exp, float hi_exp) {
    return std::pow(10.0f, lo_exp + (hi_exp - lo_exp) * rng.next_float());
}

Vec3f random_unit(Pcg32& rng) { return square_to_uniform_sphere({rng.next_float(), rng.next_float()}); }

struct Counts {
    int points = 0, spawn_self_hits = 0, shadow_self_hits = 0, rays = 0;
};

/// One configuration: a triangle or a sphere of size `size` whose centre lies `distance` from the
/// world origin in a random direction; a hit on it from outside; then the spawned rays.
void fire(Pcg32& rng, bool sphere, Counts& c) {
    // Much further away than 1e4 sizes, float cannot tell the triangle's vertices apart.
    const float distance = log_uniform(rng, -8, 8);
    const float size = distance / log_uniform(rng, 0, 4);
    const Vec3f centre = random_unit(rng) * distance;
    const Frame rot(random_unit(rng));  // random orientation
    Scene scene;
    scene.materials.push_back({"m", Bsdf(Lambert{.albedo = Spectrum(0.5f)}), -1});
    if (sphere) {
        scene.spheres.push_back({centre, size, 0, -1});
    } else {
        for (Vec3f p : {Vec3f(-0.6f, -0.4f, 0), Vec3f(0.7f, -0.5f, 0), Vec3f(-0.1f, 0.8f, 0)})
            scene.positions.push_back(centre + rot.to_world(p * size));
        scene.normals.assign(3, Vec3f(0.0f));
        scene.uvs.assign(3, Vec2f(0, 0));
        scene.indices = {0, 1, 2};
        scene.tri_material = {0};
        scene.tri_light = {-1};
    }
    scene.finalize(AccelKind::Bvh);
    // A hit from outside, aimed at a point near the middle of the surface.
    const Vec3f n0 = sphere ? random_unit(rng) : rot.n;
    const Vec3f aim = sphere ? centre + n0 * size
                             : centre + rot.to_world(Vec3f{0.1f * (rng.next_float() - 0.5f), 0.1f * (rng.next_float() - 0.5f), 0} * size);
    const Vec3f from_dir = normalize(n0 + random_unit(rng) * 0.5f);
    const Vec3f origin = aim + from_dir * (3 * size);
    SurfaceHit hit;
    if (!scene.intersect({origin, aim - origin}, hit)) return;  // (does not happen; counted below)
    ++c.points;
    // How far from the tangent plane a point must be for its side to be certain.
    const float ambiguous = 8 * (dot(abs(hit.ng), hit.p_error) + max_component(hit.p_error));
    for (int i = 0; i < k_rays; ++i) {
        const Vec3f w = random_unit(rng);
        const bool outward = dot(w, hit.ng) > 0;  // the sphere's ng points out
        // Spawned ray: any hit on a triangle, or on the sphere when leaving outward, is the
        // surface itself. Inward into the sphere, the far side is legitimately hit at the chord
        // length 2 r |cos|; only a hit much closer than that is a self-hit (grazing directions,
        // whose chord is within rounding of zero, are left out).
        const float cos_n = std::abs(dot(w, hit.ng));
        if (sphere && !outward && cos_n < 1e-3f) continue;  // grazing chord within rounding of 0
        SurfaceHit h2;
        const Ray r = spawn_ray(hit, w);
        if (scene.intersect(r, h2)) {
            const bool legit = sphere && !outward && h2.t * length(r.d) > size * cos_n;
            if (!legit) ++c.spawn_self_hits;
        }
        // Shadow ray to a point off the surface: outward anywhere up to 100 sizes away; inward
        // into the sphere, a point inside it (before the far side).
        Vec3f target;
        if (!sphere || outward) {
            target = hit.p + w * (size * log_uniform(rng, -3, 2));
        } else {
            target = hit.p + w * (size * cos_n * rng.next_float() * 1.5f);  // chord is 2 r cos
        }
        if (std::abs(dot(target - hit.p, hit.ng)) < ambiguous) continue;  // side within rounding
        if (scene.occluded(spawn_ray_to(hit, target))) ++c.shadow_self_hits;
        ++c.rays;
    }
}

}  // namespace

TEST(SelfIntersection, SpawnedRaysNeverHitTheSurfaceTheyLeave) {
    Pcg32 rng = Pcg32::stream(neumann::stat::test_seed(0x5e1f), 0);
    Counts tri, sph;
    for (int i = 0; i < k_points; ++i) fire(rng, i % 2 == 1, i % 2 ? sph : tri);
    EXPECT_EQ(tri.points, k_points / 2);
    EXPECT_EQ(sph.points, k_points / 2);
    EXPECT_GT(tri.rays + sph.rays, k_points * k_rays * 3 / 4);  // the shadow rays did run
    EXPECT_EQ(tri.spawn_self_hits, 0) << "triangles, spawn_ray";
    EXPECT_EQ(tri.shadow_self_hits, 0) << "triangles, spawn_ray_to";
    EXPECT_EQ(sph.spawn_self_hits, 0) << "spheres, spawn_ray";
    EXPECT_EQ(sph.shadow_self_hits, 0) << "spheres, spawn_ray_to";
}
