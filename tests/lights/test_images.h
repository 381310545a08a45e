// Environment images for the light tests: a synthetic bright spot (with a hot pixel next to the
// pole), a coloured gradient with a black band, and the real studio HDRI box-filtered to 64 x 32.
#pragma once
#include <cstdio>
#include <optional>
#include <string>
#include "core/image.h"
#include "rgbe_reader.h"
#include "shared_data.h"

namespace neumann::test {

inline Image bright_spot_image() {
    Image img(64, 32);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const float dx = (float(x) + 0.5f) / 64 - 0.3f, dy = (float(y) + 0.5f) / 32 - 0.35f;
            const float spot = 60 * std::exp(-(dx * dx + dy * dy) / (2 * 0.03f * 0.03f));
            img.at(x, y) = Spectrum(0.05f + spot, 0.04f + 0.8f * spot, 0.03f + 0.5f * spot);
        }
    img.at(40, 1) = Spectrum(200, 150, 100);  // a hot pixel in the second row from the top
    return img;
}

inline Image gradient_image() {
    Image img(40, 20);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const float u = (float(x) + 0.5f) / 40, v = (float(y) + 0.5f) / 20;
            img.at(x, y) = (y == 12 || y == 13) ? Spectrum(0.0f) : Spectrum(0.1f + 2 * u, 0.5f + v, 1.5f - u * v);
        }
    return img;
}

/// An equirectangular RGBE map box-filtered to 64 x 32, or nothing when the file is absent (and
/// then a failure under NEU_REQUIRE_SCENES=1). A file that is there but does not decode to a map of
/// that shape is always a failure: it must not pass as "data not installed".
inline std::optional<Image> env_map_64x32(const std::string& path) {
    if (!shared_file_present(path)) {
        std::printf("note: %s not found (set NEU_SCENES_DIR); the real-image case is skipped\n", path.c_str());
        return std::nullopt;
    }
    std::optional<Image> img = read_rgbe(path);
    if (!img || img->width % 64 != 0 || img->height % 32 != 0) {
        ADD_FAILURE() << path << " is there but does not read as an RGBE map of 64k x 32k pixels";
        return std::nullopt;
    }
    return downsample(*img, img->width / 64, img->height / 32);
}

/// The studio HDRI of the shared scenes at 64 x 32.
inline std::optional<Image> studio_image() { return env_map_64x32(shared_scenes_dir() + "/hdri/studio_small_03_1k.hdr"); }

}  // namespace neumann::test
