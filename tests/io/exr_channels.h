// Reads every channel of an EXR file as float with OpenEXR itself, independently of film/io.
#pragma once
#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>

#include <map>
#include <string>
#include <vector>

namespace neumann::test {

struct ExrChannels {
    Imath::Box2i display, data;
    int width = 0, height = 0;  // of the data window
    std::map<std::string, std::vector<float>> channels;
    float at(const std::string& name, int x, int y) const { return channels.at(name)[size_t(y) * size_t(width) + size_t(x)]; }
};

inline ExrChannels read_exr_channels(const std::string& path) {
    Imf::InputFile file(path.c_str());
    ExrChannels r;
    r.display = file.header().displayWindow();
    r.data = file.header().dataWindow();
    r.width = r.data.max.x - r.data.min.x + 1;
    r.height = r.data.max.y - r.data.min.y + 1;
    Imf::FrameBuffer fb;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
        auto& v = r.channels[it.name()];
        v.resize(size_t(r.width) * size_t(r.height));
        fb.insert(it.name(), Imf::Slice::Make(Imf::FLOAT, v.data(), r.data, sizeof(float), sizeof(float) * size_t(r.width)));
    }
    file.setFrameBuffer(fb);
    file.readPixels(r.data.min.y, r.data.max.y);
    return r;
}

}  // namespace neumann::test
