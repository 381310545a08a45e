// A linear RGB float image in row-major order, top row first: the pixels of the film, of image
// textures and of environment maps, so it sits below all of them. Readers and writers live in
// film/io/image_io.h.
#pragma once
#include <string>
#include <vector>
#include "math/spectrum.h"

namespace neumann {

struct Image {
    int width = 0, height = 0;
    std::vector<Spectrum> pixels;  // width * height, (0, 0) is the top-left pixel

    Image() = default;
    Image(int w, int h, Spectrum fill = {}) : width(w), height(h), pixels(size_t(w) * size_t(h), fill) {}
    Spectrum& at(int x, int y) { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
    const Spectrum& at(int x, int y) const { return pixels[size_t(y) * size_t(width) + size_t(x)]; }
    bool empty() const { return pixels.empty(); }
};

/// One named float channel of an image's size, row-major like Image (an EXR layer such as "A",
/// "albedo.R" or "Z").
struct ImageChannel {
    std::string name;
    std::vector<float> values;
};

}  // namespace neumann
