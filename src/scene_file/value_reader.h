// Typed, located reads out of a parsed JSON tree: every value keeps its file:line:col and JSON path,
// every number is range-checked, and unknown keys get "did you mean" suggestions.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "math/spectrum.h"
#include "math/transform.h"
#include "scene/loaders/json.h"

namespace neumann {

using json::Value;

/// "parent.key", or "key" at the root.
inline std::string member_path(const std::string& parent, const std::string& key) { return parent.empty() ? key : parent + "." + key; }
inline std::string index_path(const std::string& parent, size_t i) { return parent + "[" + std::to_string(i) + "]"; }

inline std::string list_names(const std::vector<std::string>& names) {
    std::string s;
    for (size_t i = 0; i < names.size(); ++i) s += (i ? ", " : "") + names[i];
    return s.empty() ? "none" : s;
}

/// Reads typed values out of the JSON tree, reporting every problem with its location.
class ValueReader {
  public:
    ValueReader(std::string file, std::string base_dir, Diagnostics& diag)
        : file_(std::move(file)), base_dir_(std::move(base_dir)), diag_(diag) {}

    SourceLoc loc(const Value& v, const std::string& path) const { return {file_, v.line, v.column, path}; }
    void error(const Value& v, const std::string& path, const std::string& msg) { diag_.error(loc(v, path), msg); }
    void warning(const Value& v, const std::string& path, const std::string& msg) { diag_.warning(loc(v, path), msg); }
    Diagnostics& diag() { return diag_; }
    const std::string& file() const { return file_; }

    std::string resolve(const std::string& p) const {
        namespace fs = std::filesystem;
        fs::path fp(p);
        if (fp.is_absolute() || base_dir_.empty()) return p;
        return (fs::path(base_dir_) / fp).lexically_normal().string();
    }

    /// Reports members of obj that were never looked up and are not allowed, suggesting the
    /// closest allowed key. An allowed key is never "unknown", even when a reader returned early
    /// (a missing mesh file) before looking it up.
    void check_keys(const Value& obj, const std::string& path, const std::string& what,
                    const std::vector<std::string>& allowed) {
        if (!obj.is_object()) return;
        for (size_t i = 0; i < obj.object.size(); ++i) {
            if (i < obj.key_used.size() && obj.key_used[i]) continue;
            const std::string& key = obj.object[i].first;
            if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
            SourceLoc l{file_, i < obj.key_lines.size() ? obj.key_lines[i] : obj.line,
                        i < obj.key_columns.size() ? obj.key_columns[i] : obj.column, member_path(path, key)};
            std::string msg = "unknown key '" + key + "' for " + what;
            std::string near = closest_match(key, allowed);
            if (!near.empty()) msg += "; did you mean '" + near + "'?";
            else msg += " (expected one of: " + list_names(allowed) + ")";
            diag_.error(l, msg);
        }
    }

    bool expect_object(const Value& v, const std::string& path, const std::string& what) {
        if (v.is_object()) return true;
        error(v, path, what + " must be an object, not " + std::string(v.type_name()));
        return false;
    }

    /// A number that becomes a float: every float the scene holds comes through here, so a value
    /// that would turn into infinity (1e39) is an error with its location, like NaN.
    std::optional<float> number(const Value& v, const std::string& path) {
        auto d = finite_number(v, path);
        if (!d) return std::nullopt;
        // Doubles from FLT_MAX plus half an ulp on round to infinity; compare before converting
        // (an out-of-range conversion is undefined behaviour).
        constexpr double float_overflow = 0x1.ffffffp127;
        if (std::fabs(*d) >= float_overflow) {
            // Nine digits, so that a value just past the limit does not print as the limit.
            error(v, path, "number " + fmt_num(*d, 9) + " is out of the range of a float (largest magnitude " +
                               fmt_num(double(std::numeric_limits<float>::max()), 9) + ")");
            return std::nullopt;
        }
        return float(*d);
    }

    /// A number kept as a double: integers (a seed needs all 31 bits, which a float lacks).
    std::optional<double> finite_number(const Value& v, const std::string& path) {
        if (!v.is_number()) { error(v, path, std::string("expected a number, not ") + v.type_name()); return std::nullopt; }
        if (!std::isfinite(v.number)) { error(v, path, "number is not finite"); return std::nullopt; }
        return v.number;
    }

    float get_float(const Value& obj, const std::string& key, const std::string& path, float def,
                    float lo = -infinity, float hi = infinity, bool lo_open = false) {
        const Value* v = obj.find(key);
        if (!v) return def;
        std::string p = member_path(path, key);
        auto n = number(*v, p);
        if (!n) return def;
        const float f = *n;
        if (f < lo || f > hi || (lo_open && f == lo)) {
            std::string range = std::isinf(hi) ? (lo_open ? "> " : ">= ") + fmt_num(lo)
                                               : "in [" + fmt_num(lo) + ", " + fmt_num(hi) + "]";
            error(*v, p, "'" + key + "' must be " + range + ", got " + fmt_num(f));
            return def;
        }
        return f;
    }

    int get_int(const Value& obj, const std::string& key, const std::string& path, int def, int lo, int hi) {
        const Value* v = obj.find(key);
        if (!v) return def;
        std::string p = member_path(path, key);
        auto n = finite_number(*v, p);
        if (!n) return def;
        if (*n != std::floor(*n)) { error(*v, p, "'" + key + "' must be an integer, got " + fmt_num(*n)); return def; }
        if (*n < lo || *n > hi) {
            error(*v, p, "'" + key + "' must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + fmt_num(*n));
            return def;
        }
        return int(*n);
    }

    bool get_bool(const Value& obj, const std::string& key, const std::string& path, bool def) {
        const Value* v = obj.find(key);
        if (!v) return def;
        if (!v->is_bool()) { error(*v, member_path(path, key), std::string("'") + key + "' must be true or false, not " + v->type_name()); return def; }
        return v->boolean;
    }

    std::optional<std::string> get_string(const Value& obj, const std::string& key, const std::string& path, bool required) {
        const Value* v = obj.find(key);
        if (!v) {
            if (required) error(obj, path, "missing required key '" + key + "'");
            return std::nullopt;
        }
        if (!v->is_string()) { error(*v, member_path(path, key), std::string("'") + key + "' must be a string, not " + v->type_name()); return std::nullopt; }
        return v->string;
    }

    /// A 3-vector. required: missing is an error; otherwise def is returned.
    std::optional<Vec3f> vec3(const Value& v, const std::string& path) {
        if (!v.is_array()) { error(v, path, std::string("expected an array of 3 numbers, not ") + v.type_name()); return std::nullopt; }
        if (v.array.size() != 3) { error(v, path, "expected an array of 3 numbers, got " + std::to_string(v.array.size()) + " elements"); return std::nullopt; }
        Vec3f r;
        for (int i = 0; i < 3; ++i) {
            auto n = number(v.array[size_t(i)], index_path(path, size_t(i)));
            if (!n) return std::nullopt;
            r[i] = *n;
        }
        return r;
    }
    std::optional<Vec3f> get_vec3(const Value& obj, const std::string& key, const std::string& path, bool required) {
        const Value* v = obj.find(key);
        if (!v) {
            if (required) error(obj, path, "missing required key '" + key + "'");
            return std::nullopt;
        }
        return vec3(*v, member_path(path, key));
    }

    /// An RGB value: a 3-array or a single number (grey). Negative components are errors.
    std::optional<Spectrum> spectrum(const Value& v, const std::string& path, const std::string& key) {
        Spectrum s;
        if (v.is_number()) {
            auto n = number(v, path);
            if (!n) return std::nullopt;
            s = Spectrum(*n);
        } else {
            auto r = vec3(v, path);
            if (!r) return std::nullopt;
            s = Spectrum(r->x, r->y, r->z);
        }
        if (s.r < 0 || s.g < 0 || s.b < 0) { error(v, path, "'" + key + "' must not be negative"); return std::nullopt; }
        return s;
    }
    std::optional<Spectrum> get_spectrum(const Value& obj, const std::string& key, const std::string& path, bool required) {
        const Value* v = obj.find(key);
        if (!v) {
            if (required) error(obj, path, "missing required key '" + key + "'");
            return std::nullopt;
        }
        return spectrum(*v, member_path(path, key), key);
    }

    static std::string fmt_num(double f, int digits = 6) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.*g", digits, f);
        return buf;
    }

  private:
    std::string file_, base_dir_;
    Diagnostics& diag_;
};


/// Parses {"scale": s | [x,y,z], "rotate": {"axis", "angle"} | [...], "translate": [...], "matrix": [16]}
/// into translate * rotate * scale * matrix.
Transform read_transform(ValueReader& r, const Value& v, const std::string& path);

}  // namespace neumann
