// What an importer says about a text: its errors (the text must not load) or its warnings (it
// must), for the golden-message tests of the pbrt-v4 and Mitsuba 3 importers.
#pragma once
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "core/diagnostics.h"
#include "scene_file/scene_file.h"

namespace neumann::test {

/// The importers' load-from-text entry point (load_pbrt_scene_from_string and its Mitsuba twin).
using LoadFromString = LoadedScene (*)(std::string_view text, const std::string& name, const std::string& base_dir,
                                       Diagnostics& diag, const SceneLoadOptions& options);

inline std::string errors_of(LoadFromString load, const std::string& name, const std::string& text,
                             const std::string& base_dir = "") {
    Diagnostics diag;
    SceneLoadOptions opt;
    opt.build_accel = false;
    auto scene = load(text, name, base_dir, diag, opt);
    EXPECT_EQ(scene.scene, nullptr) << "should not load:\n" << text;
    EXPECT_TRUE(diag.has_errors());
    return diag.to_string();
}

inline std::string warnings_of(LoadFromString load, const std::string& name, const std::string& text) {
    Diagnostics diag;
    SceneLoadOptions opt;
    opt.build_accel = false;
    auto scene = load(text, name, "", diag, opt);
    EXPECT_NE(scene.scene, nullptr) << "should load:\n" << text << "\n" << diag.to_string();
    return diag.to_string();
}

}  // namespace neumann::test
