// KHR_lights_punctual: point, spot and directional lights, each shining down its node's local
// -z. glTF's units are photometric (candela for point and spot, lux for directional); neumann's
// are radiometric (W/sr, W/m^2), so both are divided by 683 lm/W (docs/scene_import.md).
#include <algorithm>
#include <cmath>

#include "scene_file/gltf/importer.h"

namespace neumann::gltf {

void Importer::light(int light_index, int node_index, const Transform& to_world) {
    const tinygltf::Light& l = model_.lights[size_t(light_index)];
    const std::string what = "light " + std::to_string(light_index) + (l.name.empty() ? "" : " '" + l.name + "'");
    const SourceLoc loc = at({"extensions", "KHR_lights_punctual", "lights", light_index});
    Spectrum color(1.0f);
    if (l.color.size() == 3) color = Spectrum(float(l.color[0]), float(l.color[1]), float(l.color[2]));
    if (!(l.intensity >= 0) || std::min({color.r, color.g, color.b}) < 0) {
        diag_.error(loc, what + ": 'intensity' and 'color' must not be negative");
        return;
    }
    const Spectrum radiometric = color * float(l.intensity / lumens_per_watt);
    if (l.range > 0)
        diag_.warning(loc, what + ": 'range' is not supported; the light reaches everywhere with inverse-square falloff");
    const Vec3f position = to_world.point({0, 0, 0});
    const Vec3f dir = to_world.vector({0, 0, -1});
    if ((l.type == "spot" || l.type == "directional") && !(length_squared(dir) > 0)) {
        diag_.error(at({"nodes", node_index}), what + ": the node's transform has no direction");
        return;
    }
    if (l.type == "point") {
        scene_.lights.push_back(PointLight{position, radiometric});
    } else if (l.type == "spot") {
        const double outer = l.spot.outerConeAngle, inner = l.spot.innerConeAngle;
        if (!(outer > 0 && outer <= pi / 2 && inner >= 0 && inner < outer)) {
            diag_.error(loc, what + ": the spot's cone angles need 0 <= innerConeAngle < outerConeAngle <= pi/2");
            return;
        }
        scene_.lights.push_back(make_spot(position, normalize(dir), float(outer * 180 / pi), float(inner * 180 / pi), radiometric));
    } else if (l.type == "directional") {
        DirectionalLight d{};
        d.direction = normalize(dir);
        d.irradiance = radiometric;
        scene_.lights.push_back(d);
    } else {
        diag_.error(loc, what + ": unknown type '" + l.type + "' (expected point, spot or directional)");
    }
}

}  // namespace neumann::gltf
