// Watertight ray/triangle intersection after Woop, Benthin and Wald, "Watertight Ray/Triangle
// Intersection" (JCGT 2013): shear the ray onto +z, evaluate the three 2D edge functions, and redo
// them in double precision when one is exactly zero, so that rays through shared edges and vertices
// hit at least one of the triangles. Backfaces are not culled.
#pragma once
#include "math/constants.h"
#include "math/ray.h"

namespace neumann {

/// Stops the compiler from fusing a product into a neighbouring add (FMA contraction): the edge
/// functions must be exactly antisymmetric in their two vertices for the test to stay watertight.
inline float no_contract(float x) {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
    asm("" : "+x"(x));
#endif
    return x;
}

/// True when a ray can be traced at all: finite origin and direction, direction not zero,
/// tmin and tmax not NaN. tmax may be +inf.
inline bool ray_is_traceable(const Ray& r) {
    return is_finite(r.o) && is_finite(r.d) && (r.d.x != 0 || r.d.y != 0 || r.d.z != 0) &&
           !std::isnan(r.tmin) && !std::isnan(r.tmax) && r.tmin <= r.tmax;
}

/// Per-ray part of the watertight test (paper, section 3): the dominant axis kz, the two others
/// (swapped when d[kz] < 0 to keep the winding) and the shear constants.
struct RayShear {
    Vec3f o;
    int kx = 0, ky = 1, kz = 2;
    float sx = 0, sy = 0, sz = 1;

    explicit RayShear(const Ray& r) : o(r.o) {
        Vec3f ad = abs(r.d);
        kz = ad.x > ad.y ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
        kx = kz == 2 ? 0 : kz + 1;
        ky = kx == 2 ? 0 : kx + 1;
        if (r.d[kz] < 0) std::swap(kx, ky);
        sx = r.d[kx] / r.d[kz];
        sy = r.d[ky] / r.d[kz];
        sz = 1.0f / r.d[kz];
    }
};

/// Result of one triangle test: t along the ray (units of |d|) and the barycentrics of v1 and v2.
struct TriangleHit {
    float t, u, v;
};

/// Bound on the rounding error of t * det, where t is computed from the sheared vertex
/// coordinates; after the error analysis of pbrt-v3 (section 3.9.6). max_x, max_y: largest |x|,
/// |y| of the sheared vertices; zx, zy: largest |z| before scaling times |sx|, |sy| (the shear's
/// share of their error, in units of length, so the bound holds for any |d|); max_zs: largest |z|
/// after scaling by 1 / d_z; max_e: largest |edge function|. Products are kept unfused so that
/// the AVX2 kernel's bound is the same float.
inline float triangle_t_error_scaled(float max_x, float max_y, float zx, float zy, float max_zs, float max_e) {
    const float dx = no_contract(gamma_bound(5) * (max_x + zx)), dy = no_contract(gamma_bound(5) * (max_y + zy));
    const float dz = no_contract(gamma_bound(3) * max_zs);
    const float de = 2 * (no_contract(no_contract(gamma_bound(2) * max_x) * max_y) + no_contract(dy * max_x)) +
                     2 * no_contract(dx * max_y);
    const float sum = no_contract(no_contract(gamma_bound(3) * max_e) * max_zs) + no_contract(de * max_zs) +
                      no_contract(dz * max_e);
    return 3 * sum;
}

/// Watertight test of triangle (p0, p1, p2) against a sheared ray for t in [tmin, tmax].
/// Degenerate triangles (zero determinant) and NaN vertices never hit, and neither do hits whose
/// t is not certainly positive: a ray leaving a surface would otherwise hit a neighbour lying just
/// behind its origin, and whether it did would depend on which triangles the traversal tests.
inline bool intersect_triangle(const RayShear& s, const Vec3f& p0, const Vec3f& p1, const Vec3f& p2,
                               float tmin, float tmax, TriangleHit& out) {
    const Vec3f a = p0 - s.o, b = p1 - s.o, c = p2 - s.o;
    const float ax = a[s.kx] - no_contract(s.sx * a[s.kz]), ay = a[s.ky] - no_contract(s.sy * a[s.kz]);
    const float bx = b[s.kx] - no_contract(s.sx * b[s.kz]), by = b[s.ky] - no_contract(s.sy * b[s.kz]);
    const float cx = c[s.kx] - no_contract(s.sx * c[s.kz]), cy = c[s.ky] - no_contract(s.sy * c[s.kz]);
    // Edge functions (paper eq. 4): U weighs p0, V weighs p1, W weighs p2.
    float u = no_contract(cx * by) - no_contract(cy * bx);
    float v = no_contract(ax * cy) - no_contract(ay * cx);
    float w = no_contract(bx * ay) - no_contract(by * ax);
    if (u == 0.0f || v == 0.0f || w == 0.0f) {
        // The ray passes (in float) exactly through an edge: decide in double, where the products
        // of floats are exact, so both triangles sharing the edge agree.
        u = float(double(cx) * double(by) - double(cy) * double(bx));
        v = float(double(ax) * double(cy) - double(ay) * double(cx));
        w = float(double(bx) * double(ay) - double(by) * double(ax));
    }
    if ((u < 0 || v < 0 || w < 0) && (u > 0 || v > 0 || w > 0)) return false;
    const float det = u + v + w;
    if (det == 0.0f) return false;  // NaN passes here and fails the t test below
    const float az = s.sz * a[s.kz], bz = s.sz * b[s.kz], cz = s.sz * c[s.kz];
    const float tt = (no_contract(u * az) + no_contract(v * bz)) + no_contract(w * cz);
    // A division, not a product with 1 / det: det of a 1e-20-sized triangle is a denormal
    // whose reciprocal overflows.
    const float t = tt / det;
    if (!(t >= tmin && t <= tmax && t > 0)) return false;
    const float max_z = std::max({std::abs(a[s.kz]), std::abs(b[s.kz]), std::abs(c[s.kz])});
    const float err = triangle_t_error_scaled(
        std::max({std::abs(ax), std::abs(bx), std::abs(cx)}), std::max({std::abs(ay), std::abs(by), std::abs(cy)}),
        no_contract(std::abs(s.sx) * max_z), no_contract(std::abs(s.sy) * max_z),
        std::max({std::abs(az), std::abs(bz), std::abs(cz)}), std::max({std::abs(u), std::abs(v), std::abs(w)}));
    if (!(std::abs(tt) > err)) return false;  // t within its error bound of 0
    out = {t, v / det, w / det};
    return true;
}

inline bool intersect_triangle(const Ray& r, const Vec3f& p0, const Vec3f& p1, const Vec3f& p2, TriangleHit& out) {
    if (!ray_is_traceable(r)) return false;
    return intersect_triangle(RayShear(r), p0, p1, p2, r.tmin, r.tmax, out);
}

/// Twice the area is zero or a coordinate is not finite: such triangles are left out of builds.
inline bool triangle_is_degenerate(const Vec3f& p0, const Vec3f& p1, const Vec3f& p2) {
    if (!is_finite(p0) || !is_finite(p1) || !is_finite(p2)) return true;
    // In double so that tiny (1e-20) and huge (1e30) triangles are judged by shape, not by range.
    const double e1x = double(p1.x) - p0.x, e1y = double(p1.y) - p0.y, e1z = double(p1.z) - p0.z;
    const double e2x = double(p2.x) - p0.x, e2y = double(p2.y) - p0.y, e2z = double(p2.z) - p0.z;
    const double nx = e1y * e2z - e1z * e2y, ny = e1z * e2x - e1x * e2z, nz = e1x * e2y - e1y * e2x;
    return !(nx * nx + ny * ny + nz * nz > 0);
}

}  // namespace neumann
