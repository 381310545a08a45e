// How far an image is from a reference: relative MSE and MAPE on linear radiance (the measures of
// convergence plots), and FLIP (Andersson et al. 2020, "FLIP: A Difference Evaluator for
// Alternating Images"), the perceptual difference of two display images, in its LDR form.
// Both images must have the same size; a size mismatch throws std::invalid_argument.
#pragma once
#include <vector>
#include "core/image.h"

namespace neumann {

/// The epsilon of relMSE and MAPE: it keeps black reference pixels from dividing by zero (the
/// same value as bench/hdr_images.py).
inline constexpr double metric_epsilon = 0.01;

/// Mean over pixels and channels of (x - ref)^2 / (ref^2 + eps).
double rel_mse(const Image& image, const Image& reference, double eps = metric_epsilon);

/// Mean over pixels and channels of |x - ref| / (|ref| + eps).
double mape(const Image& image, const Image& reference, double eps = metric_epsilon);

/// Per pixel, the mean over its channels of (x - ref)^2 / (ref^2 + eps): what rel_mse averages.
std::vector<float> rel_mse_map(const Image& image, const Image& reference, double eps = metric_epsilon);

/// The observer of FLIP: pixels per degree of visual angle. The paper's default, a 0.7 m wide
/// 3840-pixel monitor seen from 0.7 m, is 67.02.
inline constexpr double flip_default_ppd = 67.0206;

/// The LDR FLIP error of each pixel, in [0, 1]. Both images hold linear display values in [0, 1]
/// (tone-mapped, before the sRGB encoding: what tonemap() returns); values outside are clamped.
/// Borders are handled by repeating the edge pixels.
std::vector<float> flip_map(const Image& test, const Image& reference, double pixels_per_degree = flip_default_ppd);

/// The mean of flip_map: the FLIP value of the pair.
double flip(const Image& test, const Image& reference, double pixels_per_degree = flip_default_ppd);

}  // namespace neumann
