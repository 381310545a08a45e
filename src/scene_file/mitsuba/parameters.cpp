// Properties of Mitsuba 3 plugin elements: substitution, typed reads, transforms.
#include "scene_file/mitsuba/parameters.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "scene_file/pbrt/spectra.h"

namespace neumann::mitsuba {

namespace {

const std::vector<std::string>& property_tags() {
    static const std::vector<std::string> t = {"integer", "float", "boolean", "string", "rgb", "spectrum", "point", "vector", "transform"};
    return t;
}

const std::vector<std::string>& object_tags() {
    static const std::vector<std::string> t = {"bsdf", "texture", "emitter", "shape", "sensor", "film", "rfilter", "sampler",
                                               "integrator", "medium", "phase", "volume", "ref"};
    return t;
}

bool is_in(const std::string& s, const std::vector<std::string>& v) {
    for (const std::string& x : v)
        if (x == s) return true;
    return false;
}

SourceLoc shifted(SourceLoc at, size_t by) {
    if (at.column) at.column += uint32_t(by);
    return at;
}

}  // namespace

std::string fmt(double d) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", d);
    return buf;
}

SourceLoc Element::loc(const char* attribute) const {
    if (pugi::xml_attribute a = node.attribute(attribute)) return doc->loc(node, a);
    return loc();
}

std::optional<std::string> Substitution::attr(const Element& e, const char* name, bool required) const {
    pugi::xml_attribute a = e.node.attribute(name);
    if (!a) {
        if (required) diag_.error(e.loc(), "<" + e.tag() + "> needs the attribute '" + name + "'");
        return std::nullopt;
    }
    const std::string raw = a.value();
    std::string out;
    for (size_t i = 0; i < raw.size(); ++i) {
        if (raw[i] != '$') { out += raw[i]; continue; }
        size_t j = i + 1;
        while (j < raw.size() && (std::isalnum(static_cast<unsigned char>(raw[j])) || raw[j] == '_')) ++j;
        const std::string key = raw.substr(i + 1, j - i - 1);
        if (key.empty()) { out += '$'; continue; }
        used.insert(key);
        auto it = values.find(key);
        if (it == values.end()) {
            std::vector<std::string> names;
            for (const auto& [k, v] : values) names.push_back(k);
            std::string msg = "'$" + key + "' has no value (no <default name=\"" + key + "\"> before it, no -D " + key + "=...)";
            const std::string near = closest_match(key, names);
            if (!near.empty()) msg += "; did you mean '$" + near + "'?";
            diag_.error(shifted(e.doc->loc(e.node, a), i), msg);
            return std::nullopt;
        }
        out += it->second;
        i = j - 1;
    }
    return out;
}

std::optional<std::vector<float>> parse_numbers(const std::string& text, const SourceLoc& at, Diagnostics& diag) {
    std::vector<float> out;
    size_t i = 0;
    while (i < text.size()) {
        if (std::isspace(static_cast<unsigned char>(text[i])) || text[i] == ',') { ++i; continue; }
        size_t j = i;
        while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j])) && text[j] != ',') ++j;
        const std::string word = text.substr(i, j - i);
        double d = 0;
        const char* first = word.data() + (word[0] == '+' ? 1 : 0);
        auto [ptr, ec] = std::from_chars(first, word.data() + word.size(), d);
        if (ec != std::errc() || ptr != word.data() + word.size()) {
            diag.error(shifted(at, i), "bad number '" + word + "'");
            return std::nullopt;
        }
        if (!std::isfinite(float(d))) {
            diag.error(shifted(at, i), "number '" + word + "' is out of the range of a float");
            return std::nullopt;
        }
        out.push_back(float(d));
        i = j;
    }
    return out;
}

PropertyList::PropertyList(const Element& p, const Substitution& s) : plugin(p), sub(s) {
    Diagnostics& diag = sub.diag();
    for (pugi::xml_node c = p.node.first_child(); c; c = c.next_sibling()) {
        if (c.type() != pugi::node_element) continue;
        const Element el{c, p.doc};
        const std::string tag = c.name();
        if (is_in(tag, object_tags())) {
            objects.push_back({el, c.attribute("name").value(), false});
            continue;
        }
        if (!is_in(tag, property_tags())) {
            std::vector<std::string> all = property_tags();
            all.insert(all.end(), object_tags().begin(), object_tags().end());
            std::string msg = "unknown element <" + tag + "> inside <" + p.tag() + ">";
            const std::string near = closest_match(tag, all);
            if (!near.empty()) msg += "; did you mean <" + near + ">?";
            diag.error(el.loc(), msg);
            continue;
        }
        auto name = sub.attr(el, "name");
        if (!name) continue;
        if (const Property* prev = peek(*name)) {
            diag.error(el.loc(), "property '" + *name + "' is given twice (first at " + prev->el.loc().to_string() + ")");
            continue;
        }
        props.push_back({tag, *name, el, false});
    }
}

Property* PropertyList::find(const std::string& name) {
    for (Property& p : props)
        if (p.name == name) { p.used = true; return &p; }
    return nullptr;
}

const Property* PropertyList::peek(const std::string& name) const {
    for (const Property& p : props)
        if (p.name == name) return &p;
    return nullptr;
}

SourceLoc PropertyList::loc_of(const std::string& name) const {
    if (const Property* p = peek(name)) return p->el.loc(p->el.has("value") ? "value" : "name");
    return plugin.loc();
}

std::optional<std::string> PropertyList::value(const Property& p, const char* attribute, bool required) const {
    return sub.attr(p.el, attribute, required);
}

namespace {

bool expect_tag(const Property& p, std::initializer_list<const char*> tags, Diagnostics& diag) {
    std::string list;
    for (const char* t : tags) {
        if (p.tag == t) return true;
        list += std::string(list.empty() ? "" : " or ") + "<" + t + ">";
    }
    diag.error(p.el.loc(), "property '" + p.name + "' must be " + list + ", not <" + p.tag + ">");
    return false;
}

}  // namespace

float PropertyList::get_float(const std::string& name, float def) {
    Property* p = find(name);
    if (!p || !expect_tag(*p, {"float", "integer"}, sub.diag())) return def;
    auto v = value(*p);
    if (!v) return def;
    auto n = parse_numbers(*v, p->el.loc("value"), sub.diag());
    if (!n) return def;
    if (n->size() != 1) { sub.diag().error(p->el.loc("value"), "property '" + name + "' takes one number, got " + std::to_string(n->size())); return def; }
    return (*n)[0];
}

int PropertyList::get_int(const std::string& name, int def) {
    Property* p = find(name);
    if (!p || !expect_tag(*p, {"integer"}, sub.diag())) return def;
    auto v = value(*p);
    if (!v) return def;
    long long x = 0;
    const char* b = v->data() + (!v->empty() && (*v)[0] == '+' ? 1 : 0);
    auto [ptr, ec] = std::from_chars(b, v->data() + v->size(), x);
    if (ec != std::errc() || ptr != v->data() + v->size() || x < -(1LL << 31) || x >= (1LL << 31)) {
        sub.diag().error(p->el.loc("value"), "bad integer '" + *v + "'");
        return def;
    }
    return int(x);
}

bool PropertyList::get_bool(const std::string& name, bool def) {
    Property* p = find(name);
    if (!p || !expect_tag(*p, {"boolean"}, sub.diag())) return def;
    auto v = value(*p);
    if (!v) return def;
    if (*v == "true") return true;
    if (*v == "false") return false;
    sub.diag().error(p->el.loc("value"), "boolean '" + name + "' must be \"true\" or \"false\", got \"" + *v + "\"");
    return def;
}

std::string PropertyList::get_string(const std::string& name, const std::string& def) {
    Property* p = find(name);
    if (!p || !expect_tag(*p, {"string"}, sub.diag())) return def;
    return value(*p).value_or(def);
}

std::optional<Vec3f> PropertyList::get_vec3(const std::string& name) {
    Property* p = find(name);
    if (!p || !expect_tag(*p, {"point", "vector"}, sub.diag())) return std::nullopt;
    if (p->el.has("value")) {
        auto v = value(*p);
        if (!v) return std::nullopt;
        auto n = parse_numbers(*v, p->el.loc("value"), sub.diag());
        if (!n) return std::nullopt;
        if (n->size() != 3) { sub.diag().error(p->el.loc("value"), "<" + p->tag + "> '" + name + "' needs 3 numbers, got " + std::to_string(n->size())); return std::nullopt; }
        return Vec3f((*n)[0], (*n)[1], (*n)[2]);
    }
    Vec3f out(0.0f);
    for (int k = 0; k < 3; ++k) {
        const char* axis = k == 0 ? "x" : k == 1 ? "y" : "z";
        auto v = value(*p, axis, false);
        if (!v) continue;
        auto n = parse_numbers(*v, p->el.loc(axis), sub.diag());
        if (!n || n->size() != 1) { if (n) sub.diag().error(p->el.loc(axis), std::string("'") + axis + "' takes one number"); return std::nullopt; }
        (k == 0 ? out.x : k == 1 ? out.y : out.z) = (*n)[0];
    }
    return out;
}

std::optional<Spectrum> PropertyList::get_color(const std::string& name) {
    Property* p = find(name);
    if (!p || !expect_tag(*p, {"rgb", "spectrum", "float"}, sub.diag())) return std::nullopt;
    auto v = value(*p);
    if (!v) return std::nullopt;
    const SourceLoc at = p->el.loc("value");
    if (p->tag == "spectrum" && v->find(':') != std::string::npos) {
        // wavelength:value pairs, in nm, increasing
        pbrt::SampledSpectrum spd;
        std::string pairs = *v;
        for (char& ch : pairs)
            if (ch == ':') ch = ' ';
        auto n = parse_numbers(pairs, at, sub.diag());
        if (!n) return std::nullopt;
        if (n->size() < 2 || n->size() % 2 != 0) { sub.diag().error(at, "<spectrum> '" + name + "' needs wavelength:value pairs"); return std::nullopt; }
        for (size_t i = 0; i < n->size(); i += 2) {
            if (i > 0 && (*n)[i] <= (*n)[i - 2]) { sub.diag().error(at, "<spectrum> '" + name + "': wavelengths must increase"); return std::nullopt; }
            spd.lambda.push_back((*n)[i]);
            spd.value.push_back((*n)[i + 1]);
        }
        sub.diag().warning(at, "<spectrum> '" + name + "' is converted to linear sRGB (under a 6504 K white); neumann renders RGB");
        return pbrt::reflectance_rgb(spd);
    }
    auto n = parse_numbers(*v, at, sub.diag());
    if (!n) return std::nullopt;
    if (n->size() == 1) return Spectrum((*n)[0]);
    if (n->size() == 3 && p->tag == "rgb") return Spectrum((*n)[0], (*n)[1], (*n)[2]);
    sub.diag().error(at, "<" + p->tag + "> '" + name + "' needs " + (p->tag == "rgb" ? "1 or 3 numbers" : "one number") + ", got " +
                             std::to_string(n->size()));
    return std::nullopt;
}

Transform PropertyList::get_transform(const std::string& name, bool& ok) {
    ok = true;
    Property* p = find(name);
    if (!p) return Transform();
    if (!expect_tag(*p, {"transform"}, sub.diag())) { ok = false; return Transform(); }
    auto t = read_transform(p->el, sub);
    if (!t) { ok = false; return Transform(); }
    return *t;
}

const Element* PropertyList::object(const std::string& name) {
    for (Object& o : objects)
        if (o.name == name) { o.used = true; return &o.el; }
    return nullptr;
}

void PropertyList::warn_unused(const std::string& what) {
    for (const Property& p : props)
        if (!p.used) sub.diag().warning(p.el.loc(), what + " does not support property '" + p.name + "'; it is ignored");
    for (const Object& o : objects)
        if (!o.used)
            sub.diag().warning(o.el.loc(), what + " does not take a nested <" + o.el.tag() + ">" + (o.name.empty() ? "" : " '" + o.name + "'") +
                                               "; it is ignored");
}

std::optional<Transform> read_transform(const Element& t, const Substitution& sub) {
    Diagnostics& diag = sub.diag();
    Transform xf;
    auto numbers = [&](const Element& e, const char* attr, size_t count) -> std::optional<std::vector<float>> {
        auto v = sub.attr(e, attr);
        if (!v) return std::nullopt;
        auto n = parse_numbers(*v, e.loc(attr), diag);
        if (!n) return std::nullopt;
        if (n->size() != count) {
            diag.error(e.loc(attr), "<" + e.tag() + "> '" + attr + "' needs " + std::to_string(count) + " numbers, got " + std::to_string(n->size()));
            return std::nullopt;
        }
        return n;
    };
    // x, y, z attributes (each optional, default def) or one value="x y z" (for scale, one number
    // scales uniformly).
    auto xyz = [&](const Element& e, float def, bool uniform_allowed) -> std::optional<Vec3f> {
        if (e.has("value")) {
            auto v = sub.attr(e, "value");
            if (!v) return std::nullopt;
            auto n = parse_numbers(*v, e.loc("value"), diag);
            if (!n) return std::nullopt;
            if (n->size() == 1 && uniform_allowed) return Vec3f((*n)[0]);
            if (n->size() != 3) { diag.error(e.loc("value"), "<" + e.tag() + "> 'value' needs 3 numbers, got " + std::to_string(n->size())); return std::nullopt; }
            return Vec3f((*n)[0], (*n)[1], (*n)[2]);
        }
        Vec3f out(def);
        for (int k = 0; k < 3; ++k) {
            const char* axis = k == 0 ? "x" : k == 1 ? "y" : "z";
            if (!e.has(axis)) continue;
            auto n = numbers(e, axis, 1);
            if (!n) return std::nullopt;
            (k == 0 ? out.x : k == 1 ? out.y : out.z) = (*n)[0];
        }
        return out;
    };
    for (pugi::xml_node c = t.node.first_child(); c; c = c.next_sibling()) {
        if (c.type() != pugi::node_element) continue;
        const Element e{c, t.doc};
        const std::string op = c.name();
        Transform step;
        if (op == "translate") {
            auto v = xyz(e, 0, false);
            if (!v) return std::nullopt;
            step = Transform::translate(*v);
        } else if (op == "scale") {
            auto v = xyz(e, 1, true);
            if (!v) return std::nullopt;
            if (v->x == 0 || v->y == 0 || v->z == 0) { diag.error(e.loc(), "<scale> by zero makes the transform singular"); return std::nullopt; }
            step = Transform::scale(*v);
        } else if (op == "rotate") {
            auto axis = xyz(e, 0, false);
            auto angle = numbers(e, "angle", 1);
            if (!axis || !angle) return std::nullopt;
            if (length_squared(*axis) == 0) { diag.error(e.loc(), "<rotate> about a zero axis (give x, y and/or z)"); return std::nullopt; }
            step = Transform::rotate((*angle)[0], *axis);
        } else if (op == "matrix") {
            auto v = sub.attr(e, "value");
            if (!v) return std::nullopt;
            auto n = parse_numbers(*v, e.loc("value"), diag);
            if (!n) return std::nullopt;
            if (n->size() != 16 && n->size() != 9) {
                diag.error(e.loc("value"), "<matrix> needs 16 (or 9) numbers, got " + std::to_string(n->size()));
                return std::nullopt;
            }
            // Row by row, as Mitsuba lists them.
            Mat4 m;
            const int dim = n->size() == 16 ? 4 : 3;
            for (int i = 0; i < dim; ++i)
                for (int j = 0; j < dim; ++j) m.m[i][j] = (*n)[size_t(i * dim + j)];
            if (dim == 4 && (m.m[3][0] != 0 || m.m[3][1] != 0 || m.m[3][2] != 0 || m.m[3][3] != 1)) {
                diag.error(e.loc("value"), "<matrix> has a projective last row; only affine transforms are supported");
                return std::nullopt;
            }
            auto inv = m.inverse();
            if (!inv) { diag.error(e.loc("value"), "<matrix> is singular"); return std::nullopt; }
            step = Transform(m, *inv);
        } else if (op == "lookat") {
            auto origin = numbers(e, "origin", 3), target = numbers(e, "target", 3);
            if (!origin || !target) return std::nullopt;
            Vec3f up(0, 1, 0);
            if (e.has("up")) {
                auto u = numbers(e, "up", 3);
                if (!u) return std::nullopt;
                up = {(*u)[0], (*u)[1], (*u)[2]};
            }
            const Vec3f o{(*origin)[0], (*origin)[1], (*origin)[2]}, tg{(*target)[0], (*target)[1], (*target)[2]};
            if (length_squared(tg - o) == 0) { diag.error(e.loc(), "<lookat>: 'origin' and 'target' coincide"); return std::nullopt; }
            const Vec3f dir = normalize(tg - o);
            if (length_squared(up) == 0 || length_squared(cross(normalize(up), dir)) < 1e-12f) {
                diag.error(e.loc(), "<lookat>: 'up' is zero or parallel to the viewing direction");
                return std::nullopt;
            }
            // Mitsuba's frame: x = left = up x dir, y = the corrected up, z = dir.
            const Vec3f left = normalize(cross(normalize(up), dir));
            step = Transform::from_basis(left, cross(dir, left), dir, o);
        } else {
            std::string msg = "unknown transform operation <" + op + ">";
            const std::string near = closest_match(op, {"translate", "rotate", "scale", "matrix", "lookat"});
            if (!near.empty()) msg += "; did you mean <" + near + ">?";
            diag.error(e.loc(), msg);
            return std::nullopt;
        }
        xf = step * xf;
    }
    return xf;
}

}  // namespace neumann::mitsuba
