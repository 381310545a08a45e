// Scratch folders of the test process's own (ctest runs tests as separate processes in parallel),
// under one root that is removed with everything in it when the process exits, so test runs
// leave nothing behind in the temporary directory.
#pragma once
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace neumann::test {

/// temp/neumann_tests_PID/NAME, created on first use; the root goes at exit.
inline std::filesystem::path process_scratch_dir(const std::string& name) {
    struct Root {
        std::filesystem::path path = std::filesystem::temp_directory_path() / ("neumann_tests_" + std::to_string(::getpid()));
        ~Root() {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static const Root root;
    const std::filesystem::path dir = root.path / name;
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace neumann::test
