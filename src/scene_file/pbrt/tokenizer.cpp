// Tokens of pbrt-v4 scene files. Numbers are read with from_chars, so "1.5.2" or "3x" is one bad
// token with its location rather than two silent ones.
#include "scene_file/pbrt/tokenizer.h"

#include <charconv>

namespace neumann::pbrt {

const char* token_kind_name(Token::Kind kind) {
    switch (kind) {
        case Token::Kind::Word: return "a word";
        case Token::Kind::String: return "a string";
        case Token::Kind::Number: return "a number";
        case Token::Kind::OpenBracket: return "'['";
        case Token::Kind::CloseBracket: return "']'";
        case Token::Kind::End: return "the end of the file";
    }
    return "?";
}

char Tokenizer::advance() {
    const char c = text_[pos_++];
    if (c == '\n') { ++line_; column_ = 1; }
    else ++column_;
    return c;
}

void Tokenizer::skip_space_and_comments() {
    while (!at_end()) {
        const char c = text_[pos_];
        if (c == '#') {
            while (!at_end() && text_[pos_] != '\n') advance();
        } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v') {
            advance();
        } else {
            return;
        }
    }
}

const Token& Tokenizer::peek() {
    if (!has_peeked_) { peeked_ = scan(); has_peeked_ = true; }
    return peeked_;
}

Token Tokenizer::next() {
    if (has_peeked_) { has_peeked_ = false; return std::move(peeked_); }
    return scan();
}

namespace {

bool is_delimiter(char c) {
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v' || c == '"' || c == '[' || c == ']' || c == '#';
}

}  // namespace

Token Tokenizer::scan() {
    Token t;
    if (failed_) return t;
    skip_space_and_comments();
    t.line = line_;
    t.column = column_;
    if (at_end()) return t;
    const char c = text_[pos_];
    if (c == '[' || c == ']') {
        advance();
        t.kind = c == '[' ? Token::Kind::OpenBracket : Token::Kind::CloseBracket;
        t.text = std::string(1, c);
        return t;
    }
    if (c == '"') {
        advance();
        t.kind = Token::Kind::String;
        for (;;) {
            if (at_end() || text_[pos_] == '\n') {
                diag_.error(loc(t), "unterminated string (a string ends with '\"' on the line it starts)");
                failed_ = true;
                return Token{Token::Kind::End, {}, 0, t.line, t.column};
            }
            char ch = advance();
            if (ch == '"') return t;
            if (ch == '\\' && !at_end() && text_[pos_] != '\n') {
                const uint32_t esc_line = line_, esc_col = column_ - 1;
                ch = advance();
                switch (ch) {
                    case 'n': ch = '\n'; break;
                    case 't': ch = '\t'; break;
                    case 'r': ch = '\r'; break;
                    case 'b': ch = '\b'; break;
                    case 'f': ch = '\f'; break;
                    case '\\': case '\'': case '"': break;
                    default:
                        diag_.error(loc(esc_line, esc_col), std::string("unknown escape '\\") + ch + "' in a string");
                        failed_ = true;
                        return Token{Token::Kind::End, {}, 0, t.line, t.column};
                }
            }
            t.text += ch;
        }
    }
    const size_t start = pos_;
    while (!at_end() && !is_delimiter(text_[pos_])) advance();
    t.text = std::string(text_.substr(start, pos_ - start));
    const char first = t.text[0];
    if ((first >= '0' && first <= '9') || first == '-' || first == '+' || first == '.') {
        const char* b = t.text.data() + (first == '+' ? 1 : 0);
        const char* e = t.text.data() + t.text.size();
        auto [end, ec] = std::from_chars(b, e, t.number);
        if (ec == std::errc::result_out_of_range) {
            diag_.error(loc(t), "number '" + t.text + "' is out of range");
            failed_ = true;
            return Token{Token::Kind::End, {}, 0, t.line, t.column};
        }
        if (ec != std::errc() || end != e) {
            diag_.error(loc(t), "bad number '" + t.text + "'");
            failed_ = true;
            return Token{Token::Kind::End, {}, 0, t.line, t.column};
        }
        t.kind = Token::Kind::Number;
        return t;
    }
    t.kind = Token::Kind::Word;
    return t;
}

}  // namespace neumann::pbrt
