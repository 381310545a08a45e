// The closed set of lights as a std::variant, with free functions that dispatch to each type
// (called per sample, so no virtual calls); the per-path-vertex ones are inline. World space, y up. Units: radiance for area and environment lights, W/sr for
// point and spot, W/m^2 for directional (on a surface facing the light).
#pragma once
#include <variant>
#include "lights/directional_light.h"
#include "lights/environment_light.h"
#include "lights/point_light.h"
#include "lights/sphere_light.h"
#include "lights/spot_light.h"
#include "lights/triangle_light.h"

namespace neumann {

using Light = std::variant<PointLight, SpotLight, DirectionalLight, TriangleLight, SphereLight, EnvironmentLight>;

/// A light sample seen from ref_p; radiance is not divided by pdf_w (0 = no sample; 1 for delta).
inline LightSample sample_Li(const Light& light, const Vec3f& ref_p, Vec2f u) {
    return std::visit([&](const auto& l) { return l.sample_Li(ref_p, u); }, light);
}
/// Whether sample_Li reads u: a delta light has its one direction to give and reads none, so a
/// caller may skip drawing it.
inline bool light_uses_position_sample(const Light& light) {
    return std::visit([](const auto& l) { return !std::decay_t<decltype(l)>::is_delta; }, light);
}
/// Solid-angle density with which sample_Li from ref_p would pick direction wi hitting the light
/// at p_light (normal n_light); used for MIS after BSDF sampling hit an emitter. Infinite lights
/// read wi only. Delta lights return 0.
inline float pdf_Li(const Light& light, const Vec3f& ref_p, const Vec3f& wi, const Vec3f& p_light, const Vec3f& n_light) {
    return std::visit([&](const auto& l) { return l.pdf_Li(ref_p, wi, p_light, n_light); }, light);
}
/// Radiance leaving an area light at a point with normal n_light toward w (unit, away from the
/// light); zero on the back unless two-sided, zero for non-area lights.
inline Spectrum L_emitted(const Light& light, const Vec3f& n_light, const Vec3f& w) {
    return std::visit([&](const auto& l) { return l.L_emitted(n_light, w); }, light);
}
/// Radiance an environment light sends into the scene from direction dir (unit, pointing away from
/// the scene); zero for other lights.
inline Spectrum Le_infinite(const Light& light, const Vec3f& dir) {
    return std::visit([&](const auto& l) { return l.Le_infinite(dir); }, light);
}
/// Le_infinite(dir) and pdf_Li(light, ., dir, ., .) from one lookup (one read of an environment
/// map where two calls would read it twice): an escaped path's radiance and its MIS density.
inline Spectrum Le_infinite(const Light& light, const Vec3f& dir, float& pdf_w) {
    return std::visit(
        [&](const auto& l) {
            if constexpr (requires { l.Le_infinite(dir, &pdf_w); }) {
                return l.Le_infinite(dir, &pdf_w);
            } else {
                pdf_w = l.pdf_Li(Vec3f(0), dir, {}, {});
                return l.Le_infinite(dir);
            }
        },
        light);
}
/// An emitted ray; Le is not divided by the pdfs (delta components have pdf 1).
EmitSample sample_Le(const Light& light, Vec2f u_pos, Vec2f u_dir);
/// Densities with which sample_Le would produce ray (origin on the light with normal n_light);
/// delta components report 1, as sample_Le does.
void pdf_Le(const Light& light, const Ray& ray, const Vec3f& n_light, float& pdf_pos_a, float& pdf_dir_w);
/// Emitted power (W): E[Le |cos| / (pdf_pos_a pdf_dir_w)] under sample_Le. For infinite lights this
/// is the flux through the disk of radius scene_radius, so call after preprocess_light.
Spectrum light_power(const Light& light);
bool is_delta_light(const Light& light);
bool is_infinite_light(const Light& light);
/// Sets scene_center / scene_radius for directional and environment lights; no-op for others.
void preprocess_light(Light& light, const Bounds3f& scene_bounds);

}  // namespace neumann
