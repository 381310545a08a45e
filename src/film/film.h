// The film: per-pixel weighted sums of camera-path estimates, plus a splat buffer for
// contributions that land on arbitrary pixels (light tracing, BDPT t = 1, VCM).
#pragma once
#include <atomic>
#include <memory>
#include <vector>
#include "film/image.h"
#include "math/vec.h"

namespace neumann {

class Film {
  public:
    Film(int width, int height);
    int width() const { return width_; }
    int height() const { return height_; }

    /// Adds one camera-path sample to pixel (x, y). Each pixel is written by one thread at a time.
    void add_sample(int x, int y, const Spectrum& L, float weight = 1.0f) {
        Pixel& p = pixels_[size_t(y) * size_t(width_) + size_t(x)];
        p.sum[0] += double(L.r) * weight;
        p.sum[1] += double(L.g) * weight;
        p.sum[2] += double(L.b) * weight;
        p.weight += weight;
    }
    /// Adds a contribution at a continuous raster position; safe from any thread.
    void add_splat(Vec2f raster, const Spectrum& v);

    /// The current estimate: weighted pixel means plus splats divided by splat_samples_per_pixel.
    Image develop(double splat_samples_per_pixel = 1) const;
    bool has_splats() const { return has_splats_.load(std::memory_order_relaxed); }

  private:
    struct Pixel { double sum[3] = {0, 0, 0}; double weight = 0; };
    int width_, height_;
    std::vector<Pixel> pixels_;
    std::unique_ptr<std::atomic<float>[]> splat_;
    std::atomic<bool> has_splats_{false};
};

}  // namespace neumann
