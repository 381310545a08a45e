// Radiance RGBE (.hdr) after Ward, "Real Pixels" (Graphics Gems II, 1991) and the Radiance file
// format notes: a text header, a resolution line, then scanlines that are flat, old-style
// run-length or new-style per-channel run-length encoded. Decoding uses Ward's (m + 0.5) * 2^(e-136), keeping m = 0 at zero.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include "film/io/image_codecs.h"

namespace neumann::detail {

namespace {

struct Rgbe {
    uint8_t r, g, b, e;
};

uint8_t& channel(Rgbe& p, int ch) { return ch == 0 ? p.r : ch == 1 ? p.g : ch == 2 ? p.b : p.e; }

Spectrum rgbe_to_rgb(Rgbe p) {
    if (p.e == 0) return {};
    // Ward's +0.5 puts each value mid-bin; a zero mantissa stays zero so pure colours stay pure.
    const float f = std::ldexp(1.0f, int(p.e) - (128 + 8));
    auto dec = [f](uint8_t m) { return m == 0 ? 0.0f : (float(m) + 0.5f) * f; };
    return {dec(p.r), dec(p.g), dec(p.b)};
}

Rgbe rgb_to_rgbe(Spectrum c) {
    // RGBE stores no negatives and no NaN; clamp those to zero, huge values to the largest exponent.
    auto clean = [](float v) { return std::isfinite(v) ? std::max(v, 0.0f) : (v > 0 ? 1e38f : 0.0f); };
    const float r = clean(c.r), g = clean(c.g), b = clean(c.b);
    const float v = std::max(r, std::max(g, b));
    if (v < 1e-32f) return {0, 0, 0, 0};
    int e;
    const float d = std::frexp(v, &e) * 256.0f / v;
    return {uint8_t(std::min(255.0f, r * d)), uint8_t(std::min(255.0f, g * d)), uint8_t(std::min(255.0f, b * d)),
            uint8_t(std::clamp(e + 128, 1, 255))};
}

class Cursor {
  public:
    explicit Cursor(std::string_view s) : s_(s) {}
    bool get(uint8_t& b) {
        if (pos_ >= s_.size()) return false;
        b = static_cast<uint8_t>(s_[pos_++]);
        return true;
    }
    bool get(uint8_t* out, size_t n) {
        if (s_.size() - pos_ < n) return false;
        std::memcpy(out, s_.data() + pos_, n);
        pos_ += n;
        return true;
    }
    // One header line without its newline; false at end of data.
    bool line(std::string_view& out) {
        if (pos_ >= s_.size()) return false;
        const size_t nl = s_.find('\n', pos_);
        const size_t e = nl == std::string_view::npos ? s_.size() : nl;
        out = s_.substr(pos_, e - pos_);
        pos_ = nl == std::string_view::npos ? s_.size() : nl + 1;
        if (!out.empty() && out.back() == '\r') out.remove_suffix(1);
        return true;
    }
    size_t remaining() const { return s_.size() - pos_; }

  private:
    std::string_view s_;
    size_t pos_ = 0;
};

// Old-style scanline: flat pixels, where (1, 1, 1, n) repeats the previous pixel n << shift times.
bool read_old_scanline(Cursor& c, Rgbe* row, int width, int x, std::string& error) {
    int shift = 0;
    while (x < width) {
        uint8_t p[4];
        if (!c.get(p, 4)) { error = "truncated RGBE data"; return false; }
        if (p[0] == 1 && p[1] == 1 && p[2] == 1) {
            if (x == 0 || shift > 16) { error = "corrupt RGBE run-length data"; return false; }
            const int64_t count = int64_t(p[3]) << shift;
            if (x + count > width) { error = "corrupt RGBE run-length data (run past the end of a scanline)"; return false; }
            for (int64_t i = 0; i < count; ++i, ++x) row[x] = row[x - 1];
            shift += 8;
        } else {
            row[x++] = {p[0], p[1], p[2], p[3]};
            shift = 0;
        }
    }
    return true;
}

bool read_scanline(Cursor& c, Rgbe* row, int width, std::string& error) {
    if (width < 8 || width > 0x7fff) return read_old_scanline(c, row, width, 0, error);
    uint8_t h[4];
    if (!c.get(h, 4)) { error = "truncated RGBE data"; return false; }
    if (h[0] != 2 || h[1] != 2 || (h[2] & 0x80)) {
        // Not new-style: these four bytes are the first pixel of an old-style scanline.
        row[0] = {h[0], h[1], h[2], h[3]};
        if (h[0] == 1 && h[1] == 1 && h[2] == 1) { error = "corrupt RGBE run-length data"; return false; }
        return read_old_scanline(c, row, width, 1, error);
    }
    if (((int(h[2]) << 8) | h[3]) != width) { error = "corrupt RGBE scanline (length does not match the image width)"; return false; }
    for (int ch = 0; ch < 4; ++ch) {
        int x = 0;
        while (x < width) {
            uint8_t n;
            if (!c.get(n)) { error = "truncated RGBE data"; return false; }
            if (n > 128) {
                const int count = n - 128;
                uint8_t v;
                if (x + count > width) { error = "corrupt RGBE scanline (run past the end)"; return false; }
                if (!c.get(v)) { error = "truncated RGBE data"; return false; }
                for (int i = 0; i < count; ++i) channel(row[x + i], ch) = v;
                x += count;
            } else {
                if (n == 0 || x + n > width) { error = "corrupt RGBE scanline (bad literal length)"; return false; }
                for (int i = 0; i < n; ++i) {
                    uint8_t v;
                    if (!c.get(v)) { error = "truncated RGBE data"; return false; }
                    channel(row[x + i], ch) = v;
                }
                x += n;
            }
        }
    }
    return true;
}

// Appends one channel of a scanline with new-style run-length encoding: runs of 4 or more equal
// bytes become (128 + n, value); everything else goes out as literal packets of up to 128 bytes.
void encode_channel(const uint8_t* v, int width, std::string& out) {
    auto run_at = [&](int x) {
        int n = 1;
        while (x + n < width && n < 127 && v[x + n] == v[x]) ++n;
        return n;
    };
    int x = 0;
    while (x < width) {
        const int run = run_at(x);
        if (run >= 4) {
            out += char(128 + run);
            out += char(v[x]);
            x += run;
            continue;
        }
        const int start = x;
        while (x < width && x - start < 128 && run_at(x) < 4) ++x;
        out += char(x - start);
        out.append(reinterpret_cast<const char*>(v + start), size_t(x - start));
    }
}

}  // namespace

std::optional<Image> decode_rgbe(std::string_view s, std::string& error) {
    Cursor c(s);
    std::string_view line;
    if (!c.line(line) || line.substr(0, 2) != "#?") {
        error = "not a Radiance HDR file (expected '#?RADIANCE' on the first line)";
        return std::nullopt;
    }
    for (;;) {
        if (!c.line(line)) { error = "truncated Radiance header (no blank line before the resolution)"; return std::nullopt; }
        if (line.empty()) break;
        if (line.substr(0, 7) == "FORMAT=" && line != "FORMAT=32-bit_rle_rgbe") {
            error = "unsupported Radiance pixel format '" + std::string(line.substr(7)) + "' (only 32-bit_rle_rgbe)";
            return std::nullopt;
        }
        // EXPOSURE and other variables are informational; pixel values are taken as they are.
    }
    if (!c.line(line)) { error = "truncated Radiance header (no resolution line)"; return std::nullopt; }
    // "-Y h +X w" is the standard top-down orientation; "+Y h +X w" stores rows bottom-up.
    bool bottom_up;
    if (line.substr(0, 3) == "-Y ") bottom_up = false;
    else if (line.substr(0, 3) == "+Y ") bottom_up = true;
    else { error = "unsupported Radiance orientation '" + std::string(line) + "' (expected '-Y h +X w')"; return std::nullopt; }
    const size_t xpos = line.find(" +X ");
    int64_t h = 0, w = 0;
    bool ok = xpos != std::string_view::npos;
    if (ok) {
        auto [e1, ec1] = std::from_chars(line.data() + 3, line.data() + xpos, h);
        auto [e2, ec2] = std::from_chars(line.data() + xpos + 4, line.data() + line.size(), w);
        ok = ec1 == std::errc() && e1 == line.data() + xpos && ec2 == std::errc() && e2 == line.data() + line.size();
    }
    if (!ok || w <= 0 || h <= 0 || w > (1 << 20) || h > (1 << 20)) {
        error = "invalid Radiance resolution line '" + std::string(line) + "'";
        return std::nullopt;
    }
    // Run-length data can compress a lot, but not without bound: refuse sizes the remaining bytes
    // could not plausibly describe instead of allocating for them.
    const uint64_t pixels = uint64_t(w) * uint64_t(h);
    if (pixels > (uint64_t(1) << 28) || pixels > std::max<uint64_t>(1 << 16, 256 * uint64_t(c.remaining()))) {
        error = "Radiance image of " + std::to_string(w) + "x" + std::to_string(h) + " pixels does not fit the " +
                std::to_string(c.remaining()) + " bytes of data";
        return std::nullopt;
    }
    Image img(static_cast<int>(w), static_cast<int>(h));
    std::vector<Rgbe> row(static_cast<size_t>(w));
    for (int64_t r = 0; r < h; ++r) {
        if (!read_scanline(c, row.data(), int(w), error)) {
            error += " in scanline " + std::to_string(r) + " of " + std::to_string(h);
            return std::nullopt;
        }
        const int y = int(bottom_up ? h - 1 - r : r);
        for (int64_t x = 0; x < w; ++x) img.at(int(x), y) = rgbe_to_rgb(row[size_t(x)]);
    }
    return img;
}

bool encode_rgbe(const Image& img, std::string& out, std::string& error) {
    out = "#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y " + std::to_string(img.height) + " +X " + std::to_string(img.width) + "\n";
    const int w = img.width;
    std::vector<uint8_t> planes(size_t(w) * 4);
    for (int y = 0; y < img.height; ++y) {
        for (int x = 0; x < w; ++x) {
            const Rgbe p = rgb_to_rgbe(img.at(x, y));
            planes[size_t(x)] = p.r;
            planes[size_t(w + x)] = p.g;
            planes[size_t(2 * w + x)] = p.b;
            planes[size_t(3 * w + x)] = p.e;
        }
        if (w < 8 || w > 0x7fff) {
            // Too narrow or too wide for new-style run-length encoding: write flat pixels.
            for (int x = 0; x < w; ++x)
                for (int ch = 0; ch < 4; ++ch) out += char(planes[size_t(ch * w + x)]);
            continue;
        }
        out += char(2);
        out += char(2);
        out += char(w >> 8);
        out += char(w & 0xFF);
        for (int ch = 0; ch < 4; ++ch) encode_channel(planes.data() + size_t(ch) * size_t(w), w, out);
    }
    return true;
}

}  // namespace neumann::detail
