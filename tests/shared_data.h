// The third-party test data of ../shared/scenes: where the tests find it, and what they do when a
// file is absent. NEU_SCENES_DIR overrides the folder. A missing file skips its test with a message,
// unless NEU_REQUIRE_SCENES=1 (tools/bootstrap.sh test sets it when the folder exists, so CI has
// it): then a missing file is a failure, and a test that should run cannot quietly skip.
#pragma once
#include <gtest/gtest.h>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace neumann::test {

/// NEU_SCENES_DIR, or <source dir>/../shared/scenes.
inline std::string shared_scenes_dir() {
    if (const char* e = std::getenv("NEU_SCENES_DIR"); e && *e) return e;
    return std::string(NEU_SOURCE_DIR) + "/../shared/scenes";
}

inline bool shared_data_required() {
    const char* e = std::getenv("NEU_REQUIRE_SCENES");
    return e && std::string(e) == "1";
}

/// Whether `path` exists; when it does not and the data are required, records a failure too.
inline bool shared_file_present(const std::string& path) {
    if (std::filesystem::exists(path)) return true;
    if (shared_data_required())
        ADD_FAILURE() << "shared test data missing: " << path
                      << " (NEU_REQUIRE_SCENES=1 demands it; set NEU_SCENES_DIR to the folder holding it)";
    return false;
}

}  // namespace neumann::test

/// Skips the current test (with the path in the message) when a shared data file is absent, or
/// fails it when NEU_REQUIRE_SCENES=1.
#define NEU_REQUIRE_SHARED_FILE(path)                                                              \
    do {                                                                                           \
        const std::string neu_shared_path_ = (path);                                               \
        if (!::neumann::test::shared_file_present(neu_shared_path_))                               \
            GTEST_SKIP() << "shared test data not found at " << neu_shared_path_                   \
                         << " (set NEU_SCENES_DIR)";                                               \
    } while (0)
