#include "film/tonemap.h"

namespace neumann {

bool parse_tone_curve(const std::string& name, ToneCurve& out) {
    if (name == "none" || name == "linear") { out = ToneCurve::None; return true; }
    if (name == "reinhard") { out = ToneCurve::Reinhard; return true; }
    if (name == "filmic" || name == "aces") { out = ToneCurve::Filmic; return true; }
    return false;
}

static float curve(float x, ToneCurve c) {
    if (!(x > 0)) return 0;
    switch (c) {
        case ToneCurve::None: return std::min(x, 1.0f);
        case ToneCurve::Reinhard: return x / (1 + x);
        case ToneCurve::Filmic: {
            // Narkowicz 2015: ACES filmic fit, input pre-scaled by 0.6 so mid-grey stays near 0.18.
            float v = x * 0.6f;
            return clamp((v * (2.51f * v + 0.03f)) / (v * (2.43f * v + 0.59f) + 0.14f), 0.0f, 1.0f);
        }
    }
    return 0;
}

Image tonemap(const Image& linear, float exposure_stops, ToneCurve c) {
    Image out(linear.width, linear.height);
    float scale = std::exp2(exposure_stops);
    for (size_t i = 0; i < linear.pixels.size(); ++i) {
        const Spectrum& v = linear.pixels[i];
        out.pixels[i] = Spectrum(curve(v.r * scale, c), curve(v.g * scale, c), curve(v.b * scale, c));
    }
    return out;
}

}  // namespace neumann
