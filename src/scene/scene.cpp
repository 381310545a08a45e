#include "scene/scene.h"

#include <chrono>

namespace neumann {

void Scene::finalize(AccelKind accel_kind) {
    TriangleInput input{positions, indices};
    auto t0 = std::chrono::steady_clock::now();
    accel_ = build_accel(accel_kind, input);
    if (!accel_) accel_ = build_accel(AccelKind::Bvh, input);
    accel_build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    bounds_ = accel_->bounds();
    for (Texture& t : textures) t.compact();
    has_vertex_normals_ = false;
    for (const Vec3f& n : normals)
        if (n.x != 0 || n.y != 0 || n.z != 0) { has_vertex_normals_ = true; break; }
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
    for (uint32_t m : tri_material)
        if (m < material_flags_.size() && (material_flags_[m] & k_cutout)) { has_cutouts_ = true; break; }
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

}  // namespace

bool Scene::is_cutout(uint32_t prim, float u, float v) const {
    const uint32_t mi = tri_material[prim];
    if (!(material_flags_[mi] & k_cutout)) return false;
    const uint32_t* idx = &indices[size_t(prim) * 3];
    const Vec2f uv = (1 - u - v) * uvs[idx[0]] + u * uvs[idx[1]] + v * uvs[idx[2]];
    const float coverage = coverage_at(materials[mi], textures, uv);
    // A fixed threshold rather than a stochastic test: the same ray sees the same holes whatever
    // the sampler, thread count or integrator, and shadow rays agree with camera rays.
    return coverage < Material::cutout_threshold;
}

bool Scene::intersect_past_cutouts(const Ray& ray, Hit& h) const {
    // Restart from the same origin with tmin just past the hole: the same ray finds each triangle at
    // the same t, so tmin strictly grows and every triangle is passed at most once (no endless loop,
    // and no self-hit as an offset origin could give).
    Ray r = ray;
    do {
        r.tmin = next_float_up(h.t);
        if (!(r.tmin <= r.tmax) || !accel_->intersect(r, h)) return false;
    } while (is_cutout(h.prim, h.u, h.v));
    return true;
}

bool Scene::intersect(const Ray& ray, SurfaceHit& hit) const {
    // The accelerator rejects NaN/Inf rays itself; spheres reject them through the discriminant.
    if (ray_log) [[unlikely]] ray_log->offer(ray, false);
    Hit h;
    bool found = accel_->intersect(ray, h);
    if (found && has_cutouts_ && is_cutout(h.prim, h.u, h.v)) found = intersect_past_cutouts(ray, h);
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
        hit.shading = Frame(n);
        return true;
    }
    if (!found) return false;
    const uint32_t* idx = &indices[size_t(h.prim) * 3];
    const Vec3f &p0 = positions[idx[0]], &p1 = positions[idx[1]], &p2 = positions[idx[2]];
    float b0 = 1 - h.u - h.v, b1 = h.u, b2 = h.v;
    hit.t = h.t;
    hit.p = b0 * p0 + b1 * p1 + b2 * p2;
    hit.p_error = gamma_bound(7) * (abs(b0 * p0) + abs(b1 * p1) + abs(b2 * p2));
    // The normal in double: for a 1e-12-sized triangle the cross product is 1e-24, and its squared
    // length underflows in float (the spawned rays then leave along a wrong normal).
    const double e1x = double(p1.x) - p0.x, e1y = double(p1.y) - p0.y, e1z = double(p1.z) - p0.z;
    const double e2x = double(p2.x) - p0.x, e2y = double(p2.y) - p0.y, e2z = double(p2.z) - p0.z;
    const double nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
    const double ng_len = std::sqrt(nx * nx + ny * ny + nz * nz);
    hit.ng = ng_len > 0 ? Vec3f(float(nx / ng_len), float(ny / ng_len), float(nz / ng_len)) : Vec3f(0, 0, 1);
    Vec3f ns = hit.ng;
    if (has_vertex_normals_) {
        Vec3f n = b0 * normals[idx[0]] + b1 * normals[idx[1]] + b2 * normals[idx[2]];
        float n_len2 = length_squared(n);
        if (n_len2 > 1e-12f && std::isfinite(n_len2)) {
            n = n / std::sqrt(n_len2);
            ns = dot(n, hit.ng) < 0 ? -n : n;
        }
    }
    hit.material = tri_material[h.prim];
    // Texture coordinates only matter to textured materials.
    const uint8_t flags = material_flags_[hit.material];
    hit.uv = flags & k_uses_uv ? b0 * uvs[idx[0]] + b1 * uvs[idx[1]] + b2 * uvs[idx[2]] : Vec2f(0, 0);
    if (flags & k_perturbs_normal) ns = mapped_normal(materials[hit.material], idx, ns, hit.ng, hit.uv);
    hit.ns = ns;
    hit.light = tri_light[h.prim];
    hit.prim = h.prim;
    hit.shading = Frame(ns);
    return true;
}

Vec3f Scene::mapped_normal(const Material& m, const uint32_t* idx, const Vec3f& ns, const Vec3f& ng, Vec2f uv) const {
    // dp/du and dp/dv of the triangle from its positions and uvs (solving dp = dpdu du + dpdv dv on
    // two edges); without a usable uv parametrisation there is no tangent frame to map in.
    const Vec3f &p0 = positions[idx[0]], &p1 = positions[idx[1]], &p2 = positions[idx[2]];
    const Vec2f d02 = uvs[idx[0]] - uvs[idx[2]], d12 = uvs[idx[1]] - uvs[idx[2]];
    const float det = d02.x * d12.y - d02.y * d12.x;
    if (!(std::abs(det) > 1e-12f)) return ns;
    const Vec3f e02 = p0 - p2, e12 = p1 - p2;
    const Vec3f dpdu = (d12.y * e02 - d02.y * e12) / det;
    const Vec3f dpdv = (d02.x * e12 - d12.x * e02) / det;
    return mapped_shading_normal(m, textures, dpdu, dpdv, ns, ng, uv);
}

bool Scene::occluded(const Ray& ray) const {
    if (ray_log) [[unlikely]] ray_log->offer(ray, true);
    if (accel_->occluded(ray)) {
        if (!has_cutouts_) return true;
        // Something is on the ray; walk its closest hits to see whether all of them are holes.
        Hit h;
        if (accel_->intersect(ray, h) && (!is_cutout(h.prim, h.u, h.v) || intersect_past_cutouts(ray, h))) return true;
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
    for (int i = 0; i < 3; ++i) {
        if (n[i] > 0) po[i] = next_float_up(po[i]);
        else if (n[i] < 0) po[i] = next_float_down(po[i]);
    }
    return po;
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
