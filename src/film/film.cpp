#include "film/film.h"

namespace neumann {

Film::Film(int width, int height)
    : width_(width), height_(height), pixels_(size_t(width) * size_t(height)) {}

void Film::add_splat(Vec2f raster, const Spectrum& v) {
    // Compared as floats first: also rejects NaN, and converting a huge value to int is undefined.
    if (!(raster.x >= 0) || !(raster.y >= 0) || !(raster.x < float(width_)) || !(raster.y < float(height_))) return;
    const int x = int(raster.x), y = int(raster.y);
    if (x >= width_ || y >= height_) return;
    const float c[3] = {v.r, v.g, v.b};
    add_splat(size_t(y) * size_t(width_) + size_t(x), c);
}

void Film::save_rect(int x0, int y0, int x1, int y1) {
    if (saved_.size() != pixels_.size()) return;
    for (int y = y0; y < y1; ++y) {
        const size_t row = size_t(y) * size_t(width_);
        std::copy(pixels_.begin() + ptrdiff_t(row + size_t(x0)), pixels_.begin() + ptrdiff_t(row + size_t(x1)),
                  saved_.begin() + ptrdiff_t(row + size_t(x0)));
        const size_t k = channel_count_;
        std::copy(channels_.begin() + ptrdiff_t((row + size_t(x0)) * k), channels_.begin() + ptrdiff_t((row + size_t(x1)) * k),
                  saved_channels_.begin() + ptrdiff_t((row + size_t(x0)) * k));
    }
}

void Film::restore_rect(int x0, int y0, int x1, int y1) {
    if (saved_.size() != pixels_.size()) return;
    for (int y = y0; y < y1; ++y) {
        const size_t row = size_t(y) * size_t(width_);
        std::copy(saved_.begin() + ptrdiff_t(row + size_t(x0)), saved_.begin() + ptrdiff_t(row + size_t(x1)),
                  pixels_.begin() + ptrdiff_t(row + size_t(x0)));
        const size_t k = channel_count_;
        std::copy(saved_channels_.begin() + ptrdiff_t((row + size_t(x0)) * k), saved_channels_.begin() + ptrdiff_t((row + size_t(x1)) * k),
                  channels_.begin() + ptrdiff_t((row + size_t(x0)) * k));
    }
}

Image Film::develop(double splat_samples_per_pixel) const {
    Image img(width_, height_);
    double splat_scale = splat_samples_per_pixel > 0 ? 1.0 / splat_samples_per_pixel : 0;
    for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) {
            size_t i = size_t(y) * size_t(width_) + size_t(x);
            const Pixel& p = pixels_[i];
            Spectrum c;
            if (p.weight > 0)
                c = Spectrum(float(p.sum[0] / p.weight), float(p.sum[1] / p.weight), float(p.sum[2] / p.weight));
            if (!splat_.empty())
                for (int k = 0; k < 3; ++k) c[k] += float(splat_[i * 3 + size_t(k)] * splat_scale);
            img.at(x, y) = c;
        }
    return img;
}

}  // namespace neumann
