// Image readers and writers: round trips per format (with orientation checks against the raw
// file layout), the sRGB curves, the shipped HDR maps, and clean failures.
#include <gtest/gtest.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>
#include "film/io/image_io.h"
#include "lights/rgbe_reader.h"
#include "math/rng.h"
#include "core/read_file.h"
#include "test_paths.h"
#include "tga_rgba.h"

using namespace neumann;

namespace {

// A non-square test image: a smooth ramp, constant rows (long RLE runs), noise, and a marked
// top-left pixel so flips and transposes show.
Image test_image(int w, int h, float scale, bool allow_negative, uint64_t seed) {
    Image img(w, h);
    Pcg32 rng = Pcg32::stream(seed, 0, 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Spectrum c;
            if (y % 3 == 1) c = Spectrum(0.25f * scale);
            else if (y % 3 == 0) c = Spectrum(scale * float(x) / float(w), scale * float(y) / float(h), 0.5f * scale);
            else c = Spectrum{rng.next_float(), rng.next_float(), rng.next_float()} * scale;
            if (allow_negative && (x + y) % 7 == 0) c.g = -c.g;
            img.at(x, y) = c;
        }
    img.at(0, 0) = Spectrum(scale, 0, 0);
    return img;
}

std::optional<Image> read_ok(const std::string& path, bool raw = false) {
    Diagnostics d;
    auto img = raw ? read_image_raw_ldr(path, d) : read_image(path, d);
    EXPECT_TRUE(img.has_value()) << d.to_string();
    return img;
}

std::string read_bytes(const std::string& path) {
    std::string err;
    auto b = read_whole_file(path, err);
    EXPECT_TRUE(b) << err;
    return b ? *b : std::string();
}

std::string read_error(const std::string& path) {
    Diagnostics d;
    EXPECT_FALSE(read_image(path, d));
    return d.to_string();
}

}  // namespace

TEST(Srgb, KnownValuesAndInverse) {
    // Reference numbers from the IEC 61966-2-1 formulas evaluated in double precision.
    EXPECT_NEAR(srgb_to_linear(0.5f), 0.2140411f, 1e-6f);
    EXPECT_NEAR(srgb_to_linear(0.04045f), 0.0031308f, 1e-7f);
    EXPECT_NEAR(linear_to_srgb(0.18f), 0.4613561f, 1e-6f);
    EXPECT_EQ(srgb_to_linear(0.0f), 0.0f);
    EXPECT_NEAR(srgb_to_linear(1.0f), 1.0f, 1e-6f);
    for (int i = 0; i <= 1000; ++i) {
        const float v = float(i) / 1000.0f;
        EXPECT_NEAR(linear_to_srgb(srgb_to_linear(v)), v, 2e-6f) << v;
    }
}

TEST(ImageIo, ExrFloatRoundTripIsExact) {
    test::ScratchDir dir("img_exr");
    Image img = test_image(37, 11, 1000.0f, true, 1);
    img.at(3, 4) = Spectrum(1e-30f, 3e30f, -7.5f);
    std::string err;
    ASSERT_TRUE(write_image(dir.file("a.exr"), img, err)) << err;
    auto back = read_ok(dir.file("a.exr"));
    ASSERT_TRUE(back);
    ASSERT_EQ(back->width, 37);
    ASSERT_EQ(back->height, 11);
    for (size_t i = 0; i < img.pixels.size(); ++i) ASSERT_EQ(back->pixels[i], img.pixels[i]) << i;
}

TEST(ImageIo, ExrHalfRoundTripWithinHalfPrecision) {
    test::ScratchDir dir("img_exrh");
    const Image img = test_image(20, 9, 100.0f, true, 2);
    std::string err;
    ASSERT_TRUE(write_image(dir.file("a.EXR"), img, err, {.exr_half = true})) << err;
    auto back = read_ok(dir.file("a.EXR"));
    ASSERT_TRUE(back);
    ASSERT_EQ(back->width, 20);
    int inexact = 0;
    for (size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const float a = img.pixels[i][c], b = back->pixels[i][c];
            EXPECT_NEAR(b, a, std::fabs(a) * (1.0f / 2048.0f) + 1e-7f) << i;
            inexact += a != b;
        }
    EXPECT_GT(inexact, 0);  // it really was stored as half
    // Smaller than the float file.
    ASSERT_TRUE(write_image(dir.file("f.exr"), img, err)) << err;
    EXPECT_LT(std::filesystem::file_size(dir.file("a.EXR")), std::filesystem::file_size(dir.file("f.exr")));
}

TEST(ImageIo, PfmRoundTripIsExactAndStoresRowsBottomUp) {
    test::ScratchDir dir("img_pfm");
    const Image img = test_image(13, 6, 5.0f, true, 3);
    std::string err;
    ASSERT_TRUE(write_image(dir.file("a.pfm"), img, err)) << err;
    auto back = read_ok(dir.file("a.pfm"));
    ASSERT_TRUE(back);
    ASSERT_EQ(back->width, 13);
    ASSERT_EQ(back->height, 6);
    for (size_t i = 0; i < img.pixels.size(); ++i) ASSERT_EQ(back->pixels[i], img.pixels[i]) << i;
    // Raw layout: header "PF\n13 6\n-1.0\n", then the BOTTOM row first, little endian.
    const std::string bytes = read_bytes(dir.file("a.pfm"));
    const std::string header = "PF\n13 6\n-1.0\n";
    ASSERT_EQ(bytes.substr(0, header.size()), header);
    ASSERT_EQ(bytes.size(), header.size() + 13 * 6 * 12);
    float first[3];
    std::memcpy(first, bytes.data() + header.size(), 12);
    EXPECT_EQ(Spectrum(first[0], first[1], first[2]), img.at(0, 5));
}

TEST(ImageIo, PfmReaderHandlesGreyAndBigEndian) {
    test::ScratchDir dir("img_pfm2");
    // 2x1 grey, big endian (scale > 0): values 1.5 (left) and -2 (right).
    std::string s = "Pf\n2 1\n1.0\n";
    for (float v : {1.5f, -2.0f}) {
        uint32_t u;
        std::memcpy(&u, &v, 4);
        for (int k = 3; k >= 0; --k) s += char((u >> (8 * k)) & 0xFF);
    }
    dir.write("g.pfm", s);
    auto img = read_ok(dir.file("g.pfm"));
    ASSERT_TRUE(img);
    EXPECT_EQ(img->at(0, 0), Spectrum(1.5f));
    EXPECT_EQ(img->at(1, 0), Spectrum(-2.0f));
}

TEST(ImageIo, HdrRoundTripWithinRgbePrecision) {
    test::ScratchDir dir("img_hdr");
    // Wide enough for new-style run-length scanlines, and a 5-wide image for flat scanlines.
    for (int w : {61, 5}) {
        Image img = test_image(w, 7, 300.0f, false, 4);
        img.at(1, 1) = Spectrum(0);
        std::string err;
        ASSERT_TRUE(write_image(dir.file("a.hdr"), img, err)) << err;
        auto back = read_ok(dir.file("a.hdr"));
        ASSERT_TRUE(back);
        ASSERT_EQ(back->width, w);
        ASSERT_EQ(back->height, 7);
        for (size_t i = 0; i < img.pixels.size(); ++i) {
            const float m = img.pixels[i].max_component();
            for (int c = 0; c < 3; ++c)  // RGBE keeps 8 bits of mantissa relative to the largest channel
                EXPECT_NEAR(back->pixels[i][c], img.pixels[i][c], m / 256.0f + 1e-30f) << "w " << w << " px " << i;
        }
        EXPECT_EQ(back->at(1, 1), Spectrum(0));
        EXPECT_GT(back->at(0, 0).r, 0.99f * 300.0f);  // top-left stays top-left
        EXPECT_EQ(back->at(0, 0).g, 0.0f);
    }
    // Negative and NaN values cannot be stored: written as zero, never as garbage.
    Image odd(8, 1, Spectrum(1.0f));
    odd.at(2, 0) = Spectrum(-1.0f, std::nanf(""), 2.0f);
    std::string err;
    ASSERT_TRUE(write_image(dir.file("b.hdr"), odd, err)) << err;
    auto back = read_ok(dir.file("b.hdr"));
    ASSERT_TRUE(back);
    EXPECT_EQ(back->at(2, 0).r, 0.0f);
    EXPECT_EQ(back->at(2, 0).g, 0.0f);
    EXPECT_NEAR(back->at(2, 0).b, 2.0f, 2.0f / 256.0f);
}

TEST(ImageIo, HdrRunLengthCompressesConstantRows) {
    test::ScratchDir dir("img_hdr_rle");
    std::string err;
    ASSERT_TRUE(write_image(dir.file("c.hdr"), Image(1000, 10, Spectrum(0.5f, 1.0f, 2.0f)), err)) << err;
    // 10 rows * (4 header bytes + 4 channels * 8 runs * 2 bytes) plus the text header.
    EXPECT_LT(std::filesystem::file_size(dir.file("c.hdr")), 10u * (4 + 4 * 8 * 2) + 100u)
        << read_bytes(dir.file("c.hdr")).substr(0, 120);
    auto back = read_ok(dir.file("c.hdr"));
    ASSERT_TRUE(back);
    for (const Spectrum& p : back->pixels) ASSERT_NEAR(p.g, 1.0f, 2.0f / 256.0f);  // half a bin of the max (2)
}

TEST(ImageIo, PngRoundTripAppliesTheSrgbCurve) {
    test::ScratchDir dir("img_png");
    Image img = test_image(23, 8, 1.0f, false, 5);
    img.at(5, 5) = Spectrum(2.0f, -1.0f, std::nanf(""));  // clamped to 1, 0, 0
    img.at(6, 5) = Spectrum(0.2158605f);                   // sRGB 128/255, by the IEC formula
    std::string err;
    ASSERT_TRUE(write_image(dir.file("a.png"), img, err)) << err;
    auto lin = read_ok(dir.file("a.png"));
    auto raw = read_ok(dir.file("a.png"), true);
    ASSERT_TRUE(lin && raw);
    ASSERT_EQ(lin->width, 23);
    ASSERT_EQ(lin->height, 8);
    for (size_t i = 0; i < img.pixels.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const float v = img.pixels[i][c];
            const float expected = std::isnan(v) ? 0.0f : linear_to_srgb(std::clamp(v, 0.0f, 1.0f));
            // Raw read: the 8-bit code value / 255, within half a code of the encoded value.
            ASSERT_NEAR(raw->pixels[i][c], expected, 0.5f / 255.0f + 1e-6f) << i;
            ASSERT_NEAR(lin->pixels[i][c], srgb_to_linear(raw->pixels[i][c]), 1e-6f);
        }
    EXPECT_EQ(raw->at(6, 5).r, 128.0f / 255.0f);
    EXPECT_EQ(raw->at(5, 5), Spectrum(1.0f, 0.0f, 0.0f));
}

TEST(ImageIo, ShippedEnvironmentMapsMatchTheirDocumentedStatistics) {
    struct Case { const char* file; double max, mean; };
    for (const Case& c : {Case{"studio_small_03_1k.hdr", 3568, 1.88}, Case{"venice_sunset_1k.hdr", 6496, 0.465}}) {
        const std::string p = test::shared_scenes_dir() + "/hdri/" + c.file;
        NEU_REQUIRE_FILE(p);
        auto img = read_ok(p);
        ASSERT_TRUE(img);
        EXPECT_EQ(img->width, 1024);
        EXPECT_EQ(img->height, 512);
        double mx = 0, sum = 0;
        for (const Spectrum& s : img->pixels) {
            mx = std::max<double>(mx, s.max_component());
            sum += double(s.r) + s.g + s.b;
        }
        const double mean = sum / (3.0 * double(img->pixels.size()));
        EXPECT_NEAR(mx, c.max, c.max * 0.01) << c.file;
        EXPECT_NEAR(mean, c.mean, c.mean * 0.01) << c.file;
    }
}

// ---- orientation and channel order against independent decoders ----

namespace {

// Pixels where a and b differ (different sizes: all of them).
size_t pixel_mismatches(const Image& a, const Image& b) {
    if (a.width != b.width || a.height != b.height) return std::max(a.pixels.size(), b.pixels.size()) + 1;
    size_t n = 0;
    for (size_t i = 0; i < a.pixels.size(); ++i) n += !(a.pixels[i] == b.pixels[i]);
    return n;
}

Image flipped_vertically(const Image& img) {
    Image out(img.width, img.height);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) out.at(x, y) = img.at(x, img.height - 1 - y);
    return out;
}

Image flipped_horizontally(const Image& img) {
    Image out(img.width, img.height);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) out.at(x, y) = img.at(img.width - 1 - x, y);
    return out;
}

Image red_blue_swapped(Image img) {
    for (Spectrum& s : img.pixels) std::swap(s.r, s.b);
    return img;
}

uint32_t big_endian32(const std::string& b, size_t at) {
    return uint32_t(uint8_t(b[at])) << 24 | uint32_t(uint8_t(b[at + 1])) << 16 | uint32_t(uint8_t(b[at + 2])) << 8 |
           uint32_t(uint8_t(b[at + 3]));
}

// A PNG written byte by byte: signature, IHDR, one IDAT holding a zlib stream of a single stored
// (uncompressed) deflate block, IEND. rows: one string of samples per row, without filter bytes.
std::string handmade_png(uint32_t w, uint32_t h, uint8_t bit_depth, uint8_t colour_type, const std::vector<std::string>& rows) {
    auto crc32 = [](const std::string& s) {
        uint32_t c = 0xFFFFFFFFu;
        for (unsigned char ch : s) {
            c ^= ch;
            for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
        }
        return c ^ 0xFFFFFFFFu;
    };
    auto be32 = [](uint32_t v) { return std::string{char(v >> 24), char(v >> 16), char(v >> 8), char(v)}; };
    auto chunk = [&](const std::string& type, const std::string& data) {
        return be32(uint32_t(data.size())) + type + data + be32(crc32(type + data));
    };
    std::string raw;
    for (const std::string& r : rows) raw += '\0' + r;  // filter type 0 (None) on every row
    uint32_t a = 1, b = 0;                              // Adler-32 of the uncompressed data
    for (unsigned char ch : raw) a = (a + ch) % 65521, b = (b + a) % 65521;
    const uint16_t len = uint16_t(raw.size());
    std::string z = {char(0x78), char(0x01), char(0x01), char(len & 0xFF), char(len >> 8), char(~len & 0xFF), char((~len >> 8) & 0xFF)};
    z += raw + be32(b << 16 | a);
    const std::string ihdr = be32(w) + be32(h) + std::string{char(bit_depth), char(colour_type), 0, 0, 0};
    return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", z) + chunk("IEND", "");
}

// The hand-made 3 x 2 picture: top row red, green, grey 0x40; bottom row white, black, blue.
const uint8_t quadrant_rgb[2][3][3] = {{{255, 0, 0}, {0, 255, 0}, {64, 64, 64}}, {{255, 255, 255}, {0, 0, 0}, {0, 0, 255}}};

Image quadrant_expected(float scale) {
    Image img(3, 2);
    for (int y = 0; y < 2; ++y)
        for (int x = 0; x < 3; ++x)
            img.at(x, y) = Spectrum(quadrant_rgb[y][x][0] / scale, quadrant_rgb[y][x][1] / scale, quadrant_rgb[y][x][2] / scale);
    return img;
}

}  // namespace

TEST(ImageOrientation, HdrReaderMatchesTheIndependentRgbeDecoderPixelForPixel) {
    // lights/rgbe_reader.h is a separate RGBE decoder written for the tests from Ward's format
    // description; both read mantissas at their bucket centre and (our reader's choice, so pure
    // colours stay pure; Radiance reads half a bucket there) a zero mantissa as 0: identical pixels.
    for (const char* file : {"studio_small_03_1k.hdr", "venice_sunset_1k.hdr"}) {
        const std::string p = test::shared_scenes_dir() + "/hdri/" + file;
        NEU_REQUIRE_FILE(p);
        auto ours = read_ok(p);
        std::optional<Image> ref = test::read_rgbe(p, /*zero_mantissa_is_zero=*/true);
        ASSERT_TRUE(ours && ref) << file;
        EXPECT_EQ(pixel_mismatches(*ours, *ref), 0u) << file;
        // Negative controls: a flipped or channel-swapped reading is rejected by the same count
        // (max and mean, which the statistics test checks, do not see these).
        EXPECT_GT(pixel_mismatches(flipped_vertically(*ours), *ref), ours->pixels.size() / 2) << file;
        EXPECT_GT(pixel_mismatches(flipped_horizontally(*ours), *ref), ours->pixels.size() / 2) << file;
        EXPECT_GT(pixel_mismatches(red_blue_swapped(*ours), *ref), ours->pixels.size() / 2) << file;
    }
}

TEST(ImageOrientation, HandMadePngsDecodeWithTheirPixelsInPlace) {
    test::ScratchDir dir("img_orient");
    struct Case { const char* name; uint8_t depth, type; int channels; float scale; };
    for (const Case& c : {Case{"rgb8.png", 8, 2, 3, 255.0f}, Case{"rgba8.png", 8, 6, 4, 255.0f}, Case{"rgb16.png", 16, 2, 3, 65535.0f}}) {
        std::vector<std::string> rows;
        for (int y = 0; y < 2; ++y) {
            std::string r;
            for (int x = 0; x < 3; ++x) {
                for (int ch = 0; ch < c.channels; ++ch) {
                    const uint8_t v = ch < 3 ? quadrant_rgb[y][x][ch] : uint8_t(40 * x + 7);  // alpha is dropped
                    r += char(v);
                    if (c.depth == 16) r += char(v);  // 0xvvvv = v * 257, so v/255 again
                }
            }
            rows.push_back(r);
        }
        dir.write(c.name, handmade_png(3, 2, c.depth, c.type, rows));
        auto img = read_ok(dir.file(c.name), true);
        ASSERT_TRUE(img) << c.name;
        const Image want = quadrant_expected(255.0f);
        size_t bad = 0;
        for (size_t i = 0; i < want.pixels.size(); ++i)
            for (int ch = 0; ch < 3; ++ch) bad += std::fabs(img->pixels[i][ch] - want.pixels[i][ch]) > 1e-6f;
        EXPECT_EQ(bad, 0u) << c.name;
        EXPECT_EQ(img->at(0, 0), Spectrum(1, 0, 0)) << c.name;  // top-left red
        EXPECT_EQ(img->at(2, 1), Spectrum(0, 0, 1)) << c.name;  // bottom-right blue
        // The same comparison rejects a flipped or channel-swapped decode.
        for (const Image& wrong : {flipped_vertically(*img), flipped_horizontally(*img), red_blue_swapped(*img)}) {
            size_t off = 0;
            for (size_t i = 0; i < want.pixels.size(); ++i)
                for (int ch = 0; ch < 3; ++ch) off += std::fabs(wrong.pixels[i][ch] - want.pixels[i][ch]) > 1e-6f;
            EXPECT_GE(off, 4u) << c.name;
        }
    }
}

TEST(ImageOrientation, JpegAndPngSizesAreThoseOfTheirHeaders) {
    // Width and height parsed here from the files: PNG IHDR, JPEG start-of-frame marker.
    auto header_size = [](const std::string& b) -> std::pair<int, int> {
        if (b.size() > 24 && b.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0) return {int(big_endian32(b, 16)), int(big_endian32(b, 20))};
        for (size_t i = 2; i + 9 < b.size();) {  // JPEG: walk the marker segments up to SOF0..SOF15
            if (uint8_t(b[i]) != 0xFF) return {-1, -1};
            const uint8_t m = uint8_t(b[i + 1]);
            if (m == 0xFF) { ++i; continue; }
            const size_t len = size_t(uint8_t(b[i + 2])) << 8 | uint8_t(b[i + 3]);
            if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC)
                return {int(uint8_t(b[i + 7])) << 8 | uint8_t(b[i + 8]), int(uint8_t(b[i + 5])) << 8 | uint8_t(b[i + 6])};
            i += 2 + len;
        }
        return {-1, -1};
    };
    test::ScratchDir dir("img_sizes");
    std::vector<std::string> files;
    dir.write("tall.png", handmade_png(1, 3, 8, 0, {"\x10", "\x20", "\x30"}));
    files.push_back(dir.file("tall.png"));
    const std::string sponza = test::shared_scenes_dir() + "/sponza";
    NEU_REQUIRE_FILE(sponza + "/00_skap.jpg");
    for (const auto& e : std::filesystem::directory_iterator(sponza))
        if (e.path().extension() == ".jpg") files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    EXPECT_EQ(files.size(), 21u);  // the 20 textures of shared/scenes/README.md and tall.png
    size_t non_square = 0;
    for (const std::string& f : files) {
        const auto [w, h] = header_size(read_bytes(f));
        ASSERT_GT(w, 0) << f;
        auto img = read_ok(f);
        ASSERT_TRUE(img) << f;
        EXPECT_EQ(img->width, w) << f;
        EXPECT_EQ(img->height, h) << f;
        non_square += w != h;
    }
    EXPECT_GT(non_square, 0u);  // a transposed reading would show
}

TEST(ImageIo, ReadsTheSponzaJpegTextures) {
    const std::string p = test::shared_scenes_dir() + "/sponza/00_skap.jpg";
    NEU_REQUIRE_FILE(p);
    auto img = read_ok(p);
    ASSERT_TRUE(img);
    EXPECT_GT(img->width, 0);
    EXPECT_GT(img->height, 0);
    for (const Spectrum& s : img->pixels) ASSERT_TRUE(s.r >= 0 && s.r <= 1 && s.g >= 0 && s.g <= 1 && s.b >= 0 && s.b <= 1);
}

// ---- failures ----

TEST(ImageIoErrors, MissingAndUnsupportedFiles) {
    test::ScratchDir dir("img_err");
    EXPECT_EQ(read_error(dir.file("none.exr")),
              dir.file("none.exr") + ": error: cannot open '" + dir.file("none.exr") + "': No such file or directory\n");
    dir.write("a.gif", "GIF89a");
    EXPECT_EQ(read_error(dir.file("a.gif")), dir.file("a.gif") +
              ": error: unsupported image format '.gif' (supported: .exr, .pfm, .hdr, .png, .jpg, .jpeg, .bmp, .tga)\n");
}

TEST(ImageIoErrors, GoldenMessagesForCorruptFiles) {
    test::ScratchDir dir("img_corrupt");
    const std::string prefix = ": error: cannot read image '";
    dir.write("t.pfm", "PF\n2 3\n-1.0\n" + std::string(10, '\0'));
    EXPECT_EQ(read_error(dir.file("t.pfm")), dir.file("t.pfm") + prefix + dir.file("t.pfm") +
              "': truncated PFM: expected 72 bytes of pixels, found 10\n");
    dir.write("m.pfm", "P6\n2 3\n255\n");
    EXPECT_EQ(read_error(dir.file("m.pfm")), dir.file("m.pfm") + prefix + dir.file("m.pfm") +
              "': not a PFM file (expected 'PF' or 'Pf' at the start)\n");
    dir.write("n.hdr", "#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n");
    EXPECT_EQ(read_error(dir.file("n.hdr")), dir.file("n.hdr") + prefix + dir.file("n.hdr") +
              "': unsupported Radiance pixel format '32-bit_rle_xyze' (only 32-bit_rle_rgbe)\n");
    dir.write("o.hdr", "#?RADIANCE\n\n+X 4 -Y 4\n");
    EXPECT_EQ(read_error(dir.file("o.hdr")), dir.file("o.hdr") + prefix + dir.file("o.hdr") +
              "': unsupported Radiance orientation '+X 4 -Y 4' (expected '-Y h +X w')\n");
    dir.write("big.hdr", "#?RADIANCE\n\n-Y 1000000 +X 1000000\n");
    EXPECT_EQ(read_error(dir.file("big.hdr")), dir.file("big.hdr") + prefix + dir.file("big.hdr") +
              "': Radiance image of 1000000x1000000 pixels does not fit the 0 bytes of data\n");
    std::string err;
    ASSERT_TRUE(write_image(dir.file("ok.hdr"), Image(16, 4, Spectrum(1, 2, 3)), err)) << err;
    std::string hdr = read_bytes(dir.file("ok.hdr"));
    dir.write("cut.hdr", hdr.substr(0, hdr.size() - 5));
    EXPECT_EQ(read_error(dir.file("cut.hdr")), dir.file("cut.hdr") + prefix + dir.file("cut.hdr") +
              "': truncated RGBE data in scanline 3 of 4\n");
    dir.write("x.png", "\x89PNG\r\n\x1a\n garbage garbage");
    const std::string png_msg = read_error(dir.file("x.png"));
    EXPECT_EQ(png_msg.rfind(dir.file("x.png") + prefix + dir.file("x.png") + "': corrupt or unsupported image (", 0), 0u)
        << png_msg;
    dir.write("x.exr", "v/1\x01 not an exr file at all");
    const std::string exr_msg = read_error(dir.file("x.exr"));
    EXPECT_EQ(exr_msg.rfind(dir.file("x.exr") + prefix + dir.file("x.exr") + "': corrupt or truncated EXR file (", 0), 0u)
        << exr_msg;
}

TEST(ImageIoErrors, EveryTruncationIsReportedCleanly) {
    test::ScratchDir dir("img_trunc");
    const Image img = test_image(19, 7, 4.0f, false, 6);
    for (const char* ext : {"exr", "pfm", "hdr", "png"}) {
        const std::string full_path = dir.file(std::string("full.") + ext);
        std::string err;
        ASSERT_TRUE(write_image(full_path, img, err)) << err;
        const std::string bytes = read_bytes(full_path);
        // Every prefix for the small formats; a spread of cut points is enough to cover the rest.
        const size_t step = std::max<size_t>(1, bytes.size() / 300);
        int accepted = 0;
        // stb_image stops at the IEND tag and does not check its CRC: cutting only those final
        // 4 bytes leaves every pixel intact, so the PNG cut points stop before them.
        const size_t end = std::string_view(ext) == "png" ? bytes.size() - 4 : bytes.size();
        for (size_t n = 0; n < end; n += step) {
            std::string e;
            if (decode_image(std::string_view(bytes).substr(0, n), ext, true, e)) {
                ++accepted;
                ADD_FAILURE() << ext << ": accepted a prefix of " << n << " of " << bytes.size() << " bytes";
            }
            else EXPECT_FALSE(e.empty());
        }
        EXPECT_EQ(accepted, 0) << ext;
    }
}

TEST(ImageIoErrors, UnwritableOutputFailsWithAMessage) {
    std::string err;
    EXPECT_FALSE(write_image("/nonexistent_dir_neu/x.png", Image(2, 2), err));
    EXPECT_EQ(err.rfind("cannot write image '/nonexistent_dir_neu/x.png': cannot create '/nonexistent_dir_neu/x.png.tmp.", 0), 0u)
        << err;
    EXPECT_NE(err.find("No such file or directory"), std::string::npos) << err;
    EXPECT_FALSE(write_image("/tmp/x.gif", Image(2, 2), err));
    EXPECT_EQ(err, "cannot write image '/tmp/x.gif': unsupported output format '.gif' (supported: .exr, .pfm, .hdr, .png)");
}

TEST(ImageIoErrors, ExistingFilesSurviveFailedWrites) {
    test::ScratchDir dir("img_atomic");
    const std::string target = dir.file("out.pfm");
    dir.write("out.pfm", "precious");
    std::string err;
    // A failure before any byte is written (an image of the wrong size) leaves the file alone.
    Image broken(4, 4);
    broken.pixels.resize(3);
    EXPECT_FALSE(write_image(target, broken, err));
    EXPECT_NE(err.find("invalid image size 4x4 with 3 pixels"), std::string::npos) << err;
    EXPECT_EQ(read_bytes(target), "precious");
    // A failing rename (the target is a non-empty directory) leaves it and no temporary behind.
    std::filesystem::create_directories(dir.file("d.pfm"));
    dir.write("d.pfm/keep", "x");
    EXPECT_FALSE(write_image(dir.file("d.pfm"), Image(2, 2), err));
    EXPECT_NE(err.find("rename failed"), std::string::npos) << err;
    EXPECT_TRUE(std::filesystem::exists(dir.file("d.pfm/keep")));
    // Success replaces the file and leaves exactly the target (no *.tmp.*) in the folder.
    ASSERT_TRUE(write_image(target, Image(2, 2, Spectrum(1)), err)) << err;
    EXPECT_NE(read_bytes(target), "precious");
    int files = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir.str())) {
        ++files;
        EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
    }
    EXPECT_EQ(files, 2);  // out.pfm and d.pfm/
}

// JPEGs whose Huffman table claims more than 256 codes made stb_image write past its table
// (found by fuzz_texture): inside the file, with the table cut off by its end (where stb reads
// zeros), and after 0xFF fill bytes before the start marker; they are refused before stb sees them.
TEST(ImageIoErrors, JpegHuffmanTableWithTooManyCodesIsRefused) {
    for (const char* name : {"jpeg-huffman-table-over-256-codes", "jpeg-huffman-table-cut-off-by-the-end-of-file",
                             "jpeg-fill-bytes-before-soi-then-bad-huffman-table"}) {
        std::ifstream in(std::string(NEU_SOURCE_DIR) + "/tests/fuzz/regressions/texture/" + name, std::ios::binary);
        std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        ASSERT_GT(bytes.size(), 1u) << name;
        bytes.erase(0, 1);  // the fuzz target's format byte
        std::string error;
        EXPECT_FALSE(decode_image(bytes, "jpg", true, error)) << name;
        EXPECT_NE(error.find("Huffman table with"), std::string::npos) << name << ": " << error;
    }
}

// A 33-byte run-length TGA claiming 2047x62975 pixels took seconds and 2 GB to "decode" (found by
// fuzz_texture); an image larger than its bytes can hold is refused up front.
TEST(ImageIoErrors, ImageClaimingMorePixelsThanItsBytesCanHoldIsRefused) {
    std::ifstream in(std::string(NEU_SOURCE_DIR) + "/tests/fuzz/regressions/texture/tga-rle-claiming-129m-pixels",
                     std::ios::binary);
    std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    ASSERT_EQ(bytes.size(), 33u);
    bytes.erase(0, 1);  // the fuzz target's format byte
    std::string error;
    EXPECT_FALSE(decode_image(bytes, "tga", true, error));
    EXPECT_NE(error.find("image claims 2047x62975 pixels from only 32 bytes"), std::string::npos) << error;
}

// The fuzzer's two slow TGAs (72 and 550 bytes, each claiming about 16M pixels) took 4 and 6 s to
// decode from nothing; they are refused by the same bound, at once.
TEST(ImageIoErrors, SlowRunLengthTgasAreRefusedAtOnce) {
    const struct { const char* name; const char* message; } inputs[] = {
        {"tga-rle-72-bytes-claiming-16m-pixels", "image claims 65278x254 pixels from only 71 bytes"},
        {"tga-rle-550-bytes-slow", "image claims 65496x224 pixels from only 549 bytes"}};
    for (const auto& in : inputs) {
        std::ifstream f(std::string(NEU_SOURCE_DIR) + "/tests/fuzz/regressions/texture/" + in.name, std::ios::binary);
        std::string bytes{std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
        ASSERT_GT(bytes.size(), 1u) << in.name;
        bytes.erase(0, 1);  // the fuzz target's format byte
        std::string error;
        const auto start = std::chrono::steady_clock::now();
        EXPECT_FALSE(decode_image(bytes, "tga", true, error)) << in.name;
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        EXPECT_NE(error.find(in.message), std::string::npos) << in.name << ": " << error;
        EXPECT_LT(seconds, 0.5) << in.name;  // a refusal reads the header only (sanitizer builds too)
    }
}

// stb_image handed memcpy a null pointer for an empty first IDAT chunk (UBSan, found by
// fuzz_texture); empty IDATs are dropped first, and a PNG with one decodes exactly as without.
TEST(ImageIo, PngWithAnEmptyIdatChunkDecodesAsWithout) {
    Image img(4, 3);
    for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 4; ++x) img.at(x, y) = Spectrum(0.2f * float(x), 0.3f * float(y), 0.5f);
    const std::string path = (std::filesystem::temp_directory_path() / ("neumann_idat_" + std::to_string(::getpid()) + ".png")).string();
    std::string error;
    ASSERT_TRUE(write_image(path, img, error)) << error;
    std::string png = *read_whole_file(path, error);
    std::filesystem::remove(path);
    const size_t idat = png.find("IDAT");
    ASSERT_NE(idat, std::string::npos);
    std::string with_empty = png;
    with_empty.insert(idat - 4, std::string("\0\0\0\0IDAT\x35\xaf\x06\x1e", 12));
    auto a = decode_image(png, "png", true, error), b = decode_image(with_empty, "png", true, error);
    ASSERT_TRUE(a && b) << error;
    ASSERT_EQ(a->pixels.size(), b->pixels.size());
    for (size_t i = 0; i < a->pixels.size(); ++i) EXPECT_EQ(a->pixels[i].g, b->pixels[i].g);
}

TEST(ImageIo, CoverageIsTheAlphaChannelOrElseTheLuminance) {
    test::ScratchDir dir("coverage");
    // RGBA: colour and alpha disagree on purpose, so reading the wrong one shows.
    std::vector<uint8_t> rgba;
    for (int i = 0; i < 4; ++i) {
        const uint8_t a[4] = {0, 51, 204, 255};
        rgba.insert(rgba.end(), {uint8_t(255 - a[i]), 128, 7, a[i]});
    }
    test::write_tga_rgba(dir.file("mask.tga"), 2, 2, rgba);
    Diagnostics d;
    auto img = read_image_coverage(dir.file("mask.tga"), d);
    ASSERT_TRUE(img) << d.to_string();
    ASSERT_EQ(img->width, 2);
    EXPECT_EQ(img->at(0, 0), Spectrum(0.0f));
    EXPECT_EQ(img->at(1, 0), Spectrum(51 / 255.0f));
    EXPECT_EQ(img->at(0, 1), Spectrum(204 / 255.0f));
    EXPECT_EQ(img->at(1, 1), Spectrum(1.0f));
    // Without alpha: the undecoded grey value (no sRGB curve), here of a PNG the writer encoded.
    Image grey(2, 1);
    grey.at(0, 0) = Spectrum(0.0f);
    grey.at(1, 0) = Spectrum(1.0f);
    std::string err;
    ASSERT_TRUE(write_image(dir.file("grey.png"), grey, err)) << err;
    auto g = read_image_coverage(dir.file("grey.png"), d);
    ASSERT_TRUE(g) << d.to_string();
    EXPECT_EQ(g->at(0, 0), Spectrum(0.0f));
    EXPECT_EQ(g->at(1, 0), Spectrum(1.0f));
    // HDR formats: the luminance.
    Image hdr(1, 1);
    hdr.at(0, 0) = Spectrum(0.2f, 0.6f, 0.9f);
    ASSERT_TRUE(write_image(dir.file("c.pfm"), hdr, err)) << err;
    auto h = read_image_coverage(dir.file("c.pfm"), d);
    ASSERT_TRUE(h) << d.to_string();
    EXPECT_FLOAT_EQ(h->at(0, 0).r, Spectrum(0.2f, 0.6f, 0.9f).luminance());
}

#include <ImfStringAttribute.h>
#include "io/exr_channels.h"

TEST(ExrLayers, ExtraChannelsAndTheCropWindowReadBackWithOpenExr) {
    neumann::Image img(3, 2);
    for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = {float(i), 0.5f, 2.0f};
    std::vector<neumann::ImageChannel> layers{{"A", {1, 0, 1, 0, 1, 0.5f}}, {"Z", {3, 3.25f, 4, 5, 6, 7}},
                                              {"albedo.R", {0.1f, 0.2f, 0.3f, 0.4f, 0.5f, 0.6f}}};
    for (bool half : {false, true}) {
        const std::string path = ::testing::TempDir() + (half ? "layers_half.exr" : "layers.exr");
        neumann::ImageWriteOptions opt;
        opt.exr_half = half;
        opt.channels = &layers;
        opt.display_width = 10;
        opt.display_height = 8;
        opt.data_x = 4;
        opt.data_y = 5;
        std::string error;
        ASSERT_TRUE(neumann::write_image(path, img, error, opt)) << error;
        const neumann::test::ExrChannels r = neumann::test::read_exr_channels(path);
        EXPECT_EQ(r.display.max.x, 9);
        EXPECT_EQ(r.display.max.y, 7);
        EXPECT_EQ(r.data.min.x, 4);
        EXPECT_EQ(r.data.min.y, 5);
        EXPECT_EQ(r.width, 3);
        EXPECT_EQ(r.height, 2);
        std::vector<std::string> names;
        for (const auto& [name, values] : r.channels) names.push_back(name);
        EXPECT_EQ(names, (std::vector<std::string>{"A", "B", "G", "R", "Z", "albedo.R"}));
        const float tol = half ? 2e-3f : 0;
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 3; ++x) {
                const size_t i = size_t(y) * 3 + size_t(x);
                EXPECT_NEAR(r.at("R", x, y), img.pixels[i].r, tol * img.pixels[i].r);
                for (const auto& l : layers) EXPECT_NEAR(r.at(l.name, x, y), l.values[i], tol * 4) << l.name;
            }
        // Our own reader gives the data window's RGB.
        neumann::Diagnostics diag;
        auto back = neumann::read_image(path, diag);
        ASSERT_TRUE(back) << diag.to_string();
        EXPECT_EQ(back->width, 3);
        EXPECT_EQ(back->at(2, 1).r, 5.0f);
    }
    std::vector<neumann::ImageChannel> wrong{{"A", {1, 2}}};
    neumann::ImageWriteOptions opt;
    opt.channels = &wrong;
    std::string error;
    EXPECT_FALSE(neumann::write_image(::testing::TempDir() + "wrong.exr", img, error, opt));
    EXPECT_NE(error.find("channel 'A' has 2 values for 6 pixels"), std::string::npos) << error;
}

TEST(ExrLayers, StringAttributesReadBackWithOpenExr) {
    neumann::Image img(2, 2, neumann::Spectrum(0.5f));
    neumann::ImageWriteOptions opt;
    opt.attributes = {{"neumann:spp", "12"}, {"neumann:seconds", "3.5"}};
    const std::string path = ::testing::TempDir() + "attributes.exr";
    std::string error;
    ASSERT_TRUE(neumann::write_image(path, img, error, opt)) << error;
    Imf::InputFile file(path.c_str());
    const auto* spp = file.header().findTypedAttribute<Imf::StringAttribute>("neumann:spp");
    const auto* sec = file.header().findTypedAttribute<Imf::StringAttribute>("neumann:seconds");
    ASSERT_TRUE(spp && sec);
    EXPECT_EQ(spp->value(), "12");
    EXPECT_EQ(sec->value(), "3.5");
    // The other formats ignore them; in memory the bytes are those of the file.
    std::string bytes;
    ASSERT_TRUE(neumann::encode_image(img, "exr", bytes, error, opt)) << error;
    std::string read_error;
    EXPECT_EQ(bytes, neumann::read_whole_file(path, read_error).value_or(""));
    ASSERT_TRUE(neumann::write_image(::testing::TempDir() + "attributes.pfm", img, error, opt)) << error;
    EXPECT_FALSE(neumann::encode_image(img, "tiff", bytes, error));
    EXPECT_NE(error.find("tiff"), std::string::npos);
}
