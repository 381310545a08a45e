// OpenEXR through the OpenEXR 3 library: RGB (or Y, or luminance/chroma) channels read as float
// into the data window; written as three HALF or FLOAT channels with ZIP compression.
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfIO.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfRgbaFile.h>
#include <ImfStdIO.h>
#include <ImfStringAttribute.h>
#include <Iex.h>
#include <cstring>
#include <exception>
#include "film/io/image_codecs.h"

namespace neumann::detail {

namespace {

// Lets OpenEXR read from bytes already in memory (no second open of the file, and usable for
// data that never was a file).
class MemoryIStream : public Imf::IStream {
  public:
    explicit MemoryIStream(std::string_view s) : Imf::IStream("<memory>"), s_(s) {}
    bool read(char c[], int n) override {
        if (n < 0 || uint64_t(n) > s_.size() - pos_) throw Iex::InputExc("unexpected end of file");
        std::memcpy(c, s_.data() + pos_, size_t(n));
        pos_ += uint64_t(n);
        return pos_ < s_.size();
    }
    uint64_t tellg() override { return pos_; }
    void seekg(uint64_t pos) override {
        if (pos > s_.size()) throw Iex::InputExc("seek past the end of file");
        pos_ = pos;
    }

  private:
    std::string_view s_;
    uint64_t pos_ = 0;
};

}  // namespace

std::optional<Image> decode_exr(std::string_view bytes, std::string& error) {
    try {
        MemoryIStream stream(bytes);
        Imf::InputFile file(stream);
        const Imath::Box2i dw = file.header().dataWindow();
        const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, h = int64_t(dw.max.y) - dw.min.y + 1;
        if (w <= 0 || h <= 0 || w > (1 << 20) || h > (1 << 20) || uint64_t(w) * uint64_t(h) > (uint64_t(1) << 28)) {
            error = "invalid EXR data window " + std::to_string(w) + "x" + std::to_string(h);
            return std::nullopt;
        }
        const Imf::ChannelList& ch = file.header().channels();
        const bool rgb = ch.findChannel("R") && ch.findChannel("G") && ch.findChannel("B");
        const bool chroma = ch.findChannel("RY") || ch.findChannel("BY");
        if (!rgb && chroma) {
            // Luminance/chroma images need the library's reconstruction filter; RgbaInputFile has it.
            MemoryIStream s2(bytes);
            Imf::RgbaInputFile rf(s2);
            std::vector<Imf::Rgba> px(size_t(w) * size_t(h));
            rf.setFrameBuffer(px.data() - dw.min.x - int64_t(dw.min.y) * w, 1, size_t(w));
            rf.readPixels(dw.min.y, dw.max.y);
            Image img(static_cast<int>(w), static_cast<int>(h));
            for (size_t i = 0; i < px.size(); ++i) img.pixels[i] = {float(px[i].r), float(px[i].g), float(px[i].b)};
            return img;
        }
        const char* names[3];
        if (rgb) { names[0] = "R"; names[1] = "G"; names[2] = "B"; }
        else if (ch.findChannel("Y")) { names[0] = names[1] = names[2] = "Y"; }
        else if (ch.begin() != ch.end() && ++ch.begin() == ch.end()) { names[0] = names[1] = names[2] = ch.begin().name(); }
        else {
            std::string found;
            for (auto it = ch.begin(); it != ch.end(); ++it) found += (found.empty() ? "" : ", ") + std::string(it.name());
            error = "EXR file has no R, G, B or Y channels (found: " + (found.empty() ? std::string("none") : found) + ")";
            return std::nullopt;
        }
        Image img(static_cast<int>(w), static_cast<int>(h));
        Imf::FrameBuffer fb;
        const size_t xs = sizeof(Spectrum), ys = sizeof(Spectrum) * size_t(w);
        char* base = reinterpret_cast<char*>(img.pixels.data());
        const bool grey = names[1] == names[0];
        // A grey channel is read into r and copied to g and b afterwards.
        fb.insert(names[0], Imf::Slice::Make(Imf::FLOAT, base, dw, xs, ys));
        if (!grey) {
            fb.insert("G", Imf::Slice::Make(Imf::FLOAT, base + sizeof(float), dw, xs, ys));
            fb.insert("B", Imf::Slice::Make(Imf::FLOAT, base + 2 * sizeof(float), dw, xs, ys));
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        if (grey)
            for (Spectrum& p : img.pixels) p.g = p.b = p.r;
        return img;
    } catch (const std::exception& e) {
        error = std::string("corrupt or truncated EXR file (") + e.what() + ")";
        return std::nullopt;
    }
}

bool encode_exr(const Image& img, const ImageWriteOptions& options, std::string& out, std::string& error) {
    static_assert(sizeof(Spectrum) == 3 * sizeof(float), "EXR slices assume packed RGB floats");
    try {
        const bool half = options.exr_half;
        // A crop is the data window of the full image's display window.
        const Imath::Box2i data(Imath::V2i(options.data_x, options.data_y),
                                Imath::V2i(options.data_x + img.width - 1, options.data_y + img.height - 1));
        const Imath::Box2i display = options.display_width > 0 && options.display_height > 0
                                         ? Imath::Box2i(Imath::V2i(0, 0), Imath::V2i(options.display_width - 1, options.display_height - 1))
                                         : data;
        Imf::Header header(display, data);
        header.compression() = Imf::ZIP_COMPRESSION;
        for (const auto& [name, value] : options.attributes) header.insert(name, Imf::StringAttribute(value));
        const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
        for (const char* n : {"R", "G", "B"}) header.channels().insert(n, Imf::Channel(type));
        std::vector<Imath::half> halves;
        char* base;
        size_t xs;
        if (half) {
            halves.resize(img.pixels.size() * 3);
            for (size_t i = 0; i < img.pixels.size(); ++i)
                for (int c = 0; c < 3; ++c) halves[3 * i + size_t(c)] = Imath::half(img.pixels[i][c]);
            base = reinterpret_cast<char*>(halves.data());
            xs = 3 * sizeof(Imath::half);
        } else {
            base = const_cast<char*>(reinterpret_cast<const char*>(img.pixels.data()));
            xs = sizeof(Spectrum);
        }
        const size_t component = half ? sizeof(Imath::half) : sizeof(float);
        const size_t ys = xs * size_t(img.width);
        Imf::FrameBuffer fb;
        fb.insert("R", Imf::Slice::Make(type, base, data, xs, ys));
        fb.insert("G", Imf::Slice::Make(type, base + component, data, xs, ys));
        fb.insert("B", Imf::Slice::Make(type, base + 2 * component, data, xs, ys));
        // Extra channels: floats as they are, or halves converted once (kept alive until written).
        std::vector<std::vector<Imath::half>> extra_halves;
        if (options.channels)
            for (const ImageChannel& c : *options.channels) {
                header.channels().insert(c.name, Imf::Channel(type));
                const char* p = reinterpret_cast<const char*>(c.values.data());
                size_t step = sizeof(float);
                if (half) {
                    extra_halves.emplace_back(c.values.begin(), c.values.end());
                    p = reinterpret_cast<const char*>(extra_halves.back().data());
                    step = sizeof(Imath::half);
                }
                fb.insert(c.name, Imf::Slice::Make(type, const_cast<char*>(p), data, step, step * size_t(img.width)));
            }
        Imf::StdOSStream stream;
        {
            // The file is complete (line offset table written) only once OutputFile is destroyed.
            Imf::OutputFile file(stream, header);
            file.setFrameBuffer(fb);
            file.writePixels(img.height);
        }
        out = stream.str();
        return true;
    } catch (const std::exception& e) {
        error = std::string("EXR encoding failed (") + e.what() + ")";
        return false;
    }
}

}  // namespace neumann::detail
