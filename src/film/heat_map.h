// False-colour pictures of a scalar per pixel (the cost view's traversal counts): a colour map,
// a colour bar with its numeric scale drawn under the picture in a built-in 5x7 pixel font.
#pragma once
#include <string>
#include "core/image.h"

namespace neumann {

struct HeatMapOptions {
    double scale_max = 0;    // the value shown at the top of the scale; 0: the image's largest value
    bool color_bar = true;   // draw the bar, its scale and the label (on images at least 64x48)
    std::string label;       // words printed under the bar (upper-cased; unknown characters are blanks)
};

/// The colour of x in [0, 1] (Turbo, Mikhailov 2019, polynomial fit), display-referred sRGB.
Spectrum heat_color(float x);

/// Replaces every pixel by the colour of its first component on [0, scale max], as linear RGB (so
/// that the sRGB encoding of a PNG or a viewer shows heat_color), then draws the bar. Returns the
/// scale max used.
double apply_heat_map(Image& img, const HeatMapOptions& options);

/// Text in the built-in font: digits, A-Z, '.', '-', ',', '/', '=', '>' and space; each glyph is 5x7
/// pixels times scale, 1 pixel times scale apart. Draws nothing outside the image.
void draw_text(Image& img, int x, int y, const std::string& text, const Spectrum& color, int scale = 1);
/// Width in pixels of text drawn by draw_text.
int text_width(const std::string& text, int scale = 1);

/// A scale value in at most four significant digits without an exponent ("0", "7.25", "1204").
std::string format_scale_value(double v);

}  // namespace neumann
