// Shared pieces of the light tests: seeds, independent ray/shape intersections (double precision),
// the direction densities seen from a reference point, and "views" that re-parameterise the sphere
// so the chi-square grid resolves a small light (CapView) or lines up with an equirectangular
// image's pixels (EquirectView). Densities carry the view's Jacobian d(omega) / d(omega_view).
#pragma once
#include <cmath>
#include <cstdlib>
#include <optional>
#include "lights/light.h"
#include "math/frame.h"
#include "math/rng.h"
#include "stat/seed.h"

namespace neumann::test {

using stat::test_seed;  // fixed seeds; NEU_TEST_SEED shifts them for sweeps

inline constexpr double k_pi = 3.14159265358979323846;

struct Vec3d {
    double x = 0, y = 0, z = 0;
    Vec3d() = default;
    Vec3d(double a, double b, double c) : x(a), y(b), z(c) {}
    explicit Vec3d(const Vec3f& v) : x(v.x), y(v.y), z(v.z) {}
    Vec3d operator+(const Vec3d& o) const { return {x + o.x, y + o.y, z + o.z}; }
    Vec3d operator-(const Vec3d& o) const { return {x - o.x, y - o.y, z - o.z}; }
    Vec3d operator*(double s) const { return {x * s, y * s, z * s}; }
    Vec3f to_float() const { return {float(x), float(y), float(z)}; }
};
inline double dot(const Vec3d& a, const Vec3d& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline Vec3d cross(const Vec3d& a, const Vec3d& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
inline double length(const Vec3d& a) { return std::sqrt(dot(a, a)); }

/// Ray/triangle distance (Moller-Trumbore in double), or nothing on a miss.
inline std::optional<double> hit_triangle(const Vec3d& o, const Vec3d& d, const Vec3d& p0, const Vec3d& p1, const Vec3d& p2) {
    const Vec3d e1 = p1 - p0, e2 = p2 - p0, pv = cross(d, e2);
    const double det = dot(e1, pv);
    if (det == 0) return std::nullopt;
    const Vec3d tv = o - p0;
    // A little slack on the edges: directions sampled right on an edge, rounded to float, must
    // not fall just outside (it widens the triangle by a negligible 3e-5 of its size).
    constexpr double slack = 3e-5;
    const double b1 = dot(tv, pv) / det;
    if (b1 < -slack || b1 > 1 + slack) return std::nullopt;
    const Vec3d qv = cross(tv, e1);
    const double b2 = dot(d, qv) / det;
    if (b2 < -slack || b1 + b2 > 1 + slack) return std::nullopt;
    const double t = dot(e2, qv) / det;
    return t > 0 ? std::optional<double>(t) : std::nullopt;
}

/// Nearest positive ray/sphere distance, or nothing.
inline std::optional<double> hit_sphere(const Vec3d& o, const Vec3d& d, const Vec3d& c, double r) {
    const Vec3d oc = o - c;
    const double b = dot(oc, d), cc = dot(oc, oc) - r * r, disc = b * b - cc;
    if (disc < 0) return std::nullopt;
    const double s = std::sqrt(disc), t0 = -b - s, t1 = -b + s;
    if (t0 > 0) return t0;
    if (t1 > 0) return t1;
    return std::nullopt;
}

/// Solid-angle density of sample_Li over all directions w from ref: pdf_Li at the first hit of
/// the light along w, 0 where w misses it. The hit is found here, independently of the light code.
inline float direction_pdf(const Light& light, const Vec3f& ref, const Vec3f& w) {
    const Vec3d o(ref), d(w);
    if (const auto* t = std::get_if<TriangleLight>(&light)) {
        auto hit = hit_triangle(o, d, Vec3d(t->p0), Vec3d(t->p1), Vec3d(t->p2));
        if (!hit) return 0;
        return pdf_Li(light, ref, w, (o + d * *hit).to_float(), t->n);
    }
    if (const auto* s = std::get_if<SphereLight>(&light)) {
        auto hit = hit_sphere(o, d, Vec3d(s->center), s->radius);
        if (!hit) return 0;
        const Vec3f p = (o + d * *hit).to_float();
        return pdf_Li(light, ref, w, p, normalize(p - s->center));
    }
    return pdf_Li(light, ref, w, {}, {});
}

/// Directions inside the cap of half-angle alpha about axis, stretched over the whole sphere
/// linearly in 1 - cos(theta) (phi kept). Outside the cap there is no view direction.
class CapView {
  public:
    CapView(const Vec3f& axis, double cos_alpha) : frame_(normalize(axis)), omc_alpha_(1 - cos_alpha) {}
    /// Cap about the direction from ref to the centroid of pts, wide enough for all of them (x margin).
    template <size_t N>
    static CapView around(const Vec3f& ref, const Vec3f (&pts)[N], double margin = 1.05) {
        Vec3f c(0);
        for (const Vec3f& p : pts) c += p / float(N);
        const Vec3f axis = normalize(c - ref);
        double max_angle = 0;
        for (const Vec3f& p : pts) max_angle = std::max(max_angle, double(safe_acos(dot(axis, normalize(p - ref)))));
        return CapView(axis, std::cos(std::min(k_pi, max_angle * margin)));
    }

    std::optional<Vec3f> to_view(const Vec3f& w) const {
        const Vec3f l = frame_.to_local(w);
        // 1 - cos(theta) from the chord length, without cancellation.
        const double omc = 0.5 * (double(l.x) * l.x + double(l.y) * l.y + (double(l.z) - 1) * (double(l.z) - 1));
        if (omc > omc_alpha_) return std::nullopt;
        const double zv = 1 - 2 * omc / omc_alpha_, sv = std::sqrt(std::max(0.0, 1 - zv * zv));
        const double st = std::hypot(double(l.x), double(l.y));
        if (st == 0) return Vec3f(0, 0, 1);
        return Vec3f(float(l.x * sv / st), float(l.y * sv / st), float(zv));
    }
    Vec3f from_view(const Vec3f& v) const {
        const double omc = 0.5 * (1 - double(v.z)) * omc_alpha_;
        const double st = std::sqrt(std::max(0.0, omc * (2 - omc))), sv = std::hypot(double(v.x), double(v.y));
        const Vec3f l = sv == 0 ? Vec3f(0, 0, 1) : Vec3f(float(v.x * st / sv), float(v.y * st / sv), float(1 - omc));
        return normalize(frame_.to_world(l));
    }
    /// d(omega) / d(omega_view).
    double jacobian() const { return omc_alpha_ / 2; }

  private:
    Frame frame_;
    double omc_alpha_;
};

/// Directions by azimuth a about n (from an axis s) and elevation e above the plane normal to n;
/// the box [a0, a1] x [e0, e1] is stretched linearly over the view's (phi, z). For thin lights
/// (slivers, grazing views) whose image in a cap would cover only a few cells.
class BoxView {
  public:
    BoxView(const Frame& frame, double a0, double a1, double e0, double e1) : frame_(frame), a0_(a0), a1_(a1), e0_(e0), e1_(e1) {}
    /// Box around the directions from ref to a triangle, with n normal to the reference plane.
    static BoxView around_triangle(const Vec3f& ref, const Vec3f& p0, const Vec3f& p1, const Vec3f& p2, const Vec3f& n,
                                   double margin = 0.03) {
        const Vec3f nn = normalize(n);
        const Vec3f c = normalize((p0 + p1 + p2) / 3.0f - ref);
        const Vec3f s = normalize(c - nn * dot(c, nn));
        const Frame frame(s, cross(nn, s), nn);
        double a0 = 1e9, a1 = -1e9, e0 = 1e9, e1 = -1e9;
        const Vec3f pts[3] = {p0, p1, p2};
        for (int k = 0; k < 3; ++k)  // edges are arcs: sample them densely for the extremes
            for (int i = 0; i <= 512; ++i) {
                const float t = float(i) / 512;
                const Vec3f l = frame.to_local(normalize(lerp(t, pts[k], pts[(k + 1) % 3]) - ref));
                const double a = std::atan2(double(l.y), double(l.x)), e = std::asin(std::clamp(double(l.z), -1.0, 1.0));
                a0 = std::min(a0, a); a1 = std::max(a1, a); e0 = std::min(e0, e); e1 = std::max(e1, e);
            }
        const double da = (a1 - a0) * margin, de = (e1 - e0) * margin;
        return BoxView(frame, a0 - da, a1 + da, std::max(-k_pi / 2, e0 - de), std::min(k_pi / 2, e1 + de));
    }

    std::optional<Vec3f> to_view(const Vec3f& w) const {
        const Vec3f l = frame_.to_local(w);
        const double a = std::atan2(double(l.y), double(l.x)), e = std::asin(std::clamp(double(l.z), -1.0, 1.0));
        if (a < a0_ || a > a1_ || e < e0_ || e > e1_) return std::nullopt;
        const double phi = 2 * k_pi * (a - a0_) / (a1_ - a0_), zv = -1 + 2 * (e - e0_) / (e1_ - e0_);
        const double sv = std::sqrt(std::max(0.0, 1 - zv * zv));
        return Vec3f(float(sv * std::cos(phi)), float(sv * std::sin(phi)), float(zv));
    }
    Vec3f from_view(const Vec3f& v) const {
        double phi = std::atan2(double(v.y), double(v.x));
        if (phi < 0) phi += 2 * k_pi;
        const double a = a0_ + phi / (2 * k_pi) * (a1_ - a0_), e = elevation(v);
        return normalize(frame_.to_world(Vec3f(float(std::cos(e) * std::cos(a)), float(std::cos(e) * std::sin(a)), float(std::sin(e)))));
    }
    /// d(omega) / d(omega_view) = cos(e) (e1 - e0) / 2 (a1 - a0) / (2 pi).
    double jacobian(const Vec3f& v) const { return std::cos(elevation(v)) * (e1_ - e0_) / 2 * (a1_ - a0_) / (2 * k_pi); }

  private:
    double elevation(const Vec3f& v) const { return e0_ + 0.5 * (double(v.z) + 1) * (e1_ - e0_); }
    Frame frame_;
    double a0_, a1_, e0_, e1_;
};

/// The sphere seen through an equirectangular image: view phi = 2 pi u and view z = 1 - 2 v, so a
/// (2H) x (2W) chi-square grid has its cell edges on pixel edges. The (u, v) convention is written
/// out again here, independently of the light, from the documented formula.
class EquirectView {
  public:
    explicit EquirectView(const Transform& to_world) : to_world_(to_world), from_world_(to_world.inverse()) {}

    Vec3f to_view(const Vec3f& w) const {
        const Vec3f d = normalize(from_world_.vector(w));
        double u = 0.5 + std::atan2(double(d.x), -double(d.z)) / (2 * k_pi);
        if (u >= 1) u -= 1;
        const double theta = std::acos(std::clamp(double(d.y), -1.0, 1.0));
        const double zv = 1 - 2 * theta / k_pi, sv = std::sqrt(std::max(0.0, 1 - zv * zv));
        return Vec3f(float(sv * std::cos(2 * k_pi * u)), float(sv * std::sin(2 * k_pi * u)), float(zv));
    }
    Vec3f from_view(const Vec3f& v, double* sin_theta = nullptr) const {
        double phi = std::atan2(double(v.y), double(v.x));
        if (phi < 0) phi += 2 * k_pi;
        const double u = phi / (2 * k_pi), theta = 0.5 * k_pi * (1 - double(v.z));
        const double st = std::sin(theta), p = 2 * k_pi * (u - 0.5);
        if (sin_theta) *sin_theta = st;
        return normalize(to_world_.vector(Vec3f(float(st * std::sin(p)), float(std::cos(theta)), float(-st * std::cos(p)))));
    }
    /// d(omega) / d(omega_view) = sin(theta) pi / 2 at the view direction v.
    double jacobian(const Vec3f& v) const { return std::sin(0.5 * k_pi * (1 - double(v.z))) * k_pi / 2; }

  private:
    Transform to_world_, from_world_;
};

/// Running mean and standard error of i.i.d. estimates.
struct MeanSe {
    double sum = 0, sum2 = 0;
    int64_t n = 0;
    void add(double x) { sum += x; sum2 += x * x; ++n; }
    double mean() const { return n ? sum / double(n) : 0; }
    double se() const {
        if (n < 2) return 0;
        const double m = mean();
        return std::sqrt(std::max(0.0, (sum2 / double(n) - m * m) / double(n - 1)));
    }
};

}  // namespace neumann::test
