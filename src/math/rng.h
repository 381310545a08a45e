// PCG32 (O'Neill 2014): small state, good statistics, independent streams.
#pragma once
#include <cstdint>
#include "math/constants.h"

namespace neumann {

/// 64-bit finaliser (SplitMix64); turns structured keys into well-mixed seeds.
inline uint64_t mix_bits(uint64_t v) {
    v ^= v >> 31; v *= 0x7fb5d329728ea185ull;
    v ^= v >> 27; v *= 0x81dadef4bc2dd44dull;
    v ^= v >> 33;
    return v;
}
inline uint64_t hash_combine(uint64_t a, uint64_t b) { return mix_bits(a ^ (mix_bits(b) + 0x9e3779b97f4a7c15ull)); }

class Pcg32 {
  public:
    Pcg32() { seed(0x853c49e6748fea9bull, 0xda3e39cb94b95bdbull); }
    Pcg32(uint64_t init_state, uint64_t init_seq) { seed(init_state, init_seq); }

    /// Stream keyed by what is computed (seed, pixel, sample), never by who computes it.
    static Pcg32 stream(uint64_t seed_value, uint64_t a, uint64_t b = 0) {
        return Pcg32(hash_combine(seed_value, hash_combine(a, b)), hash_combine(a, seed_value) ^ b);
    }

    void seed(uint64_t init_state, uint64_t init_seq) {
        state_ = 0;
        inc_ = (init_seq << 1u) | 1u;
        next_u32();
        state_ += init_state;
        next_u32();
    }
    uint32_t next_u32() {
        uint64_t old = state_;
        state_ = old * 0x5851f42d4c957f2dull + inc_;
        uint32_t xorshifted = uint32_t(((old >> 18u) ^ old) >> 27u);
        uint32_t rot = uint32_t(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31));
    }
    /// Uniform in [0, 1).
    float next_float() { return std::min(one_minus_epsilon, float(next_u32() >> 8) * 0x1p-24f); }
    double next_double() {
        // Two statements: the operands of ^ are evaluated in an unspecified order.
        const uint64_t hi = next_u32();
        const uint64_t v = (hi << 21) ^ uint64_t(next_u32());
        return double(v & ((1ull << 53) - 1)) * 0x1p-53;
    }
    /// Uniform integer in [0, bound).
    uint32_t next_bounded(uint32_t bound) {
        uint32_t threshold = (~bound + 1u) % bound;
        for (;;) { uint32_t r = next_u32(); if (r >= threshold) return r % bound; }
    }

    /// The generator's whole state, for checkpoints.
    uint64_t raw_state() const { return state_; }
    uint64_t raw_increment() const { return inc_; }
    void set_raw(uint64_t state, uint64_t increment) { state_ = state; inc_ = increment; }

  private:
    uint64_t state_, inc_;
};

}  // namespace neumann
