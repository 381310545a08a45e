// An uncompressed 32-bit TGA writer for tests that need an image with an alpha channel (the
// renderer's own writers store RGB only).
#pragma once
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace neumann::test {

/// rgba holds w * h * 4 bytes, top row first; written top-down (descriptor bit 5) with 8 alpha bits.
inline void write_tga_rgba(const std::string& path, int w, int h, const std::vector<uint8_t>& rgba) {
    std::string b(18, '\0');
    b[2] = 2;  // uncompressed true colour
    b[12] = char(w & 0xFF); b[13] = char(w >> 8);
    b[14] = char(h & 0xFF); b[15] = char(h >> 8);
    b[16] = 32;
    b[17] = char(0x20 | 8);
    for (size_t i = 0; i + 3 < rgba.size(); i += 4) {
        b += char(rgba[i + 2]); b += char(rgba[i + 1]); b += char(rgba[i]); b += char(rgba[i + 3]);  // BGRA
    }
    std::ofstream(path, std::ios::binary) << b;
}

}  // namespace neumann::test
