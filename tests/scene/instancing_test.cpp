// Scene queries on instanced meshes (scene/mesh_instance.h) against the same triangles flattened
// into world space by the test: every field of SurfaceHit, any hit, cut-outs through a material
// override, and rays spawned from instanced hits far from the origin.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "geometry/teapot.h"
#include "math/frame.h"
#include "math/rng.h"
#include "math/warps.h"
#include "scene/scene.h"

using namespace neumann;

namespace {

Vec3f random_unit(Pcg32& rng) { return square_to_uniform_sphere({rng.next_float(), rng.next_float()}); }

// Each random number is drawn in its own statement: the order in which a call's arguments (or an
// overloaded operator's operands) are evaluated is unspecified, and GCC and clang differ, so
// draws inside one expression would give each compiler other scenes and rays.
Transform random_transform(Pcg32& rng, float spread, bool mirror) {
    Vec3f s{0.3f + 1.7f * rng.next_float(), 0.3f + 1.7f * rng.next_float(), 0.3f + 1.7f * rng.next_float()};
    if (mirror) s[int(rng.next_bounded(3))] *= -1;
    const Vec3f t = (Vec3f{rng.next_float(), rng.next_float(), rng.next_float()} * 2.0f - Vec3f(1.0f)) * spread;
    const float angle = 360 * rng.next_float();
    const Vec3f axis = random_unit(rng);
    return Transform::translate(t) * Transform::rotate(angle, axis) * Transform::scale(s);
}

MeshPrototype teapot_prototype(int subdivisions) {
    const TriangleMesh t = make_utah_teapot(subdivisions);
    MeshPrototype p;
    p.name = "teapot";
    p.positions = t.positions;
    p.normals = t.normals;
    p.uvs = t.uvs;
    p.indices = t.indices;
    p.tri_material.assign(t.triangle_count(), 0);
    return p;
}

void add_materials(Scene& s) {
    s.materials.push_back({"grey", Bsdf(Lambert{.albedo = Spectrum(0.5f)}), -1});
    s.materials.push_back({"red", Bsdf(Lambert{.albedo = Spectrum(0.8f, 0.1f, 0.1f)}), -1});
    Material hole{"hole", Bsdf(Lambert{.albedo = Spectrum(0.5f)}), -1};
    hole.opacity = 0;  // a cut-out everywhere: invisible
    s.materials.push_back(hole);
}

// The reference: each instance's vertices through the transform here, normals by the inverse
// transpose and renormalised, the override applied per triangle.
void flatten_into(const Scene& inst, Scene& flat, std::vector<uint32_t>& first_prim) {
    for (const MeshInstance& in : inst.instances) {
        const MeshPrototype& p = inst.prototypes[in.prototype];
        first_prim.push_back(uint32_t(flat.triangle_count()));
        const uint32_t base = uint32_t(flat.positions.size());
        for (size_t v = 0; v < p.positions.size(); ++v) {
            flat.positions.push_back(in.object_to_world.point(p.positions[v]));
            flat.normals.push_back(normalize(in.object_to_world.normal(p.normals[v])));
            flat.uvs.push_back(p.uvs[v]);
        }
        for (uint32_t i : p.indices) flat.indices.push_back(base + i);
        for (uint32_t m : p.tri_material) {
            flat.tri_material.push_back(in.material >= 0 ? uint32_t(in.material) : m);
            flat.tri_light.push_back(-1);
        }
    }
}

TEST(Instancing, SurfaceHitsMatchTheFlattenedScene) {
    Scene inst, flat;
    add_materials(inst);
    add_materials(flat);
    inst.prototypes.push_back(teapot_prototype(4));
    Pcg32 rng = Pcg32::stream(21, 0);
    for (int i = 0; i < 200; ++i)
        inst.instances.push_back({0, random_transform(rng, 30, i % 3 == 1), i % 5 == 2 ? 1 : i % 7 == 3 ? 2 : -1});
    std::vector<uint32_t> first_prim;
    flatten_into(inst, flat, first_prim);
    inst.finalize(AccelKind::Bvh);
    flat.finalize(AccelKind::Bvh);
    ASSERT_NE(inst.instance_accel(), nullptr);
    EXPECT_EQ(inst.triangle_count(), 0u);  // nothing was placed once, nothing flattened

    int hits = 0, ties = 0, cutout_hits = 0, bad_found = 0, bad_t = 0, bad_prim = 0, bad_p = 0, bad_ng = 0, bad_ns = 0,
        bad_uv = 0, bad_material = 0, bad_occluded = 0;
    const Bounds3f b = flat.bounds();
    for (int i = 0; i < 20000; ++i) {
        Ray r;
        r.o = b.lo + (b.hi - b.lo) * Vec3f{rng.next_float(), rng.next_float(), rng.next_float()};
        const Vec3f dir = random_unit(rng);
        r.d = dir * (0.5f + rng.next_float());  // not unit: t is in units of |d|
        SurfaceHit hi, hf;
        const bool fi = inst.intersect(r, hi), ff = flat.intersect(r, hf);
        if (inst.occluded(r) != flat.occluded(r)) ++bad_occluded;
        if (fi != ff) { ++bad_found; continue; }
        if (!fi) continue;
        ++hits;
        ASSERT_LT(hi.instance, inst.instances.size());
        cutout_hits += inst.instances[hi.instance].material == 2;
        // t agrees to 1e-4 relative or, for a hit near the ray's origin, to the rounding of the
        // origin's map into object space (and of the flattened vertices' map into world space): a
        // few ulps of the coordinates, stretched along the ray by 1 / cos. A grazing ray's t is
        // ill-conditioned (and an edge within rounding may be hit on either side): such hits are
        // counted, not compared.
        const float len = length(r.d), cos_n = std::abs(dot(r.d, hf.ng)) / len;
        const float coordinate_ulps = 16 * std::numeric_limits<float>::epsilon() * (max_component(abs(r.o)) + 1);
        const bool same_t = std::abs(hi.t - hf.t) * len <= 1e-4f * hf.t * len + coordinate_ulps / std::max(cos_n, 1e-3f);
        if (!same_t) { ++bad_t; continue; }
        if (first_prim[hi.instance] + hi.prim != hf.prim) { ++ties; continue; }  // either triangle at one t
        if (length(hi.p - hf.p) > 1e-4f * (1 + length(hf.p))) ++bad_p;
        if (dot(hi.ng, hf.ng) < 0.9999f) ++bad_ng;
        if (dot(hi.ns, hf.ns) < 0.999f) ++bad_ns;
        if (std::abs(hi.uv.x - hf.uv.x) + std::abs(hi.uv.y - hf.uv.y) > 1e-3f) ++bad_uv;
        if (hi.material != hf.material || hi.light != -1) ++bad_material;
        // Off the flattened surface (along its normal) the instanced point is within the bounds:
        // along the surface the two differ by their barycentrics' rounding, which is harmless.
        if (std::abs(dot(hi.p - hf.p, hf.ng)) > dot(abs(hf.ng), hi.p_error + hf.p_error)) ++bad_p;
    }
    EXPECT_GT(hits, 3000);
    EXPECT_EQ(cutout_hits, 0);  // instances whose override is a hole are never hit
    EXPECT_LE(bad_found + bad_t + ties, hits / 1000);
    EXPECT_EQ(bad_prim, 0);
    EXPECT_EQ(bad_p, 0);
    EXPECT_EQ(bad_ng, 0);
    EXPECT_EQ(bad_ns, 0);
    EXPECT_EQ(bad_uv, 0);
    EXPECT_EQ(bad_material, 0);
    EXPECT_EQ(bad_occluded, 0);
}

TEST(Instancing, APrototypePlacedOnceIsFlattened) {
    Scene s;
    add_materials(s);
    s.prototypes.push_back(teapot_prototype(2));
    s.instances.push_back({0, Transform::translate({1, 2, 3}), 1});
    s.finalize(AccelKind::Bvh);
    EXPECT_EQ(s.instance_accel(), nullptr);
    EXPECT_TRUE(s.instances.empty());
    ASSERT_EQ(s.triangle_count(), s.prototypes[0].triangle_count());
    EXPECT_EQ(s.tri_material[0], 1u);
    EXPECT_EQ(s.positions[0], s.prototypes[0].positions[0] + Vec3f(1, 2, 3));
}

// Rays leaving instanced hits far from the origin (up to 1e6, where the world-to-object map's
// rounding is many ulps of the object-space coordinates) never hit the surface they leave.
TEST(Instancing, SpawnedRaysNeverHitTheInstanceTheyLeave) {
    Pcg32 rng = Pcg32::stream(33, 0);
    int points = 0, self_hits = 0, shadow_self_hits = 0;
    for (int k = 0; k < 200; ++k) {
        const float distance = std::pow(10.0f, 6 * rng.next_float());
        const float size = distance / std::pow(10.0f, 3 * rng.next_float()) + 1e-3f;
        Scene scene;
        add_materials(scene);
        MeshPrototype tri;
        tri.positions = {{-0.6f, -0.4f, 0}, {0.7f, -0.5f, 0}, {-0.1f, 0.8f, 0}};
        tri.indices = {0, 1, 2};
        tri.tri_material = {0};
        scene.prototypes.push_back(tri);
        const Vec3f centre = random_unit(rng) * distance;
        const float angle = 360 * rng.next_float();
        const Vec3f axis = random_unit(rng);
        const float stretch = 0.5f + rng.next_float();
        const Transform place = Transform::translate(centre) * Transform::rotate(angle, axis) *
                                Transform::scale(Vec3f(size, size * stretch, size));
        scene.instances.push_back({0, place, -1});
        scene.instances.push_back({0, Transform::translate(-centre * 3.0f) * place, -1});  // elsewhere: two uses
        scene.finalize(AccelKind::Bvh);
        const Vec3f aim = place.point({0.05f * (rng.next_float() - 0.5f), 0.05f * (rng.next_float() - 0.5f), 0});
        const Vec3f n = normalize(place.normal({0, 0, 1}));
        const Vec3f from = aim + normalize(n + random_unit(rng) * 0.5f) * (3 * size);
        SurfaceHit hit;
        if (!scene.intersect({from, aim - from}, hit)) continue;
        ++points;
        const float ambiguous = 8 * (dot(abs(hit.ng), hit.p_error) + max_component(hit.p_error));
        for (int i = 0; i < 200; ++i) {
            const Vec3f w = random_unit(rng);
            SurfaceHit h2;
            if (scene.intersect(spawn_ray(hit, w), h2) && h2.instance == hit.instance) ++self_hits;
            const Vec3f target = hit.p + w * (size * std::pow(10.0f, 3 * rng.next_float() - 3));  // never as far as the other
            if (std::abs(dot(target - hit.p, hit.ng)) < ambiguous) continue;
            if (scene.occluded(spawn_ray_to(hit, target))) ++shadow_self_hits;
        }
    }
    EXPECT_GT(points, 150);
    EXPECT_EQ(self_hits, 0);
    EXPECT_EQ(shadow_self_hits, 0);
}

}  // namespace
