// Errors and warnings with source locations. Loaders report here and keep going; the app prints
// everything and exits with code 2. Library code never exits on user input.
#pragma once
#include <cstdio>
#include <string>
#include <vector>

namespace neumann {

struct SourceLoc {
    std::string file;       // as the user named it (or resolved path)
    uint32_t line = 0;      // 1-based; 0 = unknown
    uint32_t column = 0;    // 1-based; 0 = unknown
    std::string json_path;  // e.g. "shapes[2].material"; empty when not from JSON
    std::string to_string() const;  // "file:line:col" (parts omitted when unknown)
};

/// Locations in one file, for loaders that report line and column as they read.
struct FileLocator {
    const std::string& file;
    SourceLoc at(uint32_t line, uint32_t col = 0) const { return SourceLoc{file, line, col, {}}; }
};

enum class Severity { Error, Warning, Note };

class Diagnostics {
  public:
    struct Entry {
        Severity severity;
        SourceLoc loc;
        std::string message;
        std::string to_string() const;  // "file:line:col: error: message (at json.path)"
    };

    void error(const SourceLoc& at, std::string message);
    void warning(const SourceLoc& at, std::string message);
    void note(const SourceLoc& at, std::string message);
    bool has_errors() const { return error_count_ > 0; }
    int error_count() const { return error_count_; }
    const std::vector<Entry>& entries() const { return entries_; }
    /// All messages, one per line.
    std::string to_string() const;
    void print(std::FILE* out) const;
    void clear() { entries_.clear(); error_count_ = 0; }
    /// Stops recording after this many errors (one broken file must not flood the terminal).
    static constexpr int max_errors = 50;

  private:
    std::vector<Entry> entries_;
    int error_count_ = 0;
};

/// Levenshtein-closest candidate for "did you mean" hints; empty when nothing is close.
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace neumann
