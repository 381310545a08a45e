// Bit-level building blocks of the scrambled Sobol sampler, inline because every sample dimension
// of every path vertex goes through them: bit reversal, the Laine-Karras hash that makes a nested
// uniform (Owen) scramble, and the first two Sobol dimensions.
#pragma once
#include <algorithm>
#include <cstdint>
#include "math/constants.h"

namespace neumann::sobol_detail {

inline float to_unit_float(uint32_t bits) { return std::min(one_minus_epsilon, float(bits >> 8) * 0x1p-24f); }

inline uint32_t reverse_bits(uint32_t v) {
    // Byte swap, then reverse the bits inside each byte: three mask steps instead of five.
    v = __builtin_bswap32(v);
    v = ((v >> 4) & 0x0f0f0f0fu) | ((v & 0x0f0f0f0fu) << 4);
    v = ((v >> 2) & 0x33333333u) | ((v & 0x33333333u) << 2);
    return ((v >> 1) & 0x55555555u) | ((v & 0x55555555u) << 1);
}

// A hash in which every output bit depends only on the same and less significant input bits
// (addition and multiplication by even constants carry upward only). Applied to bit-reversed
// values it is a nested uniform (Owen) scramble: each digit is flipped as a function of the more
// significant digits (Laine & Karras 2011; constants of Burley 2020).
inline uint32_t lk_hash(uint32_t x, uint32_t seed) {
    x += seed;
    x ^= x * 0x6c50b47cu;
    x ^= x * 0xb82f1e52u;
    x ^= x * 0xc7afe638u;
    x ^= x * 0x8d22f6e6u;
    return x;
}

// First two dimensions of the Sobol sequence: van der Corput (the identity generator matrix, read
// in bit-reversed order) and the Pascal matrix mod 2, whose columns follow v_{j+1} = v_j ^ (v_j >> 1).
inline uint32_t sobol_dim1(uint32_t i) {
    uint32_t v = 1u << 31, x = 0;
    for (; i; i >>= 1, v ^= v >> 1)
        if (i & 1) x ^= v;
    return x;
}

// The second dimension, bit-reversed, by four byte-wise table lookups: the generator matrix is
// linear over GF(2), so the XOR of the columns selected by each byte of i can be tabulated.
struct SobolDim1Tables {
    uint32_t t[4][256];
    SobolDim1Tables() {
        for (int b = 0; b < 4; ++b)
            for (uint32_t v = 0; v < 256; ++v) t[b][v] = reverse_bits(sobol_dim1(v << (8 * b)));
    }
};
inline const SobolDim1Tables sobol_dim1_tables;
inline uint32_t sobol_dim1_reversed(uint32_t i) {
    const auto& t = sobol_dim1_tables.t;
    return t[0][i & 0xff] ^ t[1][(i >> 8) & 0xff] ^ t[2][(i >> 16) & 0xff] ^ t[3][i >> 24];
}

}  // namespace neumann::sobol_detail
