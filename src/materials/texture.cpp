#include "materials/texture.h"

#include <bit>
#include <cmath>

namespace neumann {

namespace {

/// The two texel columns (or rows) around continuous coordinate c of an n-texel repeating axis, and
/// the weight of the second. c = frac * n - 0.5 with frac in [0, 1] puts the first in [-1, n - 1]:
/// wrapping is a compare, not an integer division (eight of them per lookup made texture lookups
/// 40 % of a path-traced Sponza).
struct TexelPair {
    int i0, i1;
    float w1;
};
inline TexelPair texel_pair(float frac, int n) {
    const float c = frac * float(n) - 0.5f;
    const float f = std::floor(c);
    int i0 = int(f);
    const float w1 = c - f;
    if (i0 < 0) i0 += n;
    if (i0 >= n) i0 -= n;
    const int i1 = i0 + 1 == n ? 0 : i0 + 1;
    return {i0, i1, w1};
}

/// uv's fractional part in [0, 1]; 0 for NaN and infinities, which have none.
inline float wrap_unit(float u) {
    const float f = u - std::floor(u);
    return f >= 0 && f <= 1 ? f : 0.0f;
}

}  // namespace

namespace {

/// The four texels a bilinear lookup at uv reads (indices into the texel arrays) and the weights
/// of the second column and row; for a texture of positive size.
struct Footprint {
    size_t i00, i10, i01, i11;
    float fx, fy;
};
inline Footprint footprint(Vec2f uv, int width, int height) {
    const TexelPair x = texel_pair(wrap_unit(uv.x), width);
    const TexelPair y = texel_pair(1 - wrap_unit(uv.y), height);
    const size_t r0 = size_t(y.i0) * size_t(width), r1 = size_t(y.i1) * size_t(width);
    return {r0 + size_t(x.i0), r0 + size_t(x.i1), r1 + size_t(x.i0), r1 + size_t(x.i1), x.w1, y.w1};
}

}  // namespace

void Texture::prefetch(Vec2f uv) const {
    if (image.width <= 0 || image.height <= 0) return;
    const Footprint f = footprint(uv, image.width, image.height);
    if (packed.empty()) {
        __builtin_prefetch(&image.pixels[f.i00]);
        __builtin_prefetch(&image.pixels[f.i01]);
    } else {
        __builtin_prefetch(&packed[f.i00]);
        __builtin_prefetch(&packed[f.i01]);
    }
}

Spectrum Texture::lookup(Vec2f uv) const {
    if (image.width <= 0 || image.height <= 0) return Spectrum(1.0f);
    // The four texels around uv, from the palette indices or from the float image.
    const Footprint f = footprint(uv, image.width, image.height);
    const size_t i00 = f.i00, i10 = f.i10, i01 = f.i01, i11 = f.i11;
    const float fx = f.fx, fy = f.fy;
    auto texel = [&](size_t i) {
        if (packed.empty()) return image.pixels[i];
        const uint32_t p = packed[i];
        return Spectrum(palette[p & 255u], palette[(p >> 8) & 255u], palette[(p >> 16) & 255u]);
    };
    return (1 - fy) * ((1 - fx) * texel(i00) + fx * texel(i10)) + fy * ((1 - fx) * texel(i01) + fx * texel(i11));
}

Vec2f Texture::luminance_differences(Vec2f st) const {
    const int w = image.width, h = image.height;
    if (w <= 0 || h <= 0) return {0, 0};
    // Continuous texel coordinates of st (as in texel_pair); the samples half a texel either side
    // lie at c - 0.5 and c + 0.5, whose bilinear footprints are columns a, a + 1 and a + 1, a + 2
    // with the same weight; the centre sample uses a, a + 1 or a + 1, a + 2 by where c falls.
    // Rows likewise, with t growing upwards: t + dt is the row coordinate r - 0.5.
    const float c = wrap_unit(st.x) * float(w) - 0.5f, r = (1 - wrap_unit(st.y)) * float(h) - 0.5f;
    const float fa = std::floor(c - 0.5f), fb = std::floor(r - 0.5f);
    const float wx = (c - 0.5f) - fa, wy = (r - 0.5f) - fb;
    auto wrap = [](int i, int n) { return i < 0 ? i + n : i >= n ? i - n : i; };
    int col[3], row[3];
    col[0] = wrap(int(fa), w);  // in [-1, w - 1] before wrapping, as in texel_pair
    row[0] = wrap(int(fb), h);
    for (int k = 1; k < 3; ++k) {
        col[k] = col[k - 1] + 1 == w ? 0 : col[k - 1] + 1;
        row[k] = row[k - 1] + 1 == h ? 0 : row[k - 1] + 1;
    }
    auto texel = [&](int y, int x) {
        const size_t i = size_t(row[y]) * size_t(w) + size_t(col[x]);
        if (packed.empty()) return image.pixels[i].luminance();
        const uint32_t p = packed[i];
        return Spectrum(palette[p & 255u], palette[(p >> 8) & 255u], palette[(p >> 16) & 255u]).luminance();
    };
    float lum[3][3];
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x) lum[y][x] = texel(y, x);
    auto bilerp = [&](int y, int x, float fx, float fy) {
        return (1 - fy) * ((1 - fx) * lum[y][x] + fx * lum[y][x + 1]) + fy * ((1 - fx) * lum[y + 1][x] + fx * lum[y + 1][x + 1]);
    };
    // The centre's column (row) pair and weight: c = (c - 0.5) + 0.5.
    const int cx = wx >= 0.5f ? 1 : 0, cy = wy >= 0.5f ? 1 : 0;
    const float cwx = wx >= 0.5f ? wx - 0.5f : wx + 0.5f, cwy = wy >= 0.5f ? wy - 0.5f : wy + 0.5f;
    const float du = bilerp(cy, 1, wx, cwy) - bilerp(cy, 0, wx, cwy);
    const float dv = bilerp(0, cx, cwx, wy) - bilerp(1, cx, cwx, wy);
    return {du, dv};
}

void Texture::compact() {
    if (!packed.empty() || image.pixels.empty()) return;
    // Distinct values by their bits, in an open-addressing table; more than 256: leave it be.
    constexpr uint32_t k_slots = 1024, k_empty = 0xffffffffu;  // no float channel value has these bits (a NaN)
    std::vector<uint32_t> keys(k_slots, k_empty);
    std::vector<uint8_t> index(k_slots, 0);
    std::vector<float> values;
    auto slot_of = [&](float v) -> int {
        const uint32_t bits = std::bit_cast<uint32_t>(v);
        if (bits == k_empty) return -1;
        uint32_t h = (bits * 0x9e3779b1u) >> 22;  // 10 bits: k_slots
        while (keys[h] != k_empty && keys[h] != bits) h = (h + 1) & (k_slots - 1);
        if (keys[h] == k_empty) {
            if (values.size() == 256) return -1;
            keys[h] = bits;
            index[h] = uint8_t(values.size());
            values.push_back(v);
        }
        return int(h);
    };
    std::vector<uint32_t> out(image.pixels.size());
    for (size_t i = 0; i < image.pixels.size(); ++i) {
        const Spectrum& c = image.pixels[i];
        const int sr = slot_of(c.r), sg = slot_of(c.g), sb = slot_of(c.b);
        if (sr < 0 || sg < 0 || sb < 0) return;
        out[i] = uint32_t(index[size_t(sr)]) | uint32_t(index[size_t(sg)]) << 8 | uint32_t(index[size_t(sb)]) << 16;
    }
    packed = std::move(out);
    palette = std::move(values);
    image.pixels = {};  // width and height stay
}

}  // namespace neumann
