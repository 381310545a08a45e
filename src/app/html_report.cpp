#include "app/html_report.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "film/image_metrics.h"
#include "film/io/image_io.h"

namespace neumann {

namespace {

std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&#39;"; break;
            default: out += c;
        }
    }
    return out;
}

// Inside a JS string literal in a <script>: no quote, backslash or "</" can end it early.
std::string js_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\', out += c;
        else if (c == '<') out += "\\x3c";
        else if (c == '\n') out += "\\n";
        else out += c;
    }
    return out + "\"";
}

std::string png_uri(const Image& display) {
    std::string bytes, error;
    if (!encode_image(display, "png", bytes, error)) throw std::runtime_error("report: " + error);
    return "data:image/png;base64," + base64(bytes);
}

// Display values of an image at the scene's exposure plus `stops`.
std::string exposed_uri(const Report& r, const Image& img, int stops) {
    return png_uri(tonemap(img, r.exposure + float(stops), r.tonemap));
}

const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
const char* colour_of(size_t i) { return palette[i % (sizeof(palette) / sizeof(palette[0]))]; }

std::string number(double v) {
    if (v == 0) return "0";
    if (std::abs(v) >= 1e-3 && std::abs(v) < 1e4) return fmt::format("{:.4g}", v);
    return fmt::format("{:.3e}", v);
}

// 10^d as an axis label: 0.01, 1, 100, or 1e-5 beyond.
std::string decade(double d) {
    const int e = int(std::lround(d));
    if (e >= -3 && e <= 4) return number(std::pow(10.0, e));
    return fmt::format("1e{}", e);
}

// relMSE against seconds on log-log axes, one path (and its points) per entry with a curve.
std::string svg_plot(const Report& r) {
    constexpr double W = 720, H = 420, left = 70, right = 170, top = 20, bottom = 50;
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const ReportEntry& e : r.entries)
        for (const ErrorRow& row : e.curve)
            if (row.seconds > 0 && row.rel_mse > 0) {
                x0 = std::min(x0, std::log10(row.seconds));
                x1 = std::max(x1, std::log10(row.seconds));
                y0 = std::min(y0, std::log10(row.rel_mse));
                y1 = std::max(y1, std::log10(row.rel_mse));
            }
    std::string s = fmt::format(R"(<svg id="plot" xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}">)",
                                W, H, W, H);
    if (x0 > x1) return s + R"(<text x="20" y="40">no error curve: nothing was rendered here</text></svg>)";
    x0 = std::floor(x0);
    x1 = std::max(std::ceil(x1), x0 + 1);
    y0 = std::floor(y0);
    y1 = std::max(std::ceil(y1), y0 + 1);
    auto px = [&](double lx) { return left + (lx - x0) / (x1 - x0) * (W - left - right); };
    auto py = [&](double ly) { return H - bottom - (ly - y0) / (y1 - y0) * (H - top - bottom); };
    s += fmt::format(R"(<rect x="{}" y="{}" width="{}" height="{}" fill="#fff" stroke="#999"/>)", left, top, W - left - right,
                     H - top - bottom);
    // Decades with grid lines, and 2 and 5 as minor ticks.
    for (double d = x0; d <= x1 + 1e-9; d += 1) {
        s += fmt::format(R"(<line x1="{0:.1f}" y1="{1}" x2="{0:.1f}" y2="{2}" stroke="#ddd"/>)", px(d), top, H - bottom);
        s += fmt::format(R"(<text x="{:.1f}" y="{}" text-anchor="middle" font-size="12">{}</text>)", px(d), H - bottom + 16,
                         number(std::pow(10.0, d)));
        for (double m : {2.0, 5.0})
            if (d + std::log10(m) < x1)
                s += fmt::format(R"(<line x1="{0:.1f}" y1="{1}" x2="{0:.1f}" y2="{2}" stroke="#eee"/>)", px(d + std::log10(m)), top,
                                 H - bottom);
    }
    for (double d = y0; d <= y1 + 1e-9; d += 1) {
        s += fmt::format(R"(<line x1="{1}" y1="{0:.1f}" x2="{2}" y2="{0:.1f}" stroke="#ddd"/>)", py(d), left, W - right);
        s += fmt::format(R"(<text x="{}" y="{:.1f}" text-anchor="end" font-size="12">{}</text>)", left - 6, py(d) + 4, decade(d));
    }
    s += fmt::format(R"(<text x="{:.1f}" y="{}" text-anchor="middle" font-size="13">seconds of rendering</text>)",
                     (left + W - right) / 2, H - 10);
    s += fmt::format(R"svg(<text x="16" y="{:.1f}" text-anchor="middle" font-size="13" transform="rotate(-90 16 {:.1f})">relMSE</text>)svg",
                     (top + H - bottom) / 2, (top + H - bottom) / 2);
    int legend = 0;
    for (size_t i = 0; i < r.entries.size(); ++i) {
        const ReportEntry& e = r.entries[i];
        std::string d, dots;
        int n = 0;
        for (const ErrorRow& row : e.curve) {
            if (!(row.seconds > 0 && row.rel_mse > 0)) continue;
            const double x = px(std::log10(row.seconds)), y = py(std::log10(row.rel_mse));
            d += fmt::format("{}{:.1f} {:.1f} ", n == 0 ? "M" : "L", x, y);
            dots += fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="2.5" fill="{}"><title>{}: {} spp, {} s, relMSE {}</title></circle>)",
                                x, y, colour_of(i), escape(e.name), row.spp, number(row.seconds), number(row.rel_mse));
            ++n;
        }
        if (n == 0) continue;
        s += fmt::format(R"(<path class="curve" data-name="{}" data-points="{}" d="{}" fill="none" stroke="{}" stroke-width="2"/>)",
                         escape(e.name), n, d, colour_of(i));
        s += dots;
        const double ly = top + 14 + 20 * legend++;
        s += fmt::format(R"(<line x1="{}" y1="{:.1f}" x2="{}" y2="{:.1f}" stroke="{}" stroke-width="3"/>)", W - right + 12, ly,
                         W - right + 36, ly, colour_of(i));
        s += fmt::format(R"(<text x="{}" y="{:.1f}" font-size="13">{}</text>)", W - right + 42, ly + 4, escape(e.name));
    }
    return s + "</svg>";
}

const char* style = R"(
body { font-family: system-ui, sans-serif; margin: 24px; color: #222; background: #fafafa; }
h1 { font-size: 22px; } h2 { font-size: 18px; margin-top: 28px; }
table { border-collapse: collapse; } td, th { border: 1px solid #ccc; padding: 4px 10px; text-align: right; }
th { background: #eee; } td:first-child, th:first-child { text-align: left; }
.viewer { position: relative; display: inline-block; line-height: 0; border: 1px solid #888; cursor: ew-resize; }
.viewer img, .grid img { image-rendering: pixelated; }
#rightwrap { position: absolute; left: 0; top: 0; }
#divider { position: absolute; top: 0; bottom: 0; width: 2px; background: #fff; box-shadow: 0 0 3px #000; pointer-events: none; }
.controls { margin: 8px 0; } .controls label { margin-right: 18px; }
.grid { display: flex; flex-wrap: wrap; gap: 14px; } .grid figure { margin: 0; }
figcaption { font-size: 13px; margin-top: 4px; line-height: 1.3; }
.legend { display: inline-block; width: 240px; height: 12px; vertical-align: middle;
  background: linear-gradient(to right, #000004, #3b0f70, #8c2981, #de4968, #fe9f6d, #fcfdbf); }
.warn { color: #a40; }
)";

// Split screen: the right image is clipped to the right of the divider; exposure swaps the
// pre-exposed PNGs. The page's images and plot need no script to show; the script adds the
// controls' behaviour and marks the body with data-ready once it ran.
const char* script = R"(
function setup() {
  const stops = REPORT.stops, names = Object.keys(REPORT.images);
  const exposure = document.getElementById('exposure'), label = document.getElementById('exposure-label');
  const left = document.getElementById('left-select'), right = document.getElementById('right-select');
  const split = document.getElementById('split'), viewer = document.getElementById('viewer');
  const wrap = document.getElementById('rightwrap'), divider = document.getElementById('divider');
  function uri(name) { return REPORT.images[name][Number(exposure.value)]; }
  function draw() {
    document.getElementById('left').src = uri(left.value);
    document.getElementById('right').src = uri(right.value);
    for (const img of document.querySelectorAll('img.exposed')) img.src = uri(img.dataset.name);
    const s = stops[Number(exposure.value)];
    label.textContent = (s > 0 ? '+' : '') + s + ' stops';
    const p = Number(split.value);
    wrap.style.clipPath = 'inset(0 0 0 ' + p + '%)';
    divider.style.left = p + '%';
  }
  for (const sel of [left, right])
    for (const n of names) sel.add(new Option(n, n));
  left.value = names[0];
  right.value = names[Math.min(1, names.length - 1)];
  for (const el of [exposure, left, right, split]) el.addEventListener('input', draw);
  viewer.addEventListener('mousemove', e => {
    if (e.buttons !== 1) return;
    const r = viewer.getBoundingClientRect();
    split.value = Math.round(100 * (e.clientX - r.left) / r.width);
    draw();
  });
  draw();
  document.body.dataset.ready = '1';
}
setup();
)";

}  // namespace

std::string base64(const std::string& bytes) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    size_t i = 0;
    for (; i + 2 < bytes.size(); i += 3) {
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | uint32_t(uint8_t(bytes[i + 1])) << 8 | uint8_t(bytes[i + 2]);
        out += t[v >> 18];
        out += t[(v >> 12) & 63];
        out += t[(v >> 6) & 63];
        out += t[v & 63];
    }
    if (i < bytes.size()) {
        const bool two = i + 1 < bytes.size();
        const uint32_t v = uint32_t(uint8_t(bytes[i])) << 16 | (two ? uint32_t(uint8_t(bytes[i + 1])) << 8 : 0);
        out += t[v >> 18];
        out += t[(v >> 12) & 63];
        out += two ? t[(v >> 6) & 63] : '=';
        out += '=';
    }
    return out;
}

Image false_colour(const std::vector<float>& values, int width, int height) {
    // Stops of a perceptually ordered dark-to-light map (close to "magma"), in sRGB 0..255.
    static const float stops[6][3] = {{0, 0, 4}, {59, 15, 112}, {140, 41, 129}, {222, 73, 104}, {254, 159, 109}, {252, 253, 191}};
    Image out(width, height);
    for (size_t i = 0; i < out.pixels.size() && i < values.size(); ++i) {
        const float t = std::clamp(std::isfinite(values[i]) ? values[i] : 1.0f, 0.0f, 1.0f) * 5;
        const int k = std::min(int(t), 4);
        const float f = t - float(k);
        Spectrum c;
        for (int ch = 0; ch < 3; ++ch)
            c[ch] = srgb_to_linear(((1 - f) * stops[k][ch] + f * stops[k + 1][ch]) / 255.0f);
        out.pixels[i] = c;
    }
    return out;
}

std::string html_report(const Report& r) {
    const int w = r.reference.width, h = r.reference.height;
    // Small renders are shown enlarged by a whole factor (pixelated), to about 512 pixels wide.
    const int zoom = std::max(1, 512 / std::max(w, 1));
    const int vw = w * zoom, vh = h * zoom;
    const int tw = std::max(w, std::min(vw, 320)), th = tw * h / std::max(w, 1);
    const int mid = int(std::find(std::begin(report_stops), std::end(report_stops), 0) - std::begin(report_stops));

    std::string images_js = "{";
    std::vector<std::pair<std::string, const Image*>> all{{"reference", &r.reference}};
    for (const ReportEntry& e : r.entries) all.push_back({e.name, &e.image});
    std::vector<std::string> default_uri;
    for (size_t i = 0; i < all.size(); ++i) {
        images_js += (i ? ",\n" : "\n") + js_string(all[i].first) + ": [";
        for (size_t k = 0; k < std::size(report_stops); ++k) {
            const std::string u = exposed_uri(r, *all[i].second, report_stops[k]);
            if (int(k) == mid) default_uri.push_back(u);
            images_js += (k ? "," : "") + js_string(u);
        }
        images_js += "]";
    }
    images_js += "}";

    std::string page = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>neumann compare: " +
                       escape(r.scene) + "</title>\n<style>" + style + "</style></head>\n<body>\n";
    page += "<h1>neumann compare: " + escape(r.scene) + "</h1>\n<p>";
    if (r.time_s > 0) page += fmt::format("Each integrator rendered for {} s of wall time. ", number(r.time_s));
    page += fmt::format("{}&times;{} pixels. Reference: {}.</p>\n", w, h, escape(r.reference_source));

    page += "<h2>Errors against the reference</h2>\n<table id=\"metrics\"><tr><th>image</th><th>made</th><th>spp</th><th>seconds</th>"
            "<th>relMSE</th><th>MAPE</th><th>FLIP</th></tr>\n";
    for (const ReportEntry& e : r.entries)
        page += fmt::format("<tr data-name=\"{}\"><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                            escape(e.name), escape(e.name), escape(e.source), e.spp > 0 ? std::to_string(e.spp) : "",
                            e.seconds > 0 ? number(e.seconds) : "", number(e.rel_mse), number(e.mape), number(e.flip));
    page += "</table>\n<p style=\"font-size:13px\">relMSE: mean over pixels and channels of (x &minus; ref)&sup2; / (ref&sup2; + 0.01); "
            "MAPE: mean of |x &minus; ref| / (|ref| + 0.01), both on linear radiance. FLIP: the LDR FLIP difference of the "
            "tone-mapped images (0 equal, 1 most different), for an observer at 67 pixels per degree.</p>\n";
    for (const ReportEntry& e : r.entries)
        if (!e.warning.empty()) page += "<p class=\"warn\">" + escape(e.name) + ": " + escape(e.warning) + "</p>\n";

    page += "<h2>Convergence</h2>\n<p style=\"font-size:13px\">relMSE against the reference after every pass, against "
            "seconds of rendering (log-log).</p>\n" +
            svg_plot(r) + "\n";
    page += "<h2>Compare</h2>\n<div class=\"controls\"><label>left <select id=\"left-select\"></select></label>"
            "<label>right <select id=\"right-select\"></select></label>"
            "<label>split <input type=\"range\" id=\"split\" min=\"0\" max=\"100\" value=\"50\"></label>";
    page += fmt::format("<label>exposure <input type=\"range\" id=\"exposure\" min=\"0\" max=\"{}\" value=\"{}\"> <span "
                        "id=\"exposure-label\">0 stops</span></label></div>\n",
                        std::size(report_stops) - 1, mid);
    const std::string right_uri = default_uri.size() > 1 ? default_uri[1] : default_uri[0];
    page += fmt::format("<div class=\"viewer\" id=\"viewer\"><img id=\"left\" alt=\"left\" width=\"{0}\" height=\"{1}\" src=\"{2}\">"
                        "<div id=\"rightwrap\" style=\"clip-path: inset(0 0 0 50%)\"><img id=\"right\" alt=\"right\" width=\"{0}\" "
                        "height=\"{1}\" src=\"{3}\"></div><div id=\"divider\" style=\"left: 50%\"></div></div>\n",
                        vw, vh, default_uri[0], right_uri);

    page += "<h2>Images</h2>\n<div class=\"grid\">\n";
    for (size_t i = 0; i < all.size(); ++i) {
        std::string caption = "<b>" + escape(all[i].first) + "</b>";
        if (i > 0) {
            const ReportEntry& e = r.entries[i - 1];
            caption += "<br>" + escape(e.source) + (e.spp > 0 ? fmt::format(", {} spp", e.spp) : "") +
                       "<br>relMSE " + number(e.rel_mse);
        } else {
            caption += "<br>" + escape(r.reference_source);
        }
        page += fmt::format("<figure><img class=\"exposed\" data-name=\"{}\" alt=\"{}\" width=\"{}\" height=\"{}\" src=\"{}\">"
                            "<figcaption>{}</figcaption></figure>\n",
                            escape(all[i].first), escape(all[i].first), tw, th, default_uri[i], caption);
    }
    page += "</div>\n";

    page += "<h2>Relative error</h2>\n<p style=\"font-size:13px\">Per pixel, the relative RMS error over the channels, "
            "&radic;(mean of (x &minus; ref)&sup2; / (ref&sup2; + 0.01)), on a log scale: <span class=\"legend\"></span> "
            "from 0.001 (black) to 1 and above (pale yellow).</p>\n<div class=\"grid\">\n";
    for (const ReportEntry& e : r.entries) {
        std::vector<float> m = rel_mse_map(e.image, r.reference);
        for (float& v : m) v = (std::log10(std::max(std::sqrt(v), 1e-3f)) + 3) / 3;
        page += fmt::format("<figure><img class=\"error\" alt=\"relative error of {0}\" width=\"{1}\" height=\"{2}\" src=\"{3}\">"
                            "<figcaption>{0}</figcaption></figure>\n",
                            escape(e.name), tw, th, png_uri(false_colour(m, w, h)));
    }
    page += "</div>\n<h2>FLIP</h2>\n<p style=\"font-size:13px\">The FLIP error of the tone-mapped images per pixel: "
            "<span class=\"legend\"></span> from 0 (black) to 1 (pale yellow).</p>\n<div class=\"grid\">\n";
    const Image ref_display = tonemap(r.reference, r.exposure, r.tonemap);
    for (const ReportEntry& e : r.entries)
        page += fmt::format("<figure><img class=\"flip\" alt=\"FLIP of {0}\" width=\"{1}\" height=\"{2}\" src=\"{3}\">"
                            "<figcaption>{0}: {4}</figcaption></figure>\n",
                            escape(e.name), tw, th,
                            png_uri(false_colour(flip_map(tonemap(e.image, r.exposure, r.tonemap), ref_display), w, h)),
                            number(e.flip));
    page += "</div>\n";
    page += "<script>\nconst REPORT = {stops: [";
    for (size_t k = 0; k < std::size(report_stops); ++k) page += (k ? "," : "") + std::to_string(report_stops[k]);
    page += "], images: " + images_js + "};\n" + script + "</script>\n</body></html>\n";
    return page;
}

}  // namespace neumann
