// A small JSON reader (RFC 8259 plus // and /* */ comments) that keeps the line and column of
// every value and key, so scene errors can say "file:line:col". Nothing is silently accepted:
// trailing commas, NaN/Infinity, raw control characters and duplicate keys are errors.
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include "core/diagnostics.h"

namespace neumann::json {

enum class Type { Null, Bool, Number, String, Array, Object };

struct Member;

struct Value {
    Type type = Type::Null;
    bool boolean = false;
    double number = 0;
    std::string string;
    std::vector<Value> array;
    std::vector<Member> object;                         // in file order
    uint32_t line = 0, column = 0;                      // where the value starts (1-based)
    std::vector<uint32_t> key_lines, key_columns;       // per object member: where its key starts
    mutable std::vector<bool> key_used;                 // per object member: set by find()

    /// Looks a member up by key and marks it used (so unread keys can be reported later).
    /// Returns nullptr when this is not an object or the key is absent.
    const Value* find(std::string_view key) const;
    bool is_number() const { return type == Type::Number; }
    bool is_string() const { return type == Type::String; }
    bool is_array() const { return type == Type::Array; }
    bool is_object() const { return type == Type::Object; }
    bool is_bool() const { return type == Type::Bool; }
    bool is_null() const { return type == Type::Null; }
    /// "number", "string", "array", "object", "bool" or "null".
    const char* type_name() const;
};

/// An object member. Not std::pair: a pair of an incomplete Value may not be instantiated (clang
/// with libstdc++ rejects it), a plain struct may.
struct Member {
    std::string first;  // the key
    Value second;
};

/// Deepest array/object nesting accepted; deeper input is an error, never a stack overflow.
inline constexpr int max_depth = 256;

/// Parses text. Errors go to diag as "file:line:col: error: ..." (columns count bytes) and the
/// result is nullopt; parsing stops at the first syntax error.
std::optional<Value> parse(std::string_view text, const std::string& file_name, Diagnostics& diag);

const char* type_name(Type t);

/// s as the inside of a JSON string literal (quotes, backslashes and control characters escaped).
std::string escape(std::string_view s);

}  // namespace neumann::json
