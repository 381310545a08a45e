// The film: per-pixel weighted sums of camera-path estimates, plus a splat buffer for
// contributions that land on arbitrary pixels (light tracing, BDPT t = 1, VCM).
#pragma once
#include <algorithm>
#include <memory>
#include <vector>
#include "core/image.h"
#include "core/state_io.h"
#include "math/vec.h"

namespace neumann {

/// v scaled so that its largest component is at most limit (limit <= 0: unchanged). The firefly
/// clamp of pbrt-v4's film (maxcomponentvalue): it keeps the hue and is biased.
inline Spectrum clamp_max_component(const Spectrum& v, float limit) {
    const float m = v.max_component();
    if (!(limit > 0) || !(m > limit)) return v;
    const float s = limit / m;
    // min: the rounding of c * s must not lift a component past the limit.
    return {std::min(v.r * s, limit), std::min(v.g * s, limit), std::min(v.b * s, limit)};
}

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
    /// Adds a contribution to pixel y * width + x (known to be inside). Not thread-safe: render
    /// passes record splats and apply them in a fixed order once the pass has finished
    /// (integrators/splat_recorder.h, which also maps raster positions to pixels), so that the
    /// sums never depend on the threads.
    void add_splat(size_t pixel, const float v[3]) {
        if (splat_.empty()) splat_.assign(pixels_.size() * 3, 0.0);  // only films that get splats pay for them
        double* s = &splat_[pixel * 3];
        s[0] += double(v[0]);
        s[1] += double(v[1]);
        s[2] += double(v[2]);
        has_splats_ = true;
    }

    /// Extra per-pixel sums (a pixel's layers: alpha, albedo, ...), `count` doubles per pixel,
    /// allocated only here; call before enable_saves. add_channels adds count values to pixel (x, y).
    void enable_channels(int count) { channel_count_ = size_t(count); channels_.assign(pixels_.size() * channel_count_, 0.0); }
    void add_channels(int x, int y, const double* v) {
        double* c = &channels_[(size_t(y) * size_t(width_) + size_t(x)) * channel_count_];
        for (size_t k = 0; k < channel_count_; ++k) c[k] += v[k];
    }
    double channel_sum(size_t pixel, int k) const { return channels_[pixel * channel_count_ + size_t(k)]; }
    /// The sum of component c of the samples of a pixel y * width + x.
    double sample_sum(size_t pixel, int c) const { return pixels_[pixel].sum[c]; }

    /// Copies the pixel sums of the rectangle [x0, x1) x [y0, y1) aside; restore_rect puts them
    /// back. A pass that is interrupted restores the tiles it had touched, so that it leaves no trace.
    /// Call enable_saves() once first; then threads may save and restore disjoint rectangles.
    void enable_saves() { saved_.resize(pixels_.size()); saved_channels_.resize(channels_.size()); }
    void save_rect(int x0, int y0, int x1, int y1);
    void restore_rect(int x0, int y0, int x1, int y1);
    /// The same for the whole splat buffer.
    void save_splats() { saved_splat_ = splat_; }
    void restore_splats() {
        splat_ = saved_splat_;
        has_splats_ = !splat_.empty();
    }

    /// The current estimate: weighted pixel means plus splats divided by splat_samples_per_pixel.
    Image develop(double splat_samples_per_pixel = 1) const;
    bool has_splats() const { return has_splats_; }
    /// Every sum of the film (pixels, splats, channels) for a checkpoint; load refuses a state of
    /// another size.
    void save(StateWriter& w) const;
    bool load(StateReader& r);
    /// The camera-sample sums (pixels and channels) of the rectangle [x0, x1) x [y0, y1), for
    /// another process rendering the same image; import_rect replaces the rectangle's sums with
    /// them (false, the film unchanged, when they do not fit).
    void export_rect(StateWriter& w, int x0, int y0, int x1, int y1) const;
    bool import_rect(StateReader& r, int x0, int y0, int x1, int y1);

  private:
    struct Pixel { double sum[3] = {0, 0, 0}; double weight = 0; };
    int width_, height_;
    std::vector<Pixel> pixels_;
    std::vector<Pixel> saved_;   // save_rect's copies (allocated by enable_saves)
    std::vector<double> splat_;  // 3 per pixel, allocated by the first splat
    std::vector<double> saved_splat_;
    size_t channel_count_ = 0;
    std::vector<double> channels_, saved_channels_;  // channel_count_ per pixel
    bool has_splats_ = false;
};

}  // namespace neumann
