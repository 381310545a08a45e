// Mitsuba 3 emitters: area (on a shape, one-sided along its normal), point, spot, directional,
// constant and envmap (latitude-longitude, laid out as Mitsuba lays it: u = atan2(x, -z) / 2 pi,
// v = acos(y) / pi in the emitter's frame, which is our layout turned half way about y).
#include <cmath>

#include "film/io/image_io.h"
#include "scene_file/mitsuba/importer.h"

namespace neumann::mitsuba {

namespace {

/// True when the 3x3 part is a rotation (orthonormal, no mirroring) up to float error.
bool is_rotation(const Transform& t) {
    const Vec3f x = t.vector({1, 0, 0}), y = t.vector({0, 1, 0}), z = t.vector({0, 0, 1});
    const float eps = 1e-4f;
    return std::abs(length(x) - 1) < eps && std::abs(length(y) - 1) < eps && std::abs(length(z) - 1) < eps &&
           std::abs(dot(x, y)) < eps && std::abs(dot(x, z)) < eps && std::abs(dot(y, z)) < eps && !t.swaps_handedness();
}

}  // namespace

pbrt::AreaLightDesc Importer::area_emitter(const Element& e) {
    PropertyList ps(e, sub_);
    pbrt::AreaLightDesc a;
    a.present = true;
    a.loc = e.loc();
    a.L = color_param(ps, "radiance", Spectrum(1.0f), false, nullptr);
    a.two_sided = false;
    ps.warn_unused("emitter 'area'");
    return a;
}

void Importer::emitter(const Element& e) {
    PropertyList ps(e, sub_);
    const auto type_attr = sub_.attr(e, "type");
    if (!type_attr) return;
    const std::string& type = *type_attr;
    const std::string what = "emitter '" + type + "'";
    bool ok = true;
    const Transform to_world = ps.get_transform("to_world", ok);
    if (!ok) return;
    if (type == "point") {
        const Spectrum I = color_param(ps, "intensity", Spectrum(1.0f), false, nullptr);
        Vec3f p = to_world.point({0, 0, 0});
        if (ps.peek("position")) {
            if (ps.peek("to_world")) diag_.error(ps.loc_of("position"), what + ": give 'position' or 'to_world', not both");
            p = ps.get_vec3("position").value_or(p);
        }
        scene_.lights.push_back(PointLight{p, I});
    } else if (type == "spot") {
        const Spectrum I = color_param(ps, "intensity", Spectrum(1.0f), false, nullptr);
        const float cutoff = ps.get_float("cutoff_angle", 20);
        const float beam = ps.get_float("beam_width", cutoff * 0.75f);
        if (!(cutoff > 0 && cutoff < 180)) { diag_.error(ps.loc_of("cutoff_angle"), what + ": 'cutoff_angle' must be in (0, 180), got " + fmt(cutoff)); return; }
        if (!(beam >= 0 && beam <= cutoff)) { diag_.error(ps.loc_of("beam_width"), what + ": 'beam_width' must be in [0, cutoff_angle], got " + fmt(beam)); return; }
        if (beam < cutoff)
            diag_.warning(e.loc(), what + ": the falloff between 'beam_width' and 'cutoff_angle' is a smoothstep in cos(angle) here, "
                                          "linear in the angle in Mitsuba");
        if (const Element* t = ps.object("texture")) diag_.warning(t->loc(), what + ": a projected texture is not supported; it is ignored");
        const Vec3f dir = to_world.vector({0, 0, 1});
        if (length_squared(dir) == 0) { diag_.error(ps.loc_of("to_world"), what + ": 'to_world' is degenerate"); return; }
        scene_.lights.push_back(make_spot(to_world.point({0, 0, 0}), normalize(dir), cutoff, std::min(beam, cutoff), I));
    } else if (type == "directional") {
        const Spectrum E = color_param(ps, "irradiance", Spectrum(1.0f), false, nullptr);
        Vec3f dir = to_world.vector({0, 0, 1});
        if (ps.peek("direction")) {
            if (ps.peek("to_world")) diag_.error(ps.loc_of("direction"), what + ": give 'direction' or 'to_world', not both");
            dir = ps.get_vec3("direction").value_or(dir);
        }
        if (length_squared(dir) == 0) { diag_.error(ps.loc_of("direction"), what + ": the direction is zero"); return; }
        DirectionalLight d{};
        d.direction = normalize(dir);  // the way the light travels
        d.irradiance = E;
        scene_.lights.push_back(d);
    } else if (type == "constant") {
        const Spectrum L = color_param(ps, "radiance", Spectrum(1.0f), false, nullptr);
        scene_.lights.push_back(make_environment(L, Image(), Transform()));
    } else if (type == "envmap") {
        const std::string file = ps.get_string("filename", "");
        if (file.empty()) { diag_.error(e.loc(), what + " needs <string name=\"filename\">"); return; }
        const float scale = ps.get_float("scale", 1);
        if (!(scale >= 0)) { diag_.error(ps.loc_of("scale"), what + ": 'scale' must not be negative"); return; }
        const std::string path = resolve(e, file);
        Diagnostics local;
        auto img = read_image(path, local);
        if (!img) {
            diag_.error(ps.loc_of("filename"), "cannot read environment map '" + path + "': " +
                                                   (local.entries().empty() ? "unreadable" : local.entries().front().message));
            return;
        }
        Transform xf = to_world;
        if (!is_rotation(xf)) {
            diag_.warning(ps.loc_of("to_world"), what + ": a 'to_world' that scales, shears or mirrors is not supported; only rotations are");
            xf = Transform();
        }
        ps.find("filter_type");
        ps.find("mis_compensation");
        scene_.lights.push_back(make_environment(Spectrum(scale), std::move(*img), xf * Transform::rotate(180, {0, 1, 0})));
    } else if (type == "area") {
        diag_.error(e.loc("type"), "an 'area' emitter belongs inside a <shape>");
        return;
    } else if (type == "projector" || type == "sunsky" || type == "sky" || type == "sun") {
        for (Property& p : ps.props) p.used = true;
        diag_.warning(e.loc("type"), what + " is not supported; it is skipped");
        return;
    } else {
        std::string msg = "unknown emitter type '" + type + "'";
        const std::string near = closest_match(type, {"area", "point", "spot", "directional", "constant", "envmap", "projector"});
        if (!near.empty()) msg += "; did you mean '" + near + "'?";
        diag_.error(e.loc("type"), msg);
        return;
    }
    ps.warn_unused(what);
}

}  // namespace neumann::mitsuba
