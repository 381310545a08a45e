// Bilinear texture lookups with repeat wrapping, against a lookup written the plain way (integer
// modulo on every texel index) and against hand-computed values.
#include "materials/texture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace neumann {
namespace {

Texture make_texture(int w, int h) {
    Texture t;
    t.image = Image(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) t.image.at(x, y) = Spectrum(float(x + 1), float(10 * (y + 1)), float(x * h + y));
    return t;
}

// The definition: texel (x, y) holds the colour at uv ((x + 0.5) / w, 1 - (y + 0.5) / h).
Spectrum reference_lookup(const Texture& t, Vec2f uv) {
    const int w = t.image.width, h = t.image.height;
    const float x = (uv.x - std::floor(uv.x)) * float(w) - 0.5f;
    const float y = (1 - (uv.y - std::floor(uv.y))) * float(h) - 0.5f;
    const int x0 = int(std::floor(x)), y0 = int(std::floor(y));
    const float fx = x - float(x0), fy = y - float(y0);
    auto texel = [&](int xi, int yi) { return t.image.at(((xi % w) + w) % w, ((yi % h) + h) % h); };
    return (1 - fy) * ((1 - fx) * texel(x0, y0) + fx * texel(x0 + 1, y0)) +
           fy * ((1 - fx) * texel(x0, y0 + 1) + fx * texel(x0 + 1, y0 + 1));
}

void expect_same(const Spectrum& a, const Spectrum& b, Vec2f uv) {
    EXPECT_EQ(a.r, b.r) << uv.x << "," << uv.y;
    EXPECT_EQ(a.g, b.g) << uv.x << "," << uv.y;
    EXPECT_EQ(a.b, b.b) << uv.x << "," << uv.y;
}

TEST(Texture, TexelCentresReturnTheirTexelAndEdgesWrap) {
    const Texture t = make_texture(3, 2);
    // Centre of texel (2, 0): the top-right one.
    expect_same(t.lookup({2.5f / 3, 1 - 0.25f}), t.image.at(2, 0), {});
    // u = 0 lies halfway between the last column and the first.
    const Spectrum left = t.lookup({0.0f, 0.75f});
    EXPECT_FLOAT_EQ(left.r, 0.5f * (3 + 1));
    // v = 0 (the bottom edge) lies halfway between the bottom row and the top one.
    const Spectrum bottom = t.lookup({0.5f / 3, 0.0f});
    EXPECT_FLOAT_EQ(bottom.g, 0.5f * (10 + 20));
    // Whole periods away: the same value.
    expect_same(t.lookup({0.25f + 4, 0.625f - 3}), t.lookup({0.25f, 0.625f}), {});  // exact in float
}

TEST(Texture, AgreesBitForBitWithTheModuloLookup) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> u(-5, 5);
    for (auto [w, h] : {std::pair{1, 1}, std::pair{2, 3}, std::pair{7, 5}, std::pair{64, 1}}) {
        const Texture t = make_texture(w, h);
        for (int i = 0; i < 20000; ++i) {
            const Vec2f uv{u(rng), u(rng)};  // braces: drawn left to right
            expect_same(t.lookup(uv), reference_lookup(t, uv), uv);
        }
        // Exactly on texel boundaries and period edges, and just below them.
        for (float a : {0.0f, 1.0f, -1.0f, 1.0f / float(w), -1e-9f, std::nextafter(1.0f, 0.0f), 2.0f})
            for (float b : {0.0f, 1.0f, -1e-9f, 0.5f, std::nextafter(0.0f, -1.0f)}) expect_same(t.lookup({a, b}), reference_lookup(t, {a, b}), {a, b});
    }
}

TEST(Texture, NonFiniteCoordinatesGiveATexelNotGarbage) {
    const Texture t = make_texture(4, 4);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (Vec2f uv : {Vec2f(nan, 0.3f), Vec2f(0.3f, nan), Vec2f(inf, -inf)}) {
        const Spectrum s = t.lookup(uv);
        EXPECT_TRUE(std::isfinite(s.r) && std::isfinite(s.g) && std::isfinite(s.b));
        EXPECT_GE(s.r, 1.0f);
        EXPECT_LE(s.r, 4.0f);
    }
}

}  // namespace
}  // namespace neumann

namespace neumann {
namespace {

// An 8-bit texture packed into palette indices looks up the same values, bit for bit, at a third
// of the memory; one with more than 256 distinct values stays as it was.
TEST(Texture, PackingEightBitImagesKeepsEveryLookup) {
    Texture t;
    t.image = Image(37, 23);
    std::mt19937 rng(11);
    for (Spectrum& s : t.image.pixels) {
        auto level = [&] { return std::pow(float(rng() % 256) / 255.0f, 2.2f); };
        s = Spectrum(level(), level(), level());
    }
    Texture packed = t;
    packed.compact();
    ASSERT_TRUE(packed.is_packed());
    EXPECT_TRUE(packed.image.pixels.empty());
    EXPECT_EQ(packed.packed.size(), size_t(37 * 23));
    EXPECT_LE(packed.palette.size(), 256u);
    std::uniform_real_distribution<float> u(-3, 3);
    for (int i = 0; i < 20000; ++i) {
        const Vec2f uv{u(rng), u(rng)};  // braces: drawn left to right
        expect_same(packed.lookup(uv), t.lookup(uv), uv);
    }
    // 257 distinct values: not packed, and still the same lookups.
    Texture wide = make_texture(257, 1);
    for (int x = 0; x < 257; ++x) wide.image.at(x, 0) = Spectrum(float(x));
    const Texture before = wide;
    wide.compact();
    EXPECT_FALSE(wide.is_packed());
    for (float s : {0.1f, 0.5f, 0.97f}) expect_same(wide.lookup({s, 0.5f}), before.lookup({s, 0.5f}), {s, 0.5f});
}

}  // namespace
}  // namespace neumann

namespace neumann {
namespace {

// The bump map's central differences from one 3x3 block equal the four bilinear lookups half a
// texel either side (the plain modulo reference above), up to rounding, on float and packed
// images, across period edges and on one-texel-wide axes.
TEST(Texture, LuminanceDifferencesEqualFourLookups) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(-3, 3);
    for (auto [w, h] : {std::pair{1, 1}, std::pair{2, 3}, std::pair{7, 5}, std::pair{64, 1}, std::pair{31, 47}}) {
        Texture t;
        t.image = Image(w, h);
        for (Spectrum& s : t.image.pixels)  // braces: drawn left to right
            s = Spectrum{float(rng() % 256) / 255.0f, float(rng() % 256) / 255.0f, float(rng() % 256) / 255.0f};
        Texture packed = t;
        packed.compact();
        ASSERT_TRUE(packed.is_packed());
        const float ds = 0.5f / float(w), dt = 0.5f / float(h);
        auto lum = [&](Vec2f st) { return reference_lookup(t, st).luminance(); };
        std::vector<Vec2f> points;
        for (int i = 0; i < 5000; ++i) points.push_back({u(rng), u(rng)});
        for (float a : {0.0f, 1.0f, ds, 2 * ds, -1e-7f, std::nextafter(1.0f, 0.0f)})
            for (float b : {0.0f, 1.0f, dt, 2 * dt, -1e-7f}) points.emplace_back(a, b);
        double worst = 0;
        for (const Vec2f st : points) {
            const float du = lum({st.x + ds, st.y}) - lum({st.x - ds, st.y});
            const float dv = lum({st.x, st.y + dt}) - lum({st.x, st.y - dt});
            for (const Texture* tex : {&t, &packed}) {
                const Vec2f d = tex->luminance_differences(st);
                worst = std::max({worst, double(std::abs(d.x - du)), double(std::abs(d.y - dv))});
                ASSERT_NEAR(d.x, du, 2e-5f) << w << "x" << h << " at " << st.x << "," << st.y;
                ASSERT_NEAR(d.y, dv, 2e-5f) << w << "x" << h << " at " << st.x << "," << st.y;
            }
        }
        EXPECT_LT(worst, 2e-5) << w << "x" << h;
    }
}

}  // namespace
}  // namespace neumann
