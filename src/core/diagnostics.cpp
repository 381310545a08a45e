#include "core/diagnostics.h"

#include <algorithm>

namespace neumann {

std::string SourceLoc::to_string() const {
    std::string s = file.empty() ? std::string("<input>") : file;
    if (line > 0) {
        s.push_back(':');
        s.append(std::to_string(line));
        if (column > 0) {
            s.push_back(':');
            s.append(std::to_string(column));
        }
    }
    return s;
}

std::string Diagnostics::Entry::to_string() const {
    const char* sev = severity == Severity::Error ? "error" : severity == Severity::Warning ? "warning" : "note";
    std::string s = loc.to_string() + ": " + sev + ": " + message;
    if (!loc.json_path.empty()) s += " (at " + loc.json_path + ")";
    return s;
}

void Diagnostics::error(const SourceLoc& at, std::string message) {
    ++error_count_;
    if (error_count_ <= max_errors) entries_.push_back({Severity::Error, at, std::move(message)});
    else if (error_count_ == max_errors + 1)
        entries_.push_back({Severity::Note, at, "too many errors; further errors are not shown"});
}
void Diagnostics::warning(const SourceLoc& at, std::string message) {
    if (entries_.size() < 200) entries_.push_back({Severity::Warning, at, std::move(message)});
}
void Diagnostics::note(const SourceLoc& at, std::string message) {
    if (entries_.size() < 200) entries_.push_back({Severity::Note, at, std::move(message)});
}

std::string Diagnostics::to_string() const {
    std::string s;
    for (const auto& e : entries_) s += e.to_string() + "\n";
    return s;
}

void Diagnostics::print(std::FILE* out) const {
    for (const auto& e : entries_) std::fprintf(out, "%s\n", e.to_string().c_str());
}

static size_t edit_distance(const std::string& a, const std::string& b) {
    std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (size_t j = 1; j <= b.size(); ++j)
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(prev, cur);
    }
    return prev[b.size()];
}

std::string closest_match(const std::string& word, const std::vector<std::string>& candidates) {
    std::string best;
    size_t best_d = std::max<size_t>(2, word.size() / 3) + 1;
    for (const auto& c : candidates) {
        size_t d = edit_distance(word, c);
        if (d < best_d) { best_d = d; best = c; }
    }
    return best;
}

}  // namespace neumann
