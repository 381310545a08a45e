// Reading and writing Image (linear RGB float) in the formats a renderer meets: OpenEXR, PFM and
// Radiance RGBE for radiance; PNG/JPEG/BMP/TGA (8-bit sRGB) for textures and previews.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include "core/diagnostics.h"
#include "core/image.h"

namespace neumann {

/// Reads .exr, .pfm, .hdr, .png, .jpg/.jpeg, .bmp or .tga (extension, case-insensitive).
/// 8-bit formats are decoded from sRGB to linear; alpha is dropped; grey becomes r = g = b.
/// Missing, corrupt or truncated files are reported into diag (naming the resolved path).
std::optional<Image> read_image(const std::string& path, Diagnostics& diag);

/// Like read_image but 8-bit values are only scaled to [0, 1], without the sRGB decode
/// (for data textures: bump, roughness). HDR formats read exactly as with read_image.
std::optional<Image> read_image_raw_ldr(const std::string& path, Diagnostics& diag);

/// Reads the coverage (opacity) of a cut-out mask into r = g = b, as raw values in [0, 1]: the
/// alpha channel of a PNG/TGA/BMP with one (grey + alpha or RGBA), otherwise the luminance of the
/// undecoded values (a grey mask, or a colour image). HDR formats give their luminance.
std::optional<Image> read_image_coverage(const std::string& path, Diagnostics& diag);

struct ImageWriteOptions {
    bool exr_half = false;  // EXR pixel type: 16-bit half (smaller) or 32-bit float (lossless)
    // EXR only: the image is the data window at (data_x, data_y) of a display window of
    // display_width x display_height (a crop of a larger image); 0 = the image is the whole.
    int display_width = 0, display_height = 0, data_x = 0, data_y = 0;
    // EXR only: more channels beside R, G, B, each of the image's size (A, albedo.R, Z, ...).
    const std::vector<ImageChannel>* channels = nullptr;
    // EXR only: string attributes added to the header (name, value), e.g. the samples and time of
    // a partial image. The other formats have no metadata and ignore them.
    std::vector<std::pair<std::string, std::string>> attributes;
};

/// Writes by extension: .exr (half or float RGB and options.channels, ZIP), .pfm (float RGB), .hdr (RLE RGBE),
/// .png (8-bit sRGB: expects display-referred values in [0, 1], already tone-mapped; applies
/// the sRGB OETF and clamps). The file is written to "<path>.tmp.<pid>.<n>" and renamed onto
/// path only when complete, so an existing file survives any failure. Returns false with a
/// message naming the path on failure.
bool write_image(const std::string& path, const Image& img, std::string& error,
                 const ImageWriteOptions& options = {});

/// Encodes in memory as write_image would write to a file of that extension ("exr", "pfm", "hdr",
/// "png"; for PNG the values must already be display-referred). False with a message on failure.
bool encode_image(const Image& img, std::string_view ext, std::string& bytes, std::string& error,
                  const ImageWriteOptions& options = {});

/// Decodes an image held in memory; ext is the format's extension ("exr", "png", ...).
/// srgb_decode applies to 8-bit formats only. On failure returns nullopt and sets error.
std::optional<Image> decode_image(std::string_view bytes, std::string_view ext, bool srgb_decode,
                                  std::string& error);

/// sRGB transfer functions (IEC 61966-2-1): display value in [0, 1] <-> linear.
float srgb_to_linear(float v);
float linear_to_srgb(float v);

}  // namespace neumann
