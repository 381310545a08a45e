// Pixel-sample generators behind one concrete class (called per sample dimension, so no virtuals).
// Every sample is a pure function of (seed, pixel, sample index, dimension): the image does not
// depend on the thread count or tile order.
#pragma once
#include <cstdint>
#include <string>
#include "math/vec.h"
#include "math/rng.h"
#include "samplers/sobol.h"

namespace neumann {

enum class SamplerKind { Independent, Stratified, Sobol };
bool parse_sampler_kind(const std::string& name, SamplerKind& out);  // "independent", "stratified", "sobol"
const char* sampler_kind_name(SamplerKind kind);

class Sampler {
  public:
    Sampler(SamplerKind kind, int samples_per_pixel, uint64_t seed);
    /// Positions the sampler at sample sample_index of pixel (x, y), at dimension 0.
    void start_pixel_sample(int x, int y, int sample_index);
    float get_1d() {
        const int dim = dimension_++;
        switch (kind_) {
            case SamplerKind::Independent: return rng_.next_float();
            case SamplerKind::Stratified: return stratified_1d(dim);
            case SamplerKind::Sobol: return sobol_1d(dim);
        }
        return 0;
    }
    Vec2f get_2d() {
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
    /// The 2-D sample for the position inside the pixel (always the first dimensions).
    Vec2f get_pixel_2d() {
        switch (kind_) {
            case SamplerKind::Independent: return independent_pixel_2d();
            case SamplerKind::Stratified: return stratified_2d(0);
            case SamplerKind::Sobol: return sobol_2d(0);
        }
        return {};
    }
    /// Moves past n dimensions without computing them, for a draw whose value would not be read:
    /// the dimensions after it are the ones n calls of get_1d would have left (an independent
    /// sampler's stream advances alike), so skipping instead of drawing leaves the image unchanged.
    void skip(int n) {
        if (kind_ == SamplerKind::Independent)
            for (int i = 0; i < n; ++i) rng_.next_u32();
        dimension_ += n;
    }
    SamplerKind kind() const { return kind_; }
    int samples_per_pixel() const { return spp_; }

  private:
    uint64_t pixel_key() const;
    /// 64 well-mixed bits per (pixel, dimension).
    uint64_t dimension_keys(int dim, uint64_t kind) const {
        return mix_bits(pixel_hash_ ^ ((uint64_t(uint32_t(dim)) | (kind << 40)) * 0x9e3779b97f4a7c15ull));
    }
    float stratified_1d(int dim) const;
    Vec2f stratified_2d(int dim) const;
    Vec2f independent_pixel_2d() const;
    // Owen-scrambled samples, the Owen scramble of a value v with key k being
    // reverse(lk_hash(reverse(v), k)), written so that each value is reversed as few times as
    // possible: the shuffled index starts from the reversed index kept for the pixel sample, and
    // the sample is the scramble of reverse(shuffled index), i.e. reverse(lk_hash(shuffled, k')).
    float sobol_1d(int dim) const {
        using namespace sobol_detail;
        const uint64_t keys = dimension_keys(dim, 1);
        const uint32_t i = reverse_bits(lk_hash(index_reversed_, uint32_t(keys)));  // shuffled index
        return to_unit_float(reverse_bits(lk_hash(i, uint32_t(keys >> 32))));
    }
    Vec2f sobol_2d(int dim) const {
        using namespace sobol_detail;
        const uint64_t keys = dimension_keys(dim, 2);
        const uint32_t i = reverse_bits(lk_hash(index_reversed_, uint32_t(keys)));
        // Three 32-bit keys from one 64-bit hash: the index shuffle's, and the two scrambles'.
        const uint32_t kx = uint32_t(keys >> 32), ky = kx * 0x9e3779b9u + uint32_t(keys);
        return {to_unit_float(reverse_bits(lk_hash(i, kx))), to_unit_float(reverse_bits(lk_hash(sobol_dim1_reversed(i), ky)))};
    }

    SamplerKind kind_;
    int spp_;
    uint64_t seed_;
    uint64_t pixel_hash_ = 0;  // hash of (seed, pixel), computed once per pixel sample
    int px_ = 0, py_ = 0, index_ = 0, dimension_ = 0;
    uint32_t index_reversed_ = 0;  // reverse_bits(index_), for the Sobol index shuffle
    Pcg32 rng_;
};

}  // namespace neumann
