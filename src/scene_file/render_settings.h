// How a scene file asks to be rendered: integrator, sample budget, sampler and film. Kept apart
// from the Scene, which holds only what is rendered; command-line options override these.
#pragma once
#include <cstdint>
#include <string>
#include <variant>
#include <vector>
#include "core/diagnostics.h"
#include "film/filter.h"
#include "film/tonemap.h"
#include "samplers/sampler.h"

namespace neumann {

using ToneMap = ToneCurve;

/// A key of the scene's integrator block besides "type" and "max_depth", as written. The scene
/// file does not know which parameters an integrator has: the integrator's own declaration
/// (integrators/params.h) checks these once the integrator is chosen.
struct IntegratorParamEntry {
    using Value = std::variant<bool, double, std::string>;
    std::string name;
    Value value;
    SourceLoc key_loc, value_loc;
};

struct RenderSettings {
    std::string integrator = "path";
    int max_depth = 8;
    int spp = 16;
    uint64_t seed = 1;
    SamplerKind sampler = SamplerKind::Sobol;
    float exposure = 0;  // in stops
    ToneMap tonemap = ToneMap::Filmic;
    FilterKind filter = FilterKind::Box;
    std::vector<IntegratorParamEntry> integrator_params;  // for the block's own "type"
    SourceLoc integrator_loc;  // where the block starts (for warnings about it)
    // What a pbrt-v4 Film asks for (the JSON format has no such keys); the command line's -o,
    // --crop and --clamp take precedence.
    std::string output;  // image to write when no -o is given; empty = the scene's name .png
    struct CropFraction { float x0 = 0, x1 = 1, y0 = 0, y1 = 1; } crop;  // of the image, in [0, 1]
    float clamp = 0;     // > 0: largest RGB component a sample may have
};

}  // namespace neumann
