// 8-bit (and 16-bit PNG) images through stb_image / stb_image_write. The one translation unit
// that compiles the stb implementations.
#include <algorithm>
#include <climits>
#include <cmath>
#include <string>
#include "film/io/image_codecs.h"
#include "film/io/image_io.h"

#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO
#define STBI_FAILURE_USERMSG
#define STB_IMAGE_WRITE_IMPLEMENTATION
#define STBI_WRITE_NO_STDIO
#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wimplicit-fallthrough"
#endif
#include <stb_image.h>
#include <stb_image_write.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

namespace neumann::detail {

namespace {

/// stb_image (Debian's 2022-09 snapshot) builds a JPEG Huffman table into a 257-entry array
/// without checking that the table's sixteen code counts sum to at most 256: a corrupt DHT segment
/// writes past it (found by fuzz_texture). So every DHT segment is checked before stb sees the
/// file. Segments are found by walking the markers; inside entropy-coded data a 0xFF byte is
/// always followed by 0x00 (stuffing) or a restart marker, so a DHT marker there is a real one.
/// Returns an error message, or "" when the file is not a JPEG or its tables are sound.
std::string check_jpeg_huffman_tables(std::string_view b) {
    // stb, like the standard, skips any number of 0xFF fill bytes before a marker, SOI included.
    size_t pos = 0;
    while (pos < b.size() && uint8_t(b[pos]) == 0xFF) ++pos;
    if (pos == 0 || pos >= b.size() || uint8_t(b[pos]) != 0xD8) return "";
    ++pos;
    while (pos + 1 < b.size()) {
        if (uint8_t(b[pos]) != 0xFF) { ++pos; continue; }
        const uint8_t m = uint8_t(b[pos + 1]);
        // Fill bytes, stuffed 0xFF, restart markers, SOI/EOI and TEM carry no length.
        if (m == 0xFF) { ++pos; continue; }
        if (m == 0x00 || (m >= 0xD0 && m <= 0xD9) || m == 0x01) { pos += 2; continue; }
        if (pos + 4 > b.size()) return "";  // truncated: stb reports it
        const size_t len = size_t(uint8_t(b[pos + 2])) << 8 | uint8_t(b[pos + 3]);
        const size_t end = std::min(b.size(), pos + 2 + len);
        if (m == 0xC4) {
            // As stb reads them: a table is started while any of the segment is left and may run
            // past its end, and past the end of the file stb reads zeros.
            for (size_t p = pos + 4; p < end;) {
                size_t codes = 0;
                for (size_t i = p + 1; i < std::min(b.size(), p + 17); ++i) codes += uint8_t(b[i]);
                if (codes > 256) return "corrupt JPEG (a Huffman table with " + std::to_string(codes) + " codes, at most 256)";
                p += 17 + codes;
            }
        }
        // After a segment comes the next marker, or (after SOS) entropy-coded data, which the
        // byte walk above skips.
        pos = len >= 2 ? pos + 2 + len : pos + 2;
    }
    return "";
}

/// stb_image copies each PNG IDAT chunk with memcpy into a buffer it allocates at the first
/// non-empty one, so an empty first IDAT passes a null pointer to memcpy (undefined behaviour,
/// found by fuzz_texture under UBSan). Empty IDAT chunks carry nothing, so they are dropped:
/// returns the PNG without them, or "" when there were none (or it is not a PNG).
std::string without_empty_png_idat(std::string_view b) {
    static constexpr char signature[] = "\x89PNG\r\n\x1a\n";
    if (b.size() < 8 || b.substr(0, 8) != std::string_view(signature, 8)) return "";
    std::string out;
    size_t kept = 8;  // bytes of b already known to be copied as they are
    for (size_t pos = 8; pos + 12 <= b.size();) {
        const size_t len = size_t(uint8_t(b[pos])) << 24 | size_t(uint8_t(b[pos + 1])) << 16 |
                           size_t(uint8_t(b[pos + 2])) << 8 | uint8_t(b[pos + 3]);
        if (len > b.size() - pos - 12) break;  // truncated: stb reports it
        if (len == 0 && b.substr(pos + 4, 4) == "IDAT") {
            out.append(b.substr(kept, pos - kept));
            kept = pos + 12;
        }
        pos += 12 + len;
    }
    if (kept == 8) return "";
    out.insert(0, b.substr(0, 8));
    out.append(b.substr(kept));
    return out;
}

/// The checks every stb decode goes through first (see the two workarounds above, and the size
/// limits below). Returns false with error set; bytes may be replaced by the cleaned copy.
bool check_ldr(std::string_view& bytes, std::string& cleaned, int& w, int& h, int& n, std::string& error) {
    if (bytes.size() > size_t(INT_MAX)) { error = "file too large"; return false; }
    if (std::string jpeg_error = check_jpeg_huffman_tables(bytes); !jpeg_error.empty()) {
        error = jpeg_error;
        return false;
    }
    cleaned = without_empty_png_idat(bytes);
    if (!cleaned.empty()) bytes = cleaned;
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int len = int(bytes.size());
    if (!stbi_info_from_memory(data, len, &w, &h, &n)) {
        error = std::string("corrupt or unsupported image (") + stbi_failure_reason() + ")";
        return false;
    }
    if (w <= 0 || h <= 0 || int64_t(w) * int64_t(h) > (int64_t(1) << 28)) {
        error = "invalid image size " + std::to_string(w) + "x" + std::to_string(h);
        return false;
    }
    // A few bytes of run-length TGA (or deflate, or JPEG) can claim any size, and decoding what the
    // data cannot hold only allocates gigabytes and spins (a 33-byte TGA claimed 2047x62975; found
    // by fuzz_texture). Up to 1M pixels are always decoded (16M still took 3 s from 72 bytes),
    // beyond that at most 1100 pixels per byte of file, above deflate's and JPEG's best ratios on
    // 8-bit colour.
    if (const int64_t pixels = int64_t(w) * int64_t(h);
        pixels > std::max<int64_t>(int64_t(1) << 20, int64_t(bytes.size()) * 1100)) {
        error = "image claims " + std::to_string(w) + "x" + std::to_string(h) + " pixels from only " +
                std::to_string(bytes.size()) + " bytes (truncated or corrupt)";
        return false;
    }
    return true;
}

}  // namespace

std::optional<Image> decode_ldr(std::string_view bytes, bool srgb_decode, std::string& error) {
    std::string cleaned;
    int w = 0, h = 0, n = 0;
    if (!check_ldr(bytes, cleaned, w, h, n, error)) return std::nullopt;
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int len = int(bytes.size());
    Image img(w, h);
    if (stbi_is_16_bit_from_memory(data, len)) {
        stbi_us* px = stbi_load_16_from_memory(data, len, &w, &h, &n, 3);
        if (!px) { error = std::string("corrupt image (") + stbi_failure_reason() + ")"; return std::nullopt; }
        for (size_t i = 0; i < img.pixels.size(); ++i)
            for (int c = 0; c < 3; ++c) {
                const float v = px[3 * i + size_t(c)] * (1.0f / 65535.0f);
                img.pixels[i][c] = srgb_decode ? srgb_to_linear(v) : v;
            }
        stbi_image_free(px);
        return img;
    }
    stbi_uc* px = stbi_load_from_memory(data, len, &w, &h, &n, 3);
    if (!px) { error = std::string("corrupt image (") + stbi_failure_reason() + ")"; return std::nullopt; }
    float lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = srgb_decode ? srgb_to_linear(float(i) / 255.0f) : float(i) / 255.0f;
    for (size_t i = 0; i < img.pixels.size(); ++i)
        img.pixels[i] = {lut[px[3 * i]], lut[px[3 * i + 1]], lut[px[3 * i + 2]]};
    stbi_image_free(px);
    return img;
}

std::optional<Image> decode_ldr_coverage(std::string_view bytes, std::string& error) {
    std::string cleaned;
    int w = 0, h = 0, n = 0;
    if (!check_ldr(bytes, cleaned, w, h, n, error)) return std::nullopt;
    const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
    const int len = int(bytes.size());
    // Grey + alpha and RGBA masks keep coverage in alpha; a mask without alpha is its grey value
    // (stb converts colour to luminance when asked for one channel).
    const bool has_alpha = n == 2 || n == 4;
    const int want = has_alpha ? 2 : 1;
    Image img(w, h);
    if (stbi_is_16_bit_from_memory(data, len)) {
        stbi_us* px = stbi_load_16_from_memory(data, len, &w, &h, &n, want);
        if (!px) { error = std::string("corrupt image (") + stbi_failure_reason() + ")"; return std::nullopt; }
        for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = Spectrum(px[size_t(want) * i + size_t(want - 1)] * (1.0f / 65535.0f));
        stbi_image_free(px);
        return img;
    }
    stbi_uc* px = stbi_load_from_memory(data, len, &w, &h, &n, want);
    if (!px) { error = std::string("corrupt image (") + stbi_failure_reason() + ")"; return std::nullopt; }
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = Spectrum(float(px[size_t(want) * i + size_t(want - 1)]) / 255.0f);
    stbi_image_free(px);
    return img;
}

bool encode_png(const Image& img, std::string& out, std::string& error) {
    std::vector<unsigned char> px(img.pixels.size() * 3);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const float v = img.pixels[i][c];
            // NaN becomes black rather than an arbitrary byte.
            const float e = std::isnan(v) ? 0.0f : linear_to_srgb(std::clamp(v, 0.0f, 1.0f));
            px[3 * i + size_t(c)] = (unsigned char)std::lround(e * 255.0f);
        }
    out.clear();
    auto sink = [](void* ctx, void* data, int size) {
        static_cast<std::string*>(ctx)->append(static_cast<const char*>(data), size_t(size));
    };
    if (!stbi_write_png_to_func(sink, &out, img.width, img.height, 3, px.data(), img.width * 3)) {
        error = "PNG encoding failed";
        return false;
    }
    return true;
}

}  // namespace neumann::detail
