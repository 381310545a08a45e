// The scene as integrators see it: all triangles merged into one indexed list behind one
// accelerator, instanced meshes behind a second, two-level one (only when the scene has
// instances), analytic spheres beside them, materials, lights and the camera. How to render it
// (integrator, samples, film) is not part of it: see scene_file/render_settings.h.
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "accel/accel.h"
#include "core/diagnostics.h"
#include "core/image.h"
#include "lights/light.h"
#include "lights/light_sampler.h"
#include "materials/material.h"
#include "scene/camera.h"
#include "scene/ray_log.h"
#include "scene/mesh_instance.h"

namespace neumann {

struct Sphere {
    Vec3f center;
    float radius;
    uint32_t material;
    int32_t light = -1;  // index into Scene::lights when emissive
};

/// Everything known about a ray's closest intersection.
struct SurfaceHit {
    float t = infinity;
    Vec3f p;
    Vec3f p_error;      // conservative bound of the floating-point error in p (per axis)
    Vec3f ng;           // geometric normal: normalize((v1-v0) x (v2-v0)) / outward for spheres
    Vec3f ns;           // shading normal, in the hemisphere of ng
    Vec2f uv;           // texture coordinates; (0, 0) on untextured materials
    uint32_t material = 0;
    int32_t light = -1;  // emitter index or -1
    uint32_t prim = invalid_prim;  // triangle index, or triangle_count + sphere index; instanced:
                                   // the triangle's index in its prototype
    uint32_t instance = invalid_prim;  // index into Scene::instances, or invalid_prim
    Frame shading;       // built from ns
};

class Scene {
  public:
    // Merged triangle geometry (world space).
    std::vector<Vec3f> positions;
    std::vector<Vec3f> normals;    // per vertex; zero vectors where a mesh had none
    std::vector<Vec2f> uvs;        // per vertex; zeros where a mesh had none
    std::vector<uint32_t> indices;
    std::vector<uint32_t> tri_material;
    std::vector<int32_t> tri_light;
    std::vector<Sphere> spheres;
    // Instanced geometry (mesh_instance.h). Emitting meshes are never prototypes: lights sample
    // world-space triangles, so scene readers flatten them into the arrays above.
    std::vector<MeshPrototype> prototypes;
    std::vector<MeshInstance> instances;

    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Light> lights;
    std::vector<int> infinite_lights;  // indices into lights
    LightSampler light_sampler;

    Camera camera;
    std::string file;  // the scene file it came from
    size_t shape_count = 0;  // shapes as the scene file lists them (a mesh counts once)
    size_t emitting_shape_count = 0;  // those of them that became lights (one per shape, not per triangle)
    double accel_build_ms = 0;
    RayLog* ray_log = nullptr;  // when set, offered every query (neumann render --dump-rays)

    size_t triangle_count() const { return indices.size() / 3; }
    /// Builds the accelerators and the light sampler; call once after filling the arrays. Prototypes
    /// placed by a single instance are first flattened into the world arrays (nothing to share).
    void finalize(AccelKind accel_kind);
    const Accel* accel() const { return accel_.get(); }
    /// The two-level structure over `instances`; null when the scene has none.
    const Accel* instance_accel() const { return instance_accel_.get(); }
    /// Appends instance i's triangles to the world arrays, transformed (the instance stays listed).
    void flatten_instance(size_t i);
    Bounds3f bounds() const { return bounds_; }

    /// Closest hit with t in [ray.tmin, ray.tmax]; fills hit on success.
    bool intersect(const Ray& ray, SurfaceHit& hit) const;
    bool occluded(const Ray& ray) const;

    /// The BSDF at a hit, with textures applied.
    Bsdf bsdf_at(const SurfaceHit& hit) const;

    /// Whether triangle prim at barycentrics (u, v) is a hole of its material's cut-out.
    bool is_cutout(uint32_t prim, float u, float v) const { return is_cutout(Hit{0, prim, u, v}); }
    /// The same for an accelerator hit, instanced or not.
    bool is_cutout(const Hit& h) const;

  private:
    // What each material needs at a hit, so that plain materials skip every texture branch.
    enum MaterialFlag : uint8_t { k_uses_uv = 1, k_cutout = 2, k_perturbs_normal = 4, k_textured_bsdf = 8 };
    std::vector<uint8_t> material_flags_;  // per material, set by finalize
    bool has_cutouts_ = false;             // some triangle's material is a cut-out

    /// The hit triangle's corners in world space, wherever it is stored.
    struct HitTriangle {
        Vec3f p[3];
        Vec3f n[3];        // unit or zero vertex normals (valid when has_normals)
        Vec2f uv[3];
        bool has_normals = false;
        uint32_t material = 0;
        int32_t light = -1;
    };
    HitTriangle hit_triangle(const Hit& h) const;
    uint32_t hit_material(const Hit& h) const;
    Vec2f hit_uv(const Hit& h) const;

    /// Closest and any hit over the triangles, world and instanced (no cut-out handling).
    bool intersect_triangles(const Ray& ray, Hit& h) const;
    bool occluded_triangles(const Ray& ray) const;
    /// Continues the closest hit h, a hole, past every further hole; false when nothing opaque is
    /// left on the ray.
    bool intersect_past_cutouts(const Ray& ray, Hit& h) const;
    /// The shading normal with the material's normal and bump maps applied (triangles only).
    Vec3f mapped_normal(const Material& m, const HitTriangle& tri, const Vec3f& ns, const Vec3f& ng, Vec2f uv) const;

    std::unique_ptr<Accel> accel_;
    std::unique_ptr<Accel> instance_accel_;
    std::vector<uint8_t> prototype_has_normals_;
    std::vector<Vec3f> geometric_normals_;  // per world triangle, set by finalize (geometric_normal)
    Bounds3f bounds_;
    bool has_vertex_normals_ = false;  // false: shading normals are the geometric ones
};

/// The unit normal of triangle (p0, p1, p2) by the right-hand rule, computed in double; (0, 0, 1)
/// for a degenerate one.
Vec3f geometric_normal(const Vec3f& p0, const Vec3f& p1, const Vec3f& p2);

/// Offsets p off the surface along ng (towards w) past its error bound, so that rays spawned there
/// do not hit the surface they leave (pbrt-v3 3.9.5).
Vec3f offset_ray_origin(const Vec3f& p, const Vec3f& p_error, const Vec3f& ng, const Vec3f& w);
/// A ray leaving the hit in direction w.
Ray spawn_ray(const SurfaceHit& hit, const Vec3f& w);
/// A shadow ray from the hit to point target (stops just short of it).
Ray spawn_ray_to(const SurfaceHit& hit, const Vec3f& target);

}  // namespace neumann
