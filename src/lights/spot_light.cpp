// Spot light sampling: uniform directions in the cutoff cone, intensity shaped by the falloff.
#include "lights/spot_light.h"
#include "math/frame.h"
#include "math/warps.h"

namespace neumann {

float SpotLight::falloff(float cos_theta) const {
    if (cos_theta >= cos_falloff_start) return 1;
    if (cos_theta < cos_cutoff) return 0;
    const float t = (cos_theta - cos_cutoff) / (cos_falloff_start - cos_cutoff);
    return t * t * (3 - 2 * t);
}

LightSample SpotLight::sample_Li(const Vec3f& ref_p, Vec2f) const {
    LightSample s = sample_toward_point(position, ref_p);
    if (s.pdf_w > 0) s.radiance = intensity * (falloff(dot(-s.wi, direction)) / sqr(s.distance));
    return s;
}

EmitSample SpotLight::sample_Le(Vec2f, Vec2f u_dir) const {
    EmitSample e;
    if (!(cos_cutoff < 1)) return e;  // a zero-angle cone emits nothing and has no direction density
    const Vec3f w_local = square_to_uniform_cone(u_dir, cos_cutoff);
    const Vec3f w = normalize(Frame(direction).to_world(w_local));
    e.ray = Ray{position, w};
    e.Le = intensity * falloff(w_local.z);
    e.pdf_pos_a = 1;
    e.pdf_dir_w = uniform_cone_pdf(cos_cutoff);
    e.delta_pos = true;
    return e;
}

void SpotLight::pdf_Le(const Ray& ray, const Vec3f&, float& pdf_pos_a, float& pdf_dir_w) const {
    pdf_pos_a = 1;
    if (!(cos_cutoff < 1)) { pdf_dir_w = 0; return; }
    // A few ulp of slack: directions sampled right at the cutoff must not lose their density to
    // the rounding of the frame change.
    pdf_dir_w = dot(normalize(ray.d), direction) >= cos_cutoff - 4e-7f ? uniform_cone_pdf(cos_cutoff) : 0.0f;
}

Spectrum SpotLight::power() const {
    return intensity * (two_pi * (1 - 0.5f * (cos_falloff_start + cos_cutoff)));
}

SpotLight make_spot(const Vec3f& position, const Vec3f& direction, float angle_deg, float falloff_start_deg,
                    const Spectrum& intensity) {
    const float cutoff = clamp(angle_deg, 0.0f, 180.0f);
    const float start = (falloff_start_deg < 0 || falloff_start_deg >= cutoff) ? cutoff : falloff_start_deg;
    const float len = length(direction);
    const Vec3f axis = (len > 0 && std::isfinite(len)) ? direction / len : Vec3f(0, -1, 0);
    return SpotLight{position, axis, std::cos(radians(cutoff)), std::cos(radians(start)), intensity};
}

}  // namespace neumann
