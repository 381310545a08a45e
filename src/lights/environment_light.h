// Environment light: radiance arriving from infinitely far away, constant or from an
// equirectangular image, importance-sampled by luminance x sin(theta) (pbrt-v3 12.6, 14.2.4).
//
// Equirectangular convention. For a unit direction d pointing AWAY from the scene toward the sky,
// expressed in the light's local frame (world = to_world * local, y up):
//     u = 0.5 + atan2(d.x, -d.z) / (2 pi),    v = acos(d.y) / pi,
// and pixel (x, y) covers [x / W, (x + 1) / W) x [y / H, (y + 1) / H), row 0 at the top: v = 0 is
// straight up (+y), the image centre (u = 0.5) looks down -z, u grows toward +x. The radiance is
// interpolated bilinearly between pixel centres, wrapping in u (across the seam at u = 0 = 1) and
// clamped to the first and last rows toward the poles; at a pixel centre it is that pixel's value.
//
// Sampling is piecewise constant over the pixels with weights luminance x sin(theta), the
// luminance being the mean of the interpolated radiance over the pixel (a 3 x 3 blur of the
// image with weights 1/8, 3/4, 1/8 per axis). So every pixel the interpolation reaches into has a
// positive density: a black pixel next to a bright one is sampled too. The density over
// directions is pdf(u, v) / (2 pi^2 sin theta).
#pragma once
#include "core/image.h"
#include "lights/light_sample.h"
#include "math/bounds.h"
#include "math/distribution.h"
#include "math/transform.h"

namespace neumann {

/// Build with make_environment: it fills the distribution and the radiance integral from the image.
struct EnvironmentLight {
    Spectrum scale{1.0f};        // multiplies the image (or is the radiance when the image is empty)
    Image image;                 // empty = constant radiance `scale`
    Distribution2D distribution; // over (u, v), weights mean luminance(scale * radiance) * sin(theta)
    Transform to_world;          // local -> world; a rotation (densities assume a rigid map)
    Vec3f scene_center;          // set by preprocess()
    float scene_radius = 1;
    Spectrum integral_Le;        // integral of the interpolated radiance over the sphere (set by make_environment)

    static constexpr bool is_delta = false;
    static constexpr bool is_infinite = true;

    /// Importance-sampled direction (uniform sphere when constant); distance = infinity.
    LightSample sample_Li(const Vec3f& ref_p, Vec2f u) const;
    /// Density of sample_Li for wi (only wi is read).
    float pdf_Li(const Vec3f& ref_p, const Vec3f& wi, const Vec3f& p_light, const Vec3f& n_light) const;
    Spectrum L_emitted(const Vec3f&, const Vec3f&) const { return {}; }
    /// Radiance arriving from direction dir (unit, pointing away from the scene).
    Spectrum Le_infinite(const Vec3f& dir) const;
    /// The same radiance with the density pdf_Li gives dir, from the one lookup.
    Spectrum Le_infinite(const Vec3f& dir, float* pdf_w) const;
    /// u_dir picks the direction as sample_Li does; u_pos a point on the disk of radius
    /// scene_radius facing it, tangent to the bounding sphere on the side of the sky it comes from.
    /// pdf_pos_a = 1 / (pi R^2).
    EmitSample sample_Le(Vec2f u_pos, Vec2f u_dir) const;
    void pdf_Le(const Ray& ray, const Vec3f& n_light, float& pdf_pos_a, float& pdf_dir_w) const;
    /// pi R^2 * (integral of Le over the sphere): the flux that sample_Le's disk sends into the scene.
    Spectrum power() const { return integral_Le * (pi * sqr(scene_radius)); }
    void preprocess(const Bounds3f& scene_bounds);

    /// Direction (local frame) to image coordinates and back, per the convention above.
    static Vec2f direction_to_uv(const Vec3f& d_local);
    static Vec3f uv_to_direction(Vec2f uv);

    /// The image interpolated bilinearly at (u, v) in [0, 1]^2, per the convention above (without scale).
    Spectrum bilinear(Vec2f uv) const;

  private:
    // Radiance toward the unit local direction d_local and, if asked, the solid-angle density of
    // sampling it: the one place both are computed.
    Spectrum lookup(const Vec3f& d_local, float* pdf_w) const;
    /// lookup() of a world direction: a constant map skips the change of frame it does not read.
    Spectrum lookup_world(const Vec3f& d_world, float* pdf_w) const;
    // Starts loading the image rows that a lookup at uv will read.
    void prefetch_texels(Vec2f uv) const;
};

/// Environment light with its sampling distribution and radiance integral. Negative or non-finite
/// pixels are set to 0. An all-black image gives a light that emits nothing.
EnvironmentLight make_environment(const Spectrum& radiance_scale, Image image, const Transform& to_world);

}  // namespace neumann
