// Triangle light sampling by area with the area-to-solid-angle Jacobian d^2 / |cos theta_light|.
#include "lights/triangle_light.h"
#include "math/frame.h"
#include "math/warps.h"

namespace neumann {

namespace {
// Solid-angle density of an area-sampled point: 0 whenever the Jacobian is not a finite number
// (a point seen exactly edge-on, a zero distance, a zero area).
float area_to_solid_angle(float dist2, float abs_cos_light, float area) {
    const float denom = abs_cos_light * area;
    if (!(denom > 0) || !(dist2 > 0)) return 0;
    const float pdf = dist2 / denom;
    return std::isfinite(pdf) ? pdf : 0.0f;
}
}  // namespace

LightSample TriangleLight::sample_Li(const Vec3f& ref_p, Vec2f u) const {
    LightSample s;
    if (!(area > 0)) return s;
    const Vec3f p = point(square_to_triangle(u));
    const Vec3f d = p - ref_p;
    const float dist2 = length_squared(d);
    if (!(dist2 > 0)) return s;
    const float dist = std::sqrt(dist2);
    const Vec3f wi = d / dist;
    const float cos_light = -dot(wi, n);
    s.pdf_w = area_to_solid_angle(dist2, std::abs(cos_light), area);
    if (s.pdf_w == 0) return s;
    s.wi = wi;
    s.distance = dist;
    s.p_light = p;
    s.n_light = n;
    s.radiance = (cos_light > 0 || two_sided) ? radiance : Spectrum{};
    return s;
}

float TriangleLight::pdf_Li(const Vec3f& ref_p, const Vec3f& wi, const Vec3f& p_light, const Vec3f&) const {
    if (!(area > 0)) return 0;
    return area_to_solid_angle(distance_squared(ref_p, p_light), abs_dot(wi, n), area);
}

Spectrum TriangleLight::L_emitted(const Vec3f&, const Vec3f& w) const {
    return (two_sided || dot(n, w) > 0) ? radiance : Spectrum{};
}

EmitSample TriangleLight::sample_Le(Vec2f u_pos, Vec2f u_dir) const {
    EmitSample e;
    if (!(area > 0)) return e;
    Vec3f side = n;
    float side_prob = 1;
    if (two_sided) {
        // Reuse the first direction number to pick the side, then stretch it back to [0, 1).
        if (u_dir.x < 0.5f) { u_dir.x = std::min(u_dir.x * 2, one_minus_epsilon); }
        else { u_dir.x = std::min((u_dir.x - 0.5f) * 2, one_minus_epsilon); side = -n; }
        side_prob = 0.5f;
    }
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
