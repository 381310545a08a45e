// pbrt-v4 parameter lists. Every value is checked against its declared type when parsed, so the
// readers only ever see well-formed parameters.
#include "scene_file/pbrt/parameters.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace neumann::pbrt {

namespace {

const std::vector<std::string>& known_types() {
    static const std::vector<std::string> types = {"integer", "float", "point2", "vector2", "point3", "vector3",
                                                    "normal3", "bool", "string", "texture", "rgb", "blackbody",
                                                    "spectrum"};
    return types;
}

std::string normalised_type(const std::string& t) {
    if (t == "point") return "point3";
    if (t == "vector") return "vector3";
    if (t == "normal") return "normal3";
    if (t == "color") return "rgb";
    return t;
}

/// Numbers per value of a numeric type (0: any count).
size_t group_size(const std::string& type) {
    if (type == "point2" || type == "vector2") return 2;
    if (type == "point3" || type == "vector3" || type == "normal3" || type == "rgb") return 3;
    return 1;
}

bool is_numeric(const std::string& type) {
    return type == "integer" || type == "float" || type == "point2" || type == "vector2" || type == "point3" ||
           type == "vector3" || type == "normal3" || type == "rgb" || type == "blackbody";
}

/// Checks the values of a parsed parameter against its type.
bool check_values(const Param& p, const SourceLoc& values_loc, Diagnostics& diag) {
    const std::string what = "parameter '" + p.name + "' of type " + p.type;
    if (p.count() == 0) { diag.error(values_loc, what + " has no values"); return false; }
    if (is_numeric(p.type)) {
        if (!p.strings.empty() || !p.bools.empty()) { diag.error(values_loc, what + " needs numbers"); return false; }
        const size_t g = group_size(p.type);
        if (p.numbers.size() % g != 0) {
            diag.error(values_loc, what + " needs a multiple of " + std::to_string(g) + " numbers, got " +
                                       std::to_string(p.numbers.size()));
            return false;
        }
        if (p.type == "blackbody" && p.numbers.size() != 1) {
            diag.error(values_loc, what + " needs one temperature in kelvin");
            return false;
        }
        if (p.type == "integer")
            for (double d : p.numbers)
                if (d != std::floor(d) || std::fabs(d) > 2147483647.0) {
                    diag.error(values_loc, what + " needs integers, got " + ParamSetFormat::number(d));
                    return false;
                }
        for (double d : p.numbers)
            if (!std::isfinite(float(d))) {
                diag.error(values_loc, what + ": " + ParamSetFormat::number(d) + " is out of the range of a float");
                return false;
            }
        return true;
    }
    if (p.type == "bool") {
        if (!p.numbers.empty() || !p.strings.empty()) { diag.error(values_loc, what + " needs true or false"); return false; }
        return true;
    }
    if (p.type == "string" || p.type == "texture") {
        if (!p.numbers.empty() || !p.bools.empty()) { diag.error(values_loc, what + " needs strings"); return false; }
        return true;
    }
    // spectrum: wavelength-value pairs, or one string (a named spectrum or a file)
    if (!p.bools.empty() || (!p.strings.empty() && (p.strings.size() != 1 || !p.numbers.empty()))) {
        diag.error(values_loc, what + " needs wavelength-value pairs or one name");
        return false;
    }
    if (p.numbers.size() % 2 != 0 || (p.strings.empty() && p.numbers.size() < 2)) {
        diag.error(values_loc, what + " needs an even count of numbers (wavelength-value pairs), got " +
                                   std::to_string(p.numbers.size()));
        return false;
    }
    return true;
}

/// Adds one value token to p; false when it cannot be a value.
bool add_value(Param& p, const Token& t) {
    if (t.kind == Token::Kind::Number) { p.numbers.push_back(t.number); return true; }
    if (t.kind == Token::Kind::String) {
        if (p.type == "bool" && (t.text == "true" || t.text == "false")) p.bools.push_back(t.text == "true");
        else p.strings.push_back(t.text);
        return true;
    }
    if (t.kind == Token::Kind::Word && (t.text == "true" || t.text == "false")) { p.bools.push_back(t.text == "true"); return true; }
    return false;
}

}  // namespace

std::string ParamSetFormat::number(double d) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.9g", d);
    return buf;
}

ParamSet parse_params(Tokenizer& tok, Diagnostics& diag) {
    ParamSet set;
    while (tok.peek().kind == Token::Kind::String) {
        Token decl = tok.next();
        const SourceLoc decl_loc = tok.loc(decl);
        // "type name": two words separated by blanks.
        Param p;
        p.loc = decl_loc;
        {
            size_t a = decl.text.find_first_not_of(" \t");
            size_t b = a == std::string::npos ? a : decl.text.find_first_of(" \t", a);
            size_t c = b == std::string::npos ? b : decl.text.find_first_not_of(" \t", b);
            size_t d = c == std::string::npos ? c : decl.text.find_first_of(" \t", c);
            size_t e = d == std::string::npos ? d : decl.text.find_first_not_of(" \t", d);
            if (c == std::string::npos || e != std::string::npos) {
                diag.error(decl_loc, "expected a parameter declaration \"type name\", got \"" + decl.text + "\"");
                return set;
            }
            p.type = normalised_type(decl.text.substr(a, b - a));
            p.name = decl.text.substr(c, d == std::string::npos ? std::string::npos : d - c);
        }
        if (std::find(known_types().begin(), known_types().end(), p.type) == known_types().end()) {
            std::string msg = "unknown parameter type '" + p.type + "' in \"" + decl.text + "\"";
            const std::string near = closest_match(p.type, known_types());
            msg += near.empty() ? "" : "; did you mean '" + near + "'?";
            diag.error(decl_loc, msg);
            return set;
        }
        const Token& first = tok.peek();
        const SourceLoc values_loc = tok.loc(first);
        if (first.kind == Token::Kind::OpenBracket) {
            tok.next();
            for (;;) {
                const Token& t = tok.peek();
                if (t.kind == Token::Kind::CloseBracket) { tok.next(); break; }
                if (t.kind == Token::Kind::End || t.kind == Token::Kind::OpenBracket ||
                    (t.kind == Token::Kind::Word && t.text != "true" && t.text != "false")) {
                    if (!tok.failed())
                        diag.error(values_loc, "missing ']' after the values of parameter '" + p.name + "' (found " +
                                                   (t.kind == Token::Kind::Word ? "'" + t.text + "'" : token_kind_name(t.kind)) +
                                                   " at " + std::to_string(t.line) + ":" + std::to_string(t.column) + ")");
                    return set;
                }
                add_value(p, tok.next());
            }
        } else if (!add_value(p, first) || (first.kind == Token::Kind::Word && p.bools.empty())) {
            if (!tok.failed())
                diag.error(values_loc, "expected the value of parameter '" + p.name + "', got " +
                                           (first.kind == Token::Kind::Word ? "'" + first.text + "'" : token_kind_name(first.kind)));
            return set;
        } else {
            tok.next();
        }
        if (!check_values(p, values_loc, diag)) return set;
        for (const Param& q : set.params)
            if (q.name == p.name) {
                diag.error(decl_loc, "parameter '" + p.name + "' is given twice (first at " + q.loc.to_string() + ")");
                return set;
            }
        set.params.push_back(std::move(p));
    }
    return set;
}

Param* ParamSet::find(const std::string& name) {
    for (Param& p : params)
        if (p.name == name) { p.used = true; return &p; }
    return nullptr;
}

const Param* ParamSet::peek(const std::string& name) const {
    for (const Param& p : params)
        if (p.name == name) return &p;
    return nullptr;
}

bool ParamSet::expect_type(const Param& p, const char* type, Diagnostics& diag) {
    if (p.type == type) return true;
    diag.error(p.loc, "parameter '" + p.name + "' must be of type " + type + ", not " + p.type);
    return false;
}

namespace {

bool single(const Param& p, Diagnostics& diag) {
    if (p.count() == 1) return true;
    diag.error(p.loc, "parameter '" + p.name + "' takes one value, got " + std::to_string(p.count()));
    return false;
}

}  // namespace

float ParamSet::get_float(const std::string& name, float def, Diagnostics& diag) {
    Param* p = find(name);
    if (!p || !expect_type(*p, "float", diag) || !single(*p, diag)) return def;
    return float(p->numbers[0]);
}

int ParamSet::get_int(const std::string& name, int def, Diagnostics& diag) {
    Param* p = find(name);
    if (!p || !expect_type(*p, "integer", diag) || !single(*p, diag)) return def;
    return int(p->numbers[0]);
}

bool ParamSet::get_bool(const std::string& name, bool def, Diagnostics& diag) {
    Param* p = find(name);
    if (!p || !expect_type(*p, "bool", diag) || !single(*p, diag)) return def;
    return p->bools[0];
}

std::string ParamSet::get_string(const std::string& name, const std::string& def, Diagnostics& diag) {
    Param* p = find(name);
    if (!p || !expect_type(*p, "string", diag) || !single(*p, diag)) return def;
    return p->strings[0];
}

std::optional<Vec3f> ParamSet::get_point3(const std::string& name, Diagnostics& diag) {
    Param* p = find(name);
    if (!p || !expect_type(*p, "point3", diag)) return std::nullopt;
    if (p->numbers.size() != 3) {
        diag.error(p->loc, "parameter '" + p->name + "' takes one point, got " + std::to_string(p->numbers.size() / 3));
        return std::nullopt;
    }
    return Vec3f(float(p->numbers[0]), float(p->numbers[1]), float(p->numbers[2]));
}

std::vector<float> ParamSet::get_floats(const std::string& name, Diagnostics& diag) {
    Param* p = find(name);
    if (!p || !expect_type(*p, "float", diag)) return {};
    return {p->numbers.begin(), p->numbers.end()};
}

std::vector<int> ParamSet::get_ints(const std::string& name, Diagnostics& diag) {
    Param* p = find(name);
    if (!p || !expect_type(*p, "integer", diag)) return {};
    std::vector<int> out;
    out.reserve(p->numbers.size());
    for (double d : p->numbers) out.push_back(int(d));
    return out;
}

std::vector<Vec3f> ParamSet::get_vec3s(const std::string& name, const char* type, Diagnostics& diag) {
    Param* p = find(name);
    if (!p || !expect_type(*p, type, diag)) return {};
    std::vector<Vec3f> out(p->numbers.size() / 3);
    for (size_t i = 0; i < out.size(); ++i)
        out[i] = {float(p->numbers[3 * i]), float(p->numbers[3 * i + 1]), float(p->numbers[3 * i + 2])};
    return out;
}

std::vector<Vec2f> ParamSet::get_vec2s(const std::string& name, Diagnostics& diag) {
    Param* p = find(name);
    if (!p) return {};
    // pbrt-v3 files give uv as a float array; pbrt-v4 as point2.
    if (p->type != "point2" && p->type != "float") { expect_type(*p, "point2", diag); return {}; }
    if (p->numbers.size() % 2 != 0) {
        diag.error(p->loc, "parameter '" + p->name + "' needs pairs of numbers, got " + std::to_string(p->numbers.size()));
        return {};
    }
    std::vector<Vec2f> out(p->numbers.size() / 2);
    for (size_t i = 0; i < out.size(); ++i) out[i] = {float(p->numbers[2 * i]), float(p->numbers[2 * i + 1])};
    return out;
}

void ParamSet::warn_unused(const std::string& what, Diagnostics& diag) const {
    for (const Param& p : params)
        if (!p.used) diag.warning(p.loc, what + " does not support parameter '" + p.name + "'; it is ignored");
}

}  // namespace neumann::pbrt
