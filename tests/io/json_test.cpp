// JSON reader: accepted grammar, value locations, and one golden message per error class.
#include <gtest/gtest.h>
#include <cmath>
#include "scene/loaders/json.h"

using namespace neumann;

namespace {

std::optional<json::Value> parse_ok(std::string_view text) {
    Diagnostics d;
    auto v = json::parse(text, "t.json", d);
    EXPECT_TRUE(v.has_value()) << d.to_string();
    EXPECT_FALSE(d.has_errors()) << d.to_string();
    return v;
}

// Parses text that must fail and returns the first message, e.g. "t.json:1:5: error: ...".
std::string first_error(std::string_view text) {
    Diagnostics d;
    auto v = json::parse(text, "t.json", d);
    EXPECT_FALSE(v.has_value()) << "accepted: " << text;
    EXPECT_TRUE(d.has_errors());
    return d.entries().empty() ? std::string() : d.entries().front().to_string();
}

}  // namespace

TEST(Json, ParsesEveryTypeWithLocations) {
    auto v = parse_ok("{\n  \"a\": 1.5,\n  \"b\": [true, false, null],\n  \"c\": {\"d\": \"x\"}\n}");
    ASSERT_TRUE(v);
    ASSERT_TRUE(v->is_object());
    EXPECT_EQ(v->line, 1u);
    EXPECT_EQ(v->column, 1u);
    ASSERT_EQ(v->object.size(), 3u);
    EXPECT_EQ(v->object[0].first, "a");
    EXPECT_EQ(v->object[1].first, "b");
    EXPECT_EQ(v->object[2].first, "c");
    EXPECT_EQ(v->key_lines, (std::vector<uint32_t>{2, 3, 4}));
    EXPECT_EQ(v->key_columns, (std::vector<uint32_t>{3, 3, 3}));
    const json::Value* a = v->find("a");
    ASSERT_TRUE(a);
    EXPECT_TRUE(a->is_number());
    EXPECT_EQ(a->number, 1.5);
    EXPECT_EQ(a->line, 2u);
    EXPECT_EQ(a->column, 8u);
    const json::Value* b = v->find("b");
    ASSERT_TRUE(b && b->is_array());
    ASSERT_EQ(b->array.size(), 3u);
    EXPECT_TRUE(b->array[0].is_bool() && b->array[0].boolean);
    EXPECT_TRUE(b->array[1].is_bool() && !b->array[1].boolean);
    EXPECT_EQ(b->array[2].type, json::Type::Null);
    EXPECT_EQ(b->array[1].column, 15u);
    const json::Value* c = v->find("c");
    ASSERT_TRUE(c && c->is_object());
    EXPECT_EQ(c->find("d")->string, "x");
    EXPECT_EQ(c->find("d")->type_name(), std::string("string"));
    EXPECT_EQ(v->find("zzz"), nullptr);
    EXPECT_EQ(a->find("a"), nullptr);  // not an object
}

TEST(Json, FindMarksMembersUsed) {
    auto v = parse_ok(R"({"x": 1, "y": 2, "z": 3})");
    ASSERT_TRUE(v);
    ASSERT_EQ(v->key_used.size(), 3u);
    EXPECT_FALSE(v->key_used[0] || v->key_used[1] || v->key_used[2]);
    v->find("y");
    EXPECT_FALSE(v->key_used[0]);
    EXPECT_TRUE(v->key_used[1]);
    EXPECT_FALSE(v->key_used[2]);
}

TEST(Json, TypeNames) {
    EXPECT_STREQ(json::type_name(json::Type::Number), "number");
    EXPECT_STREQ(json::type_name(json::Type::String), "string");
    EXPECT_STREQ(json::type_name(json::Type::Array), "array");
    EXPECT_STREQ(json::type_name(json::Type::Object), "object");
    EXPECT_STREQ(json::type_name(json::Type::Bool), "bool");
    EXPECT_STREQ(json::type_name(json::Type::Null), "null");
}

TEST(Json, Numbers) {
    auto v = parse_ok("[0, -0, 12, -3.25, 1e3, 2E-2, 6.02e+23, 1e-400, 1.7976931348623157e308]");
    ASSERT_TRUE(v);
    const auto& a = v->array;
    ASSERT_EQ(a.size(), 9u);
    EXPECT_EQ(a[0].number, 0);
    EXPECT_TRUE(std::signbit(a[1].number));
    EXPECT_EQ(a[2].number, 12);
    EXPECT_EQ(a[3].number, -3.25);
    EXPECT_EQ(a[4].number, 1000);
    EXPECT_DOUBLE_EQ(a[5].number, 0.02);
    EXPECT_DOUBLE_EQ(a[6].number, 6.02e23);
    EXPECT_EQ(a[7].number, 0);  // underflow rounds to zero, as strtod does
    EXPECT_EQ(a[8].number, 1.7976931348623157e308);
}

TEST(Json, TopLevelScalarsAndWhitespace) {
    EXPECT_EQ(parse_ok(" \t\r\n 42 \n")->number, 42);
    EXPECT_EQ(parse_ok("\"s\"")->string, "s");
    EXPECT_EQ(parse_ok("\xEF\xBB\xBF{}")->type, json::Type::Object);  // UTF-8 BOM
    EXPECT_TRUE(parse_ok("[]")->array.empty());
}

TEST(Json, CommentsAreWhitespace) {
    auto v = parse_ok("// header\n{ /* a\n multi-line */ \"k\" /*x*/ : // c\n 7 }\n// end");
    ASSERT_TRUE(v);
    EXPECT_EQ(v->find("k")->number, 7);
    EXPECT_EQ(v->find("k")->line, 4u);
    EXPECT_EQ(v->key_lines[0], 3u);
    EXPECT_EQ(v->key_columns[0], 16u);
}

TEST(Json, StringEscapes) {
    auto v = parse_ok(R"(["a\"b\\c\/d", "\b\f\n\r\t", "\u00e9\u20AC", "\ud83d\ude00", "\u0000x"])");
    ASSERT_TRUE(v);
    const auto& a = v->array;
    EXPECT_EQ(a[0].string, "a\"b\\c/d");
    EXPECT_EQ(a[1].string, "\b\f\n\r\t");
    EXPECT_EQ(a[2].string, "\xC3\xA9\xE2\x82\xAC");      // é €
    EXPECT_EQ(a[3].string, "\xF0\x9F\x98\x80");          // U+1F600 from a surrogate pair
    EXPECT_EQ(a[4].string, std::string("\0x", 2));
    EXPECT_EQ(parse_ok("\"gr\xC3\xBC\xC3\x9F\"")->string, "gr\xC3\xBC\xC3\x9F");  // raw UTF-8 passes
}

// ---- golden messages: text and line:column for each error class ----

TEST(JsonErrors, MissingCommaInObject) {
    EXPECT_EQ(first_error("{\n  \"a\": 1\n  \"b\": 2\n}"),
              "t.json:3:3: error: expected ',' or '}' after object member, found character '\"'");
}

TEST(JsonErrors, MissingCommaInArray) {
    EXPECT_EQ(first_error("[1 2]"), "t.json:1:4: error: expected ',' or ']' after array element, found character '2'");
}

TEST(JsonErrors, TrailingCommas) {
    EXPECT_EQ(first_error("{\"a\": 1,\n}"), "t.json:1:8: error: trailing comma before '}' (JSON does not allow it)");
    EXPECT_EQ(first_error("[1, 2, ]"), "t.json:1:6: error: trailing comma before ']' (JSON does not allow it)");
}

TEST(JsonErrors, UnterminatedString) {
    EXPECT_EQ(first_error("{\"a\": \"abc"), "t.json:1:7: error: unterminated string");
    EXPECT_EQ(first_error("[\n \"ab\ncd\"]"),
              "t.json:2:2: error: unterminated string (strings cannot span lines; write \\n)");
}

TEST(JsonErrors, InvalidNumbers) {
    EXPECT_EQ(first_error("[01]"), "t.json:1:2: error: invalid number '01': leading zeros are not allowed");
    EXPECT_EQ(first_error("[1.]"), "t.json:1:2: error: invalid number '1.': expected a digit after '.'");
    EXPECT_EQ(first_error("[.5]"), "t.json:1:2: error: invalid number '.5': a digit must come before '.'");
    EXPECT_EQ(first_error("[+1]"), "t.json:1:2: error: invalid number '+1': a leading '+' is not allowed");
    EXPECT_EQ(first_error("[1e]"), "t.json:1:2: error: invalid number '1e': expected a digit in the exponent");
    EXPECT_EQ(first_error("[-]"), "t.json:1:2: error: invalid number '-': expected a digit");
    EXPECT_EQ(first_error("[12px]"), "t.json:1:2: error: invalid number '12px': unexpected characters after the number");
    EXPECT_EQ(first_error("[1e999]"), "t.json:1:2: error: invalid number '1e999': out of the range of a double");
    EXPECT_EQ(first_error("[-1e400]"), "t.json:1:2: error: invalid number '-1e400': out of the range of a double");
}

TEST(JsonErrors, NanAndInfinity) {
    const std::string msg = "NaN and Infinity are not valid JSON numbers";
    EXPECT_EQ(first_error("[NaN]"), "t.json:1:2: error: invalid number 'NaN': " + msg);
    EXPECT_EQ(first_error("[ -Infinity]"), "t.json:1:3: error: invalid number '-Infinity': " + msg);
    EXPECT_EQ(first_error("{\"x\": nan}"), "t.json:1:7: error: invalid number 'nan': " + msg);
    EXPECT_EQ(first_error("[inf]"), "t.json:1:2: error: invalid number 'inf': " + msg);
}

TEST(JsonErrors, DuplicateKey) {
    Diagnostics d;
    auto v = json::parse("{\"a\": 1,\n \"a\": 2, \"b\": [1 2]}", "t.json", d);
    EXPECT_FALSE(v);
    ASSERT_EQ(d.entries().size(), 2u);  // the duplicate does not hide the later syntax error
    EXPECT_EQ(d.entries()[0].to_string(), "t.json:2:2: error: duplicate key 'a' (first defined at 1:2)");
    EXPECT_EQ(d.entries()[1].to_string(), "t.json:2:18: error: expected ',' or ']' after array element, found character '2'");
    // Same key in different objects is fine.
    EXPECT_TRUE(parse_ok(R"({"a": {"a": 1}, "b": {"a": 2}})"));
}

TEST(JsonErrors, UnexpectedEndOfInput) {
    EXPECT_EQ(first_error(""), "t.json:1:1: error: unexpected end of input (the file holds no JSON value)");
    EXPECT_EQ(first_error("{\"a\": 1"), "t.json:1:8: error: unexpected end of input: expected ',' or '}' after object member");
    EXPECT_EQ(first_error("[1,\n"), "t.json:2:1: error: unexpected end of input: expected a value");
    EXPECT_EQ(first_error("{\"a\":"), "t.json:1:6: error: unexpected end of input: expected a value");
}

TEST(JsonErrors, ControlCharactersAndEscapes) {
    EXPECT_EQ(first_error("[\"a\tb\"]"), "t.json:1:4: error: control character U+0009 in string (escape it)");
    EXPECT_EQ(first_error("[\"a\\qb\"]"), "t.json:1:4: error: invalid escape '\\q' in string");
    EXPECT_EQ(first_error("[\"\\u12G4\"]"), "t.json:1:3: error: invalid \\u escape: expected 4 hex digits");
    EXPECT_EQ(first_error("[\"\\ud83d\"]"),
              "t.json:1:3: error: invalid \\u escape: high surrogate not followed by a low surrogate");
    EXPECT_EQ(first_error("[\"\\ude00\"]"), "t.json:1:3: error: invalid \\u escape: unpaired low surrogate");
    EXPECT_EQ(first_error("[\"\xC3(\"]"), "t.json:1:3: error: invalid UTF-8 in string");
    EXPECT_EQ(first_error("[\"\xED\xA0\x80\"]"), "t.json:1:3: error: invalid UTF-8 in string");  // encoded surrogate
}

TEST(JsonErrors, SyntaxMisc) {
    EXPECT_EQ(first_error("{'a': 1}"), "t.json:1:2: error: keys must use double quotes, not single quotes");
    EXPECT_EQ(first_error("{a: 1}"), "t.json:1:2: error: expected a string key in double quotes, found character 'a'");
    EXPECT_EQ(first_error("{\"a\" 1}"), "t.json:1:6: error: expected ':' after object key 'a', found character '1'");
    EXPECT_EQ(first_error("[tru]"), "t.json:1:2: error: invalid literal 'tru' (expected true, false or null)");
    EXPECT_EQ(first_error("[True]"), "t.json:1:2: error: expected a value, found character 'T'");
    EXPECT_EQ(first_error("[,1]"), "t.json:1:2: error: expected a value before ','");
    EXPECT_EQ(first_error("{} {}"), "t.json:1:4: error: unexpected character '{' after the top-level value");
    EXPECT_EQ(first_error("[1] /* open"), "t.json:1:5: error: unterminated comment (missing '*/')");
    EXPECT_EQ(first_error("[\x01]"), "t.json:1:2: error: expected a value, found byte 0x01");
}

TEST(JsonErrors, NestingDepthIsBounded) {
    // At the limit: fine. One deeper: an error. Far deeper: still an error, no stack overflow.
    std::string ok = std::string(json::max_depth, '[') + std::string(json::max_depth, ']');
    EXPECT_TRUE(parse_ok(ok));
    std::string deep = std::string(json::max_depth + 1, '[') + std::string(json::max_depth + 1, ']');
    EXPECT_EQ(first_error(deep), "t.json:1:257: error: nesting deeper than 256 levels");
    std::string very_deep(1'000'000, '[');
    EXPECT_EQ(first_error(very_deep), "t.json:1:257: error: nesting deeper than 256 levels");
    std::string objs;
    for (int i = 0; i < 100000; ++i) objs += "{\"a\":";
    EXPECT_NE(first_error(objs).find("nesting deeper than 256 levels"), std::string::npos);
}

TEST(JsonErrors, TruncationNeverCrashes) {
    // Every prefix of a valid document is either valid JSON or reports an error; none may crash.
    const std::string doc = R"({"a": [1, -2.5e3, "x\u00e9\ud83d\ude00"], /* c */ "b": {"c": null, "d": true}})";
    int accepted = 0;
    for (size_t n = 0; n < doc.size(); ++n) {
        Diagnostics d;
        auto v = json::parse(std::string_view(doc).substr(0, n), "t.json", d);
        if (v) ++accepted;
        else EXPECT_TRUE(d.has_errors()) << n;
    }
    EXPECT_EQ(accepted, 0);  // no proper prefix of an object is a document
    EXPECT_TRUE(parse_ok(doc));
}

TEST(JsonEscape, QuotesBackslashesAndControlCharacters) {
    EXPECT_EQ(neumann::json::escape("a\"b\\c\nd"), "a\\\"b\\\\c\\u000ad");
    // What escape writes, parse reads back.
    neumann::Diagnostics diag;
    auto v = neumann::json::parse("\"" + neumann::json::escape("x\t\"y\"\\") + "\"", "t.json", diag);
    ASSERT_TRUE(v) << diag.to_string();
    EXPECT_EQ(v->string, "x\t\"y\"\\");
}
