// Pixel-sample generators behind one concrete class (called per sample dimension, so no virtuals).
// Every sample is a pure function of (seed, pixel, sample index, dimension): the image does not
// depend on the thread count or tile order.
#pragma once
#include <cstdint>
#include <string>
#include "math/vec.h"
#include "math/rng.h"

namespace neumann {

enum class SamplerKind { Independent, Stratified, Sobol };
bool parse_sampler_kind(const std::string& name, SamplerKind& out);  // "independent", "stratified", "sobol"
const char* sampler_kind_name(SamplerKind kind);

class Sampler {
  public:
    Sampler(SamplerKind kind, int samples_per_pixel, uint64_t seed);
    /// Positions the sampler at sample sample_index of pixel (x, y), at dimension 0.
    void start_pixel_sample(int x, int y, int sample_index);
    float get_1d();
    Vec2f get_2d();
    /// The 2-D sample for the position inside the pixel (always the first dimensions).
    Vec2f get_pixel_2d();
    SamplerKind kind() const { return kind_; }
    int samples_per_pixel() const { return spp_; }

  private:
    uint64_t pixel_key() const;
    uint64_t dimension_keys(int dim, uint64_t kind) const;  // 64 well-mixed bits per (pixel, dimension)
    float stratified_1d(int dim) const;
    Vec2f stratified_2d(int dim) const;
    float sobol_1d(int dim) const;
    Vec2f sobol_2d(int dim) const;

    SamplerKind kind_;
    int spp_;
    uint64_t seed_;
    uint64_t pixel_hash_ = 0;  // hash of (seed, pixel), computed once per pixel sample
    int px_ = 0, py_ = 0, index_ = 0, dimension_ = 0;
    Pcg32 rng_;
};

}  // namespace neumann
