// Typed integrator parameters: conversion and range checks, and values that reach the integrator.
#include <gtest/gtest.h>

#include "integrators/params.h"
#include "integrators/debug_views.h"
#include "integrators/path.h"
#include "integrators/registry.h"
#include "render_helpers.h"

namespace neumann {
namespace {

TEST(Params, DefaultsTypedGettersAndChecks) {
    const ParamSpec spec = {bool_param("on", true, "a switch"), int_param("n", 3, 0, 10, "a count"),
                            float_param("x", 0.5f, 0, 1, "a fraction"),
                            string_param("mode", "fast", "a choice", {"fast", "exact"})};
    ParamSet set(spec);
    EXPECT_TRUE(set.get_bool("on"));
    EXPECT_EQ(set.get_int("n"), 3);
    EXPECT_EQ(set.get_float("x"), 0.5f);
    EXPECT_EQ(set.get_string("mode"), "fast");
    EXPECT_THROW(set.get_int("on"), std::bad_variant_access);
    EXPECT_THROW(set.get_bool("absent"), std::logic_error);

    ParamValue v;
    std::string err;
    EXPECT_TRUE(parse_param_text(spec[1], "10", v, err));
    EXPECT_EQ(std::get<int>(v), 10);
    EXPECT_FALSE(parse_param_text(spec[1], "11", v, err));
    EXPECT_EQ(err, "'n' must be in [0, 10], got 11");
    EXPECT_FALSE(parse_param_text(spec[1], "3x", v, err));
    EXPECT_EQ(err, "'n' must be a number, got '3x'");
    EXPECT_FALSE(parse_param_text(spec[2], "1.5", v, err));
    EXPECT_EQ(err, "'x' must be in [0, 1], got 1.5");
    EXPECT_FALSE(parse_param_text(spec[2], "nan", v, err));
    EXPECT_FALSE(parse_param_text(spec[3], "exakt", v, err));
    EXPECT_EQ(err, "'mode' must be one of fast, exact, got 'exakt'; did you mean 'exact'?");
    EXPECT_TRUE(check_param(spec[3], IntegratorParamEntry::Value(std::string("exact")), v, err));
    EXPECT_EQ(std::get<std::string>(v), "exact");
    EXPECT_FALSE(check_param(spec[0], IntegratorParamEntry::Value(1.0), v, err));
    EXPECT_EQ(err, "'on' must be true or false, not number");
    EXPECT_EQ(describe_range(spec[3]), "one of fast, exact");
}

TEST(Params, EveryDeclaredDefaultIsInItsRange) {
    for (const IntegratorEntry& e : integrator_table()) {
        for (const ParamDecl& d : e.params()) {
            ParamValue v;
            std::string err;
            const std::string text = std::holds_alternative<std::string>(d.default_value)
                                         ? std::get<std::string>(d.default_value)
                                         : format_param_value(d.default_value);
            EXPECT_TRUE(parse_param_text(d, text, v, err)) << e.name << "." << d.name << ": " << err;
            EXPECT_EQ(v, d.default_value) << e.name << "." << d.name;
        }
        EXPECT_NE(make_integrator(e.name, ParamSet(e.params())), nullptr) << e.name;
    }
}

Image render_with(const LoadedScene& scene, const std::string& name, const ParamSet& p) {
    RenderOptions opt = test::options_for(scene);
    opt.spp = 2;
    opt.seed = 5;
    return make_integrator(name, p)->render(*scene.scene, opt).image;
}

TEST(Params, ValuesReachTheIntegrator) {
    auto scene = test::scene_from_json(R"({
        "camera": {"position": [0, 1, 4], "look_at": [0, 0, 0], "resolution": [16, 12]},
        "shapes": [{"type": "quad", "vertices": [[-3, 0, -3], [-3, 0, 3], [3, 0, 3], [3, 0, -3]]},
                   {"type": "sphere", "center": [0, 0.6, 0], "radius": 0.6},
                   {"type": "sphere", "center": [0, 4, 0], "radius": 0.5, "emission": 4}]})");
    ASSERT_TRUE(scene);
    ParamSet rr_on(PathIntegrator::params()), rr_off(PathIntegrator::params());
    rr_on.set("rr_depth", 0);
    rr_off.set("rr_depth", 0);
    rr_off.set("russian_roulette", false);
    EXPECT_NE(render_with(scene, "path", rr_on).pixels, render_with(scene, "path", rr_off).pixels);
    EXPECT_EQ(render_with(scene, "path", rr_on).pixels, render_with(scene, "path", rr_on).pixels);

    ParamSet near(AoIntegrator::params());
    near.set("ao_distance", 0.01f);
    EXPECT_NE(render_with(scene, "ao", near).pixels, render_with(scene, "ao", ParamSet(AoIntegrator::params())).pixels);
}

}  // namespace
}  // namespace neumann
