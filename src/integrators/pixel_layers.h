// The per-pixel layers the render driver adds beside the image (alpha, albedo, normal, depth,
// variance): where each lives among the film's extra channels, what one camera sample gives, and
// their means once the render is over.
#pragma once
#include <vector>
#include "integrators/integrator.h"

namespace neumann {

class Film;

/// Offsets into the film's extra channels (-1: not asked for).
struct LayerLayout {
    int alpha = -1, albedo = -1, normal = -1, depth = -1, squares = -1;
    int count = 0;
    bool first_hit = false;  // alpha, albedo, normal or depth: needs a look at the camera ray's first hit
};

LayerLayout layer_layout(const LayerRequest& request);

/// The first-hit values of one camera ray into v (count values; the squares are left alone).
void first_hit_values(const Scene& scene, const Ray& ray, const LayerLayout& layout, double* v);

/// The layers' means over `spp` samples per pixel, named as EXR channels: A; albedo.R/G/B;
/// normal.X/Y/Z; Z; variance.R/G/B.
std::vector<ImageChannel> develop_layers(const Film& film, const LayerLayout& layout, int spp);

}  // namespace neumann
