// Recursive-descent JSON parser following the RFC 8259 grammar, with comments allowed between
// tokens. Depth is bounded by json::max_depth; every error names the byte where it was found.
#include "scene/loaders/json.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace neumann::json {

const char* type_name(Type t) {
    switch (t) {
        case Type::Null: return "null";
        case Type::Bool: return "bool";
        case Type::Number: return "number";
        case Type::String: return "string";
        case Type::Array: return "array";
        case Type::Object: return "object";
    }
    return "null";
}

const char* Value::type_name() const { return json::type_name(type); }

const Value* Value::find(std::string_view key) const {
    if (type != Type::Object) return nullptr;
    if (key_used.size() != object.size()) key_used.resize(object.size(), false);
    for (size_t i = 0; i < object.size(); ++i) {
        if (object[i].first == key) {
            key_used[i] = true;
            return &object[i].second;
        }
    }
    return nullptr;
}

namespace {

// Thrown only inside this file to unwind to parse(); the message is already in diag.
struct SyntaxError {};

class Parser {
  public:
    Parser(std::string_view text, const std::string& file, Diagnostics& diag)
        : text_(text), file_(file), diag_(diag) {}

    std::optional<Value> run() {
        try {
            // A UTF-8 byte order mark is harmless; skip it rather than calling it a stray character.
            if (text_.substr(0, 3) == "\xEF\xBB\xBF") { pos_ = 3; line_start_ = 3; }
            skip_space();
            if (at_end()) fail_here("unexpected end of input (the file holds no JSON value)");
            Value v = parse_value(0);
            skip_space();
            if (!at_end()) fail_here("unexpected " + describe_char() + " after the top-level value");
            if (semantic_errors_) return std::nullopt;
            return v;
        } catch (const SyntaxError&) {
            return std::nullopt;
        }
    }

  private:
    std::string_view text_;
    const std::string& file_;
    Diagnostics& diag_;
    size_t pos_ = 0;
    uint32_t line_ = 1;
    size_t line_start_ = 0;
    bool semantic_errors_ = false;

    bool at_end() const { return pos_ >= text_.size(); }
    char peek() const { return text_[pos_]; }
    uint32_t column_at(size_t p) const { return uint32_t(p - line_start_ + 1); }

    SourceLoc loc_at(uint32_t line, uint32_t col) const { return SourceLoc{file_, line, col, {}}; }
    [[noreturn]] void fail_at(uint32_t line, uint32_t col, std::string msg) {
        diag_.error(loc_at(line, col), std::move(msg));
        throw SyntaxError{};
    }
    [[noreturn]] void fail_here(std::string msg) { fail_at(line_, column_at(pos_), std::move(msg)); }
    [[noreturn]] void fail_eof(const char* what) {
        fail_here(std::string("unexpected end of input: ") + what);
    }

    std::string describe_char() const {
        if (at_end()) return "end of input";
        unsigned char c = static_cast<unsigned char>(peek());
        if (c >= 0x20 && c < 0x7f) return std::string("character '") + char(c) + "'";
        char buf[32];
        std::snprintf(buf, sizeof buf, "byte 0x%02X", c);
        return buf;
    }

    void newline_at(size_t p) { ++line_; line_start_ = p + 1; }

    // Whitespace and comments between tokens.
    void skip_space() {
        while (!at_end()) {
            char c = peek();
            if (c == ' ' || c == '\t' || c == '\r') { ++pos_; }
            else if (c == '\n') { newline_at(pos_); ++pos_; }
            else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/') {
                while (!at_end() && peek() != '\n') ++pos_;
            } else if (c == '/' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') {
                uint32_t l = line_, col = column_at(pos_);
                pos_ += 2;
                for (;;) {
                    if (at_end()) fail_at(l, col, "unterminated comment (missing '*/')");
                    if (peek() == '*' && pos_ + 1 < text_.size() && text_[pos_ + 1] == '/') { pos_ += 2; break; }
                    if (peek() == '\n') newline_at(pos_);
                    ++pos_;
                }
            } else {
                break;
            }
        }
    }

    Value parse_value(int depth) {
        if (at_end()) fail_eof("expected a value");
        Value v;
        v.line = line_;
        v.column = column_at(pos_);
        char c = peek();
        switch (c) {
            case '{': parse_object(v, depth); break;
            case '[': parse_array(v, depth); break;
            case '"': v.type = Type::String; v.string = parse_string(); break;
            case 't': expect_word("true"); v.type = Type::Bool; v.boolean = true; break;
            case 'f': expect_word("false"); v.type = Type::Bool; v.boolean = false; break;
            case 'n': expect_word("null"); v.type = Type::Null; break;
            default:
                if (c == '-' || c == '+' || (c >= '0' && c <= '9') || c == '.' || c == 'N' || c == 'I' || c == 'i') {
                    v.type = Type::Number;
                    v.number = parse_number();
                } else if (c == '\'') {
                    fail_here("strings must use double quotes, not single quotes");
                } else if (c == ']' || c == '}' || c == ',') {
                    fail_here(std::string("expected a value before '") + c + "'");
                } else {
                    fail_here("expected a value, found " + describe_char());
                }
        }
        return v;
    }

    // Reads an identifier-like word so "tru", "nul" or "True" get one clear message.
    std::string_view read_word() {
        size_t b = pos_, e = pos_;
        while (e < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[e])) || text_[e] == '_')) ++e;
        return text_.substr(b, e - b);
    }

    void expect_word(std::string_view word) {
        std::string_view w = read_word();
        auto lower = [](std::string_view x) { std::string r(x); for (char& ch : r) ch = char(std::tolower(static_cast<unsigned char>(ch))); return r; };
        if (const std::string lw = lower(w); lw == "nan" || lw == "inf" || lw == "infinity")
            fail_here("invalid number '" + std::string(w) + "': NaN and Infinity are not valid JSON numbers");
        if (w != word) fail_here("invalid literal '" + std::string(w) + "' (expected true, false or null)");
        pos_ += word.size();
    }

    double parse_number() {
        const size_t start = pos_;
        const uint32_t col = column_at(pos_);
        size_t p = pos_;
        auto digit = [&](size_t i) { return i < text_.size() && text_[i] >= '0' && text_[i] <= '9'; };
        // The whole token as the user sees it, for the message.
        auto token = [&]() {
            size_t e = start;
            while (e < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[e])) || text_[e] == '.' ||
                                        text_[e] == '+' || text_[e] == '-'))
                ++e;
            return std::string(text_.substr(start, e - start));
        };
        auto invalid = [&](const char* why) {
            fail_at(line_, col, "invalid number '" + token() + "': " + why);
        };
        if (p < text_.size() && text_[p] == '-') ++p;
        if (p < text_.size() && (text_[p] == 'N' || text_[p] == 'I' || text_[p] == 'i' || text_[p] == 'n'))
            fail_at(line_, col, "invalid number '" + token() + "': NaN and Infinity are not valid JSON numbers");
        if (text_[start] == '+') invalid("a leading '+' is not allowed");
        if (p < text_.size() && text_[p] == '.') invalid("a digit must come before '.'");
        if (!digit(p)) invalid("expected a digit");
        if (text_[p] == '0' && digit(p + 1)) invalid("leading zeros are not allowed");
        while (digit(p)) ++p;
        if (p < text_.size() && text_[p] == '.') {
            ++p;
            if (!digit(p)) invalid("expected a digit after '.'");
            while (digit(p)) ++p;
        }
        if (p < text_.size() && (text_[p] == 'e' || text_[p] == 'E')) {
            ++p;
            if (p < text_.size() && (text_[p] == '+' || text_[p] == '-')) ++p;
            if (!digit(p)) invalid("expected a digit in the exponent");
            while (digit(p)) ++p;
        }
        // Glued letters ("12px", "0x10") are a broken token, not a number followed by junk.
        if (p < text_.size() && (std::isalpha(static_cast<unsigned char>(text_[p])) || text_[p] == '_' || text_[p] == '.'))
            invalid("unexpected characters after the number");
        double value = 0;
        auto [end, ec] = std::from_chars(text_.data() + start, text_.data() + p, value);
        if (ec == std::errc::result_out_of_range) {
            // from_chars reports underflow and overflow alike; underflow (1e-400) is just zero.
            if (decimal_magnitude(start, p) < 0) { pos_ = p; return 0.0; }
            invalid("out of the range of a double");
        }
        if (ec != std::errc() || end != text_.data() + p) invalid("not a number");
        if (!std::isfinite(value)) invalid("out of the range of a double");
        pos_ = p;
        return value;
    }

    // Power of ten of the leading significant digit of the (grammar-checked) number in [b, e).
    // Only its sign matters: from_chars flags both overflow and underflow as out of range.
    long decimal_magnitude(size_t b, size_t e) const {
        size_t i = b + (text_[b] == '-' ? 1 : 0);
        while (i < e && text_[i] == '0') ++i;
        long int_digits = 0;
        while (i < e && text_[i] >= '0' && text_[i] <= '9') { ++int_digits; ++i; }
        long m = int_digits - 1;
        if (i < e && text_[i] == '.') {
            ++i;
            long zeros = 0;
            while (i < e && text_[i] == '0') { ++zeros; ++i; }
            if (int_digits == 0) m = -(zeros + 1);
            while (i < e && text_[i] >= '0' && text_[i] <= '9') ++i;
        }
        long exp = 0;
        if (i < e && (text_[i] == 'e' || text_[i] == 'E')) {
            ++i;
            const bool neg = text_[i] == '-';
            if (text_[i] == '+' || text_[i] == '-') ++i;
            for (; i < e; ++i) exp = std::min<long>(exp * 10 + (text_[i] - '0'), 100000000L);
            if (neg) exp = -exp;
        }
        return m + exp;
    }

    static void append_utf8(std::string& out, uint32_t cp) {
        if (cp < 0x80) out += char(cp);
        else if (cp < 0x800) { out += char(0xC0 | (cp >> 6)); out += char(0x80 | (cp & 0x3F)); }
        else if (cp < 0x10000) {
            out += char(0xE0 | (cp >> 12)); out += char(0x80 | ((cp >> 6) & 0x3F)); out += char(0x80 | (cp & 0x3F));
        } else {
            out += char(0xF0 | (cp >> 18)); out += char(0x80 | ((cp >> 12) & 0x3F));
            out += char(0x80 | ((cp >> 6) & 0x3F)); out += char(0x80 | (cp & 0x3F));
        }
    }

    uint32_t read_hex4(size_t p, uint32_t esc_line, uint32_t esc_col) {
        if (p + 4 > text_.size()) fail_at(esc_line, esc_col, "unterminated string (in a \\u escape)");
        uint32_t v = 0;
        for (size_t i = p; i < p + 4; ++i) {
            char c = text_[i];
            v <<= 4;
            if (c >= '0' && c <= '9') v |= uint32_t(c - '0');
            else if (c >= 'a' && c <= 'f') v |= uint32_t(c - 'a' + 10);
            else if (c >= 'A' && c <= 'F') v |= uint32_t(c - 'A' + 10);
            else fail_at(esc_line, esc_col, "invalid \\u escape: expected 4 hex digits");
        }
        return v;
    }

    // Length of a valid UTF-8 sequence starting at p, or 0 when it is malformed
    // (overlong forms, surrogates and code points above U+10FFFF are rejected).
    size_t utf8_length(size_t p) const {
        auto b = [&](size_t i) { return i < text_.size() ? static_cast<unsigned char>(text_[i]) : 0u; };
        auto cont = [&](size_t i) { return (b(i) & 0xC0) == 0x80; };
        unsigned c = b(p);
        if (c >= 0xC2 && c <= 0xDF) return cont(p + 1) ? 2 : 0;
        if (c >= 0xE0 && c <= 0xEF) {
            if (!cont(p + 1) || !cont(p + 2)) return 0;
            unsigned c1 = b(p + 1);
            if (c == 0xE0 && c1 < 0xA0) return 0;
            if (c == 0xED && c1 >= 0xA0) return 0;
            return 3;
        }
        if (c >= 0xF0 && c <= 0xF4) {
            if (!cont(p + 1) || !cont(p + 2) || !cont(p + 3)) return 0;
            unsigned c1 = b(p + 1);
            if (c == 0xF0 && c1 < 0x90) return 0;
            if (c == 0xF4 && c1 >= 0x90) return 0;
            return 4;
        }
        return 0;
    }

    std::string parse_string() {
        const uint32_t l = line_, col = column_at(pos_);
        ++pos_;  // opening quote
        std::string out;
        for (;;) {
            if (at_end()) fail_at(l, col, "unterminated string");
            const unsigned char c = static_cast<unsigned char>(peek());
            if (c == '"') { ++pos_; return out; }
            if (c == '\n') fail_at(l, col, "unterminated string (strings cannot span lines; write \\n)");
            if (c < 0x20) {
                char buf[96];
                std::snprintf(buf, sizeof buf, "control character U+%04X in string (escape it)", c);
                fail_here(buf);
            }
            if (c == '\\') {
                const uint32_t ecol = column_at(pos_);
                if (pos_ + 1 >= text_.size()) fail_at(l, col, "unterminated string");
                const char e = text_[pos_ + 1];
                pos_ += 2;
                switch (e) {
                    case '"': out += '"'; break;
                    case '\\': out += '\\'; break;
                    case '/': out += '/'; break;
                    case 'b': out += '\b'; break;
                    case 'f': out += '\f'; break;
                    case 'n': out += '\n'; break;
                    case 'r': out += '\r'; break;
                    case 't': out += '\t'; break;
                    case 'u': {
                        uint32_t cp = read_hex4(pos_, line_, ecol);
                        pos_ += 4;
                        if (cp >= 0xD800 && cp <= 0xDBFF) {
                            // A high surrogate must be followed by an escaped low surrogate.
                            if (pos_ + 1 < text_.size() && text_[pos_] == '\\' && text_[pos_ + 1] == 'u') {
                                uint32_t lo = read_hex4(pos_ + 2, line_, column_at(pos_));
                                if (lo >= 0xDC00 && lo <= 0xDFFF) {
                                    cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
                                    pos_ += 6;
                                } else {
                                    fail_at(line_, ecol, "invalid \\u escape: high surrogate not followed by a low surrogate");
                                }
                            } else {
                                fail_at(line_, ecol, "invalid \\u escape: high surrogate not followed by a low surrogate");
                            }
                        } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
                            fail_at(line_, ecol, "invalid \\u escape: unpaired low surrogate");
                        }
                        append_utf8(out, cp);
                        break;
                    }
                    default: {
                        std::string shown = (static_cast<unsigned char>(e) >= 0x20 && static_cast<unsigned char>(e) < 0x7f)
                                                ? std::string(1, e) : std::string("?");
                        fail_at(line_, ecol, "invalid escape '\\" + shown + "' in string");
                    }
                }
                continue;
            }
            if (c < 0x80) { out += char(c); ++pos_; continue; }
            const size_t n = utf8_length(pos_);
            if (n == 0) fail_here("invalid UTF-8 in string");
            out.append(text_.substr(pos_, n));
            pos_ += n;
        }
    }

    void enter(int depth) {
        if (depth >= max_depth)
            fail_here("nesting deeper than " + std::to_string(max_depth) + " levels");
    }

    void parse_array(Value& v, int depth) {
        enter(depth);
        v.type = Type::Array;
        ++pos_;  // '['
        skip_space();
        if (at_end()) fail_eof("expected a value or ']'");
        if (peek() == ']') { ++pos_; return; }
        for (;;) {
            v.array.push_back(parse_value(depth + 1));
            skip_space();
            if (at_end()) fail_eof("expected ',' or ']' after array element");
            const char c = peek();
            if (c == ']') { ++pos_; return; }
            if (c != ',') fail_here("expected ',' or ']' after array element, found " + describe_char());
            const uint32_t comma_line = line_, comma_col = column_at(pos_);
            ++pos_;
            skip_space();
            if (!at_end() && peek() == ']')
                fail_at(comma_line, comma_col, "trailing comma before ']' (JSON does not allow it)");
        }
    }

    void parse_object(Value& v, int depth) {
        enter(depth);
        v.type = Type::Object;
        ++pos_;  // '{'
        skip_space();
        if (at_end()) fail_eof("expected a key or '}'");
        if (peek() == '}') { ++pos_; return; }
        for (;;) {
            if (at_end()) fail_eof("expected a key");
            if (peek() != '"') {
                if (peek() == '\'') fail_here("keys must use double quotes, not single quotes");
                fail_here("expected a string key in double quotes, found " + describe_char());
            }
            const uint32_t kl = line_, kc = column_at(pos_);
            std::string key = parse_string();
            for (size_t i = 0; i < v.object.size(); ++i) {
                if (v.object[i].first == key) {
                    // Not a syntax error: keep going so later mistakes are reported too.
                    diag_.error(loc_at(kl, kc), "duplicate key '" + key + "' (first defined at " +
                                                    std::to_string(v.key_lines[i]) + ":" +
                                                    std::to_string(v.key_columns[i]) + ")");
                    semantic_errors_ = true;
                    break;
                }
            }
            skip_space();
            if (at_end()) fail_eof("expected ':' after object key");
            if (peek() != ':') fail_here("expected ':' after object key '" + key + "', found " + describe_char());
            ++pos_;
            skip_space();
            Value member = parse_value(depth + 1);
            v.object.push_back(Member{std::move(key), std::move(member)});
            v.key_lines.push_back(kl);
            v.key_columns.push_back(kc);
            v.key_used.push_back(false);
            skip_space();
            if (at_end()) fail_eof("expected ',' or '}' after object member");
            const char c = peek();
            if (c == '}') { ++pos_; return; }
            if (c != ',') fail_here("expected ',' or '}' after object member, found " + describe_char());
            const uint32_t comma_line = line_, comma_col = column_at(pos_);
            ++pos_;
            skip_space();
            if (!at_end() && peek() == '}')
                fail_at(comma_line, comma_col, "trailing comma before '}' (JSON does not allow it)");
        }
    }
};

}  // namespace

std::optional<Value> parse(std::string_view text, const std::string& file_name, Diagnostics& diag) {
    return Parser(text, file_name, diag).run();
}

std::string escape(std::string_view s) {
    std::string o;
    o.reserve(s.size());
    for (char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += c;
        } else if (static_cast<unsigned char>(c) < 0x20) {
            char b[8];
            std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
            o += b;
        } else {
            o += c;
        }
    }
    return o;
}

}  // namespace neumann::json
