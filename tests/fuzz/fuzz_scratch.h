// The scratch folder fuzz targets resolve referenced files in: created once per process under the
// system temporary folder, holding one small valid file of each kind a scene can reference, and
// removed at exit. Inputs name these files; anything else they name is simply missing.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include "film/io/image_io.h"

namespace neumann::fuzz {

inline const std::string& scratch_folder() {
    static const std::string folder = [] {
        namespace fs = std::filesystem;
        const fs::path dir = fs::temp_directory_path() / ("neumann-fuzz-" + std::to_string(::getpid()));
        fs::create_directories(dir);
        const auto text = [&](const char* name, const char* body) { std::ofstream(dir / name) << body; };
        text("mesh.obj",
             "mtllib mesh.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
             "vn 0 0 1\nusemtl lit\nf 1/1/1 2/2/1 3/3/1 4/4/1\nusemtl plain\nf 1 3 4\n");
        text("mesh.mtl", "newmtl lit\nKd 0.5 0.5 0.5\nKe 1 1 1\nmap_Kd tex.png\nnewmtl plain\nKs 0.5 0.5 0.5\nNs 20\n");
        text("mesh.ply",
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
        Image img(4, 2);
        for (int y = 0; y < 2; ++y)
            for (int x = 0; x < 4; ++x) img.at(x, y) = Spectrum(0.25f * float(x), 0.5f * float(y), 0.3f);
        std::string error;
        for (const char* name : {"tex.png", "env.hdr", "env.pfm", "env.exr"}) write_image((dir / name).string(), img, error);
        std::atexit([] {
            std::error_code ec;
            std::filesystem::remove_all(std::filesystem::temp_directory_path() / ("neumann-fuzz-" + std::to_string(::getpid())), ec);
        });
        return dir.string();
    }();
    return folder;
}

}  // namespace neumann::fuzz
