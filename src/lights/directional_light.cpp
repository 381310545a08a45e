// Directional light sampling: the direction is fixed; emitted rays start on a disk facing the scene.
#include "lights/directional_light.h"
#include "math/frame.h"
#include "math/warps.h"

namespace neumann {

namespace detail {
void scene_sphere(const Bounds3f& bounds, Vec3f& center, float& radius) {
    if (bounds.empty() || !is_finite(bounds.lo) || !is_finite(bounds.hi)) {
        center = Vec3f(0);
        radius = 1;
        return;
    }
    center = bounds.center();
    radius = length(bounds.hi - center);
    // A single point still needs a disk of positive area, or pdf_pos_a would be infinite.
    radius = std::max(radius, 1e-4f * (1 + max_component(abs(center))));
}
}  // namespace detail

LightSample DirectionalLight::sample_Li(const Vec3f& ref_p, Vec2f) const {
    LightSample s;
    s.wi = -direction;
    s.distance = infinity;
    s.radiance = irradiance;
    s.pdf_w = 1;
    // Twice the scene diameter away: outside the scene for every reference point inside it.
    s.p_light = ref_p + s.wi * (4 * scene_radius);
    s.n_light = direction;
    s.is_delta = true;
    return s;
}

EmitSample DirectionalLight::sample_Le(Vec2f u_pos, Vec2f) const {
    EmitSample e;
    const Frame frame(direction);
    const Vec2f d = square_to_disk_concentric(u_pos);
    const Vec3f disk_center = scene_center - direction * scene_radius;
    e.ray = Ray{disk_center + (frame.s * d.x + frame.t * d.y) * scene_radius, direction};
    e.n_light = direction;
    e.Le = irradiance;
    e.pdf_pos_a = 1 / (pi * sqr(scene_radius));
    e.pdf_dir_w = 1;
    e.delta_dir = true;
    return e;
}

void DirectionalLight::pdf_Le(const Ray&, const Vec3f&, float& pdf_pos_a, float& pdf_dir_w) const {
    pdf_pos_a = 1 / (pi * sqr(scene_radius));
    pdf_dir_w = 1;  // delta direction: the same convention as sample_Le
}

void DirectionalLight::preprocess(const Bounds3f& scene_bounds) {
    detail::scene_sphere(scene_bounds, scene_center, scene_radius);
}

}  // namespace neumann
