// Line and token scanning for the line-oriented text formats (OBJ, MTL, ASCII PLY): no copies,
// every token keeps its 1-based column so messages can point at it.
#pragma once
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>

namespace neumann::detail {

struct Token {
    std::string_view text;
    uint32_t column = 0;  // 1-based, in bytes
    bool empty() const { return text.empty(); }
};

/// Walks a buffer line by line ("\n" or "\r\n"); line numbers are 1-based.
class LineReader {
  public:
    explicit LineReader(std::string_view text) : text_(text) {}
    bool next(std::string_view& line) {
        if (pos_ >= text_.size()) return false;
        const char* b = text_.data() + pos_;
        const void* nl = std::memchr(b, '\n', text_.size() - pos_);
        size_t len = nl ? size_t(static_cast<const char*>(nl) - b) : text_.size() - pos_;
        pos_ += len + (nl ? 1 : 0);
        if (len > 0 && b[len - 1] == '\r') --len;
        line = std::string_view(b, len);
        ++line_number_;
        return true;
    }
    uint32_t line_number() const { return line_number_; }
    size_t offset() const { return pos_; }

  private:
    std::string_view text_;
    size_t pos_ = 0;
    uint32_t line_number_ = 0;
};

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Splits one line into whitespace-separated tokens.
class Tokenizer {
  public:
    explicit Tokenizer(std::string_view line) : line_(line) {}
    Token next() {
        while (pos_ < line_.size() && is_space(line_[pos_])) ++pos_;
        const size_t b = pos_;
        while (pos_ < line_.size() && !is_space(line_[pos_])) ++pos_;
        return {line_.substr(b, pos_ - b), uint32_t(b + 1)};
    }
    /// Everything after the current position, trimmed (for file names with spaces).
    Token rest() {
        while (pos_ < line_.size() && is_space(line_[pos_])) ++pos_;
        size_t e = line_.size();
        while (e > pos_ && is_space(line_[e - 1])) --e;
        Token t{line_.substr(pos_, e - pos_), uint32_t(pos_ + 1)};
        pos_ = line_.size();
        return t;
    }
    bool at_end() {
        while (pos_ < line_.size() && is_space(line_[pos_])) ++pos_;
        return pos_ >= line_.size();
    }

  private:
    std::string_view line_;
    size_t pos_ = 0;
};

/// Drops a '#' comment and what follows it.
inline std::string_view strip_comment(std::string_view line) {
    const size_t h = line.find('#');
    return h == std::string_view::npos ? line : line.substr(0, h);
}

enum class NumberStatus { Ok, Invalid, NonFinite };

/// Parses a whole token as a float (a leading '+' is allowed, as many exporters write one).
/// "nan"/"inf" and values beyond the float range give NonFinite.
inline NumberStatus parse_float(std::string_view s, float& out) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    if (s.empty()) return NumberStatus::Invalid;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    if (ec == std::errc::result_out_of_range) {
        // Overflow is non-finite; underflow is a harmless zero.
        double d = 0;
        auto r = std::from_chars(s.data(), s.data() + s.size(), d);
        if (r.ptr != s.data() + s.size()) return NumberStatus::Invalid;
        if (r.ec == std::errc::result_out_of_range) {
            const size_t e = s.find_first_of("eE");
            const bool tiny = e != std::string_view::npos && e + 1 < s.size() && s[e + 1] == '-';
            if (!tiny) return NumberStatus::NonFinite;
            d = 0;
        }
        if (std::fabs(d) > 1.0) return NumberStatus::NonFinite;
        out = float(d);
        return NumberStatus::Ok;
    }
    if (ec != std::errc() || end != s.data() + s.size()) return NumberStatus::Invalid;
    if (!std::isfinite(out)) return NumberStatus::NonFinite;
    return NumberStatus::Ok;
}

/// d as a float, with values that round beyond the float range becoming +-infinity (a plain
/// conversion of such a double is undefined behaviour); callers then report them as non-finite.
inline float narrow_to_float(double d) {
    constexpr double overflow = 0x1.ffffffp127;  // FLT_MAX plus half an ulp: rounds to infinity
    if (d >= overflow) return std::numeric_limits<float>::infinity();
    if (d <= -overflow) return -std::numeric_limits<float>::infinity();
    return float(d);  // NaN stays NaN
}

/// Parses a whole token as a signed integer (leading '+' allowed).
inline bool parse_int(std::string_view s, int64_t& out) {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    if (s.empty()) return false;
    auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace neumann::detail
