#include "film/heat_map.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include "film/io/image_io.h"

namespace neumann {

namespace {

struct Glyph {
    char c;
    unsigned char rows[7];  // five bits per row, the leftmost column in bit 4
};

// A plain 5x7 font.
constexpr Glyph k_font[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}}, {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}}, {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}}, {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}}, {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}}, {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}}, {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}}, {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}}, {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}}, {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}}, {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}}, {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}}, {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}}, {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}}, {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}}, {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}}, {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}}, {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}}, {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}}, {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
};

const Glyph* glyph(char c) {
    const char u = char(std::toupper(static_cast<unsigned char>(c)));
    for (const Glyph& g : k_font)
        if (g.c == u) return &g;
    return nullptr;
}

Spectrum to_linear(const Spectrum& display) {
    return {srgb_to_linear(display.r), srgb_to_linear(display.g), srgb_to_linear(display.b)};
}

void fill_rect(Image& img, int x0, int y0, int x1, int y1, const Spectrum& c) {
    for (int y = std::max(y0, 0); y < std::min(y1, img.height); ++y)
        for (int x = std::max(x0, 0); x < std::min(x1, img.width); ++x) img.at(x, y) = c;
}

}  // namespace

Spectrum heat_color(float x) {
    const double t = std::clamp(double(x), 0.0, 1.0);
    const double r = 0.13572138 + t * (4.61539260 + t * (-42.66032258 + t * (132.13108234 + t * (-152.94239396 + t * 59.28637943))));
    const double g = 0.09140261 + t * (2.19418839 + t * (4.84296658 + t * (-14.18503333 + t * (4.27729857 + t * 2.82956604))));
    const double b = 0.10667330 + t * (12.64194608 + t * (-60.58204836 + t * (110.36276771 + t * (-89.90310912 + t * 27.34824973))));
    return {float(std::clamp(r, 0.0, 1.0)), float(std::clamp(g, 0.0, 1.0)), float(std::clamp(b, 0.0, 1.0))};
}

int text_width(const std::string& text, int scale) { return text.empty() ? 0 : int(text.size()) * 6 * scale - scale; }

void draw_text(Image& img, int x, int y, const std::string& text, const Spectrum& color, int scale) {
    for (size_t i = 0; i < text.size(); ++i) {
        const Glyph* g = glyph(text[i]);
        if (!g) continue;
        const int gx = x + int(i) * 6 * scale;
        for (int row = 0; row < 7; ++row)
            for (int col = 0; col < 5; ++col)
                if (g->rows[row] & (0x10 >> col))
                    fill_rect(img, gx + col * scale, y + row * scale, gx + (col + 1) * scale, y + (row + 1) * scale, color);
    }
}

std::string format_scale_value(double v) {
    char buf[64];
    if (!(v < 1e15)) return "MANY";
    if (v >= 100 || v == std::floor(v)) std::snprintf(buf, sizeof buf, "%.0f", v);
    else if (v >= 10) std::snprintf(buf, sizeof buf, "%.1f", v);
    else std::snprintf(buf, sizeof buf, "%.2f", v);
    return buf;
}

double apply_heat_map(Image& img, const HeatMapOptions& options) {
    double top = options.scale_max;
    if (!(top > 0)) {
        top = 0;
        for (const Spectrum& p : img.pixels) top = std::max(top, double(p.r));
    }
    for (Spectrum& p : img.pixels) p = to_linear(heat_color(top > 0 ? float(double(p.r) / top) : 0.0f));
    if (!options.color_bar || img.width < 64 || img.height < 48) return top;
    // A strip along the bottom: the bar, then "0", the label and the top value under it.
    const int s = img.width >= 720 ? 2 : 1;
    const int pad = 3 * s, bar_h = 6 * s, text_h = 7 * s;
    const int strip_h = pad + bar_h + pad + text_h + pad;
    const int y0 = img.height - strip_h;
    fill_rect(img, 0, y0, img.width, img.height, to_linear({0.08f, 0.08f, 0.08f}));
    const int bx0 = pad, bx1 = img.width - pad;
    for (int x = bx0; x < bx1; ++x)
        fill_rect(img, x, y0 + pad, x + 1, y0 + pad + bar_h, to_linear(heat_color(float(x - bx0) / float(std::max(1, bx1 - bx0 - 1)))));
    const Spectrum white = to_linear({0.95f, 0.95f, 0.95f});
    const int ty = y0 + pad + bar_h + pad;
    const std::string hi = format_scale_value(top);
    draw_text(img, bx0, ty, "0", white, s);
    draw_text(img, bx1 - text_width(hi, s), ty, hi, white, s);
    std::string label = options.label;
    const int room = (bx1 - bx0) - text_width(hi, s) - text_width("0", s) - 4 * 6 * s;
    while (!label.empty() && text_width(label, s) > room) label.pop_back();
    draw_text(img, (img.width - text_width(label, s)) / 2, ty, label, white, s);
    return top;
}

}  // namespace neumann
