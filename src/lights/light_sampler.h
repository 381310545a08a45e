// Light selection proportional to emitted power (luminance of light_power), with an alias table
// for O(1) choices (pbrt-v4 12.6.2). Lights with zero power are never chosen; if all are zero the
// choice is uniform.
#pragma once
#include <span>
#include "lights/light.h"
#include "math/distribution.h"

namespace neumann {

class LightSampler {
  public:
    /// Call after preprocess_light, since infinite lights' power depends on the scene radius.
    void build(std::span<const Light> lights);
    /// Index of the chosen light (-1 when there are none); prob is its probability, equal to pmf().
    int sample(float u, float& prob) const;
    /// The same, also returning u re-stretched to [0, 1) for reuse.
    int sample(float u, float& prob, float& u_remapped) const;
    float pmf(int light_index) const { return table_.pmf(light_index); }
    size_t size() const { return table_.size(); }

  private:
    AliasTable table_;
};

}  // namespace neumann
