// Small glTF files for the importer's tests, written as text: binary data as base64 data: URIs,
// and a .glb assembled from a JSON text and a binary chunk.
#pragma once
#include <cstdint>
#include <cstring>
#include <gtest/gtest.h>

#include "core/image.h"
#include "film/io/image_io.h"
#include <string>
#include <vector>

namespace neumann::test {

inline std::string base64(const std::string& bytes) {
    static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < bytes.size(); i += 3) {
        uint32_t v = uint32_t(uint8_t(bytes[i])) << 16;
        if (i + 1 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 1])) << 8;
        if (i + 2 < bytes.size()) v |= uint32_t(uint8_t(bytes[i + 2]));
        out += abc[(v >> 18) & 63];
        out += abc[(v >> 12) & 63];
        out += i + 1 < bytes.size() ? abc[(v >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? abc[v & 63] : '=';
    }
    return out;
}

template <class T>
void append(std::string& bytes, const std::vector<T>& values) {
    const size_t at = bytes.size();
    bytes.resize(at + values.size() * sizeof(T));
    if (!values.empty()) std::memcpy(bytes.data() + at, values.data(), values.size() * sizeof(T));
}

/// text with the first `from` replaced by `to` (which must be there).
inline std::string with(std::string text, const std::string& from, const std::string& to) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

inline std::string data_uri(const std::string& bytes) { return "data:application/octet-stream;base64," + base64(bytes); }

/// A .glb: 12-byte header, the JSON chunk (padded with spaces), the BIN chunk (padded with zeros).
inline std::string make_glb(std::string json, std::string bin) {
    while (json.size() % 4) json += ' ';
    while (bin.size() % 4) bin += '\0';
    std::string out;
    auto u32 = [&out](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    u32(0x46546C67);
    u32(2);
    u32(uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size())));
    u32(uint32_t(json.size()));
    u32(0x4E4F534A);
    out += json;
    if (!bin.empty()) {
        u32(uint32_t(bin.size()));
        u32(0x004E4942);
        out += bin;
    }
    return out;
}

/// One triangle (0,0,0), (1,0,0), (0,1,0) as buffer 0: positions at byte 0 (36 bytes), then
/// indices 0 1 2 as UNSIGNED_SHORT at byte 36.
inline std::string triangle_bytes() {
    std::string b;
    append(b, std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
    append(b, std::vector<uint16_t>{0, 1, 2});
    return b;
}

/// Node members that give a node the file's camera 0 and point light 0 (so that no warning about
/// a missing camera or light is issued).
inline const std::string camera_and_light = R"("camera": 0, "extensions": {"KHR_lights_punctual": {"light": 0}})";

/// A file around the one triangle: `nodes` (scene 0 holds node 0), `extra` (more top-level
/// members, each with a trailing comma), a camera and a point light of 683 cd.
inline std::string triangle_gltf(const std::string& nodes = R"([{"mesh": 0, )" + camera_and_light + "}]",
                                 const std::string& extra = "",
                                 const std::string& primitive_extra = "") {
    return R"({
"asset": {"version": "2.0"},
"extensionsUsed": ["KHR_lights_punctual"],
"scene": 0,
"scenes": [{"nodes": [0]}],
"nodes": )" + nodes + R"(,
)" + extra + R"("cameras": [{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}],
"meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1)" + primitive_extra + R"(}]}],
"accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
              {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}],
"bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
"buffers": [{"byteLength": 42, "uri": ")" + data_uri(triangle_bytes()) + R"("}],
"extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "intensity": 683}]}}
}
)";
}

/// A 2 x 2 PNG of one colour, sRGB-encoded (8-bit value 128 = linear 0.2158), as a data: URI.
inline std::string png_uri() {
    Image img(2, 2, Spectrum(0.2158605f, 0.2158605f, 0.2158605f));
    std::string bytes, error;
    EXPECT_TRUE(encode_image(img, "png", bytes, error)) << error;
    return "data:image/png;base64," + base64(bytes);
}

}  // namespace neumann::test
