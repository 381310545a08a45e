// The per-format encoders and decoders behind image_io.h; each works on bytes in memory so the
// dispatcher can add the write-to-temporary-then-rename step once for all of them.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include "core/image.h"
#include "film/io/image_io.h"

namespace neumann::detail {

std::optional<Image> decode_exr(std::string_view bytes, std::string& error);
std::optional<Image> decode_pfm(std::string_view bytes, std::string& error);
std::optional<Image> decode_rgbe(std::string_view bytes, std::string& error);
std::optional<Image> decode_ldr(std::string_view bytes, bool srgb_decode, std::string& error);  // stb_image
/// Coverage into r = g = b: the alpha channel when there is one, else the luminance (no sRGB decode).
std::optional<Image> decode_ldr_coverage(std::string_view bytes, std::string& error);

bool encode_exr(const Image& img, const ImageWriteOptions& options, std::string& out, std::string& error);
bool encode_pfm(const Image& img, std::string& out, std::string& error);
bool encode_rgbe(const Image& img, std::string& out, std::string& error);
bool encode_png(const Image& img, std::string& out, std::string& error);  // stb_image_write

}  // namespace neumann::detail
