#include "film/filter.h"

#include <vector>

namespace neumann {

PixelFilter::PixelFilter(FilterKind kind) : kind_(kind) {
    if (kind == FilterKind::Gaussian) {
        radius_ = 1.5f;
        const float sigma = 0.5f;
        const int bins = 256;
        std::vector<float> w(bins);
        const float tail = std::exp(-radius_ * radius_ / (2 * sigma * sigma));
        for (int i = 0; i < bins; ++i) {
            float x = -radius_ + 2 * radius_ * (float(i) + 0.5f) / float(bins);
            w[size_t(i)] = std::max(0.0f, std::exp(-x * x / (2 * sigma * sigma)) - tail);
        }
        marginal_ = Distribution1D(w);
    }
}

Vec2f PixelFilter::sample_offset(Vec2f u) const {
    if (kind_ == FilterKind::Box) return {u.x - 0.5f, u.y - 0.5f};
    float x = marginal_.sample_continuous(u.x), y = marginal_.sample_continuous(u.y);
    return {(2 * x - 1) * radius_, (2 * y - 1) * radius_};
}

}  // namespace neumann
