// Small fixed-size vectors. One Vec3f type serves points, directions and normals; names say which.
#pragma once
#include "math/constants.h"

namespace neumann {

struct Vec2f {
    float x = 0, y = 0;
    constexpr Vec2f() = default;
    constexpr Vec2f(float x_, float y_) : x(x_), y(y_) {}
    constexpr float operator[](int i) const { return i == 0 ? x : y; }
    constexpr float& operator[](int i) { return i == 0 ? x : y; }
    constexpr Vec2f operator+(Vec2f b) const { return {x + b.x, y + b.y}; }
    constexpr Vec2f operator-(Vec2f b) const { return {x - b.x, y - b.y}; }
    constexpr Vec2f operator*(float s) const { return {x * s, y * s}; }
};
constexpr Vec2f operator*(float s, Vec2f v) { return v * s; }

struct Vec3f {
    float x = 0, y = 0, z = 0;
    constexpr Vec3f() = default;
    constexpr Vec3f(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}
    constexpr explicit Vec3f(float s) : x(s), y(s), z(s) {}
    constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr Vec3f operator-() const { return {-x, -y, -z}; }
    constexpr Vec3f operator+(const Vec3f& b) const { return {x + b.x, y + b.y, z + b.z}; }
    constexpr Vec3f operator-(const Vec3f& b) const { return {x - b.x, y - b.y, z - b.z}; }
    constexpr Vec3f operator*(const Vec3f& b) const { return {x * b.x, y * b.y, z * b.z}; }
    constexpr Vec3f operator/(const Vec3f& b) const { return {x / b.x, y / b.y, z / b.z}; }
    constexpr Vec3f operator*(float s) const { return {x * s, y * s, z * s}; }
    constexpr Vec3f operator/(float s) const { float r = 1 / s; return {x * r, y * r, z * r}; }
    constexpr Vec3f& operator+=(const Vec3f& b) { x += b.x; y += b.y; z += b.z; return *this; }
    constexpr Vec3f& operator-=(const Vec3f& b) { x -= b.x; y -= b.y; z -= b.z; return *this; }
    constexpr Vec3f& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
    constexpr bool operator==(const Vec3f& b) const { return x == b.x && y == b.y && z == b.z; }
};
constexpr Vec3f operator*(float s, const Vec3f& v) { return v * s; }

struct Vec3i { int32_t x = 0, y = 0, z = 0; };

constexpr float dot(const Vec3f& a, const Vec3f& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline float abs_dot(const Vec3f& a, const Vec3f& b) { return std::abs(dot(a, b)); }
constexpr Vec3f cross(const Vec3f& a, const Vec3f& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length_squared(const Vec3f& v) { return dot(v, v); }
inline float length(const Vec3f& v) { return std::sqrt(dot(v, v)); }
inline Vec3f normalize(const Vec3f& v) { return v / length(v); }
inline float distance(const Vec3f& a, const Vec3f& b) { return length(a - b); }
inline float distance_squared(const Vec3f& a, const Vec3f& b) { return length_squared(a - b); }
inline Vec3f min(const Vec3f& a, const Vec3f& b) { return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)}; }
inline Vec3f max(const Vec3f& a, const Vec3f& b) { return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)}; }
inline Vec3f abs(const Vec3f& v) { return {std::abs(v.x), std::abs(v.y), std::abs(v.z)}; }
inline float max_component(const Vec3f& v) { return std::max(v.x, std::max(v.y, v.z)); }
inline float min_component(const Vec3f& v) { return std::min(v.x, std::min(v.y, v.z)); }
inline int max_dimension(const Vec3f& v) { return v.x > v.y ? (v.x > v.z ? 0 : 2) : (v.y > v.z ? 1 : 2); }
inline bool is_finite(const Vec3f& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
/// Flips v into the hemisphere of n.
inline Vec3f face_forward(const Vec3f& v, const Vec3f& n) { return dot(v, n) < 0 ? -v : v; }
/// Mirror direction of wo about n (both unit, pointing away from the surface).
inline Vec3f reflect(const Vec3f& wo, const Vec3f& n) { return 2 * dot(wo, n) * n - wo; }

}  // namespace neumann
