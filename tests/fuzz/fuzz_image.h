// Shared body of the image fuzz targets: decode, then check the image is what it claims to be.
#pragma once
#include <cstdint>
#include <optional>
#include <string_view>
#include "film/io/image_io.h"

namespace neumann::fuzz {

/// Returns the decoded image (for further use by the caller), or nullopt.
inline std::optional<Image> decode_and_check(const uint8_t* data, size_t size, std::string_view ext, bool srgb) {
    std::string error;
    auto img = decode_image(std::string_view(reinterpret_cast<const char*>(data), size), ext, srgb, error);
    if (!img) {
        if (error.empty()) __builtin_trap();  // a failure always says why
        return std::nullopt;
    }
    if (img->width <= 0 || img->height <= 0 || img->pixels.size() != size_t(img->width) * size_t(img->height))
        __builtin_trap();
    volatile float sink = 0;
    for (const auto& p : img->pixels) sink = sink + p.r + p.g + p.b;  // every pixel is readable
    return img;
}

}  // namespace neumann::fuzz
