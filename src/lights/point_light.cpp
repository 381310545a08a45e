// Point light sampling: the direction to the light is fixed, emission is uniform over the sphere.
#include "lights/point_light.h"
#include "math/warps.h"

namespace neumann {

LightSample PointLight::sample_Li(const Vec3f& ref_p, Vec2f) const {
    LightSample s = sample_toward_point(position, ref_p);
    if (s.pdf_w > 0) s.radiance = intensity / sqr(s.distance);  // inverse-square law
    return s;
}

EmitSample PointLight::sample_Le(Vec2f, Vec2f u_dir) const {
    EmitSample e;
    e.ray = Ray{position, square_to_uniform_sphere(u_dir)};
    e.Le = intensity;
    e.pdf_pos_a = 1;
    e.pdf_dir_w = uniform_sphere_pdf();
    e.delta_pos = true;
    return e;
}

void PointLight::pdf_Le(const Ray&, const Vec3f&, float& pdf_pos_a, float& pdf_dir_w) const {
    pdf_pos_a = 1;  // delta position: the same convention as sample_Le
    pdf_dir_w = uniform_sphere_pdf();
}

}  // namespace neumann
