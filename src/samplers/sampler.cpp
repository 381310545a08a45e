// The three pixel samplers. independent: a PCG32 stream per (seed, pixel, sample). stratified:
// jittered strata whose order is shuffled per (pixel, dimension) by a hashed permutation (Kensler
// 2013, "Correlated Multi-Jittered Sampling", permutation by cycle walking). sobol: a padded
// (0,2)-sequence: the first two Sobol dimensions for every dimension pair, Owen-scrambled by
// hashing and with a hashed shuffle of the sample index per (pixel, pair) (Burley 2020, "Practical
// Hash-based Owen Scrambling"), so every pair is an independently scrambled (0,2)-sequence.
#include "samplers/sampler.h"

namespace neumann {

bool parse_sampler_kind(const std::string& name, SamplerKind& out) {
    if (name == "independent") out = SamplerKind::Independent;
    else if (name == "stratified") out = SamplerKind::Stratified;
    else if (name == "sobol") out = SamplerKind::Sobol;
    else return false;
    return true;
}

const char* sampler_kind_name(SamplerKind kind) {
    switch (kind) {
        case SamplerKind::Independent: return "independent";
        case SamplerKind::Stratified: return "stratified";
        case SamplerKind::Sobol: return "sobol";
    }
    return "unknown";
}

namespace {

// Dimensions 0 and 1 belong to get_pixel_2d(); get_1d()/get_2d() start after them.
constexpr int first_free_dimension = 2;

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
inline uint32_t owen_scramble(uint32_t v, uint32_t seed) { return reverse_bits(lk_hash(reverse_bits(v), seed)); }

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
const SobolDim1Tables sobol_dim1_tables;
inline uint32_t sobol_dim1_reversed(uint32_t i) {
    const auto& t = sobol_dim1_tables.t;
    return t[0][i & 0xff] ^ t[1][(i >> 8) & 0xff] ^ t[2][(i >> 16) & 0xff] ^ t[3][i >> 24];
}

inline uint32_t hash32(uint64_t a, uint64_t b, uint64_t c) { return uint32_t(hash_combine(hash_combine(a, b), c) >> 16); }

// A pseudo-random permutation of [0, n) evaluated at i: an invertible hash on the enclosing power
// of two, repeated until the value falls inside [0, n) (cycle walking keeps it a bijection).
inline uint32_t permute(uint32_t i, uint32_t n, uint32_t key) {
    if (n <= 1) return 0;
    uint32_t w = n - 1;
    w |= w >> 1; w |= w >> 2; w |= w >> 4; w |= w >> 8; w |= w >> 16;
    do {
        // Each step is a bijection on the low bits selected by w.
        i ^= key;
        i *= 0xe170893du;
        i ^= key >> 16;
        i ^= (i & w) >> 4;
        i ^= key >> 8;
        i *= 0x0929eb3fu;
        i ^= key >> 23;
        i ^= (i & w) >> 1;
        i *= 1 | key >> 27;
        i *= 0x6935fa69u;
        i ^= (i & w) >> 11;
        i *= 0x74dcb303u;
        i ^= (i & w) >> 2;
        i *= 0x9e501cc3u;
        i ^= (i & w) >> 2;
        i *= 0xc860a3dfu;
        i &= w;
        i ^= i >> 5;
    } while (i >= n);
    return i;
}

// Strata nx * ny == spp with nx the largest divisor not above sqrt(spp): every sample index of a
// pass owns exactly one stratum.
inline void strata_shape(int spp, int& nx, int& ny) {
    nx = 1;
    for (int d = 1; d * d <= spp; ++d)
        if (spp % d == 0) nx = d;
    ny = spp / nx;
}

}  // namespace

Sampler::Sampler(SamplerKind kind, int samples_per_pixel, uint64_t seed)
    : kind_(kind), spp_(std::max(1, samples_per_pixel)), seed_(seed) {}

void Sampler::start_pixel_sample(int x, int y, int sample_index) {
    px_ = x;
    py_ = y;
    index_ = sample_index;
    dimension_ = first_free_dimension;
    pixel_hash_ = hash_combine(seed_, pixel_key());
    if (kind_ == SamplerKind::Independent) rng_ = Pcg32::stream(seed_, pixel_key(), uint64_t(uint32_t(sample_index)));
}

uint64_t Sampler::pixel_key() const { return (uint64_t(uint32_t(py_)) << 32) | uint32_t(px_); }

uint64_t Sampler::dimension_keys(int dim, uint64_t kind) const {
    return mix_bits(pixel_hash_ ^ ((uint64_t(uint32_t(dim)) | (kind << 40)) * 0x9e3779b97f4a7c15ull));
}

float Sampler::get_1d() {
    const int dim = dimension_++;
    switch (kind_) {
        case SamplerKind::Independent: return rng_.next_float();
        case SamplerKind::Stratified: return stratified_1d(dim);
        case SamplerKind::Sobol: return sobol_1d(dim);
    }
    return 0;
}

Vec2f Sampler::get_2d() {
    const int dim = dimension_;
    dimension_ += 2;
    switch (kind_) {
        case SamplerKind::Independent: {
            const float a = rng_.next_float();
            return {a, rng_.next_float()};
        }
        case SamplerKind::Stratified: return stratified_2d(dim);
        case SamplerKind::Sobol: return sobol_2d(dim);
    }
    return {};
}

Vec2f Sampler::get_pixel_2d() {
    switch (kind_) {
        case SamplerKind::Independent: {
            // Its own stream, so the value does not depend on when it is asked for.
            Pcg32 r = Pcg32::stream(seed_ ^ 0x706978656c326400ull, pixel_key(), uint64_t(uint32_t(index_)));
            const float a = r.next_float();
            return {a, r.next_float()};
        }
        case SamplerKind::Stratified: return stratified_2d(0);
        case SamplerKind::Sobol: return sobol_2d(0);
    }
    return {};
}

float Sampler::stratified_1d(int dim) const {
    // Sample indices beyond spp start new passes, each with its own stratum order.
    const uint32_t pass = uint32_t(index_) / uint32_t(spp_), i = uint32_t(index_) % uint32_t(spp_);
    const uint32_t stratum = permute(i, uint32_t(spp_), hash32(seed_, pixel_key(), (uint64_t(dim) << 32) | pass));
    const float jitter = to_unit_float(hash32(seed_ ^ 0x6a69747465720001ull, pixel_key(), (uint64_t(dim) << 32) | uint32_t(index_)));
    return std::min(one_minus_epsilon, (float(stratum) + jitter) / float(spp_));
}

Vec2f Sampler::stratified_2d(int dim) const {
    int nx, ny;
    strata_shape(spp_, nx, ny);
    const uint32_t pass = uint32_t(index_) / uint32_t(spp_), i = uint32_t(index_) % uint32_t(spp_);
    const uint32_t stratum = permute(i, uint32_t(spp_), hash32(seed_, pixel_key(), (uint64_t(dim) << 32) | pass));
    const uint64_t jkey = (uint64_t(dim) << 32) | uint32_t(index_);
    const float jx = to_unit_float(hash32(seed_ ^ 0x6a69747465720002ull, pixel_key(), jkey));
    const float jy = to_unit_float(hash32(seed_ ^ 0x6a69747465720003ull, pixel_key(), jkey));
    const int sx = int(stratum % uint32_t(nx)), sy = int(stratum / uint32_t(nx));
    return {std::min(one_minus_epsilon, (float(sx) + jx) / float(nx)), std::min(one_minus_epsilon, (float(sy) + jy) / float(ny))};
}

// Owen-scrambled samples written so that each value is bit-reversed only once:
// owen_scramble(reverse(i), k) == reverse(lk_hash(i, k)).
float Sampler::sobol_1d(int dim) const {
    const uint64_t keys = dimension_keys(dim, 1);
    const uint32_t i = owen_scramble(uint32_t(index_), uint32_t(keys));  // shuffled index
    return to_unit_float(reverse_bits(lk_hash(i, uint32_t(keys >> 32))));
}

Vec2f Sampler::sobol_2d(int dim) const {
    const uint64_t keys = dimension_keys(dim, 2);
    const uint32_t i = owen_scramble(uint32_t(index_), uint32_t(keys));
    // Three 32-bit keys from one 64-bit hash: the index shuffle's, and the two scrambles'.
    const uint32_t kx = uint32_t(keys >> 32), ky = kx * 0x9e3779b9u + uint32_t(keys);
    return {to_unit_float(reverse_bits(lk_hash(i, kx))), to_unit_float(reverse_bits(lk_hash(sobol_dim1_reversed(i), ky)))};
}

}  // namespace neumann
