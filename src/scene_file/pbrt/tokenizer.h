// The tokens of a pbrt-v4 scene file: words (directive names, true/false), quoted strings,
// numbers and brackets, each with its file:line:col; '#' starts a comment to the end of the line.
#pragma once
#include <cstdint>
#include <string>
#include <string_view>

#include "core/diagnostics.h"

namespace neumann::pbrt {

struct Token {
    enum class Kind { Word, String, Number, OpenBracket, CloseBracket, End };
    Kind kind = Kind::End;
    std::string text;   // a string's content without quotes and with escapes resolved; a word's or number's spelling
    double number = 0;  // for Number
    uint32_t line = 0, column = 0;
};

const char* token_kind_name(Token::Kind kind);

/// Reads tokens one at a time from a file's text, which must outlive it. A malformed token
/// (an unterminated string, a bad number) is an error and ends the file: the tokenizer then
/// returns End.
class Tokenizer {
  public:
    Tokenizer(std::string_view text, std::string file, Diagnostics& diag) : text_(text), file_(std::move(file)), diag_(diag) {}

    Token next();
    const Token& peek();
    const std::string& file() const { return file_; }
    bool failed() const { return failed_; }  // a malformed token ended the file
    SourceLoc loc(const Token& t) const { return {file_, t.line, t.column, {}}; }
    SourceLoc loc(uint32_t line, uint32_t column) const { return {file_, line, column, {}}; }

  private:
    Token scan();
    void skip_space_and_comments();
    bool at_end() const { return pos_ >= text_.size(); }
    char advance();

    std::string_view text_;
    std::string file_;
    Diagnostics& diag_;
    size_t pos_ = 0;
    uint32_t line_ = 1, column_ = 1;
    bool failed_ = false;
    bool has_peeked_ = false;
    Token peeked_;
};

}  // namespace neumann::pbrt
