// RGB radiometric quantities. The single Spectrum type keeps the door open for spectral rendering.
#pragma once
#include "math/constants.h"

namespace neumann {

struct Spectrum {
    float r = 0, g = 0, b = 0;
    constexpr Spectrum() = default;
    constexpr Spectrum(float r_, float g_, float b_) : r(r_), g(g_), b(b_) {}
    constexpr explicit Spectrum(float s) : r(s), g(s), b(s) {}
    constexpr float operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
    constexpr float& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
    constexpr Spectrum operator+(const Spectrum& o) const { return {r + o.r, g + o.g, b + o.b}; }
    constexpr Spectrum operator-(const Spectrum& o) const { return {r - o.r, g - o.g, b - o.b}; }
    constexpr Spectrum operator*(const Spectrum& o) const { return {r * o.r, g * o.g, b * o.b}; }
    constexpr Spectrum operator/(const Spectrum& o) const { return {r / o.r, g / o.g, b / o.b}; }
    constexpr Spectrum operator*(float s) const { return {r * s, g * s, b * s}; }
    constexpr Spectrum operator/(float s) const { float i = 1 / s; return {r * i, g * i, b * i}; }
    constexpr Spectrum& operator+=(const Spectrum& o) { r += o.r; g += o.g; b += o.b; return *this; }
    constexpr Spectrum& operator*=(const Spectrum& o) { r *= o.r; g *= o.g; b *= o.b; return *this; }
    constexpr Spectrum& operator*=(float s) { r *= s; g *= s; b *= s; return *this; }
    constexpr bool operator==(const Spectrum& o) const { return r == o.r && g == o.g && b == o.b; }
    constexpr bool is_black() const { return r == 0 && g == 0 && b == 0; }
    float max_component() const { return std::max(r, std::max(g, b)); }
    float average() const { return (r + g + b) * (1.0f / 3.0f); }
    /// Rec. 709 luminance; used for light power and Russian roulette.
    float luminance() const { return 0.212671f * r + 0.715160f * g + 0.072169f * b; }
    bool is_finite() const { return std::isfinite(r) && std::isfinite(g) && std::isfinite(b); }
    bool is_valid() const { return is_finite() && r >= 0 && g >= 0 && b >= 0; }
};
constexpr Spectrum operator*(float s, const Spectrum& c) { return c * s; }
inline Spectrum exp(const Spectrum& c) { return {std::exp(c.r), std::exp(c.g), std::exp(c.b)}; }
inline Spectrum sqrt(const Spectrum& c) { return {std::sqrt(c.r), std::sqrt(c.g), std::sqrt(c.b)}; }

}  // namespace neumann
