#include "materials/texture.h"

#include <cmath>

namespace neumann {

Spectrum Texture::lookup(Vec2f uv) const {
    if (image.empty()) return Spectrum(1.0f);
    float x = (uv.x - std::floor(uv.x)) * float(image.width) - 0.5f;
    float y = (1 - (uv.y - std::floor(uv.y))) * float(image.height) - 0.5f;
    int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    float fx = x - float(x0), fy = y - float(y0);
    auto texel = [&](int xi, int yi) {
        xi = ((xi % image.width) + image.width) % image.width;
        yi = ((yi % image.height) + image.height) % image.height;
        return image.at(xi, yi);
    };
    return (1 - fy) * ((1 - fx) * texel(x0, y0) + fx * texel(x0 + 1, y0)) +
           fy * ((1 - fx) * texel(x0, y0 + 1) + fx * texel(x0 + 1, y0 + 1));
}

}  // namespace neumann
