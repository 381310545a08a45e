// Where the io tests find the shared scene data and write scratch files.
#pragma once
#include <gtest/gtest.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace neumann::test {

/// NEU_SCENES_DIR, or <source dir>/../shared/scenes.
inline std::string scenes_dir() {
    if (const char* e = std::getenv("NEU_SCENES_DIR"); e && *e) return e;
    return std::string(NEU_SOURCE_DIR) + "/../shared/scenes";
}

/// A fresh folder for one test's files, removed by the destructor.
class ScratchDir {
  public:
    explicit ScratchDir(const std::string& tag) {
        path_ = std::filesystem::temp_directory_path() / ("neu_io_" + tag + "_" + std::to_string(::getpid()));
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~ScratchDir() {
        std::error_code ec;
        std::filesystem::remove_all(path_, ec);
    }
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    std::string str() const { return path_.string(); }
    void write(const std::string& name, const std::string& bytes) const {
        std::ofstream(file(name), std::ios::binary) << bytes;
    }

  private:
    std::filesystem::path path_;
};

}  // namespace neumann::test

/// Skips the current test (with the path in the message) when a shared scene file is absent.
#define NEU_REQUIRE_FILE(path)                                                                     \
    do {                                                                                           \
        if (!std::filesystem::exists(path))                                                        \
            GTEST_SKIP() << "scene data not found at " << (path) << " (set NEU_SCENES_DIR)";      \
    } while (0)
