#include "integrators/params.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace neumann {

namespace {

std::string fmt_num(double f) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.6g", f);
    return buf;
}

std::string list(const std::vector<std::string>& names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
    return s.empty() ? "none" : s;
}

bool in_range(const ParamDecl& d, double x, std::string& error) {
    if (x >= d.lo && x <= d.hi) return true;
    error = "'" + d.name + "' must be " + describe_range(d) + ", got " + fmt_num(x);
    return false;
}

bool check_number(const ParamDecl& d, double x, ParamValue& out, std::string& error) {
    if (d.type == ParamType::Int) {
        if (x != std::floor(x)) { error = "'" + d.name + "' must be an integer, got " + fmt_num(x); return false; }
        if (!in_range(d, x, error)) return false;
        out = int(x);
        return true;
    }
    if (!in_range(d, x, error)) return false;
    if (std::fabs(x) > double(std::numeric_limits<float>::max())) {
        error = "'" + d.name + "' is out of the range of a float, got " + fmt_num(x);
        return false;
    }
    out = float(x);
    return true;
}

bool check_string(const ParamDecl& d, const std::string& s, ParamValue& out, std::string& error) {
    if (!d.choices.empty() && std::find(d.choices.begin(), d.choices.end(), s) == d.choices.end()) {
        const std::string near = closest_match(s, d.choices);
        error = "'" + d.name + "' must be one of " + list(d.choices) + ", got '" + s + "'" +
                (near.empty() ? "" : "; did you mean '" + near + "'?");
        return false;
    }
    out = s;
    return true;
}

}  // namespace

const char* param_type_name(ParamType t) {
    switch (t) {
        case ParamType::Bool: return "bool";
        case ParamType::Int: return "int";
        case ParamType::Float: return "float";
        case ParamType::String: return "string";
    }
    return "?";
}

ParamDecl bool_param(std::string name, bool def, std::string doc) {
    return {std::move(name), ParamType::Bool, def, 0, 1, {}, std::move(doc)};
}
ParamDecl int_param(std::string name, int def, int lo, int hi, std::string doc) {
    return {std::move(name), ParamType::Int, def, double(lo), double(hi), {}, std::move(doc)};
}
ParamDecl float_param(std::string name, float def, float lo, float hi, std::string doc) {
    return {std::move(name), ParamType::Float, def, double(lo), double(hi), {}, std::move(doc)};
}
ParamDecl string_param(std::string name, std::string def, std::string doc, std::vector<std::string> choices) {
    return {std::move(name), ParamType::String, std::move(def), 0, 0, std::move(choices), std::move(doc)};
}

std::string format_param_value(const ParamValue& v) {
    if (const bool* b = std::get_if<bool>(&v)) return *b ? "true" : "false";
    if (const int* i = std::get_if<int>(&v)) return std::to_string(*i);
    if (const float* f = std::get_if<float>(&v)) {
        // The shortest text that reads back as the same float (2/3 needs nine digits), so that a
        // default copied from `info --integrators` is the default.
        char buf[40];
        for (int digits = 6; digits <= 9; ++digits) {
            std::snprintf(buf, sizeof buf, "%.*g", digits, double(*f));
            if (std::strtof(buf, nullptr) == *f) break;
        }
        return buf;
    }
    return "\"" + std::get<std::string>(v) + "\"";
}

std::string describe_range(const ParamDecl& d) {
    if (d.type == ParamType::Bool) return "true or false";
    if (d.type == ParamType::String) return d.choices.empty() ? "" : "one of " + list(d.choices);
    const bool no_hi = d.hi >= 1e300 || std::isinf(d.hi);
    // Integers as integers: 1e+09 reads as a float.
    auto num = [&](double x) { return d.type == ParamType::Int ? std::to_string(int64_t(x)) : fmt_num(x); };
    if (no_hi) return ">= " + num(d.lo);
    return "in [" + num(d.lo) + ", " + num(d.hi) + "]";
}

ParamSet::ParamSet(const ParamSpec& spec) {
    for (const ParamDecl& d : spec) values_.emplace_back(d.name, d.default_value);
}

void ParamSet::set(const std::string& name, ParamValue v) {
    for (auto& [n, value] : values_)
        if (n == name) { value = std::move(v); return; }
    throw std::logic_error("parameter '" + name + "' is not declared");
}

const ParamValue& ParamSet::get(const std::string& name) const {
    for (const auto& [n, value] : values_)
        if (n == name) return value;
    throw std::logic_error("parameter '" + name + "' is not declared");
}

bool ParamSet::get_bool(const std::string& name) const { return std::get<bool>(get(name)); }
int ParamSet::get_int(const std::string& name) const { return std::get<int>(get(name)); }
float ParamSet::get_float(const std::string& name) const { return std::get<float>(get(name)); }
const std::string& ParamSet::get_string(const std::string& name) const { return std::get<std::string>(get(name)); }

bool check_param(const ParamDecl& d, const IntegratorParamEntry::Value& in, ParamValue& out, std::string& error) {
    const char* given = std::holds_alternative<bool>(in) ? "bool" : std::holds_alternative<double>(in) ? "number" : "string";
    switch (d.type) {
        case ParamType::Bool:
            if (const bool* b = std::get_if<bool>(&in)) { out = *b; return true; }
            error = "'" + d.name + "' must be true or false, not " + given;
            return false;
        case ParamType::Int:
        case ParamType::Float:
            if (const double* x = std::get_if<double>(&in)) return check_number(d, *x, out, error);
            error = "'" + d.name + "' must be a number, not " + given;
            return false;
        case ParamType::String:
            if (const std::string* s = std::get_if<std::string>(&in)) return check_string(d, *s, out, error);
            error = "'" + d.name + "' must be a string, not " + given;
            return false;
    }
    return false;
}

bool parse_param_text(const ParamDecl& d, const std::string& text, ParamValue& out, std::string& error) {
    switch (d.type) {
        case ParamType::Bool:
            if (text == "true" || text == "false") { out = text == "true"; return true; }
            error = "'" + d.name + "' must be true or false, got '" + text + "'";
            return false;
        case ParamType::Int:
        case ParamType::Float: {
            char* end = nullptr;
            const double x = text.empty() ? 0 : std::strtod(text.c_str(), &end);
            if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(x)) {
                error = "'" + d.name + "' must be a number, got '" + text + "'";
                return false;
            }
            return check_number(d, x, out, error);
        }
        case ParamType::String: return check_string(d, text, out, error);
    }
    return false;
}

std::string unknown_param_message(const ParamSpec& spec, const std::string& integrator, const std::string& name,
                                  const char* noun) {
    std::vector<std::string> names;
    for (const ParamDecl& d : spec) names.push_back(d.name);
    std::string msg = std::string("unknown ") + noun + " '" + name + "' for the " + integrator + " integrator";
    const std::string near = closest_match(name, names);
    if (!near.empty()) msg += "; did you mean '" + near + "'?";
    else msg += " (expected one of: " + list(names) + ")";
    return msg;
}

void apply_scene_params(const ParamSpec& spec, const std::string& integrator,
                        const std::vector<IntegratorParamEntry>& entries, ParamSet& set, Diagnostics& diag) {
    for (const IntegratorParamEntry& e : entries) {
        const ParamDecl* decl = nullptr;
        for (const ParamDecl& d : spec)
            if (d.name == e.name) decl = &d;
        if (!decl) { diag.error(e.key_loc, unknown_param_message(spec, integrator, e.name)); continue; }
        ParamValue v;
        std::string error;
        if (check_param(*decl, e.value, v, error)) set.set(e.name, std::move(v));
        else diag.error(e.value_loc, error);
    }
}

}  // namespace neumann
