// Triangle light emission sampling (light paths); the per-vertex sample_Li/pdf_Li are inline in the header.
#include "lights/triangle_light.h"
#include "math/frame.h"
#include "math/warps.h"

namespace neumann {

EmitSample TriangleLight::sample_Le(Vec2f u_pos, Vec2f u_dir) const {
    EmitSample e;
    if (!(area > 0)) return e;
    Vec3f side;
    const float side_prob = pick_emitting_side(two_sided, n, u_dir, side);
    const Vec3f w_local = square_to_cosine_hemisphere(u_dir);
    const Vec3f w = normalize(Frame(side).to_world(w_local));
    e.ray = Ray{point(square_to_triangle(u_pos)), w};
    e.n_light = side;
    // The density is taken from the world direction, exactly as pdf_Le recomputes it.
    const float cos_w = dot(w, side);
    e.Le = cos_w > 0 ? radiance : Spectrum{};
    e.pdf_pos_a = 1 / area;
    e.pdf_dir_w = side_prob * cosine_hemisphere_pdf(cos_w);
    return e;
}

void TriangleLight::pdf_Le(const Ray& ray, const Vec3f&, float& pdf_pos_a, float& pdf_dir_w) const {
    if (!(area > 0)) { pdf_pos_a = pdf_dir_w = 0; return; }
    pdf_pos_a = 1 / area;
    const Vec3f w = normalize(ray.d);
    const float c = dot(w, n);
    pdf_dir_w = two_sided ? 0.5f * cosine_hemisphere_pdf(c < 0 ? dot(w, -n) : c) : cosine_hemisphere_pdf(c);
}

TriangleLight make_triangle_light(const Vec3f& p0, const Vec3f& p1, const Vec3f& p2, const Spectrum& radiance,
                                  bool two_sided, uint32_t prim) {
    TriangleLight t{p0, p1, p2, Vec3f(0, 0, 1), 0.0f, radiance, two_sided, prim};
    const Vec3f c = cross(p1 - p0, p2 - p0);
    const float len = length(c);
    if (len > 0 && std::isfinite(len)) {
        t.n = c / len;
        t.area = 0.5f * len;
    }
    return t;
}

}  // namespace neumann
