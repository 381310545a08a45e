// Where the io tests find the shared scene data and write scratch files.
#pragma once
#include <gtest/gtest.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>
#include "shared_data.h"

namespace neumann::test {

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

/// Skips the current test when a shared scene file is absent (fails it under NEU_REQUIRE_SCENES=1).
#define NEU_REQUIRE_FILE(path) NEU_REQUIRE_SHARED_FILE(path)
