#include "film/film.h"

namespace neumann {

Film::Film(int width, int height)
    : width_(width), height_(height), pixels_(size_t(width) * size_t(height)),
      splat_(new std::atomic<float>[size_t(width) * size_t(height) * 3]) {
    for (size_t i = 0; i < size_t(width) * size_t(height) * 3; ++i) splat_[i].store(0, std::memory_order_relaxed);
}

void Film::add_splat(Vec2f raster, const Spectrum& v) {
    int x = int(raster.x), y = int(raster.y);
    if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
    size_t i = (size_t(y) * size_t(width_) + size_t(x)) * 3;
    for (int c = 0; c < 3; ++c) splat_[i + size_t(c)].fetch_add(v[c], std::memory_order_relaxed);
    has_splats_.store(true, std::memory_order_relaxed);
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
            for (int k = 0; k < 3; ++k) c[k] += float(double(splat_[i * 3 + size_t(k)].load(std::memory_order_relaxed)) * splat_scale);
            img.at(x, y) = c;
        }
    return img;
}

}  // namespace neumann
