// AVX-512 kernel of the watertight ray/triangle test (Woop et al. 2013) on one TriBlock8. Include
// only from *_avx512.cpp files. The arithmetic is that of intersect_block_avx2() (tri_block_avx2.h),
// operation for operation and with products kept unfused, so all kernels return the same bits; what
// changes is the bookkeeping: compares go to mask registers (AVX-512VL), the lanes already out are
// masked off the division and the error bound (masked lanes raise no floating-point exception, so no
// blend with 1), and the closest lane is found with a vector minimum.
#pragma once
#include <immintrin.h>
#include "accel/tri_block.h"

namespace neumann::detail {

inline __m256 nc8x(__m256 x) {
    asm("" : "+v"(x));  // keeps the product unfused, see no_contract(); "v": any of ymm0-31
    return x;
}

/// Broadcast per-ray constants of the shear.
struct RayShear8x {
    RayShear s;
    __m256 okx, oky, okz, sx, sy, sz;
    explicit RayShear8x(const RayShear& sh)
        : s(sh), okx(_mm256_set1_ps(sh.o[sh.kx])), oky(_mm256_set1_ps(sh.o[sh.ky])), okz(_mm256_set1_ps(sh.o[sh.kz])),
          sx(_mm256_set1_ps(sh.sx)), sy(_mm256_set1_ps(sh.sy)), sz(_mm256_set1_ps(sh.sz)) {}
};

/// Smallest of the eight lanes, in every lane.
inline __m256 hmin8(__m256 x) {
    x = _mm256_min_ps(x, _mm256_permute_ps(x, _MM_SHUFFLE(2, 3, 0, 1)));
    x = _mm256_min_ps(x, _mm256_permute_ps(x, _MM_SHUFFLE(1, 0, 3, 2)));
    return _mm256_min_ps(x, _mm256_permute2f128_ps(x, x, 0x01));
}

inline float lane8(__m256 x, int i) { return _mm256_cvtss_f32(_mm256_permutexvar_ps(_mm256_set1_epi32(i), x)); }

template <bool AnyHit>
[[gnu::always_inline]] inline bool intersect_block_avx512(const TriBlock8& b, const RayShear8x& r, float tmin, float& tmax, Hit& hit) {
    const int kx = r.s.kx, ky = r.s.ky, kz = r.s.kz;
    const __m256 az = _mm256_sub_ps(_mm256_load_ps(b.p[0][kz]), r.okz);
    const __m256 bz = _mm256_sub_ps(_mm256_load_ps(b.p[1][kz]), r.okz);
    const __m256 cz = _mm256_sub_ps(_mm256_load_ps(b.p[2][kz]), r.okz);
    const __m256 ax = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[0][kx]), r.okx), nc8x(_mm256_mul_ps(r.sx, az)));
    const __m256 ay = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[0][ky]), r.oky), nc8x(_mm256_mul_ps(r.sy, az)));
    const __m256 bx = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[1][kx]), r.okx), nc8x(_mm256_mul_ps(r.sx, bz)));
    const __m256 by = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[1][ky]), r.oky), nc8x(_mm256_mul_ps(r.sy, bz)));
    const __m256 cx = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[2][kx]), r.okx), nc8x(_mm256_mul_ps(r.sx, cz)));
    const __m256 cy = _mm256_sub_ps(_mm256_sub_ps(_mm256_load_ps(b.p[2][ky]), r.oky), nc8x(_mm256_mul_ps(r.sy, cz)));
    __m256 u = _mm256_sub_ps(nc8x(_mm256_mul_ps(cx, by)), nc8x(_mm256_mul_ps(cy, bx)));
    __m256 v = _mm256_sub_ps(nc8x(_mm256_mul_ps(ax, cy)), nc8x(_mm256_mul_ps(ay, cx)));
    __m256 w = _mm256_sub_ps(nc8x(_mm256_mul_ps(bx, ay)), nc8x(_mm256_mul_ps(by, ax)));
    const __m256 zero = _mm256_setzero_ps();
    if (__mmask8 edge = _mm256_cmp_ps_mask(u, zero, _CMP_EQ_OQ) | _mm256_cmp_ps_mask(v, zero, _CMP_EQ_OQ) |
                        _mm256_cmp_ps_mask(w, zero, _CMP_EQ_OQ)) [[unlikely]] {
        // Exactly on an edge in float: redo those lanes in double (paper, section 3.2), as the
        // AVX2 kernel does, but eight lanes at a time. The other lanes are zeroed on the way in
        // (they may hold NaN, and no arithmetic on them may raise) and keep their float value on
        // the way out. The products of floats are exact in double, so fusing changes nothing.
        const auto redo = [edge](__m256 e, __m256 p, __m256 q, __m256 s, __m256 t) {
            const auto wide = [edge](__m256 x) { return _mm512_maskz_cvtps_pd(edge, x); };
            const __m512d d = _mm512_sub_pd(_mm512_mul_pd(wide(p), wide(q)), _mm512_mul_pd(wide(s), wide(t)));
            return _mm512_mask_cvtpd_ps(e, edge, d);
        };
        u = redo(u, cx, by, cy, bx);
        v = redo(v, ax, cy, ay, cx);
        w = redo(w, bx, ay, by, ax);
    }
    const __mmask8 any_neg = _mm256_cmp_ps_mask(u, zero, _CMP_LT_OQ) | _mm256_cmp_ps_mask(v, zero, _CMP_LT_OQ) |
                             _mm256_cmp_ps_mask(w, zero, _CMP_LT_OQ);
    const __mmask8 any_pos = _mm256_cmp_ps_mask(u, zero, _CMP_GT_OQ) | _mm256_cmp_ps_mask(v, zero, _CMP_GT_OQ) |
                             _mm256_cmp_ps_mask(w, zero, _CMP_GT_OQ);
    const __m256 det = _mm256_add_ps(_mm256_add_ps(u, v), w);
    __mmask8 ok = __mmask8(~(any_neg & any_pos)) & _mm256_cmp_ps_mask(det, zero, _CMP_NEQ_OQ);
    if (ok == 0) return false;
    const __m256 tt = _mm256_add_ps(_mm256_add_ps(nc8x(_mm256_mul_ps(u, _mm256_mul_ps(r.sz, az))),
                                                  nc8x(_mm256_mul_ps(v, _mm256_mul_ps(r.sz, bz)))),
                                    nc8x(_mm256_mul_ps(w, _mm256_mul_ps(r.sz, cz))));
    // Lanes out of `ok` are not divided (zero), and raise no exception (--fp-traps).
    const __m256 t = _mm256_maskz_div_ps(ok, tt, det);
    ok = _mm256_mask_cmp_ps_mask(ok, t, _mm256_set1_ps(tmin), _CMP_GE_OQ);
    ok = _mm256_mask_cmp_ps_mask(ok, t, _mm256_set1_ps(tmax), _CMP_LE_OQ);
    ok = _mm256_mask_cmp_ps_mask(ok, t, zero, _CMP_GT_OQ);
    if (ok == 0) return false;
    {
        // t must be certainly positive: triangle_t_error_scaled(), operation for operation. The
        // lanes out of `ok` are zeroed, as in the AVX2 kernel (max would raise on their NaNs).
        const __m256 sign = _mm256_set1_ps(-0.0f);
        const auto abs8 = [&](__m256 x) { return _mm256_maskz_andnot_ps(ok, sign, x); };
        const auto max3 = [&](__m256 x, __m256 y, __m256 z) {
            return _mm256_max_ps(_mm256_max_ps(abs8(x), abs8(y)), abs8(z));
        };
        const auto mul = [](__m256 x, __m256 y) { return nc8x(_mm256_mul_ps(x, y)); };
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
        ok = _mm256_mask_cmp_ps_mask(ok, abs8(tt), _mm256_mul_ps(_mm256_set1_ps(3.0f), sum), _CMP_GT_OQ);
        if (ok == 0) return false;
    }
    if constexpr (AnyHit) {
        return true;
    } else {
        // The first lane of the smallest t, as the AVX2 kernel picks it.
        const __m256 tk = _mm256_mask_blend_ps(ok, _mm256_set1_ps(infinity), t);
        const int best = __builtin_ctz(unsigned(_mm256_mask_cmp_ps_mask(ok, tk, hmin8(tk), _CMP_EQ_OQ)));
        const float tb = lane8(t, best), db = lane8(det, best);
        tmax = tb;
        hit = {tb, b.prim[best], lane8(v, best) / db, lane8(w, best) / db};
        return true;
    }
}

}  // namespace neumann::detail
