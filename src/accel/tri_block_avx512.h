// AVX-512 kernel of the watertight ray/triangle test (Woop et al. 2013) on one TriBlock8. Include
// only from *_avx512.cpp files. The arithmetic is that of intersect_block_avx2() (tri_block_avx2.h),
// operation for operation and with products kept unfused, so all kernels return the same bits; what
// changes is the bookkeeping: compares go to mask registers (AVX-512VL), the lanes already out are
// masked off the division and the error bound (masked lanes raise no floating-point exception, so no
// blend with 1), and the closest lane is found with a vector minimum. intersect_pair_avx512 runs the
// test on two blocks at once, sixteen lanes wide.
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


// GCC 12's 512-bit intrinsics start from _mm512_undefined_ps(), which -Wmaybe-uninitialized
// reports once they are inlined here; the values are never read.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

inline __m512 nc16(__m512 x) {
    asm("" : "+v"(x));  // keeps the product unfused, see no_contract()
    return x;
}

/// Two blocks' row side by side: lanes 0-7 from `lo`, 8-15 from `hi`.
inline __m512 rows16(const float* lo, const float* hi) {
    return _mm512_insertf32x8(_mm512_castps256_ps512(_mm256_load_ps(lo)), _mm256_load_ps(hi), 1);
}

/// The same test on two blocks at once, sixteen lanes wide (a leaf of 9 to 16 triangles). The
/// answer is the one of testing `b0` then `b1` with intersect_block_avx512: the smallest t wins,
/// on a tie `b1`'s lane (it would have been accepted at t == tmax), and within a block the first.
template <bool AnyHit>
[[gnu::always_inline]] inline bool intersect_pair_avx512(const TriBlock8& b0, const TriBlock8& b1, const RayShear8x& r, float tmin, float& tmax,
                                  Hit& hit) {
    const int kx = r.s.kx, ky = r.s.ky, kz = r.s.kz;
    const __m512 okx = _mm512_set1_ps(r.s.o[kx]), oky = _mm512_set1_ps(r.s.o[ky]), okz = _mm512_set1_ps(r.s.o[kz]);
    const __m512 sx = _mm512_set1_ps(r.s.sx), sy = _mm512_set1_ps(r.s.sy), sz = _mm512_set1_ps(r.s.sz);
    const auto row = [&](int vtx, int axis) { return rows16(b0.p[vtx][axis], b1.p[vtx][axis]); };
    const __m512 az = _mm512_sub_ps(row(0, kz), okz);
    const __m512 bz = _mm512_sub_ps(row(1, kz), okz);
    const __m512 cz = _mm512_sub_ps(row(2, kz), okz);
    const __m512 ax = _mm512_sub_ps(_mm512_sub_ps(row(0, kx), okx), nc16(_mm512_mul_ps(sx, az)));
    const __m512 ay = _mm512_sub_ps(_mm512_sub_ps(row(0, ky), oky), nc16(_mm512_mul_ps(sy, az)));
    const __m512 bx = _mm512_sub_ps(_mm512_sub_ps(row(1, kx), okx), nc16(_mm512_mul_ps(sx, bz)));
    const __m512 by = _mm512_sub_ps(_mm512_sub_ps(row(1, ky), oky), nc16(_mm512_mul_ps(sy, bz)));
    const __m512 cx = _mm512_sub_ps(_mm512_sub_ps(row(2, kx), okx), nc16(_mm512_mul_ps(sx, cz)));
    const __m512 cy = _mm512_sub_ps(_mm512_sub_ps(row(2, ky), oky), nc16(_mm512_mul_ps(sy, cz)));
    __m512 u = _mm512_sub_ps(nc16(_mm512_mul_ps(cx, by)), nc16(_mm512_mul_ps(cy, bx)));
    __m512 v = _mm512_sub_ps(nc16(_mm512_mul_ps(ax, cy)), nc16(_mm512_mul_ps(ay, cx)));
    __m512 w = _mm512_sub_ps(nc16(_mm512_mul_ps(bx, ay)), nc16(_mm512_mul_ps(by, ax)));
    const __m512 zero = _mm512_setzero_ps();
    if (__mmask16 edge = _mm512_cmp_ps_mask(u, zero, _CMP_EQ_OQ) | _mm512_cmp_ps_mask(v, zero, _CMP_EQ_OQ) |
                         _mm512_cmp_ps_mask(w, zero, _CMP_EQ_OQ)) [[unlikely]] {
        // Exactly on an edge: those lanes in double, eight at a time, as intersect_block_avx512.
        const auto redo = [edge](__m512 e, __m512 p, __m512 q, __m512 s, __m512 t) {
            const auto half = [](__m512 x, int h) { return _mm512_maskz_extractf32x8_ps(0xff, x, h); };
            __m256 out[2];
            for (int h = 0; h < 2; ++h) {
                const __mmask8 m = __mmask8(edge >> (8 * h));
                const auto wide = [m](__m256 x) { return _mm512_maskz_cvtps_pd(m, x); };
                const __m512d d = _mm512_sub_pd(_mm512_mul_pd(wide(half(p, h)), wide(half(q, h))),
                                                _mm512_mul_pd(wide(half(s, h)), wide(half(t, h))));
                out[h] = _mm512_mask_cvtpd_ps(half(e, h), m, d);
            }
            return _mm512_insertf32x8(_mm512_castps256_ps512(out[0]), out[1], 1);
        };
        u = redo(u, cx, by, cy, bx);
        v = redo(v, ax, cy, ay, cx);
        w = redo(w, bx, ay, by, ax);
    }
    const __mmask16 any_neg = _mm512_cmp_ps_mask(u, zero, _CMP_LT_OQ) | _mm512_cmp_ps_mask(v, zero, _CMP_LT_OQ) |
                              _mm512_cmp_ps_mask(w, zero, _CMP_LT_OQ);
    const __mmask16 any_pos = _mm512_cmp_ps_mask(u, zero, _CMP_GT_OQ) | _mm512_cmp_ps_mask(v, zero, _CMP_GT_OQ) |
                              _mm512_cmp_ps_mask(w, zero, _CMP_GT_OQ);
    const __m512 det = _mm512_add_ps(_mm512_add_ps(u, v), w);
    __mmask16 ok = __mmask16(~(any_neg & any_pos)) & _mm512_cmp_ps_mask(det, zero, _CMP_NEQ_OQ);
    if (ok == 0) return false;
    const __m512 tt = _mm512_add_ps(_mm512_add_ps(nc16(_mm512_mul_ps(u, _mm512_mul_ps(sz, az))),
                                                  nc16(_mm512_mul_ps(v, _mm512_mul_ps(sz, bz)))),
                                    nc16(_mm512_mul_ps(w, _mm512_mul_ps(sz, cz))));
    const __m512 t = _mm512_maskz_div_ps(ok, tt, det);
    ok = _mm512_mask_cmp_ps_mask(ok, t, _mm512_set1_ps(tmin), _CMP_GE_OQ);
    ok = _mm512_mask_cmp_ps_mask(ok, t, _mm512_set1_ps(tmax), _CMP_LE_OQ);
    ok = _mm512_mask_cmp_ps_mask(ok, t, zero, _CMP_GT_OQ);
    if (ok == 0) return false;
    {
        const __m512 sign = _mm512_set1_ps(-0.0f);
        const auto abs16 = [&](__m512 x) { return _mm512_maskz_andnot_ps(ok, sign, x); };
        const auto max3 = [&](__m512 x, __m512 y, __m512 z) {
            return _mm512_max_ps(_mm512_max_ps(abs16(x), abs16(y)), abs16(z));
        };
        const auto mul = [](__m512 x, __m512 y) { return nc16(_mm512_mul_ps(x, y)); };
        const __m512 max_x = max3(ax, bx, cx), max_y = max3(ay, by, cy), max_z = max3(az, bz, cz);
        const __m512 max_zs = max3(_mm512_mul_ps(sz, az), _mm512_mul_ps(sz, bz), _mm512_mul_ps(sz, cz));
        const __m512 max_e = max3(u, v, w);
        const __m512 g2 = _mm512_set1_ps(gamma_bound(2)), g3 = _mm512_set1_ps(gamma_bound(3)),
                     g5 = _mm512_set1_ps(gamma_bound(5)), two = _mm512_set1_ps(2.0f);
        const __m512 zx = mul(abs16(sx), max_z), zy = mul(abs16(sy), max_z);
        const __m512 dx = mul(g5, _mm512_add_ps(max_x, zx)), dy = mul(g5, _mm512_add_ps(max_y, zy));
        const __m512 dz = mul(g3, max_zs);
        const __m512 de = _mm512_add_ps(_mm512_mul_ps(two, _mm512_add_ps(mul(mul(g2, max_x), max_y), mul(dy, max_x))),
                                        _mm512_mul_ps(two, mul(dx, max_y)));
        const __m512 sum = _mm512_add_ps(_mm512_add_ps(mul(mul(g3, max_e), max_zs), mul(de, max_zs)), mul(dz, max_e));
        ok = _mm512_mask_cmp_ps_mask(ok, abs16(tt), _mm512_mul_ps(_mm512_set1_ps(3.0f), sum), _CMP_GT_OQ);
        if (ok == 0) return false;
    }
    if constexpr (AnyHit) {
        return true;
    } else {
        const __m512 tk = _mm512_mask_blend_ps(ok, _mm512_set1_ps(infinity), t);
        const __m256 m8 = hmin8(_mm256_min_ps(_mm512_maskz_extractf32x8_ps(0xff, tk, 0), _mm512_maskz_extractf32x8_ps(0xff, tk, 1)));
        const unsigned at_min = _mm512_mask_cmp_ps_mask(ok, tk, _mm512_broadcastss_ps(_mm256_castps256_ps128(m8)), _CMP_EQ_OQ);
        const int best = at_min >> 8 ? 8 + __builtin_ctz(at_min >> 8) : __builtin_ctz(at_min);
        const auto lane = [best](__m512 x) { return _mm512_cvtss_f32(_mm512_permutexvar_ps(_mm512_set1_epi32(best), x)); };
        const float tb = lane(t), db = lane(det);
        tmax = tb;
        hit = {tb, best < 8 ? b0.prim[best] : b1.prim[best - 8], lane(v) / db, lane(w) / db};
        return true;
    }
}

#pragma GCC diagnostic pop

}  // namespace neumann::detail
