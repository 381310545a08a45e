// The properties of one Mitsuba 3 plugin element (<float name="fov" value="45"/>, <rgb>, <point>,
// <transform>, ...) with $name substitution from <default>, typed reads that report bad values at
// their file:line:col, nested objects (<bsdf>, <texture>, <ref>, ...), and a warning for every
// property no reader asked for. Private to scene_file/mitsuba/.
#pragma once
#include <map>
#include <set>
#include <optional>
#include <string>
#include <vector>

#include "math/spectrum.h"
#include "math/transform.h"
#include "scene_file/mitsuba/xml_document.h"

namespace neumann::mitsuba {

/// An element of a parsed file.
struct Element {
    pugi::xml_node node;
    const XmlDocument* doc = nullptr;
    std::string tag() const { return node.name(); }
    SourceLoc loc() const { return doc->loc(node); }
    /// Where the attribute's value starts, or the element when it has no such attribute.
    SourceLoc loc(const char* attribute) const;
    bool has(const char* attribute) const { return bool(node.attribute(attribute)); }
};

/// The values of <default name= value=> and the $name substitution in attribute values.
class Substitution {
  public:
    explicit Substitution(Diagnostics& diag) : diag_(diag) {}
    std::map<std::string, std::string> values;
    mutable std::set<std::string> used;  // the names some $name asked for
    /// The attribute with every $name replaced; nullopt after an error (a missing required
    /// attribute, a $name without a value) or when it is absent and optional.
    std::optional<std::string> attr(const Element& e, const char* name, bool required = true) const;
    Diagnostics& diag() const { return diag_; }

  private:
    Diagnostics& diag_;
};

/// Numbers separated by commas and/or white space; an error at the bad one otherwise.
std::optional<std::vector<float>> parse_numbers(const std::string& text, const SourceLoc& at, Diagnostics& diag);
/// Mitsuba's number formatting for messages.
std::string fmt(double d);

struct Property {
    std::string tag;  // integer, float, boolean, string, rgb, spectrum, point, vector, transform
    std::string name;
    Element el;
    bool used = false;
};

class PropertyList {
  public:
    /// Reads the children of plugin: properties, and nested objects (kept in `objects`). Unknown
    /// element names and properties given twice are errors.
    PropertyList(const Element& plugin, const Substitution& sub);

    Element plugin;
    std::vector<Property> props;
    struct Object {
        Element el;
        std::string name;  // its name attribute (which property it is), often empty
        bool used = false;
    };
    std::vector<Object> objects;  // <bsdf>, <texture>, <emitter>, <ref>, ... in file order

    Property* find(const std::string& name);  // marks it used
    const Property* peek(const std::string& name) const;
    SourceLoc loc_of(const std::string& name) const;  // the property's value, else the plugin

    float get_float(const std::string& name, float def);
    int get_int(const std::string& name, int def);
    bool get_bool(const std::string& name, bool def);
    std::string get_string(const std::string& name, const std::string& def);
    std::optional<Vec3f> get_vec3(const std::string& name);  // <point>/<vector>
    /// A colour property (<rgb>, <spectrum>, or a <float> for grey); nullopt when absent or bad.
    std::optional<Spectrum> get_color(const std::string& name);
    /// <transform name=...>; identity when absent. Errors leave ok false.
    Transform get_transform(const std::string& name, bool& ok);

    /// The nested object named `name` (an object element or <ref name=...>), marked used.
    const Element* object(const std::string& name);

    /// A warning for each property and nested object never read, naming its file:line:col.
    void warn_unused(const std::string& what);

    const Substitution& sub;

  private:
    std::optional<std::string> value(const Property& p, const char* attribute = "value", bool required = true) const;
};

/// Reads the operations of a <transform> element in order (each applies after the previous
/// ones: the result is opN * ... * op1); nullopt after an error.
std::optional<Transform> read_transform(const Element& t, const Substitution& sub);

}  // namespace neumann::mitsuba
