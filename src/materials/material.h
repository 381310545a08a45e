// A material: a BSDF prototype whose parameters, coverage and shading normal may come from
// textures, and the functions that apply those textures at a surface point.
#pragma once
#include <string>
#include <vector>
#include "materials/bsdf.h"
#include "materials/texture.h"

namespace neumann {

/// Every map is optional; the scene records which ones a material has, so that intersection and
/// shading do nothing extra for materials without them.
struct Material {
    std::string name;
    Bsdf bsdf;
    TextureRef albedo_texture;    // multiplies the diffuse albedo (linear RGB)
    TextureRef alpha_texture;     // coverage in r (raw [0, 1]); times opacity, below 0.5 is a hole
    float opacity = 1;            // constant coverage; below 0.5 without a map the surface is invisible
    TextureRef normal_texture;    // tangent-space normal map, raw: (0.5, 0.5, 1) is the unperturbed normal
    TextureRef bump_texture;      // height map (luminance, raw [0, 1]) ...
    float bump_scale = 1;         // ... times this, in scene units along the shading normal
    TextureRef specular_texture;  // multiplies Phong ks (linear RGB)
    TextureRef exponent_texture;  // multiplies the Phong exponent (r, raw)

    /// Coverage below this makes a hit a hole that closest-hit and shadow rays pass through.
    static constexpr float cutout_threshold = 0.5f;

    bool textures_bsdf() const { return albedo_texture.present() || specular_texture.present() || exponent_texture.present(); }
    bool perturbs_normal() const { return normal_texture.present() || bump_texture.present(); }
    bool is_cutout_material() const { return alpha_texture.present() || opacity < cutout_threshold; }
};

/// The material's BSDF with its albedo, specular and exponent maps applied at uv.
Bsdf textured_bsdf(const Material& m, const std::vector<Texture>& textures, Vec2f uv);

/// Prefetches the texels that textured_bsdf will read at uv (Texture::prefetch).
void prefetch_bsdf_textures(const Material& m, const std::vector<Texture>& textures, Vec2f uv);

/// The material's coverage at uv (opacity times the alpha map).
float coverage_at(const Material& m, const std::vector<Texture>& textures, Vec2f uv);

/// The shading normal ns with the material's normal and bump maps applied at uv, given the surface
/// tangents dp/du and dp/dv; ns itself where the tangents are unusable or the mapped normal
/// would leave the hemisphere of the geometric normal ng.
Vec3f mapped_shading_normal(const Material& m, const std::vector<Texture>& textures, const Vec3f& dpdu,
                            const Vec3f& dpdv, const Vec3f& ns, const Vec3f& ng, Vec2f uv);

}  // namespace neumann
