// A directive's parameter list, "type name" [values]: parsed with each parameter's location,
// read by name with its type checked, and what no reader asked for reported as ignored.
#pragma once
#include <optional>
#include <string>
#include <vector>

#include "core/diagnostics.h"
#include "math/vec.h"
#include "scene_file/pbrt/tokenizer.h"

namespace neumann::pbrt {

struct Param {
    std::string type;  // integer, float, point2, vector2, point3, vector3, normal3, bool, string,
                       // texture, rgb, blackbody, spectrum (older spellings are normalised)
    std::string name;
    SourceLoc loc;     // of the "type name" string
    std::vector<double> numbers;
    std::vector<std::string> strings;
    std::vector<bool> bools;
    bool used = false;
    size_t count() const { return numbers.size() + strings.size() + bools.size(); }
};

/// The parameters of one directive. Readers report a parameter of the wrong type or count as an
/// error and return the default; unused() lists what was never read.
class ParamSet {
  public:
    std::vector<Param> params;

    /// The parameter of this name (marked used), or nullptr.
    Param* find(const std::string& name);
    const Param* peek(const std::string& name) const;

    float get_float(const std::string& name, float def, Diagnostics& diag);
    int get_int(const std::string& name, int def, Diagnostics& diag);
    bool get_bool(const std::string& name, bool def, Diagnostics& diag);
    std::string get_string(const std::string& name, const std::string& def, Diagnostics& diag);
    std::optional<Vec3f> get_point3(const std::string& name, Diagnostics& diag);
    std::vector<float> get_floats(const std::string& name, Diagnostics& diag);
    std::vector<int> get_ints(const std::string& name, Diagnostics& diag);
    /// point3/vector3/normal3 arrays (type is one of them); empty when absent.
    std::vector<Vec3f> get_vec3s(const std::string& name, const char* type, Diagnostics& diag);
    std::vector<Vec2f> get_vec2s(const std::string& name, Diagnostics& diag);

    /// Checks that p has type `type` (error otherwise).
    static bool expect_type(const Param& p, const char* type, Diagnostics& diag);

    /// A warning for each parameter never read: "'what' does not support parameter 'x'; ignored".
    void warn_unused(const std::string& what, Diagnostics& diag) const;
};

/// Numbers as messages print them.
struct ParamSetFormat { static std::string number(double d); };
inline std::string fmt(double d) { return ParamSetFormat::number(d); }

/// Parses "type name" value pairs after a directive until the next token that cannot start one.
/// Errors (a malformed declaration, a missing ']', values of the wrong kind) go to diag.
ParamSet parse_params(Tokenizer& tok, Diagnostics& diag);

}  // namespace neumann::pbrt
