// Whole-file reads (one fread into a string) and small path helpers for the loaders.
#include "core/read_file.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace neumann {

std::string resolved_path(const std::string& path) {
    std::error_code ec;
    std::filesystem::path p = std::filesystem::absolute(path, ec);
    if (ec) return path;
    return p.lexically_normal().string();
}

std::optional<std::string> read_whole_file(const std::string& path, std::string& error) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (std::filesystem::is_directory(status)) {
        error = "cannot read '" + resolved_path(path) + "': it is a directory";
        return std::nullopt;
    }
    // Devices such as /dev/zero never end; pipes (process substitution) do, so they are allowed.
    if (std::filesystem::is_character_file(status) || std::filesystem::is_block_file(status) ||
        std::filesystem::is_socket(status)) {
        error = "cannot read '" + resolved_path(path) + "': not a regular file";
        return std::nullopt;
    }
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) {
        error = "cannot open '" + resolved_path(path) + "': " + std::strerror(errno);
        return std::nullopt;
    }
    std::string data;
    size_t got = 0;
    if (std::fseek(f, 0, SEEK_END) == 0) {
        const long size = std::ftell(f);
        std::fseek(f, 0, SEEK_SET);
        if (size > 0) {
            data.resize(size_t(size));
            got = std::fread(data.data(), 1, data.size(), f);
            data.resize(got);
        }
    }
    // Pipes and files that grew meanwhile: read on in chunks.
    char buf[1 << 16];
    size_t n;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) data.append(buf, n);
    const bool failed = std::ferror(f) != 0;
    std::fclose(f);
    if (failed) {
        error = "error while reading '" + resolved_path(path) + "'";
        return std::nullopt;
    }
    return data;
}

std::string parent_folder(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    if (slash == std::string::npos) return "";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

std::string join_path(const std::string& folder, std::string rel) {
    for (char& c : rel)
        if (c == '\\') c = '/';
    if (folder.empty() || (!rel.empty() && rel[0] == '/')) return rel;
    if (folder.back() == '/') return folder + rel;
    return folder + "/" + rel;
}

}  // namespace neumann
