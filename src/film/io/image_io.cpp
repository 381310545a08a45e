// Format dispatch by extension, and the safe write: encode to memory, write "<path>.tmp.<pid>.<n>",
// flush and close, then rename onto the target (atomic on POSIX within one file system).
#include "film/io/image_io.h"

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <unistd.h>
#include "film/io/image_codecs.h"
#include "core/read_file.h"

namespace neumann {

float srgb_to_linear(float v) {
    return v <= 0.04045f ? v * (1.0f / 12.92f) : std::pow((v + 0.055f) * (1.0f / 1.055f), 2.4f);
}

float linear_to_srgb(float v) {
    return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

namespace {

std::string lower_extension(const std::string& path) {
    const size_t dot = path.find_last_of('.');
    const size_t slash = path.find_last_of('/');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot + 1);
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

bool is_ldr_ext(std::string_view e) { return e == "png" || e == "jpg" || e == "jpeg" || e == "bmp" || e == "tga"; }

enum class Decode { Srgb, Raw, Coverage };

std::optional<Image> read_any(const std::string& path, Decode mode, Diagnostics& diag) {
    const SourceLoc at{path, 0, 0, {}};
    const std::string ext = lower_extension(path);
    if (ext != "exr" && ext != "pfm" && ext != "hdr" && !is_ldr_ext(ext)) {
        diag.error(at, "unsupported image format '" + (ext.empty() ? std::string("(no extension)") : "." + ext) +
                           "' (supported: .exr, .pfm, .hdr, .png, .jpg, .jpeg, .bmp, .tga)");
        return std::nullopt;
    }
    std::string error;
    auto bytes = read_whole_file(path, error);
    if (!bytes) {
        diag.error(at, error);
        return std::nullopt;
    }
    std::optional<Image> img;
    if (mode == Decode::Coverage && is_ldr_ext(ext)) {
        img = detail::decode_ldr_coverage(*bytes, error);
    } else {
        img = decode_image(*bytes, ext, mode == Decode::Srgb, error);
        if (img && mode == Decode::Coverage)
            for (Spectrum& p : img->pixels) p = Spectrum(p.luminance());
    }
    if (!img) diag.error(at, "cannot read image '" + resolved_path(path) + "': " + error);
    return img;
}

// Writes bytes to a temporary beside path and renames it over path once everything succeeded.
bool write_atomically(const std::string& path, const std::string& bytes, std::string& error) {
    static std::atomic<unsigned> counter{0};
    const std::string tmp = path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) {
        error = "cannot write image '" + resolved_path(path) + "': cannot create '" + tmp + "': " + std::strerror(errno);
        return false;
    }
    bool ok = std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    int saved = errno;
    if (std::fflush(f) != 0) { ok = false; saved = errno; }
    if (std::fclose(f) != 0) { ok = false; saved = errno; }
    if (!ok) {
        std::remove(tmp.c_str());
        error = "cannot write image '" + resolved_path(path) + "': " + std::strerror(saved);
        return false;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        saved = errno;
        std::remove(tmp.c_str());
        error = "cannot write image '" + resolved_path(path) + "': rename failed: " + std::strerror(saved);
        return false;
    }
    return true;
}

}  // namespace

std::optional<Image> decode_image(std::string_view bytes, std::string_view ext, bool srgb_decode, std::string& error) {
    std::optional<Image> img;
    if (ext == "exr") img = detail::decode_exr(bytes, error);
    else if (ext == "pfm") img = detail::decode_pfm(bytes, error);
    else if (ext == "hdr") img = detail::decode_rgbe(bytes, error);
    else if (is_ldr_ext(ext)) img = detail::decode_ldr(bytes, srgb_decode, error);
    else error = "unsupported image format '." + std::string(ext) + "'";
    return img;
}

std::optional<Image> read_image(const std::string& path, Diagnostics& diag) { return read_any(path, Decode::Srgb, diag); }

std::optional<Image> read_image_raw_ldr(const std::string& path, Diagnostics& diag) { return read_any(path, Decode::Raw, diag); }

std::optional<Image> read_image_coverage(const std::string& path, Diagnostics& diag) {
    return read_any(path, Decode::Coverage, diag);
}

bool encode_image(const Image& img, std::string_view ext, std::string& bytes, std::string& error,
                  const ImageWriteOptions& options) {
    if (ext == "exr") return detail::encode_exr(img, options, bytes, error);
    if (ext == "pfm") return detail::encode_pfm(img, bytes, error);
    if (ext == "hdr") return detail::encode_rgbe(img, bytes, error);
    if (ext == "png") return detail::encode_png(img, bytes, error);
    error = "unsupported image format '." + std::string(ext) + "'";
    return false;
}

bool write_image(const std::string& path, const Image& img, std::string& error, const ImageWriteOptions& options) {
    if (img.width <= 0 || img.height <= 0 || img.pixels.size() != size_t(img.width) * size_t(img.height)) {
        error = "cannot write image '" + resolved_path(path) + "': invalid image size " + std::to_string(img.width) + "x" +
                std::to_string(img.height) + " with " + std::to_string(img.pixels.size()) + " pixels";
        return false;
    }
    if (options.channels)
        for (const ImageChannel& c : *options.channels)
            if (c.values.size() != img.pixels.size()) {
                error = "cannot write image '" + resolved_path(path) + "': channel '" + c.name + "' has " +
                        std::to_string(c.values.size()) + " values for " + std::to_string(img.pixels.size()) + " pixels";
                return false;
            }
    const std::string ext = lower_extension(path);
    if (ext != "exr" && ext != "pfm" && ext != "hdr" && ext != "png") {
        error = "cannot write image '" + resolved_path(path) + "': unsupported output format '" +
                (ext.empty() ? std::string("(no extension)") : "." + ext) + "' (supported: .exr, .pfm, .hdr, .png)";
        return false;
    }
    std::string bytes, why;
    const bool ok = encode_image(img, ext, bytes, why, options);
    if (!ok) {
        error = "cannot write image '" + resolved_path(path) + "': " + why;
        return false;
    }
    return write_atomically(path, bytes, error);
}

}  // namespace neumann
