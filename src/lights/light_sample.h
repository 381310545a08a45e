// The records light sampling hands to integrators: a direct-lighting sample seen from a shading
// point (next-event estimation) and an emitted ray for light paths (pbrt-v3 12.1, 16.1; Veach 1997 ch. 8).
#pragma once
#include <algorithm>
#include "math/constants.h"
#include "math/ray.h"
#include "math/spectrum.h"

namespace neumann {

/// A point (or direction) on a light chosen as seen from a reference point.
struct LightSample {
    Spectrum radiance;     // arriving along -wi at the reference point; not divided by pdf_w. For a
                           // point/spot light: intensity / distance^2; directional: irradiance.
    Vec3f wi;              // unit, from the reference point toward the light
    float distance = 0;    // to p_light; infinity for directional and environment lights
    float pdf_w = 0;       // solid-angle density of wi; 0 = no sample; 1 for delta lights
    Vec3f p_light;         // point on the light (infinite lights: a point beyond the scene bounds)
    Vec3f n_light;         // surface normal at p_light (infinite lights: -wi; point/spot: zero)
    bool is_delta = false; // pdf_w is a convention, not a density (point, spot, directional)
};

/// The geometric part of a sample of a light at a single point (point and spot lights): direction,
/// distance and the delta convention; the caller sets radiance = intensity toward -wi / distance^2.
/// pdf_w stays 0 (no sample) when ref_p coincides with the light or lies at infinity.
inline LightSample sample_toward_point(const Vec3f& position, const Vec3f& ref_p) {
    LightSample s;
    const Vec3f d = position - ref_p;
    const float dist2 = length_squared(d);
    if (!(dist2 > 0) || !std::isfinite(dist2)) return s;
    s.distance = std::sqrt(dist2);
    s.wi = d / s.distance;
    s.pdf_w = 1;
    s.p_light = position;
    s.is_delta = true;
    return s;
}

/// The side an emitting surface sends a ray from: n for a one-sided emitter; for a two-sided one,
/// n or -n with probability 1/2 each, picked by the first direction number, which is then
/// stretched back to [0, 1) so that it still drives the direction. Returns the side's probability.
inline float pick_emitting_side(bool two_sided, const Vec3f& n, Vec2f& u_dir, Vec3f& side) {
    side = n;
    if (!two_sided) return 1;
    if (u_dir.x < 0.5f) {
        u_dir.x = std::min(u_dir.x * 2, one_minus_epsilon);
    } else {
        u_dir.x = std::min((u_dir.x - 0.5f) * 2, one_minus_epsilon);
        side = -n;
    }
    return 0.5f;
}

/// A ray leaving a light, as light tracing, photon mapping and BDPT start their paths.
struct EmitSample {
    Ray ray;               // unit direction, tmin 0
    Vec3f n_light;         // surface normal at the origin; zero for point and spot lights
    Spectrum Le;           // radiance (area, environment), intensity (point, spot) or irradiance
                           // (directional); not divided by the pdfs
    float pdf_pos_a = 0;   // area density of the origin; 1 for delta positions (point, spot)
    float pdf_dir_w = 0;   // solid-angle density of the direction; 1 for delta directions
    bool delta_pos = false, delta_dir = false;
};

}  // namespace neumann
