// Heat maps of the cost view: values map through the colour scale, the bar runs from the colour
// of 0 to the colour of the top, and the scale's numbers are drawn.
#include <gtest/gtest.h>
#include "film/heat_map.h"
#include "film/io/image_io.h"

using namespace neumann;

namespace {
Spectrum linear(const Spectrum& display) {
    return {srgb_to_linear(display.r), srgb_to_linear(display.g), srgb_to_linear(display.b)};
}
}  // namespace

TEST(HeatMap, ValuesMapOntoTheScale) {
    Image img(4, 1);
    for (int x = 0; x < 4; ++x) img.at(x, 0) = Spectrum(float(x) * 10);
    EXPECT_EQ(apply_heat_map(img, {}), 30.0);  // auto: the largest value
    EXPECT_TRUE(img.at(0, 0) == linear(heat_color(0)));
    EXPECT_TRUE(img.at(3, 0) == linear(heat_color(1)));
    Image fixed(2, 1);
    fixed.at(0, 0) = Spectrum(5.0f);
    fixed.at(1, 0) = Spectrum(50.0f);  // above the scale: clamped to its top
    HeatMapOptions o;
    o.scale_max = 10;
    EXPECT_EQ(apply_heat_map(fixed, o), 10.0);
    EXPECT_TRUE(fixed.at(0, 0) == linear(heat_color(0.5f)));
    EXPECT_TRUE(fixed.at(1, 0) == linear(heat_color(1)));
    // The colour map: dark for nothing, blue low, red high.
    EXPECT_LT(heat_color(0).r + heat_color(0).g + heat_color(0).b, 0.5f);
    EXPECT_GT(heat_color(0.15f).b, heat_color(0.15f).r);
    EXPECT_GT(heat_color(0.9f).r, heat_color(0.9f).b);
}

TEST(HeatMap, BarAndScaleAreDrawnUnderThePicture) {
    Image img(200, 100);
    for (int y = 0; y < 100; ++y)
        for (int x = 0; x < 200; ++x) img.at(x, y) = Spectrum(float(x));
    HeatMapOptions o;
    o.label = "triangles";
    apply_heat_map(img, o);
    // The bar's row: the colour of 0 at its left end, of the top at its right end.
    const int strip = 3 + 6 + 3 + 7 + 3;
    const int bar_y = 100 - strip + 3;
    EXPECT_TRUE(img.at(3, bar_y) == linear(heat_color(0)));
    EXPECT_TRUE(img.at(196, bar_y) == linear(heat_color(1)));
    // The text row holds white glyph pixels: "0" at the left, "199" at the right.
    const Spectrum white = linear({0.95f, 0.95f, 0.95f});
    int left = 0, right = 0;
    for (int y = 100 - 10; y < 100 - 3; ++y) {
        for (int x = 3; x < 8; ++x) left += img.at(x, y) == white;
        for (int x = 196 - text_width("199"); x < 196; ++x) right += img.at(x, y) == white;
    }
    EXPECT_GT(left, 8);
    EXPECT_GT(right, 20);
    // Above the strip the picture is untouched by it.
    EXPECT_TRUE(img.at(100, 10) == linear(heat_color(100.0f / 199.0f)));
}

TEST(HeatMap, SmallImagesGetNoBar) {
    Image img(32, 24);
    for (Spectrum& p : img.pixels) p = Spectrum(1.0f);
    apply_heat_map(img, {});
    for (const Spectrum& p : img.pixels) EXPECT_TRUE(p == linear(heat_color(1)));
}

TEST(HeatMap, ScaleNumbers) {
    EXPECT_EQ(format_scale_value(0), "0");
    EXPECT_EQ(format_scale_value(7.25), "7.25");
    EXPECT_EQ(format_scale_value(37.46), "37.5");
    EXPECT_EQ(format_scale_value(1204.4), "1204");
    EXPECT_EQ(format_scale_value(12), "12");
    EXPECT_EQ(text_width("12"), 11);
}
