// Dispatch of the light interface over the variant; every alternative must offer every member.
#include "lights/light.h"

namespace neumann {

EmitSample sample_Le(const Light& light, Vec2f u_pos, Vec2f u_dir) {
    return std::visit([&](const auto& l) { return l.sample_Le(u_pos, u_dir); }, light);
}

void pdf_Le(const Light& light, const Ray& ray, const Vec3f& n_light, float& pdf_pos_a, float& pdf_dir_w) {
    std::visit([&](const auto& l) { l.pdf_Le(ray, n_light, pdf_pos_a, pdf_dir_w); }, light);
}

Spectrum light_power(const Light& light) {
    return std::visit([](const auto& l) { return l.power(); }, light);
}

bool is_delta_light(const Light& light) {
    return std::visit([](const auto& l) { return std::decay_t<decltype(l)>::is_delta; }, light);
}

bool is_infinite_light(const Light& light) {
    return std::visit([](const auto& l) { return std::decay_t<decltype(l)>::is_infinite; }, light);
}

void preprocess_light(Light& light, const Bounds3f& scene_bounds) {
    std::visit([&](auto& l) { l.preprocess(scene_bounds); }, light);
}

}  // namespace neumann
