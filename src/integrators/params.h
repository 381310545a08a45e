// Typed integrator parameters: each integrator declares its own (name, type, default, range, doc)
// next to its class; the scene's integrator block and `--param NAME=VALUE` are checked against
// that declaration, and the integrator is made with the checked values.
#pragma once
#include <string>
#include <variant>
#include <vector>
#include "core/diagnostics.h"
#include "scene_file/render_settings.h"

namespace neumann {

enum class ParamType { Bool, Int, Float, String };
const char* param_type_name(ParamType t);  // "bool", "int", "float", "string" ("enum" with choices)

using ParamValue = std::variant<bool, int, float, std::string>;

/// One parameter an integrator reads. Numbers are checked against [lo, hi]; a string with
/// choices is an enum and must be one of them.
struct ParamDecl {
    std::string name;
    ParamType type = ParamType::Bool;
    ParamValue default_value;
    double lo = -1e300, hi = 1e300;
    std::vector<std::string> choices;
    std::string doc;  // one line
};

/// Everything one integrator reads, in the order `neumann info --integrators` lists it.
using ParamSpec = std::vector<ParamDecl>;

ParamDecl bool_param(std::string name, bool def, std::string doc);
ParamDecl int_param(std::string name, int def, int lo, int hi, std::string doc);
ParamDecl float_param(std::string name, float def, float lo, float hi, std::string doc);
ParamDecl string_param(std::string name, std::string def, std::string doc, std::vector<std::string> choices = {});

/// "true", "3", "0.25", "" or "sobol" as a user writes it.
std::string format_param_value(const ParamValue& v);
/// "[0, 65536]", ">= 0", "one of a, b" or "" when anything of the type is allowed.
std::string describe_range(const ParamDecl& d);

/// Checked values for every declared parameter (defaults where nothing was given).
class ParamSet {
  public:
    ParamSet() = default;
    explicit ParamSet(const ParamSpec& spec);
    /// Replaces a declared parameter's value; the caller has checked it (check_param).
    void set(const std::string& name, ParamValue v);
    bool get_bool(const std::string& name) const;
    int get_int(const std::string& name) const;
    float get_float(const std::string& name) const;
    const std::string& get_string(const std::string& name) const;

  private:
    const ParamValue& get(const std::string& name) const;  // throws std::logic_error if undeclared
    std::vector<std::pair<std::string, ParamValue>> values_;
};

/// Converts a scene value (bool, number or string, as the loader read it) to d's type and checks
/// its range; on failure returns false and sets error (the message without location).
bool check_param(const ParamDecl& d, const IntegratorParamEntry::Value& in, ParamValue& out, std::string& error);
/// Same for text from the command line ("true", "0.5", "sobol").
bool parse_param_text(const ParamDecl& d, const std::string& text, ParamValue& out, std::string& error);

/// "unknown key 'x' for the path integrator; did you mean 'y'?" (or the list of its keys).
std::string unknown_param_message(const ParamSpec& spec, const std::string& integrator, const std::string& name,
                                  const char* noun = "key");

/// Checks the scene's integrator block entries against spec into set; errors go to diag at the
/// entries' locations.
void apply_scene_params(const ParamSpec& spec, const std::string& integrator,
                        const std::vector<IntegratorParamEntry>& entries, ParamSet& set, Diagnostics& diag);

}  // namespace neumann
