// Display transforms: exposure in stops, then a tone curve, then (for 8-bit output) the sRGB OETF
// applied by the PNG writer. The filmic curve is Narkowicz's fit of the ACES reference transform.
#pragma once
#include <string>
#include "core/image.h"

namespace neumann {

enum class ToneCurve { None, Reinhard, Filmic };
bool parse_tone_curve(const std::string& name, ToneCurve& out);  // "none", "reinhard", "filmic"

/// Maps linear scene radiance to display-referred values in [0, 1].
Image tonemap(const Image& linear, float exposure_stops, ToneCurve curve);

}  // namespace neumann
