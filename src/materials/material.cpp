#include "materials/material.h"

#include <algorithm>
#include <cmath>

namespace neumann {

Bsdf textured_bsdf(const Material& m, const std::vector<Texture>& textures, Vec2f uv) {
    Bsdf b = m.bsdf;
    if (m.albedo_texture.present()) {
        Spectrum tex = textures[size_t(m.albedo_texture.index)].lookup(m.albedo_texture.map(uv));
        std::visit([&](auto& x) {
            using T = std::decay_t<decltype(x)>;
            if constexpr (std::is_same_v<T, Lambert>) x.albedo = x.albedo * tex;
            else if constexpr (std::is_same_v<T, Phong>) x.kd = x.kd * tex;
            else if constexpr (std::is_same_v<T, Plastic>) x.albedo = x.albedo * tex;
        }, b);
    }
    if (m.specular_texture.present() || m.exponent_texture.present()) {
        if (Phong* ph = std::get_if<Phong>(&b)) {
            if (m.specular_texture.present())
                ph->ks = ph->ks * textures[size_t(m.specular_texture.index)].lookup(m.specular_texture.map(uv));
            if (m.exponent_texture.present())
                ph->exponent *= textures[size_t(m.exponent_texture.index)].lookup(m.exponent_texture.map(uv)).r;
            // kd + ks <= 1 per texel keeps the lobe pair energy-conserving (the loader scales
            // constant colours the same way).
            const float total = (ph->kd + ph->ks).max_component();
            if (total > 1) { ph->kd = ph->kd / total; ph->ks = ph->ks / total; }
        }
    }
    return b;
}

void prefetch_bsdf_textures(const Material& m, const std::vector<Texture>& textures, Vec2f uv) {
    for (const TextureRef* ref : {&m.albedo_texture, &m.specular_texture, &m.exponent_texture})
        if (ref->present()) textures[size_t(ref->index)].prefetch(ref->map(uv));
}

float coverage_at(const Material& m, const std::vector<Texture>& textures, Vec2f uv) {
    float coverage = m.opacity;
    if (m.alpha_texture.present()) coverage *= textures[size_t(m.alpha_texture.index)].lookup(m.alpha_texture.map(uv)).r;
    return coverage;
}

Vec3f mapped_shading_normal(const Material& m, const std::vector<Texture>& textures, const Vec3f& dpdu,
                            const Vec3f& dpdv, const Vec3f& ns, const Vec3f& ng, Vec2f uv) {
    // The tangents projected into the shading plane, so interpolated normals stay smooth.
    Vec3f tu = dpdu - ns * dot(ns, dpdu), tv = dpdv - ns * dot(ns, dpdv);
    if (!(length_squared(tu) > 0) || !(length_squared(tv) > 0)) return ns;
    Vec3f n = ns;
    if (m.normal_texture.present()) {
        // Tangent space: x along +u, y along +v (flipped with mirrored uvs), z along ns.
        const Spectrum c = textures[size_t(m.normal_texture.index)].lookup(m.normal_texture.map(uv));
        const Vec3f t = normalize(tu);
        Vec3f b = cross(ns, t);
        if (dot(b, tv) < 0) b = -b;
        n = t * (2 * c.r - 1) + b * (2 * c.g - 1) + ns * (2 * c.b - 1);
    }
    if (m.bump_texture.present()) {
        // Displacement d = bump_scale * h(u, v) along n: the surface p + d n has tangents
        // tu + dd/du n and tv + dd/dv n (the dn/du terms are dropped: heights are small), and its
        // normal is their cross product. Derivatives by central differences one texel wide.
        const Texture& tex = textures[size_t(m.bump_texture.index)];
        const TextureRef& ref = m.bump_texture;
        const Vec2f st = ref.map(uv);
        const float ds = 0.5f / float(std::max(tex.image.width, 1)), dt = 0.5f / float(std::max(tex.image.height, 1));
        const Vec2f diff = tex.luminance_differences(st);
        const float dd_du = m.bump_scale * diff.x / (2 * ds) * ref.scale.x;
        const float dd_dv = m.bump_scale * diff.y / (2 * dt) * ref.scale.y;
        const float len = length(n);
        if (len > 0) {
            const Vec3f nn = n / len;
            const Vec3f base = cross(tu, tv);
            const Vec3f bumped = cross(tu + nn * dd_du, tv + nn * dd_dv);
            n = dot(base, ns) < 0 ? -bumped : bumped;
        }
    }
    // Keep the SurfaceHit contract (ns in the hemisphere of ng); a map that tilts the normal
    // below the surface is ignored there.
    const float len2 = length_squared(n);
    if (!(len2 > 0) || !std::isfinite(len2)) return ns;
    n = n / std::sqrt(len2);
    return dot(n, ng) > 1e-4f ? n : ns;
}

}  // namespace neumann
