// Environment images for the light tests: a synthetic bright spot (with a hot pixel next to the
// pole), a coloured gradient with a black band, and the real studio HDRI box-filtered to 64 x 32.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include "film/image.h"
#include "rgbe_reader.h"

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

/// The studio HDRI downsampled 16x (to 64 x 32), or nothing when the file is not available.
inline std::optional<Image> studio_image() {
    const std::string name = "scenes/hdri/studio_small_03_1k.hdr";
    std::vector<std::string> candidates;
    if (const char* dir = std::getenv("NEU_SHARED_DIR")) candidates.push_back(std::string(dir) + "/" + name);
    candidates.push_back(std::string(NEU_SOURCE_DIR) + "/shared/" + name);
    candidates.push_back(std::string(NEU_SOURCE_DIR) + "/../shared/" + name);
    for (const std::string& path : candidates) {
        if (!std::filesystem::exists(path)) continue;
        std::optional<Image> img = read_rgbe(path);
        if (img && img->width % 64 == 0 && img->height % 32 == 0)
            return downsample(*img, img->width / 64, img->height / 32);
    }
    return std::nullopt;
}

}  // namespace neumann::test
