// Pixel reconstruction filters by importance sampling (pbrt-v4 5.4.3): each camera sample's
// position is drawn from the filter around its pixel centre and counts with weight 1 in that
// pixel, so filters need no splatting across tiles and the image stays deterministic.
#pragma once
#include <memory>
#include "math/distribution.h"
#include "math/vec.h"

namespace neumann {

enum class FilterKind { Box, Gaussian };

class PixelFilter {
  public:
    /// Box: uniform over the pixel. Gaussian: sigma 0.5 px truncated at radius 1.5 px (pbrt's default).
    explicit PixelFilter(FilterKind kind);
    /// Offset from the pixel centre, in pixels, for a uniform 2-D sample.
    Vec2f sample_offset(Vec2f u) const;
    FilterKind kind() const { return kind_; }
    float radius() const { return radius_; }

  private:
    FilterKind kind_;
    float radius_ = 0.5f;
    Distribution1D marginal_;  // separable: the same 1-D distribution on both axes
};

}  // namespace neumann
