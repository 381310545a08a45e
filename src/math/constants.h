// Numeric constants and small scalar helpers shared by every layer.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace neumann {

inline constexpr float pi = 3.14159265358979323846f;
inline constexpr float inv_pi = 0.31830988618379067154f;
inline constexpr float inv_two_pi = 0.15915494309189533577f;
inline constexpr float inv_four_pi = 0.07957747154594766788f;
inline constexpr float two_pi = 6.28318530717958647692f;
inline constexpr float four_pi = 12.5663706143591729538f;
inline constexpr float infinity = std::numeric_limits<float>::infinity();
// Largest float strictly below 1: the upper end of every [0, 1) random number.
inline constexpr float one_minus_epsilon = 0x1.fffffep-1f;

template <class T> constexpr T sqr(T x) { return x * x; }
template <class T> constexpr T clamp(T x, T lo, T hi) { return x < lo ? lo : (x > hi ? hi : x); }
template <class T> constexpr T lerp(float t, T a, T b) { return (1 - t) * a + t * b; }
inline float safe_sqrt(float x) { return std::sqrt(std::max(0.0f, x)); }
inline float safe_acos(float x) { return std::acos(clamp(x, -1.0f, 1.0f)); }
inline float radians(float deg) { return deg * (pi / 180.0f); }
inline float degrees(float rad) { return rad * (180.0f / pi); }

inline uint32_t float_bits(float f) { uint32_t u; std::memcpy(&u, &f, 4); return u; }
inline float bits_float(uint32_t u) { float f; std::memcpy(&f, &u, 4); return f; }

/// Next representable float toward +inf (toward -inf for next_float_down); used for conservative bounds.
inline float next_float_up(float v) {
    if (std::isinf(v) && v > 0) return v;
    if (v == -0.0f) v = 0.0f;
    uint32_t ui = float_bits(v);
    ui = v >= 0 ? ui + 1 : ui - 1;
    return bits_float(ui);
}
inline float next_float_down(float v) {
    if (std::isinf(v) && v < 0) return v;
    if (v == 0.0f) v = -0.0f;
    uint32_t ui = float_bits(v);
    ui = v > 0 ? ui - 1 : ui + 1;
    return bits_float(ui);
}

/// next_float_up(v) where direction > 0, next_float_down(v) where direction < 0, v itself where it
/// is 0 or NaN: bit for bit those functions' results for every v but a NaN, without their branches,
/// for callers whose directions are as good as random (ray origins pushed off a surface along its
/// normal's signs, where the branches mispredicted).
inline float next_float_toward(float v, float direction) {
    const uint32_t b = float_bits(v);
    const bool up = direction > 0, negative = (b >> 31) != 0;
    const bool zero = (b << 1) == 0, inf = (b << 1) == 0xff000000u;
    // Up, a positive value's bits grow and a negative one's shrink; down, the other way round.
    const bool grows = up != negative;
    uint32_t stepped = grows ? b + 1 : b - 1;
    stepped = zero ? (up ? 1u : 0x80000001u) : stepped;  // from either zero to the smallest denormal
    stepped = inf && grows ? b : stepped;                // +inf up and -inf down stay
    return direction > 0 || direction < 0 ? bits_float(stepped) : v;
}

// Error bound factor for n floating-point operations (Higham's gamma_n, pbrt-v3 3.9).
inline constexpr float gamma_bound(int n) {
    constexpr float machine_eps = std::numeric_limits<float>::epsilon() * 0.5f;
    return (n * machine_eps) / (1 - n * machine_eps);
}

}  // namespace neumann
