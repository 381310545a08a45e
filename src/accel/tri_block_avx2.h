// AVX2 kernel of the watertight ray/triangle test (Woop et al. 2013) on one TriBlock8. Include only
// from *_avx2.cpp files. The arithmetic matches intersect_triangle() operation for operation
// (products kept unfused), so the SIMD and scalar paths return the same t and stay watertight.
#pragma once
#include <immintrin.h>
#include "accel/tri_block.h"

namespace neumann::detail {

inline __m256 nc8(__m256 x) {
    asm("" : "+x"(x));  // keeps the product unfused, see no_contract()
    return x;
}

/// Broadcast per-ray constants of the shear.
struct RayShear8 {
    RayShear s;
    __m256 okx, oky, okz, sx, sy, sz;
    explicit RayShear8(const RayShear& sh)
        : s(sh), okx(_mm256_set1_ps(sh.o[sh.kx])), oky(_mm256_set1_ps(sh.o[sh.ky])), okz(_mm256_set1_ps(sh.o[sh.kz])),
          sx(_mm256_set1_ps(sh.sx)), sy(_mm256_set1_ps(sh.sy)), sz(_mm256_set1_ps(sh.sz)) {}
};

template <bool AnyHit>
[[gnu::always_inline]] inline bool intersect_block_avx2(const TriBlock8& b, const RayShear8& r, float tmin, float& tmax, Hit& hit) {
    const int kx = r.s.kx, ky = r.s.ky, kz = r.s.kz;
    const __m256 az = _mm256_sub_ps(_mm256_load_ps(b.p[0][kz]), r.okz);
    const __m256 bz = _mm256_sub_ps(_mm256_load_ps(b.p[1][kz]), r.okz);
    const __m256 cz = _mm256_sub_ps(_mm256_load_ps(b.p[2][kz]), r.okz);
    const __m256 ax = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[0][kx]), r.okx), nc8(_mm256_mul_ps(r.sx, az)));
    const __m256 ay = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[0][ky]), r.oky), nc8(_mm256_mul_ps(r.sy, az)));
    const __m256 bx = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[1][kx]), r.okx), nc8(_mm256_mul_ps(r.sx, bz)));
    const __m256 by = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[1][ky]), r.oky), nc8(_mm256_mul_ps(r.sy, bz)));
    const __m256 cx = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[2][kx]), r.okx), nc8(_mm256_mul_ps(r.sx, cz)));
    const __m256 cy = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[2][ky]), r.oky), nc8(_mm256_mul_ps(r.sy, cz)));
    __m256 u = _mm256_sub_ps(nc8(_mm256_mul_ps(cx, by)), nc8(_mm256_mul_ps(cy, bx)));
    __m256 v = _mm256_sub_ps(nc8(_mm256_mul_ps(ax, cy)), nc8(_mm256_mul_ps(ay, cx)));
    __m256 w = _mm256_sub_ps(nc8(_mm256_mul_ps(bx, ay)), nc8(_mm256_mul_ps(by, ax)));
    const __m256 zero = _mm256_setzero_ps();
    const __m256 on_edge = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(u, zero, _CMP_EQ_OQ), _mm256_cmp_ps(v, zero, _CMP_EQ_OQ)),
                                        _mm256_cmp_ps(w, zero, _CMP_EQ_OQ));
    if (int edge_mask = _mm256_movemask_ps(on_edge)) [[unlikely]] {
        // Exactly on an edge in float: redo those lanes in double (paper, section 3.2).
        alignas(32) float fax[8], fay[8], fbx[8], fby[8], fcx[8], fcy[8], fu[8], fv[8], fw[8];
        _mm256_store_ps(fax, ax); _mm256_store_ps(fay, ay); _mm256_store_ps(fbx, bx);
        _mm256_store_ps(fby, by); _mm256_store_ps(fcx, cx); _mm256_store_ps(fcy, cy);
        _mm256_store_ps(fu, u); _mm256_store_ps(fv, v); _mm256_store_ps(fw, w);
        while (edge_mask) {
            const int i = __builtin_ctz(edge_mask);
            edge_mask &= edge_mask - 1;
            fu[i] = float(double(fcx[i]) * double(fby[i]) - double(fcy[i]) * double(fbx[i]));
            fv[i] = float(double(fax[i]) * double(fcy[i]) - double(fay[i]) * double(fcx[i]));
            fw[i] = float(double(fbx[i]) * double(fay[i]) - double(fby[i]) * double(fax[i]));
        }
        u = _mm256_load_ps(fu); v = _mm256_load_ps(fv); w = _mm256_load_ps(fw);
    }
    const __m256 any_neg = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(u, zero, _CMP_LT_OQ), _mm256_cmp_ps(v, zero, _CMP_LT_OQ)),
                                        _mm256_cmp_ps(w, zero, _CMP_LT_OQ));
    const __m256 any_pos = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(u, zero, _CMP_GT_OQ), _mm256_cmp_ps(v, zero, _CMP_GT_OQ)),
                                        _mm256_cmp_ps(w, zero, _CMP_GT_OQ));
    const __m256 det = _mm256_add_ps(_mm256_add_ps(u, v), w);
    __m256 ok = _mm256_andnot_ps(_mm256_and_ps(any_neg, any_pos), _mm256_cmp_ps(det, zero, _CMP_NEQ_OQ));
    if (_mm256_movemask_ps(ok) == 0) return false;
    const __m256 tt = _mm256_add_ps(_mm256_add_ps(nc8(_mm256_mul_ps(u, _mm256_mul_ps(r.sz, az))),
                                                  nc8(_mm256_mul_ps(v, _mm256_mul_ps(r.sz, bz)))),
                                    nc8(_mm256_mul_ps(w, _mm256_mul_ps(r.sz, cz))));
    // A division, see intersect_triangle(); by 1 in the lanes already out (det 0 or NaN), which
    // keeps the kernel free of floating-point exceptions (--fp-traps).
    const __m256 t = _mm256_div_ps(tt, _mm256_blendv_ps(_mm256_set1_ps(1.0f), det, ok));
    ok = _mm256_and_ps(ok, _mm256_and_ps(_mm256_cmp_ps(t, _mm256_set1_ps(tmin), _CMP_GE_OQ),
                                         _mm256_cmp_ps(t, _mm256_set1_ps(tmax), _CMP_LE_OQ)));
    ok = _mm256_and_ps(ok, _mm256_cmp_ps(t, zero, _CMP_GT_OQ));
    int mask = _mm256_movemask_ps(ok);
    if (mask == 0) return false;
    {
        // t must be certainly positive: triangle_t_error_scaled(), operation for operation.
        const __m256 sign = _mm256_set1_ps(-0.0f);
        // Lanes already out are zeroed first: max_ps raises FE_INVALID on their NaNs.
        const auto abs8 = [&](__m256 x) { return _mm256_and_ps(_mm256_andnot_ps(sign, x), ok); };
        const auto max3 = [&](__m256 x, __m256 y, __m256 z) {
            return _mm256_max_ps(_mm256_max_ps(abs8(x), abs8(y)), abs8(z));
        };
        const auto mul = [](__m256 x, __m256 y) { return nc8(_mm256_mul_ps(x, y)); };
        const __m256 max_x = max3(ax, bx, cx), max_y = max3(ay, by, cy), max_z = max3(az, bz, cz);
        const __m256 max_zs = max3(_mm256_mul_ps(r.sz, az), _mm256_mul_ps(r.sz, bz), _mm256_mul_ps(r.sz, cz));
        const __m256 max_e = max3(u, v, w);
        const __m256 g2 = _mm256_set1_ps(gamma_bound(2)), g3 = _mm256_set1_ps(gamma_bound(3)),
                     g5 = _mm256_set1_ps(gamma_bound(5)), two = _mm256_set1_ps(2.0f);
        const __m256 zx = mul(abs8(r.sx), max_z), zy = mul(abs8(r.sy), max_z);
        const __m256 dx = mul(g5, _mm256_add_ps(max_x, zx)), dy = mul(g5, _mm256_add_ps(max_y, zy));
        const __m256 dz = mul(g3, max_zs);
        const __m256 de = _mm256_add_ps(_mm256_mul_ps(two, _mm256_add_ps(mul(mul(g2, max_x), max_y), mul(dy, max_x))),
                                        _mm256_mul_ps(two, mul(dx, max_y)));
        const __m256 sum = _mm256_add_ps(_mm256_add_ps(mul(mul(g3, max_e), max_zs), mul(de, max_zs)), mul(dz, max_e));
        ok = _mm256_and_ps(ok, _mm256_cmp_ps(abs8(tt), _mm256_mul_ps(_mm256_set1_ps(3.0f), sum), _CMP_GT_OQ));
        mask = _mm256_movemask_ps(ok);
        if (mask == 0) return false;
    }
    if constexpr (AnyHit) {
        return true;
    } else {
        alignas(32) float ft[8];
        _mm256_store_ps(ft, _mm256_blendv_ps(_mm256_set1_ps(infinity), t, ok));
        int best = __builtin_ctz(mask);
        for (int m = mask & (mask - 1); m; m &= m - 1) {
            const int i = __builtin_ctz(m);
            if (ft[i] < ft[best]) best = i;
        }
        alignas(32) float fv[8], fw[8], fd[8];
        _mm256_store_ps(fv, v); _mm256_store_ps(fw, w); _mm256_store_ps(fd, det);
        tmax = ft[best];
        hit = {ft[best], b.prim[best], fv[best] / fd[best], fw[best] / fd[best]};
        return true;
    }
}

}  // namespace neumann::detail
