// The camera and the render settings of a scene file: "camera", "integrator", "sampler", "film".
#include "scene_file/scene_builder.h"

#include <cmath>

namespace neumann {

using json::Value;


void SceneBuilder::read_camera(const Value& v, const std::string& path) {
    if (!r_.expect_object(v, path, "'camera'")) return;
    std::string type = r_.get_string(v, "type", path, false).value_or("perspective");
    if (type != "perspective" && type != "thinlens" && type != "orthographic") {
        r_.error(*v.find("type"), member_path(path, "type"),
                 "unknown camera type '" + type + "' (expected perspective, thinlens or orthographic)");
    }
    CameraDesc d;
    d.position = r_.get_vec3(v, "position", path, true).value_or(d.position);
    d.look_at = r_.get_vec3(v, "look_at", path, true).value_or(d.look_at);
    d.up = r_.get_vec3(v, "up", path, false).value_or(d.up);
    if (type == "orthographic") {
        d.projection = Projection::Orthographic;
        d.ortho_extent = r_.get_float(v, "extent", path, 2, 0, infinity, true);
    } else {
        d.fov_deg = r_.get_float(v, "fov", path, 40, 0, 180, true);
        if (d.fov_deg >= 180) r_.error(*v.find("fov"), member_path(path, "fov"), "'fov' must be below 180 degrees");
    }
    if (const Value* res = v.find("resolution")) {
        std::string p = member_path(path, "resolution");
        if (!res->is_array() || res->array.size() != 2) {
            r_.error(*res, p, "'resolution' must be an array of 2 integers [width, height]");
        } else {
            int wh[2] = {512, 512};
            for (int i = 0; i < 2; ++i) {
                auto n = r_.finite_number(res->array[size_t(i)], index_path(p, size_t(i)));
                if (!n) continue;
                if (*n != std::floor(*n) || *n < 1 || *n > 16384)
                    r_.error(res->array[size_t(i)], index_path(p, size_t(i)), "resolution must be an integer in [1, 16384]");
                else wh[i] = int(*n);
            }
            d.width = wh[0];
            d.height = wh[1];
        }
    }
    if (type == "thinlens") {
        d.aperture_radius = r_.get_float(v, "aperture", path, 0, 0);
        d.focus_distance = r_.get_float(v, "focus_distance", path, length(d.look_at - d.position), 0, infinity, true);
    }
    Vec3f fwd = d.look_at - d.position;
    if (length_squared(fwd) == 0) r_.error(v, path, "camera 'position' and 'look_at' coincide");
    else if (length_squared(cross(fwd, d.up)) == 0) r_.error(v, path, "camera 'up' is parallel to the viewing direction");
    std::vector<std::string> keys = {"type", "position", "look_at", "up", type == "orthographic" ? "extent" : "fov", "resolution"};
    if (type == "thinlens") { keys.push_back("aperture"); keys.push_back("focus_distance"); }
    r_.check_keys(v, path, "a " + type + " camera", keys);
    scene_.camera = Camera(d);
}

/// "type" and "max_depth" are common to every integrator; every other key is a parameter of
/// the block's type, kept with its location for that integrator's declaration to check.
void SceneBuilder::read_integrator(const Value& v, const std::string& path) {
    if (!r_.expect_object(v, path, "'integrator'")) return;
    auto& s = settings_;
    s.integrator_loc = r_.loc(v, path);
    if (auto t = r_.get_string(v, "type", path, false)) s.integrator = *t;
    s.max_depth = r_.get_int(v, "max_depth", path, s.max_depth, 0, 1 << 16);
    for (size_t i = 0; i < v.object.size(); ++i) {
        const auto& [key, value] = v.object[i];
        if (key == "type" || key == "max_depth") continue;
        const std::string p = member_path(path, key);
        IntegratorParamEntry e;
        e.name = key;
        e.key_loc = SourceLoc{r_.file(), i < v.key_lines.size() ? v.key_lines[i] : v.line,
                              i < v.key_columns.size() ? v.key_columns[i] : v.column, p};
        e.value_loc = r_.loc(value, p);
        if (value.is_bool()) e.value = value.boolean;
        else if (value.is_string()) e.value = value.string;
        else if (value.is_number()) {
            auto n = r_.finite_number(value, p);
            if (!n) continue;
            e.value = *n;
        } else {
            r_.error(value, p, "integrator parameter '" + key + "' must be a bool, a number or a string, not " +
                                   value.type_name());
            continue;
        }
        s.integrator_params.push_back(std::move(e));
    }
}

void SceneBuilder::read_sampler(const Value& v, const std::string& path) {
    if (!r_.expect_object(v, path, "'sampler'")) return;
    auto& s = settings_;
    if (auto t = r_.get_string(v, "type", path, false)) {
        if (!parse_sampler_kind(*t, s.sampler))
            r_.error(*v.find("type"), member_path(path, "type"), "unknown sampler '" + *t + "' (expected independent, stratified or sobol)");
    }
    s.spp = r_.get_int(v, "spp", path, s.spp, 1, 1 << 24);
    s.seed = uint64_t(r_.get_int(v, "seed", path, int(s.seed), 0, 0x7fffffff));
    r_.check_keys(v, path, "'sampler'", {"type", "spp", "seed"});
}

void SceneBuilder::read_film(const Value& v, const std::string& path) {
    if (!r_.expect_object(v, path, "'film'")) return;
    auto& s = settings_;
    if (auto f = r_.get_string(v, "filter", path, false)) {
        if (*f == "box") s.filter = FilterKind::Box;
        else if (*f == "gaussian") s.filter = FilterKind::Gaussian;
        else r_.error(*v.find("filter"), member_path(path, "filter"), "unknown filter '" + *f + "' (expected box or gaussian)");
    }
    if (auto t = r_.get_string(v, "tonemap", path, false)) {
        if (!parse_tone_curve(*t, s.tonemap))
            r_.error(*v.find("tonemap"), member_path(path, "tonemap"), "unknown tone map '" + *t + "' (expected none, reinhard or filmic)");
    }
    s.exposure = r_.get_float(v, "exposure", path, s.exposure, -64, 64);
    r_.check_keys(v, path, "'film'", {"filter", "tonemap", "exposure"});
}

}  // namespace neumann
