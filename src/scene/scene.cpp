#include "scene/scene.h"

#include <chrono>
#include "accel/instance_bvh.h"
#include "core/parallel.h"

namespace neumann {

namespace {
bool any_nonzero(const std::vector<Vec3f>& normals) {
    for (const Vec3f& n : normals)
        if (n.x != 0 || n.y != 0 || n.z != 0) return true;
    return false;
}
}  // namespace

void Scene::flatten_instance(size_t i) {
    const MeshInstance& inst = instances[i];
    const MeshPrototype& proto = prototypes[inst.prototype];
    const Transform& xf = inst.object_to_world;
    const uint32_t base = uint32_t(positions.size());
    // The same arithmetic as the scene readers' add_triangles, so a flattened instance has the
    // vertices a mesh placed by that transform would have.
    for (size_t v = 0; v < proto.positions.size(); ++v) {
        positions.push_back(xf.point(proto.positions[v]));
        Vec3f n(0.0f);
        if (v < proto.normals.size()) {
            n = xf.normal(proto.normals[v]);
            const float l = length(n);
            n = l > 0 && std::isfinite(l) ? n / l : Vec3f(0.0f);
        }
        normals.push_back(n);
        uvs.push_back(v < proto.uvs.size() ? proto.uvs[v] : Vec2f(0, 0));
    }
    for (size_t t = 0; t < proto.triangle_count(); ++t) {
        const uint32_t k1 = inst.flip_winding ? 2 : 1, k2 = inst.flip_winding ? 1 : 2;
        indices.insert(indices.end(), {base + proto.indices[3 * t], base + proto.indices[3 * t + k1],
                                       base + proto.indices[3 * t + k2]});
        tri_material.push_back(inst.material >= 0 ? uint32_t(inst.material) : proto.tri_material[t]);
        tri_light.push_back(-1);
    }
}

void Scene::finalize(AccelKind accel_kind) {
    // A prototype placed once shares nothing: its triangles join the world list instead.
    {
        std::vector<uint32_t> uses(prototypes.size(), 0);
        for (const MeshInstance& in : instances)
            if (in.prototype < prototypes.size()) ++uses[in.prototype];
        std::vector<MeshInstance> kept;
        for (size_t i = 0; i < instances.size(); ++i) {
            if (instances[i].prototype >= prototypes.size()) continue;
            if (uses[instances[i].prototype] == 1) flatten_instance(i);
            else kept.push_back(instances[i]);
        }
        instances = std::move(kept);
    }
    TriangleInput input{positions, indices};
    auto t0 = std::chrono::steady_clock::now();
    accel_ = build_accel(accel_kind, input);
    if (!accel_) accel_ = build_accel(AccelKind::Bvh, input);
    bounds_ = accel_->bounds();
    for (Texture& t : textures) t.compact();
    instance_accel_.reset();
    prototype_has_normals_.assign(prototypes.size(), 0);
    if (!instances.empty()) {
        // Our own structures below the top level, whatever the world list uses (Embree included:
        // the hot core of instanced traversal is ours).
        const AccelKind bottom = accel_kind == AccelKind::Embree ? AccelKind::Bvh : accel_kind;
        std::vector<std::unique_ptr<Accel>> built(prototypes.size());
        std::vector<uint32_t> uses(prototypes.size(), 0);
        for (const MeshInstance& in : instances) ++uses[in.prototype];
        for (size_t p = 0; p < prototypes.size(); ++p) {
            if (uses[p] == 0) continue;  // flattened or never placed
            built[p] = build_accel(bottom, TriangleInput{prototypes[p].positions, prototypes[p].indices});
            prototype_has_normals_[p] = any_nonzero(prototypes[p].normals);
        }
        std::vector<InstanceInput> placed(instances.size());
        for (size_t i = 0; i < instances.size(); ++i) placed[i] = {instances[i].prototype, instances[i].object_to_world};
        instance_accel_ = build_instance_bvh(std::move(built), placed);
        bounds_.extend(instance_accel_->bounds());
    }
    accel_build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    has_vertex_normals_ = any_nonzero(normals);
    // Each hit on a world triangle reads its normal instead of computing it (in double, with a
    // square root and three divisions): 12 bytes a triangle, fetched beside the vertex positions.
    geometric_normals_.resize(indices.size() / 3);
    parallel_for(0, int64_t(geometric_normals_.size()), [&](int64_t t) {
        const uint32_t* idx = &indices[size_t(t) * 3];
        const bool valid = idx[0] < positions.size() && idx[1] < positions.size() && idx[2] < positions.size();
        geometric_normals_[size_t(t)] = valid ? geometric_normal(positions[idx[0]], positions[idx[1]], positions[idx[2]]) : Vec3f(0, 0, 1);
    }, 4096);
    material_flags_.assign(materials.size(), 0);
    for (size_t i = 0; i < materials.size(); ++i) {
        const Material& m = materials[i];
        uint8_t f = 0;
        if (m.is_cutout_material()) f |= k_cutout;
        if (m.perturbs_normal()) f |= k_perturbs_normal;
        if (m.textures_bsdf()) f |= k_textured_bsdf;
        if (m.alpha_texture.present() || (f & (k_perturbs_normal | k_textured_bsdf))) f |= k_uses_uv;
        material_flags_[i] = f;
    }
    has_cutouts_ = false;
    auto cutout = [&](uint32_t m) { return m < material_flags_.size() && (material_flags_[m] & k_cutout); };
    for (uint32_t m : tri_material)
        if (cutout(m)) { has_cutouts_ = true; break; }
    for (const MeshInstance& in : instances) {
        if (in.material >= 0) { has_cutouts_ |= cutout(uint32_t(in.material)); continue; }
        for (uint32_t m : prototypes[in.prototype].tri_material)
            if (cutout(m)) { has_cutouts_ = true; break; }
    }
    for (const auto& s : spheres) {
        bounds_.extend(s.center - Vec3f(s.radius));
        bounds_.extend(s.center + Vec3f(s.radius));
    }
    if (bounds_.empty()) bounds_ = Bounds3f{Vec3f(-1), Vec3f(1)};
    infinite_lights.clear();
    for (size_t i = 0; i < lights.size(); ++i) {
        preprocess_light(lights[i], bounds_);
        if (is_infinite_light(lights[i])) infinite_lights.push_back(int(i));
    }
    light_sampler.build(lights);
}

namespace {

// Ray/sphere in double precision; returns the nearest t in (tmin, tmax).
bool intersect_sphere(const Sphere& s, const Ray& ray, float tmax, float& t_out) {
    double ox = double(ray.o.x) - s.center.x, oy = double(ray.o.y) - s.center.y, oz = double(ray.o.z) - s.center.z;
    double dx = ray.d.x, dy = ray.d.y, dz = ray.d.z;
    double a = dx * dx + dy * dy + dz * dz;
    double b = 2 * (dx * ox + dy * oy + dz * oz);
    double c = ox * ox + oy * oy + oz * oz - double(s.radius) * s.radius;
    double disc = b * b - 4 * a * c;
    if (!(disc >= 0) || a == 0) return false;
    double root = std::sqrt(disc);
    double q = b < 0 ? -0.5 * (b - root) : -0.5 * (b + root);
    double t0 = q / a, t1 = q != 0 ? c / q : t0;
    if (t0 > t1) std::swap(t0, t1);
    double t = t0;
    if (!(t > ray.tmin) || !(t < tmax)) {
        t = t1;
        if (!(t > ray.tmin) || !(t < tmax)) return false;
    }
    t_out = float(t);
    return true;
}

// The bound on the error of xf(q) for a point q known to within q_error (pbrt-v4,
// Transform::operator()(Point3fi)), plus the rounding a spawned ray's origin meets on its way
// back into object space (world_to_object applied to p, mapped to world by |M|): offsetting past
// both keeps instanced surfaces from shadowing themselves.
Vec3f transformed_point_error(const Transform& xf, const Vec3f& q, const Vec3f& q_error) {
    const auto& m = xf.matrix().m;
    const Transform world_to_object = xf.inverse();
    const auto& mi = world_to_object.matrix().m;
    const Vec3f p = xf.point(q);
    Vec3f back;
    for (int r = 0; r < 3; ++r)
        back[r] = gamma_bound(3) * (std::abs(mi[r][0] * p.x) + std::abs(mi[r][1] * p.y) + std::abs(mi[r][2] * p.z) +
                                    std::abs(mi[r][3]));
    Vec3f e;
    for (int r = 0; r < 3; ++r) {
        const float m0 = std::abs(m[r][0]), m1 = std::abs(m[r][1]), m2 = std::abs(m[r][2]);
        e[r] = (gamma_bound(3) + 1) * (m0 * (q_error.x + back.x) + m1 * (q_error.y + back.y) + m2 * (q_error.z + back.z)) +
               gamma_bound(3) * (std::abs(m[r][0] * q.x) + std::abs(m[r][1] * q.y) + std::abs(m[r][2] * q.z) + std::abs(m[r][3]));
    }
    return e;
}

}  // namespace

uint32_t Scene::hit_material(const Hit& h) const {
    if (h.instance == invalid_prim) return tri_material[h.prim];
    const MeshInstance& in = instances[h.instance];
    return in.material >= 0 ? uint32_t(in.material) : prototypes[in.prototype].tri_material[h.prim];
}

Vec2f Scene::hit_uv(const Hit& h) const {
    const bool inst = h.instance != invalid_prim;
    const std::vector<Vec2f>& uv = inst ? prototypes[instances[h.instance].prototype].uvs : uvs;
    const uint32_t* idx = inst ? &prototypes[instances[h.instance].prototype].indices[size_t(h.prim) * 3]
                               : &indices[size_t(h.prim) * 3];
    if (uv.empty()) return Vec2f(0, 0);
    return (1 - h.u - h.v) * uv[idx[0]] + h.u * uv[idx[1]] + h.v * uv[idx[2]];
}

Scene::HitTriangle Scene::hit_triangle(const Hit& h) const {
    HitTriangle tri;
    tri.material = hit_material(h);
    if (h.instance == invalid_prim) {
        // Only what the hit will read: normals and uvs are further loads from the vertex arrays.
        const uint32_t* idx = &indices[size_t(h.prim) * 3];
        const bool uses_uv = material_flags_[tri.material] & k_uses_uv;
        for (int k = 0; k < 3; ++k) {
            tri.p[k] = positions[idx[k]];
            if (has_vertex_normals_) tri.n[k] = normals[idx[k]];
            if (uses_uv) tri.uv[k] = uvs[idx[k]];
        }
        tri.has_normals = has_vertex_normals_;
        tri.light = tri_light[h.prim];
        return tri;
    }
    // World-space corners by the same arithmetic as flatten_instance, so that normals and tangent
    // frames are those of the flattened triangle.
    const MeshInstance& in = instances[h.instance];
    const MeshPrototype& proto = prototypes[in.prototype];
    const uint32_t* idx = &proto.indices[size_t(h.prim) * 3];
    tri.has_normals = prototype_has_normals_[in.prototype] != 0;
    for (int k = 0; k < 3; ++k) {
        tri.p[k] = in.object_to_world.point(proto.positions[idx[k]]);
        tri.uv[k] = idx[k] < proto.uvs.size() ? proto.uvs[idx[k]] : Vec2f(0, 0);
        tri.n[k] = Vec3f(0.0f);
        if (tri.has_normals && idx[k] < proto.normals.size()) {
            const Vec3f n = in.object_to_world.normal(proto.normals[idx[k]]);
            const float l = length(n);
            tri.n[k] = l > 0 && std::isfinite(l) ? n / l : Vec3f(0.0f);
        }
    }
    return tri;
}

Vec3f geometric_normal(const Vec3f& p0, const Vec3f& p1, const Vec3f& p2) {
    // In double: for a 1e-12-sized triangle the cross product is 1e-24, and its squared length
    // underflows in float (the spawned rays then leave along a wrong normal).
    const double e1x = double(p1.x) - p0.x, e1y = double(p1.y) - p0.y, e1z = double(p1.z) - p0.z;
    const double e2x = double(p2.x) - p0.x, e2y = double(p2.y) - p0.y, e2z = double(p2.z) - p0.z;
    const double nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
    const double ng_len = std::sqrt(nx * nx + ny * ny + nz * nz);
    return ng_len > 0 ? Vec3f(float(nx / ng_len), float(ny / ng_len), float(nz / ng_len)) : Vec3f(0, 0, 1);
}

bool Scene::is_cutout(const Hit& h) const {
    const uint32_t mi = hit_material(h);
    if (!(material_flags_[mi] & k_cutout)) return false;
    const float coverage = coverage_at(materials[mi], textures, hit_uv(h));
    // A fixed threshold rather than a stochastic test: the same ray sees the same holes whatever
    // the sampler, thread count or integrator, and shadow rays agree with camera rays.
    return coverage < Material::cutout_threshold;
}

bool Scene::intersect_triangles(const Ray& ray, Hit& h) const {
    bool found = accel_->intersect(ray, h);
    if (instance_accel_) {
        Ray r = ray;
        if (found) r.tmax = h.t;
        Hit hi;
        if (instance_accel_->intersect(r, hi) && (!found || hi.t < h.t)) {
            h = hi;
            found = true;
        }
    }
    return found;
}

bool Scene::occluded_triangles(const Ray& ray) const {
    return accel_->occluded(ray) || (instance_accel_ && instance_accel_->occluded(ray));
}

bool Scene::intersect_past_cutouts(const Ray& ray, Hit& h) const {
    // Restart from the same origin with tmin just past the hole: the same ray finds each triangle at
    // the same t, so tmin strictly grows and every triangle is passed at most once (no endless loop,
    // and no self-hit as an offset origin could give).
    Ray r = ray;
    do {
        r.tmin = next_float_up(h.t);
        if (!(r.tmin <= r.tmax) || !intersect_triangles(r, h)) return false;
    } while (is_cutout(h));
    return true;
}

bool Scene::intersect(const Ray& ray, SurfaceHit& hit) const {
    // The accelerator rejects NaN/Inf rays itself; spheres reject them through the discriminant.
    if (ray_log) [[unlikely]] ray_log->offer(ray, false);
    Hit h;
    bool found = intersect_triangles(ray, h);
    if (found && has_cutouts_ && is_cutout(h)) found = intersect_past_cutouts(ray, h);
    float tmax = found ? h.t : ray.tmax;
    int sphere_hit = -1;
    for (size_t i = 0; i < spheres.size(); ++i) {
        float t;
        if (intersect_sphere(spheres[i], ray, tmax, t)) { tmax = t; sphere_hit = int(i); }
    }
    if (sphere_hit >= 0) {
        const Sphere& s = spheres[size_t(sphere_hit)];
        Vec3f p = ray.at(tmax);
        Vec3f rel = p - s.center;
        float len = length(rel);
        Vec3f n = len > 0 ? rel / len : Vec3f(0, 1, 0);
        rel = n * s.radius;  // reproject onto the surface
        p = s.center + rel;
        hit.t = tmax;
        hit.p = p;
        hit.p_error = gamma_bound(5) * abs(rel) + gamma_bound(1) * abs(p);
        hit.ng = hit.ns = n;
        // Texture coordinates (longitude, latitude) only matter to textured materials.
        if (material_flags_[s.material] & k_uses_uv) {
            float phi = std::atan2(n.z, n.x);
            hit.uv = Vec2f(phi < 0 ? (phi + two_pi) * inv_two_pi : phi * inv_two_pi, safe_acos(n.y) * inv_pi);
        } else {
            hit.uv = Vec2f(0, 0);
        }
        hit.material = s.material;
        hit.light = s.light;
        hit.prim = uint32_t(triangle_count() + size_t(sphere_hit));
        hit.instance = invalid_prim;
        hit.shading = Frame(n);
        return true;
    }
    if (!found) return false;
    const HitTriangle tri = hit_triangle(h);
    const Vec3f &p0 = tri.p[0], &p1 = tri.p[1], &p2 = tri.p[2];
    float b0 = 1 - h.u - h.v, b1 = h.u, b2 = h.v;
    hit.t = h.t;
    if (h.instance == invalid_prim) {
        hit.p = b0 * p0 + b1 * p1 + b2 * p2;
        hit.p_error = gamma_bound(7) * (abs(b0 * p0) + abs(b1 * p1) + abs(b2 * p2));
    } else {
        // pbrt-v4's way: the point in object space with its bound, then through the transform
        // with the transform's rounding added (Transform::operator()(Point3fi)).
        const MeshInstance& in = instances[h.instance];
        const MeshPrototype& proto = prototypes[in.prototype];
        const uint32_t* idx = &proto.indices[size_t(h.prim) * 3];
        const Vec3f &q0 = proto.positions[idx[0]], &q1 = proto.positions[idx[1]], &q2 = proto.positions[idx[2]];
        const Vec3f q = b0 * q0 + b1 * q1 + b2 * q2;
        const Vec3f q_error = gamma_bound(7) * (abs(b0 * q0) + abs(b1 * q1) + abs(b2 * q2));
        hit.p = in.object_to_world.point(q);
        hit.p_error = transformed_point_error(in.object_to_world, q, q_error);
    }
    if (h.instance == invalid_prim) {
        hit.ng = geometric_normals_[h.prim];
    } else {
        hit.ng = geometric_normal(p0, p1, p2);
        if (instances[h.instance].flip_winding) hit.ng = -hit.ng;
    }
    Vec3f ns = hit.ng;
    if (tri.has_normals) {
        Vec3f n = b0 * tri.n[0] + b1 * tri.n[1] + b2 * tri.n[2];
        float n_len2 = length_squared(n);
        if (n_len2 > 1e-12f && std::isfinite(n_len2)) {
            n = n / std::sqrt(n_len2);
            ns = dot(n, hit.ng) < 0 ? -n : n;
        }
    }
    hit.material = tri.material;
    // Texture coordinates only matter to textured materials.
    const uint8_t flags = material_flags_[hit.material];
    hit.uv = flags & k_uses_uv ? b0 * tri.uv[0] + b1 * tri.uv[1] + b2 * tri.uv[2] : Vec2f(0, 0);
    // The BSDF's texels are read after the bump map's: loading them now overlaps the two waits.
    if (flags & k_textured_bsdf) prefetch_bsdf_textures(materials[hit.material], textures, hit.uv);
    if (flags & k_perturbs_normal) ns = mapped_normal(materials[hit.material], tri, ns, hit.ng, hit.uv);
    hit.ns = ns;
    hit.light = tri.light;
    hit.prim = h.prim;
    hit.instance = h.instance;
    hit.shading = Frame(ns);
    return true;
}

Vec3f Scene::mapped_normal(const Material& m, const HitTriangle& tri, const Vec3f& ns, const Vec3f& ng, Vec2f uv) const {
    // dp/du and dp/dv of the triangle from its positions and uvs (solving dp = dpdu du + dpdv dv on
    // two edges); without a usable uv parametrisation there is no tangent frame to map in.
    const Vec3f &p0 = tri.p[0], &p1 = tri.p[1], &p2 = tri.p[2];
    const Vec2f d02 = tri.uv[0] - tri.uv[2], d12 = tri.uv[1] - tri.uv[2];
    const float det = d02.x * d12.y - d02.y * d12.x;
    if (!(std::abs(det) > 1e-12f)) return ns;
    const Vec3f e02 = p0 - p2, e12 = p1 - p2;
    const Vec3f dpdu = (d12.y * e02 - d02.y * e12) / det;
    const Vec3f dpdv = (d02.x * e12 - d12.x * e02) / det;
    return mapped_shading_normal(m, textures, dpdu, dpdv, ns, ng, uv);
}

bool Scene::occluded(const Ray& ray) const {
    if (ray_log) [[unlikely]] ray_log->offer(ray, true);
    if (occluded_triangles(ray)) {
        if (!has_cutouts_) return true;
        // Something is on the ray; walk its closest hits to see whether all of them are holes.
        Hit h;
        if (intersect_triangles(ray, h) && (!is_cutout(h) || intersect_past_cutouts(ray, h))) return true;
    }
    for (const auto& s : spheres) {
        float t;
        if (intersect_sphere(s, ray, ray.tmax, t)) return true;
    }
    return false;
}

Bsdf Scene::bsdf_at(const SurfaceHit& hit) const {
    const Material& m = materials[hit.material];
    if (!(material_flags_[hit.material] & k_textured_bsdf)) return m.bsdf;
    return textured_bsdf(m, textures, hit.uv);
}

Vec3f offset_ray_origin(const Vec3f& p, const Vec3f& p_error, const Vec3f& ng, const Vec3f& w) {
    Vec3f n = dot(w, ng) < 0 ? -ng : ng;
    // pbrt-v3's bound along the normal, plus the largest per-axis bound: an axis-aligned plane such
    // as y = 0 has no error along its normal, yet the traversal's own rounding (of p0 - o in the
    // other axes) would still find the surface again at t = 0 after a one-ulp step.
    float d = dot(abs(ng), p_error) + max_component(p_error);
    Vec3f po = p + n * d;
    // Round away from the surface so the offset is never lost.
    return {next_float_toward(po.x, n.x), next_float_toward(po.y, n.y), next_float_toward(po.z, n.z)};
}

Ray spawn_ray(const SurfaceHit& hit, const Vec3f& w) {
    Ray r;
    r.o = offset_ray_origin(hit.p, hit.p_error, hit.ng, w);
    r.d = w;
    r.tmin = 0;
    r.tmax = infinity;
    return r;
}

Ray spawn_ray_to(const SurfaceHit& hit, const Vec3f& target) {
    Ray r;
    r.o = offset_ray_origin(hit.p, hit.p_error, hit.ng, target - hit.p);
    r.d = target - r.o;
    r.tmin = 0;
    r.tmax = 1 - 1e-4f;  // target itself is on another surface; stop short of it
    return r;
}

}  // namespace neumann
