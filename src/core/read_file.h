// Whole-file reads and path helpers shared by the mesh, image and scene loaders. Reading a file
// in one call and parsing from memory is several times faster than line-by-line stream input.
#pragma once
#include <optional>
#include <string>

namespace neumann {

/// Reads the whole file as bytes. On failure returns nullopt and sets error to a message that
/// names the resolved (absolute) path and the reason, e.g. "cannot open '/a/b.obj': No such file".
std::optional<std::string> read_whole_file(const std::string& path, std::string& error);

/// The folder part of a path ("" for a bare file name), without a trailing slash.
std::string parent_folder(const std::string& path);

/// Joins a relative path onto a folder; absolute paths and an empty folder return rel unchanged.
/// Backslashes (written by some Windows exporters) are turned into '/'.
std::string join_path(const std::string& folder, std::string rel);

/// Absolute, normalized form of a path for messages; the input itself if that fails.
std::string resolved_path(const std::string& path);

}  // namespace neumann
