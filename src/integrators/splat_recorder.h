// Splats made by one tile of a render pass, kept in the order they were made and applied to the
// films only when the whole pass has finished, in an order fixed by the samples alone: by sample
// index, then tile, then pixel, then creation. A pass's samples are exactly the indices
// [first, first + n), so this order is the same for any split of the samples into passes and any
// thread count: splatted images are bit-identical, and an interrupted pass is dropped by not
// applying it.
#pragma once
#include <cstdint>
#include <vector>
#include "film/film.h"
#include "integrators/integrator.h"

namespace neumann {

class SplatRecorder {
  public:
    /// Starts recording a tile of `pixels` pixels with `samples` samples each, for films that cover
    /// `window` of the image; splats on the image (target 0) are clamped to `clamp`
    /// (clamp_max_component; 0 = off).
    void begin(const CropWindow& window, int pixels, int samples, float clamp = 0) {
        x0_ = window.x0;
        y0_ = window.y0;
        width_ = window.width();
        height_ = window.height();
        samples_ = samples;
        clamp_ = clamp;
        entries_.clear();
        starts_.clear();
        starts_.reserve(size_t(pixels) * size_t(samples) + 1);
    }
    /// Called before each (pixel, sample) of the tile, in the tile's loop order (pixel-major).
    void next_sample() { starts_.push_back(uint32_t(entries_.size())); }
    /// A contribution at a raster position of the whole image on film `target` (0 = the image;
    /// others are extra films an integrator registers, such as BDPT's per-strategy images).
    /// Dropped outside the films' window. The clamp applies to the image only: the strategy
    /// images show what each strategy gave.
    void add(Vec2f raster, const Spectrum& v, uint32_t target = 0) {
        // Compared as floats first: also rejects NaN, and converting a huge value to int is undefined.
        if (!(raster.x >= 0) || !(raster.y >= 0) || !(raster.x < 1e9f) || !(raster.y < 1e9f)) return;
        const int x = int(raster.x) - x0_, y = int(raster.y) - y0_;
        if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
        const Spectrum c = target == 0 ? clamp_max_component(v, clamp_) : v;
        entries_.push_back({target, uint32_t(y) * uint32_t(width_) + uint32_t(x), {c.r, c.g, c.b}});
    }
    void finish() { starts_.push_back(uint32_t(entries_.size())); }

    /// Applies sample `s` (0-based within the pass) of every pixel of the tile, in pixel order.
    void apply_sample(int s, Film* const* films, size_t film_count) const {
        const size_t pixels = samples_ > 0 ? (starts_.size() - 1) / size_t(samples_) : 0;
        for (size_t p = 0; p < pixels; ++p) {
            const size_t k = p * size_t(samples_) + size_t(s);
            for (uint32_t e = starts_[k]; e < starts_[k + 1]; ++e) {
                const Entry& en = entries_[e];
                if (en.target < film_count) films[en.target]->add_splat(en.pixel, en.v);
            }
        }
    }
    /// Forgets what was recorded and gives its memory back.
    void release() {
        std::vector<Entry>().swap(entries_);
        std::vector<uint32_t>().swap(starts_);
    }
    bool empty() const { return entries_.empty(); }

    /// What a finished tile recorded, for the process that applies the splats (another rank of a
    /// distributed render); load replaces this recorder's content with it, checking that every
    /// splat falls inside films of `pixels` pixels (false, the recorder emptied, otherwise).
    void save(StateWriter& w) const {
        w.put(int32_t(samples_));
        w.put_vector(entries_);
        w.put_vector(starts_);
    }
    bool load(StateReader& r, size_t pixels) {
        samples_ = r.get<int32_t>();
        bool ok = r.get_vector(entries_) && r.get_vector(starts_) && samples_ > 0 && !starts_.empty() &&
                  (starts_.size() - 1) % size_t(samples_) == 0 && starts_.back() == entries_.size();
        for (size_t k = 1; ok && k < starts_.size(); ++k) ok = starts_[k - 1] <= starts_[k];
        for (size_t e = 0; ok && e < entries_.size(); ++e) ok = entries_[e].pixel < pixels;
        if (!ok) {
            r.fail();
            release();
            samples_ = 0;
        }
        return ok;
    }
    size_t size() const { return entries_.size(); }

  private:
    struct Entry {
        uint32_t target;
        uint32_t pixel;
        float v[3];
    };
    int x0_ = 0, y0_ = 0, width_ = 0, height_ = 0, samples_ = 0;
    float clamp_ = 0;
    std::vector<Entry> entries_;
    std::vector<uint32_t> starts_;  // per (pixel, sample), then one past the end
};

}  // namespace neumann
