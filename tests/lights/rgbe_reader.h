// A minimal Radiance .hdr (RGBE) reader for tests that need a real environment map without the I/O
// layer: "-Y H +X W" files, flat or new-style run-length scanlines (Ward, "Real Pixels", Graphics
// Gems II). Returns nothing on anything unexpected; production code reads images via film/io.
#pragma once
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>
#include "core/image.h"

namespace neumann::test {

/// zero_mantissa_is_zero: read a zero mantissa as 0 (as film/io does) instead of half a bucket (as
/// Radiance does).
inline std::optional<Image> read_rgbe(const std::string& path, bool zero_mantissa_is_zero = false) {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return std::nullopt;
    struct Closer { std::FILE* f; ~Closer() { std::fclose(f); } } closer{f};
    std::vector<unsigned char> data;
    unsigned char buf[65536];
    for (size_t n; (n = std::fread(buf, 1, sizeof(buf), f)) > 0;) data.insert(data.end(), buf, buf + n);

    size_t pos = 0;
    auto line = [&]() {
        std::string s;
        while (pos < data.size() && data[pos] != '\n') s += char(data[pos++]);
        ++pos;
        return s;
    };
    if (line().rfind("#?", 0) != 0) return std::nullopt;
    for (;;) {  // header lines up to the blank line
        if (pos >= data.size()) return std::nullopt;
        std::string s = line();
        if (s.empty()) break;
        if (s.rfind("FORMAT=", 0) == 0 && s != "FORMAT=32-bit_rle_rgbe") return std::nullopt;
    }
    int w = 0, h = 0;
    if (std::sscanf(line().c_str(), "-Y %d +X %d", &h, &w) != 2 || w <= 0 || h <= 0 || w > 1 << 15 || h > 1 << 15)
        return std::nullopt;

    Image img(w, h);
    std::vector<unsigned char> scan(size_t(w) * 4);
    for (int y = 0; y < h; ++y) {
        if (pos + 4 > data.size()) return std::nullopt;
        const bool rle = w >= 8 && w < 32768 && data[pos] == 2 && data[pos + 1] == 2 && ((data[pos + 2] << 8) | data[pos + 3]) == w;
        if (rle) {
            pos += 4;
            for (int c = 0; c < 4; ++c) {
                for (int x = 0; x < w;) {
                    if (pos >= data.size()) return std::nullopt;
                    int count = data[pos++];
                    if (count > 128) {
                        count -= 128;
                        if (x + count > w || pos >= data.size()) return std::nullopt;
                        for (int k = 0; k < count; ++k) scan[size_t(x++) * 4 + size_t(c)] = data[pos];
                        ++pos;
                    } else {
                        if (count == 0 || x + count > w || pos + size_t(count) > data.size()) return std::nullopt;
                        for (int k = 0; k < count; ++k) scan[size_t(x++) * 4 + size_t(c)] = data[pos++];
                    }
                }
            }
        } else {
            if (pos + scan.size() > data.size()) return std::nullopt;
            std::memcpy(scan.data(), data.data() + pos, scan.size());
            pos += scan.size();
        }
        for (int x = 0; x < w; ++x) {
            const unsigned char* p = &scan[size_t(x) * 4];
            // Mantissas are read at their bucket centre, (m + 0.5) 2^(e - 136), as Radiance does.
            const float scale = p[3] == 0 ? 0.0f : std::ldexp(1.0f, int(p[3]) - 136);
            auto m = [&](unsigned char v) { return v == 0 && zero_mantissa_is_zero ? 0.0f : (v + 0.5f) * scale; };
            img.at(x, y) = p[3] == 0 ? Spectrum{} : Spectrum(m(p[0]), m(p[1]), m(p[2]));
        }
    }
    return img;
}

/// Box-filters an image down by integer factors (fx, fy); sizes must divide.
inline Image downsample(const Image& in, int fx, int fy) {
    Image out(in.width / fx, in.height / fy);
    for (int y = 0; y < out.height; ++y)
        for (int x = 0; x < out.width; ++x) {
            Spectrum s;
            for (int j = 0; j < fy; ++j)
                for (int i = 0; i < fx; ++i) s += in.at(x * fx + i, y * fy + j);
            out.at(x, y) = s / float(fx * fy);
        }
    return out;
}

}  // namespace neumann::test
