// Power-proportional light selection over an alias table.
#include "lights/light_sampler.h"
#include <vector>

namespace neumann {

void LightSampler::build(std::span<const Light> lights) {
    std::vector<float> weights(lights.size());
    for (size_t i = 0; i < lights.size(); ++i) {
        const float w = light_power(lights[i]).luminance();
        weights[i] = (std::isfinite(w) && w > 0) ? w : 0.0f;
    }
    table_ = AliasTable(weights);
}

int LightSampler::sample(float u, float& prob) const { return table_.sample(u, &prob); }

int LightSampler::sample(float u, float& prob, float& u_remapped) const { return table_.sample(u, &prob, &u_remapped); }

}  // namespace neumann
