// The three pixel samplers. independent: a PCG32 stream per (seed, pixel, sample). stratified:
// jittered strata whose order is shuffled per (pixel, dimension) by a hashed permutation (Kensler
// 2013, "Correlated Multi-Jittered Sampling", permutation by cycle walking). sobol: a padded
// (0,2)-sequence: the first two Sobol dimensions for every dimension pair, Owen-scrambled by
// hashing and with a hashed shuffle of the sample index per (pixel, pair) (Burley 2020, "Practical
// Hash-based Owen Scrambling"), so every pair is an independently scrambled (0,2)-sequence.
#include "samplers/sampler.h"

namespace neumann {

using namespace sobol_detail;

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

inline uint32_t hash32(uint64_t a, uint64_t b, uint64_t c) { return uint32_t(hash_combine(hash_combine(a, b), c) >> 16); }

// A pseudo-random permutation of [0, n) evaluated at i: a keyed bijection on the enclosing power
// of two (rounds of key xor, odd multiplication and xorshift, each invertible on k bits), repeated
// until the value falls inside [0, n) (cycle walking keeps it a bijection). Four rounds with
// independent 16-bit round keys: fewer rounds left neighbouring dimensions visibly correlated.
inline uint32_t permute(uint32_t i, uint32_t n, uint64_t key) {
    if (n <= 1) return 0;
    const int bits = 32 - __builtin_clz(n - 1);
    const uint32_t mask = bits >= 32 ? ~0u : (1u << bits) - 1;
    const int shift = (bits + 1) / 2;
    do {
        for (int r = 0; r < 4; ++r) {
            i ^= uint32_t(key >> (16 * r)) & mask;
            i = (i * 0x9e3779b1u) & mask;
            i ^= i >> shift;
            i = (i * 0x85ebca6bu) & mask;
            i ^= i >> (shift > 1 ? shift - 1 : 1);
        }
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
    index_reversed_ = sobol_detail::reverse_bits(uint32_t(sample_index));
    dimension_ = 2;  // dimensions 0 and 1 belong to get_pixel_2d()
    pixel_hash_ = hash_combine(seed_, pixel_key());
    if (kind_ == SamplerKind::Independent) rng_ = Pcg32::stream(seed_, pixel_key(), uint64_t(uint32_t(sample_index)));
}

uint64_t Sampler::pixel_key() const { return (uint64_t(uint32_t(py_)) << 32) | uint32_t(px_); }


Vec2f Sampler::independent_pixel_2d() const {
    // Its own stream, so the value does not depend on when it is asked for.
    Pcg32 r = Pcg32::stream(seed_ ^ 0x706978656c326400ull, pixel_key(), uint64_t(uint32_t(index_)));
    const float a = r.next_float();
    return {a, r.next_float()};
}

float Sampler::stratified_1d(int dim) const {
    // Sample indices beyond spp start new passes, each with its own stratum order.
    const uint32_t pass = uint32_t(index_) / uint32_t(spp_), i = uint32_t(index_) % uint32_t(spp_);
    const uint32_t stratum = permute(i, uint32_t(spp_), hash_combine(pixel_hash_, (uint64_t(dim) << 32) | pass));
    const float jitter = to_unit_float(hash32(seed_ ^ 0x6a69747465720001ull, pixel_key(), (uint64_t(dim) << 32) | uint32_t(index_)));
    return std::min(one_minus_epsilon, (float(stratum) + jitter) / float(spp_));
}

Vec2f Sampler::stratified_2d(int dim) const {
    int nx, ny;
    strata_shape(spp_, nx, ny);
    const uint32_t pass = uint32_t(index_) / uint32_t(spp_), i = uint32_t(index_) % uint32_t(spp_);
    const uint32_t stratum = permute(i, uint32_t(spp_), hash_combine(pixel_hash_, (uint64_t(dim) << 32) | pass));
    const uint64_t jkey = (uint64_t(dim) << 32) | uint32_t(index_);
    const float jx = to_unit_float(hash32(seed_ ^ 0x6a69747465720002ull, pixel_key(), jkey));
    const float jy = to_unit_float(hash32(seed_ ^ 0x6a69747465720003ull, pixel_key(), jkey));
    const int sx = int(stratum % uint32_t(nx)), sy = int(stratum / uint32_t(nx));
    return {std::min(one_minus_epsilon, (float(sx) + jx) / float(nx)), std::min(one_minus_epsilon, (float(sy) + jy) / float(ny))};
}

}  // namespace neumann
