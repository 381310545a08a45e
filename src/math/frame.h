// Orthonormal frames: local shading coordinates with z along the normal.
// Basis construction after Duff et al., "Building an Orthonormal Basis, Revisited" (JCGT 2017).
#pragma once
#include "math/sin_cos.h"
#include "math/vec.h"

namespace neumann {

inline void coordinate_system(const Vec3f& n, Vec3f& s, Vec3f& t) {
    float sign = std::copysign(1.0f, n.z);
    float a = -1.0f / (sign + n.z);
    float b = n.x * n.y * a;
    s = Vec3f(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
    t = Vec3f(b, sign + n.y * n.y * a, -n.y);
}

struct Frame {
    Vec3f s{1, 0, 0}, t{0, 1, 0}, n{0, 0, 1};
    Frame() = default;
    explicit Frame(const Vec3f& normal) : n(normal) { coordinate_system(n, s, t); }
    Frame(const Vec3f& s_, const Vec3f& t_, const Vec3f& n_) : s(s_), t(t_), n(n_) {}
    Vec3f to_local(const Vec3f& v) const { return {dot(v, s), dot(v, t), dot(v, n)}; }
    Vec3f to_world(const Vec3f& v) const { return s * v.x + t * v.y + n * v.z; }
};

// Spherical helpers in the local frame (z up).
inline float cos_theta(const Vec3f& w) { return w.z; }
inline float abs_cos_theta(const Vec3f& w) { return std::abs(w.z); }
inline float cos2_theta(const Vec3f& w) { return w.z * w.z; }
inline float sin2_theta(const Vec3f& w) { return std::max(0.0f, 1.0f - w.z * w.z); }
inline float sin_theta(const Vec3f& w) { return std::sqrt(sin2_theta(w)); }
inline float tan2_theta(const Vec3f& w) { return sin2_theta(w) / cos2_theta(w); }
inline float cos_phi(const Vec3f& w) { float st = sin_theta(w); return st == 0 ? 1 : clamp(w.x / st, -1.0f, 1.0f); }
inline float sin_phi(const Vec3f& w) { float st = sin_theta(w); return st == 0 ? 0 : clamp(w.y / st, -1.0f, 1.0f); }
inline bool same_hemisphere(const Vec3f& a, const Vec3f& b) { return a.z * b.z > 0; }
/// The direction of polar angle theta and azimuth phi, given their sines and cosines.
inline Vec3f spherical_direction(float sin_t, float cos_t, SinCos phi) {
    const float s = clamp(sin_t, -1.0f, 1.0f);
    return {s * phi.cos, s * phi.sin, clamp(cos_t, -1.0f, 1.0f)};
}

}  // namespace neumann
