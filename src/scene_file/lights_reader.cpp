// Lights of a scene file besides emitting shapes: point, spot, directional and environment.
#include "scene_file/scene_builder.h"

#include "film/io/image_io.h"

namespace neumann {

using json::Value;


void SceneBuilder::read_lights(const Value& v, const std::string& path) {
    if (!v.is_array()) { r_.error(v, path, std::string("'lights' must be an array, not ") + v.type_name()); return; }
    for (size_t i = 0; i < v.array.size(); ++i) {
        const Value& l = v.array[i];
        std::string p = index_path(path, i);
        if (!r_.expect_object(l, p, "a light")) continue;
        auto type = r_.get_string(l, "type", p, true);
        if (!type) continue;
        std::vector<std::string> keys = {"type"};
        if (*type == "point") {
            Vec3f pos = r_.get_vec3(l, "position", p, true).value_or(Vec3f(0.0f));
            Spectrum I = r_.get_spectrum(l, "intensity", p, true).value_or(Spectrum(0.0f));
            scene_.lights.push_back(PointLight{pos, I});
            keys.insert(keys.end(), {"position", "intensity"});
        } else if (*type == "spot") {
            Vec3f pos = r_.get_vec3(l, "position", p, true).value_or(Vec3f(0.0f));
            Vec3f dir = r_.get_vec3(l, "direction", p, true).value_or(Vec3f(0, -1, 0));
            if (length_squared(dir) == 0) { r_.error(l, member_path(p, "direction"), "spot 'direction' must not be zero"); dir = {0, -1, 0}; }
            float angle = r_.get_float(l, "angle", p, 30, 0, 180, true);
            float falloff = r_.get_float(l, "falloff_start", p, angle, 0, angle);
            Spectrum I = r_.get_spectrum(l, "intensity", p, true).value_or(Spectrum(0.0f));
            scene_.lights.push_back(make_spot(pos, normalize(dir), angle, falloff, I));
            keys.insert(keys.end(), {"position", "direction", "angle", "falloff_start", "intensity"});
        } else if (*type == "directional") {
            Vec3f dir = r_.get_vec3(l, "direction", p, true).value_or(Vec3f(0, -1, 0));
            if (length_squared(dir) == 0) { r_.error(l, member_path(p, "direction"), "directional 'direction' must not be zero"); dir = {0, -1, 0}; }
            Spectrum E = r_.get_spectrum(l, "irradiance", p, true).value_or(Spectrum(0.0f));
            DirectionalLight d{};
            d.direction = normalize(dir);
            d.irradiance = E;
            scene_.lights.push_back(d);
            keys.insert(keys.end(), {"direction", "irradiance"});
        } else if (*type == "environment") {
            auto file = r_.get_string(l, "file", p, false);
            auto radiance = r_.get_spectrum(l, "radiance", p, false);
            float scale = r_.get_float(l, "scale", p, 1, 0);
            Transform xf;
            if (const Value* t = l.find("transform")) xf = read_transform(r_, *t, member_path(p, "transform"));
            if (file && radiance) r_.error(l, p, "an environment takes 'file' or 'radiance', not both");
            Image img;
            if (file) {
                std::string resolved = r_.resolve(*file);
                Diagnostics local;
                auto im = read_image(resolved, local);
                if (!im) {
                    std::string why = local.entries().empty() ? "unreadable" : local.entries().front().message;
                    r_.error(*l.find("file"), member_path(p, "file"), "cannot read environment map '" + resolved + "': " + why);
                } else {
                    img = std::move(*im);
                }
            }
            Spectrum s = radiance.value_or(Spectrum(1.0f)) * scale;
            scene_.lights.push_back(make_environment(s, std::move(img), xf));
            keys.insert(keys.end(), {"file", "radiance", "scale", "transform"});
        } else {
            std::vector<std::string> known = {"point", "spot", "directional", "environment"};
            std::string near = closest_match(*type, known);
            r_.error(*l.find("type"), member_path(p, "type"), "unknown light type '" + *type + "'" +
                     (near.empty() ? " (expected one of: " + list_names(known) + ")" : "; did you mean '" + near + "'?"));
            continue;
        }
        r_.check_keys(l, p, "a " + *type + " light", keys);
    }
}

}  // namespace neumann
