// A primary-sample-space sampler: the numbers a path sample consumed, kept as a vector of
// uniforms in [0, 1) grown lazily from a seeded Pcg32, so the same path can be replayed from the
// start and perturbed one number at a time (what Metropolis light transport mutates; Kelemen et
// al. 2002; pbrt-v3 16.4.1). It is a SampleStream (integrators/sample_streams.h).
#pragma once
#include <vector>
#include "math/rng.h"
#include "math/vec.h"

namespace neumann {

class PssSampler {
  public:
    explicit PssSampler(uint64_t seed, uint64_t stream = 0) : rng_(seed, stream) {}
    float get_1d() {
        if (next_ == values_.size()) values_.push_back(rng_.next_float());
        return values_[next_++];
    }
    Vec2f get_2d() {
        const float a = get_1d();
        return {a, get_1d()};
    }
    /// Replays from the first number: the same numbers again, then fresh ones past the end.
    void start() { next_ = 0; }
    /// Overwrites number i (which must have been drawn) by u in [0, 1).
    void set(size_t i, float u) { values_[i] = u; }
    float value(size_t i) const { return values_[i]; }
    /// How many numbers have been drawn since the sampler was made.
    size_t size() const { return values_.size(); }

  private:
    Pcg32 rng_;
    std::vector<float> values_;
    size_t next_ = 0;
};

/// The three streams of one primary-sample-space path sample, each its own vector.
struct PssStreams {
    explicit PssStreams(uint64_t seed) : camera(seed, 1), light(seed, 2), connection(seed, 3) {}
    void start() { camera.start(); light.start(); connection.start(); }
    PssSampler camera, light, connection;
};

}  // namespace neumann
