#include "film/film.h"

#include <algorithm>

namespace neumann {

Film::Film(int width, int height)
    : width_(width), height_(height), pixels_(size_t(width) * size_t(height)) {}

namespace {
// Copies the rows [y0, y1) of columns [x0, x1) between two row-major arrays of k values per pixel.
template <class T>
void copy_rect(const std::vector<T>& from, std::vector<T>& to, int width, size_t k, int x0, int y0, int x1, int y1) {
    for (int y = y0; y < y1; ++y) {
        const size_t row = size_t(y) * size_t(width);
        std::copy(from.begin() + ptrdiff_t((row + size_t(x0)) * k), from.begin() + ptrdiff_t((row + size_t(x1)) * k),
                  to.begin() + ptrdiff_t((row + size_t(x0)) * k));
    }
}
}  // namespace

void Film::save_rect(int x0, int y0, int x1, int y1) {
    if (saved_.size() != pixels_.size()) return;
    copy_rect(pixels_, saved_, width_, 1, x0, y0, x1, y1);
    copy_rect(channels_, saved_channels_, width_, channel_count_, x0, y0, x1, y1);
}

void Film::restore_rect(int x0, int y0, int x1, int y1) {
    if (saved_.size() != pixels_.size()) return;
    copy_rect(saved_, pixels_, width_, 1, x0, y0, x1, y1);
    copy_rect(saved_channels_, channels_, width_, channel_count_, x0, y0, x1, y1);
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

void Film::save(StateWriter& w) const {
    w.tag("film");
    w.put(int32_t(width_));
    w.put(int32_t(height_));
    w.put_vector(pixels_);
    w.put_vector(splat_);
    w.put(uint64_t(channel_count_));
    w.put_vector(channels_);
}

bool Film::load(StateReader& r) {
    if (!r.expect("film") || r.get<int32_t>() != width_ || r.get<int32_t>() != height_) { r.fail(); return false; }
    std::vector<Pixel> pixels;
    std::vector<double> splat, channels;
    r.get_vector(pixels);
    r.get_vector(splat);
    const uint64_t count = r.get<uint64_t>();
    r.get_vector(channels);
    if (!r.ok() || pixels.size() != pixels_.size() || (!splat.empty() && splat.size() != pixels_.size() * 3) ||
        count != channel_count_ || channels.size() != channels_.size()) {
        r.fail();
        return false;
    }
    pixels_ = std::move(pixels);
    splat_ = std::move(splat);
    channels_ = std::move(channels);
    has_splats_ = !splat_.empty();
    return true;
}

void Film::export_rect(StateWriter& w, int x0, int y0, int x1, int y1) const {
    std::vector<Pixel> pixels;
    std::vector<double> channels;
    for (int y = y0; y < y1; ++y) {
        const size_t row = size_t(y) * size_t(width_);
        pixels.insert(pixels.end(), pixels_.begin() + ptrdiff_t(row + size_t(x0)), pixels_.begin() + ptrdiff_t(row + size_t(x1)));
        channels.insert(channels.end(), channels_.begin() + ptrdiff_t((row + size_t(x0)) * channel_count_),
                        channels_.begin() + ptrdiff_t((row + size_t(x1)) * channel_count_));
    }
    w.put_vector(pixels);
    w.put_vector(channels);
}

bool Film::import_rect(StateReader& r, int x0, int y0, int x1, int y1) {
    std::vector<Pixel> pixels;
    std::vector<double> channels;
    r.get_vector(pixels);
    r.get_vector(channels);
    const bool inside = x0 >= 0 && y0 >= 0 && x0 <= x1 && y0 <= y1 && x1 <= width_ && y1 <= height_;
    const size_t n = inside ? size_t(x1 - x0) * size_t(y1 - y0) : 0;
    if (!r.ok() || !inside || pixels.size() != n || channels.size() != n * channel_count_) {
        r.fail();
        return false;
    }
    const size_t w = size_t(x1 - x0);
    for (int y = y0; y < y1; ++y) {
        const size_t row = size_t(y) * size_t(width_), k = size_t(y - y0) * w;
        std::copy(pixels.begin() + ptrdiff_t(k), pixels.begin() + ptrdiff_t(k + w), pixels_.begin() + ptrdiff_t(row + size_t(x0)));
        std::copy(channels.begin() + ptrdiff_t(k * channel_count_), channels.begin() + ptrdiff_t((k + w) * channel_count_),
                  channels_.begin() + ptrdiff_t((row + size_t(x0)) * channel_count_));
    }
    return true;
}

}  // namespace neumann
