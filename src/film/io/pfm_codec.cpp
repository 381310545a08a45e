// Portable Float Map: "PF" (RGB) or "Pf" (grey), width height, scale (< 0: little endian), then
// 32-bit floats row by row from the BOTTOM row up (the format's convention; Image is top-down).
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include "film/io/image_codecs.h"

namespace neumann::detail {

namespace {

bool is_ws(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// Reads the next whitespace-delimited header token starting at pos.
std::string_view header_token(std::string_view s, size_t& pos) {
    while (pos < s.size() && is_ws(s[pos])) ++pos;
    const size_t b = pos;
    while (pos < s.size() && !is_ws(s[pos])) ++pos;
    return s.substr(b, pos - b);
}

uint32_t byteswap32(uint32_t v) {
    return (v >> 24) | ((v >> 8) & 0xFF00u) | ((v << 8) & 0xFF0000u) | (v << 24);
}

}  // namespace

std::optional<Image> decode_pfm(std::string_view s, std::string& error) {
    size_t pos = 0;
    const std::string_view magic = header_token(s, pos);
    int channels;
    if (magic == "PF") channels = 3;
    else if (magic == "Pf") channels = 1;
    else { error = "not a PFM file (expected 'PF' or 'Pf' at the start)"; return std::nullopt; }
    int64_t w = 0, h = 0;
    double scale = 0;
    const std::string_view ws = header_token(s, pos), hs = header_token(s, pos), ss = header_token(s, pos);
    auto as_int = [](std::string_view t, int64_t& v) {
        auto [e, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        return !t.empty() && ec == std::errc() && e == t.data() + t.size();
    };
    if (!as_int(ws, w) || !as_int(hs, h) || w <= 0 || h <= 0 || w > (1 << 20) || h > (1 << 20)) {
        error = "invalid PFM size '" + std::string(ws) + " " + std::string(hs) + "'";
        return std::nullopt;
    }
    {
        auto [e, ec] = std::from_chars(ss.data(), ss.data() + ss.size(), scale);
        if (ss.empty() || ec != std::errc() || e != ss.data() + ss.size() || scale == 0 || !std::isfinite(scale)) {
            error = "invalid PFM scale '" + std::string(ss) + "'";
            return std::nullopt;
        }
    }
    // Exactly one whitespace byte separates the header from the raster.
    if (pos >= s.size()) { error = "truncated PFM: no pixel data"; return std::nullopt; }
    ++pos;
    const uint64_t need = uint64_t(w) * uint64_t(h) * uint64_t(channels) * 4;
    if (s.size() - pos < need) {
        error = "truncated PFM: expected " + std::to_string(need) + " bytes of pixels, found " + std::to_string(s.size() - pos);
        return std::nullopt;
    }
    const bool file_little = scale < 0;
    const bool swap = file_little != (std::endian::native == std::endian::little);
    Image img(static_cast<int>(w), static_cast<int>(h));
    const char* p = s.data() + pos;
    for (int64_t row = 0; row < h; ++row) {
        const int y = int(h - 1 - row);
        for (int64_t x = 0; x < w; ++x) {
            float c[3];
            for (int k = 0; k < channels; ++k) {
                uint32_t u;
                std::memcpy(&u, p, 4);
                p += 4;
                if (swap) u = byteswap32(u);
                std::memcpy(&c[k], &u, 4);
            }
            img.at(int(x), y) = channels == 3 ? Spectrum(c[0], c[1], c[2]) : Spectrum(c[0]);
        }
    }
    return img;
}

bool encode_pfm(const Image& img, std::string& out, std::string& error) {
    out = "PF\n" + std::to_string(img.width) + " " + std::to_string(img.height) + "\n" +
          (std::endian::native == std::endian::little ? "-1.0\n" : "1.0\n");
    const size_t header = out.size();
    out.resize(header + size_t(img.width) * size_t(img.height) * 12);
    char* p = out.data() + header;
    for (int row = 0; row < img.height; ++row) {
        const int y = img.height - 1 - row;
        for (int x = 0; x < img.width; ++x) {
            const Spectrum& c = img.at(x, y);
            const float v[3] = {c.r, c.g, c.b};
            std::memcpy(p, v, 12);
            p += 12;
        }
    }
    return true;
}

}  // namespace neumann::detail
