// Sphere light sampling: uniform cone from outside (1 - cos theta_max kept free of cancellation,
// so small, far spheres are sampled accurately), area sampling from inside, where only a
// two-sided sphere emits.
#include "lights/sphere_light.h"
#include "math/frame.h"
#include "math/warps.h"

namespace neumann {

namespace {
// 1 - cos(theta_max) for the cone subtended by a sphere with sin^2(theta_max) = r^2 / d^2, written
// as sin^2 / (1 + cos) to avoid cancellation when the sphere is small or far.
float one_minus_cos_max(float sin2_max) {
    const float cos_max = safe_sqrt(1 - sin2_max);
    return sin2_max / (1 + cos_max);
}
}  // namespace

bool SphereLight::sees_cone_from(const Vec3f& ref_p) const {
    // A small margin: from just above the surface the cone is nearly a hemisphere and its
    // intersection test becomes ill-conditioned, so area sampling takes over.
    return distance_squared(ref_p, center) > sqr(radius) * (1 + 1e-4f);
}

LightSample SphereLight::sample_Li(const Vec3f& ref_p, Vec2f u) const {
    LightSample s;
    if (!(radius > 0)) return s;
    if (sees_cone_from(ref_p)) {
        const Vec3f dc = center - ref_p;
        const float dist2_c = length_squared(dc), dist_c = std::sqrt(dist2_c);
        const float omc_max = one_minus_cos_max(sqr(radius) / dist2_c);
        const float omc = u.x * omc_max;  // 1 - cos(theta), uniform in [0, 1 - cos theta_max)
        const float cos_t = 1 - omc;
        const float sin_t = safe_sqrt(omc * (2 - omc));
        const Frame frame(dc / dist_c);
        const Vec3f wi = normalize(frame.to_world(spherical_direction(sin_t, cos_t, sin_cos_turn(u.y))));
        // Nearest intersection along wi; the root is clamped at the silhouette, where it is tangent.
        const float t = dist_c * cos_t - safe_sqrt(sqr(radius) - dist2_c * sqr(sin_t));
        const Vec3f n = normalize(ref_p + wi * t - center);
        const float pdf = 1 / (two_pi * omc_max);
        if (!std::isfinite(pdf) || !is_finite(n)) return s;
        s.wi = wi;
        s.p_light = center + n * radius;
        s.n_light = n;
        s.distance = distance(ref_p, s.p_light);
        s.pdf_w = pdf;
        s.radiance = radiance;
        return s;
    }
    const Vec3f n = square_to_uniform_sphere(u);
    const Vec3f p = center + n * radius;
    const Vec3f d = p - ref_p;
    const float dist2 = length_squared(d);
    if (!(dist2 > 0)) return s;
    const float dist = std::sqrt(dist2);
    s.wi = d / dist;
    const float cos_light = -dot(s.wi, n);
    const float pdf = dist2 / (std::abs(cos_light) * surface_area());
    if (!std::isfinite(pdf) || !(pdf > 0)) return LightSample{};
    s.pdf_w = pdf;
    s.distance = dist;
    s.p_light = p;
    s.n_light = n;
    s.radiance = (cos_light > 0 || two_sided) ? radiance : Spectrum{};
    return s;
}

float SphereLight::pdf_Li(const Vec3f& ref_p, const Vec3f& wi, const Vec3f& p_light, const Vec3f&) const {
    if (!(radius > 0)) return 0;
    if (sees_cone_from(ref_p)) {
        const float pdf = 1 / (two_pi * one_minus_cos_max(sqr(radius) / distance_squared(ref_p, center)));
        return std::isfinite(pdf) ? pdf : 0.0f;
    }
    const Vec3f n = normalize(p_light - center);
    const float pdf = distance_squared(ref_p, p_light) / (abs_dot(wi, n) * surface_area());
    return (std::isfinite(pdf) && pdf > 0) ? pdf : 0.0f;
}

Spectrum SphereLight::L_emitted(const Vec3f& n_light, const Vec3f& w) const {
    return (two_sided || dot(n_light, w) > 0) ? radiance : Spectrum{};
}

EmitSample SphereLight::sample_Le(Vec2f u_pos, Vec2f u_dir) const {
    EmitSample e;
    if (!(radius > 0)) return e;
    const Vec3f n = square_to_uniform_sphere(u_pos);
    Vec3f side;  // the inner side's rays point into the sphere
    const float side_prob = pick_emitting_side(two_sided, n, u_dir, side);
    const Vec3f w = normalize(Frame(side).to_world(square_to_cosine_hemisphere(u_dir)));
    const float cos_w = dot(w, side);
    e.ray = Ray{center + n * radius, w};
    e.n_light = side;
    e.Le = cos_w > 0 ? radiance : Spectrum{};
    e.pdf_pos_a = 1 / surface_area();
    e.pdf_dir_w = side_prob * cosine_hemisphere_pdf(cos_w);
    return e;
}

void SphereLight::pdf_Le(const Ray& ray, const Vec3f& n_light, float& pdf_pos_a, float& pdf_dir_w) const {
    if (!(radius > 0)) { pdf_pos_a = pdf_dir_w = 0; return; }
    // The caller's normal is exact where ray.o - center is not (a small sphere far from the origin
    // loses most of its bits in the subtraction); recompute only when none is given.
    const Vec3f n = length_squared(n_light) > 0 ? n_light : normalize(ray.o - center);
    pdf_pos_a = 1 / surface_area();
    const float c = dot(normalize(ray.d), n);
    // Two-sided: the side the ray leaves by, chosen with probability 1/2; n may point either way.
    pdf_dir_w = two_sided ? 0.5f * cosine_hemisphere_pdf(std::abs(c)) : cosine_hemisphere_pdf(c);
}

}  // namespace neumann
