// Chi-square tests of every light sampling routine against the density the light reports for it:
// sample_Li directions against pdf_Li (triangles of several shapes incl. a grazing view, spheres near,
// far and from inside, one- and two-sided, environment maps), sample_Le directions against pdf_Le
// (spot, point, triangle, sphere). One Holm-Bonferroni family at alpha = 0.01, and negative
// controls the same code rejects.
#include <gtest/gtest.h>
#include <chrono>
#include <cstdio>
#include <functional>
#include "light_test_util.h"
#include "lights/light_sampler.h"
#include "stat/chi2.h"
#include "test_images.h"

using namespace neumann;
using namespace neumann::test;

namespace {

constexpr double k_alpha = 0.01;

Chi2Options sphere_options(int theta_bins, int phi_bins, uint64_t seed, int samples = 300'000) {
    Chi2Options o;
    // Depth 5 gives the same p-values as the default 7 on these cases (checked at 4, 5 and 7) at a
    // fraction of the cost.
    o.quad_depth = 5;
    // The quadrature can miss the tip of a triangle's corner poking into a cell (a zero cell);
    // a few samples there are not a bug, a sampler leaking outside its support would be many more.
    o.zero_pdf_tolerance = 5e-5;
    o.samples = samples;
    o.theta_bins = theta_bins;
    o.phi_bins = phi_bins;
    o.alpha = k_alpha;
    o.seed = test_seed(seed);
    return o;
}

using DensityFn = std::function<float(Vec3f)>;  // per steradian, world directions

// sample_Li from ref seen through a cap around the light; pdf defaults to the light's own.
Chi2Result chi2_li_cap(const Light& light, const Vec3f& ref, const CapView& view, const Chi2Options& opt,
                       DensityFn density = {}) {
    if (!density) density = [&](Vec3f w) { return direction_pdf(light, ref, w); };
    return chi2_sphere(
        [&](Vec2f u, float) -> std::optional<Vec3f> {
            const LightSample s = sample_Li(light, ref, u);
            if (!(s.pdf_w > 0)) return std::nullopt;
            return view.to_view(s.wi);  // outside the cap counts as a failed sample
        },
        [&](Vec3f v) { return float(double(density(view.from_view(v))) * view.jacobian()); }, opt);
}

// sample_Li from ref seen through an azimuth/elevation box around a thin triangle.
Chi2Result chi2_li_box(const TriangleLight& t, const Vec3f& ref, const Vec3f& n, const Chi2Options& opt) {
    const Light light = t;
    const BoxView view = BoxView::around_triangle(ref, t.p0, t.p1, t.p2, n);
    return chi2_sphere(
        [&](Vec2f u, float) -> std::optional<Vec3f> {
            const LightSample s = sample_Li(light, ref, u);
            if (!(s.pdf_w > 0)) return std::nullopt;
            return view.to_view(s.wi);
        },
        [&](Vec3f v) { return float(double(direction_pdf(light, ref, view.from_view(v))) * view.jacobian(v)); }, opt);
}

// sample_Li over the whole sphere in world coordinates.
Chi2Result chi2_li_world(const Light& light, const Vec3f& ref, const Chi2Options& opt) {
    return chi2_sphere(
        [&](Vec2f u, float) -> std::optional<Vec3f> {
            const LightSample s = sample_Li(light, ref, u);
            if (!(s.pdf_w > 0)) return std::nullopt;
            return s.wi;
        },
        [&](Vec3f w) { return direction_pdf(light, ref, w); }, opt);
}

// Environment sample_Li seen through the equirectangular view of its own transform, on a grid of
// k x k cells per pixel (k = 2 also checks that samples are uniform inside each pixel).
Chi2Result chi2_env(const EnvironmentLight& env, uint64_t seed, DensityFn density = {}, int k = 1) {
    const Light light = env;
    const EquirectView view(env.to_world);
    if (!density) density = [&](Vec3f w) { return pdf_Li(light, Vec3f(0), w, {}, {}); };
    return chi2_sphere(
        [&](Vec2f u, float) -> std::optional<Vec3f> {
            const LightSample s = sample_Li(light, Vec3f(0.3f, -1, 2), u);
            if (!(s.pdf_w > 0)) return std::nullopt;
            return view.to_view(s.wi);
        },
        [&](Vec3f v) { return float(double(density(view.from_view(v))) * view.jacobian(v)); },
        sphere_options(k * env.image.height, k * env.image.width, seed, 400'000));
}

// sample_Le directions, seen through a cap or in world coordinates, against pdf_Le. Curved lights
// (fixed_origin) keep one origin, since their direction density depends on where the ray starts.
Chi2Result chi2_le(const Light& light, const std::optional<CapView>& view, const Chi2Options& opt, bool fixed_origin = false) {
    return chi2_sphere(
        [&](Vec2f u, float u_lobe) -> std::optional<Vec3f> {
            // u_lobe spreads the position sample; the direction density must not depend on it.
            const EmitSample e = sample_Le(light, fixed_origin ? Vec2f(0.3f, 0.6f) : Vec2f(u_lobe, 1 - u_lobe), u);
            if (!(e.pdf_dir_w > 0)) return std::nullopt;
            return view ? view->to_view(e.ray.d) : std::optional<Vec3f>(e.ray.d);
        },
        [&](Vec3f v) {
            const Vec3f w = view ? view->from_view(v) : v;
            const EmitSample origin = sample_Le(light, Vec2f(0.3f, 0.6f), Vec2f(0.5f, 0.5f));
            float pdf_pos = 0, pdf_dir = 0;
            pdf_Le(light, Ray{origin.ray.o, w}, origin.n_light, pdf_pos, pdf_dir);
            return float(double(pdf_dir) * (view ? view->jacobian() : 1.0));
        }, opt);
}

// The triangle of the drop-the-cosine control: large, close, seen obliquely, so |cos| spans 0.1..1.
const TriangleLight k_oblique = make_triangle_light({-1, 0, -1}, {2.5f, 0, -1}, {-1, 0, 2.5f}, Spectrum(1), false, 0);
const Vec3f k_oblique_ref(-0.2f, 0.35f, -0.1f);

CapView cap_of(const TriangleLight& t, const Vec3f& ref) {
    const Vec3f pts[3] = {t.p0, t.p1, t.p2};
    return CapView::around(ref, pts);
}
CapView cap_of(const SphereLight& s, const Vec3f& ref) {
    const double sin_max = s.radius / double(distance(ref, s.center));
    const double theta = std::asin(std::min(1.0, sin_max)) * 1.03;
    return CapView(s.center - ref, std::cos(theta));
}
CapView cap_of(const SpotLight& s) { return CapView(s.direction, std::cos(std::acos(double(s.cos_cutoff)) * 1.03)); }

EnvironmentLight spot_env(const Transform& t = {}) { return make_environment(Spectrum(1), bright_spot_image(), t); }

}  // namespace

TEST(LightChi2, SamplersMatchTheirPdfs) {
    Chi2Family family(k_alpha);
    // Each member's name carries its run time, so slow cases show in the summary.
    auto timed = [&](const std::string& name, const std::function<Chi2Result()>& run) {
        const auto t0 = std::chrono::steady_clock::now();
        Chi2Result r = run();
        const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        family.add(name + " (" + std::to_string(int(ms)) + " ms)", std::move(r));
    };
    auto add_tri = [&](const std::string& name, const TriangleLight& t, const Vec3f& ref, uint64_t seed) {
        timed(name, [&] { return chi2_li_cap(t, ref, cap_of(t, ref), sphere_options(30, 60, seed)); });
    };
    auto add_sphere = [&](const std::string& name, const SphereLight& s, const Vec3f& ref, uint64_t seed) {
        timed(name, [&] { return chi2_li_cap(s, ref, cap_of(s, ref), sphere_options(30, 60, seed)); });
    };

    // --- triangles: sample_Li by area, density d^2 / (|cos| A)
    add_tri("triangle, near, general position", make_triangle_light({-0.5f, 1, -0.3f}, {0.6f, 1.2f, -0.4f}, {0.1f, 0.9f, 0.7f}, Spectrum(1), false, 0),
            {0.1f, 0, 0.05f}, 101);
    add_tri("triangle, oblique and close", k_oblique, k_oblique_ref, 102);
    // Thin images: binned by azimuth and elevation about a plane through the light's long extent.
    const TriangleLight sliver = make_triangle_light({-2, 1, 0}, {2, 1.3f, 0.2f}, {0, 1.1f, 0.25f}, Spectrum(1), false, 0);
    timed("triangle, long sliver", [&] { return chi2_li_box(sliver, Vec3f(0), cross(sliver.p0, sliver.p1), sphere_options(30, 60, 103)); });
    const TriangleLight grazing = make_triangle_light({-1, 0, -1}, {1, 0, -1}, {0, 0, 1}, Spectrum(1), false, 0);
    timed("triangle, grazing (cos 0.02..0.05)", [&] { return chi2_li_box(grazing, {-2.5f, 0.08f, 0.1f}, grazing.n, sphere_options(30, 60, 104)); });
    add_tri("triangle, small and far", make_triangle_light({5, 5, 5}, {5.1f, 5, 5}, {5, 5.12f, 5.05f}, Spectrum(1), false, 0),
            {0, 0, 0}, 105);
    add_tri("triangle, two-sided seen from behind", make_triangle_light({0, 1, 0}, {0, 1, 1}, {1, 1, 0}, Spectrum(1), true, 0),
            {0.2f, 2, 0.3f}, 106);

    // --- spheres: cone from outside, area from inside
    add_sphere("sphere, near (d = 1.4 r)", SphereLight{{0, 0, 0}, 1, Spectrum(1), 0}, {0.2f, 1.3f, 0.45f}, 111);
    add_sphere("sphere, far (d = 21 r)", SphereLight{{3, -2, 10}, 0.5f, Spectrum(1), 0}, {0, 0, 0}, 112);
    timed("sphere, from inside (area sampling)", [&] { return chi2_li_world(SphereLight{{0, 0, 0}, 1, Spectrum(1), 0}, {0.3f, -0.2f, 0.5f}, sphere_options(30, 60, 113)); });
    add_sphere("sphere two-sided, near (d = 1.4 r)", SphereLight{{0, 0, 0}, 1, Spectrum(1), 0, true}, {0.2f, 1.3f, 0.45f}, 114);
    timed("sphere two-sided, from inside", [&] { return chi2_li_world(SphereLight{{0, 0, 0}, 1, Spectrum(1), 0, true}, {0.3f, -0.2f, 0.5f}, sphere_options(30, 60, 115)); });

    // --- environment maps: importance sampling by luminance x sin(theta)
    timed("environment, bright spot, 2 x 2 cells per pixel", [&] { return chi2_env(spot_env(), 121, {}, 2); });
    timed("environment, bright spot, rotated", [&] { return chi2_env(spot_env(Transform::rotate(30, {1, 1, 0})), 122); });
    timed("environment, gradient with black band", [&] { return chi2_env(make_environment(Spectrum(2, 1, 0.5f), gradient_image(), {}), 123); });
    if (std::optional<Image> studio = studio_image())  // absent: a note (a failure under NEU_REQUIRE_SCENES=1)
        timed("environment, studio_small_03 (64 x 32)", [&] { return chi2_env(make_environment(Spectrum(1), *studio, {}), 124); });
    timed("environment, constant", [&] { return chi2_li_world(make_environment(Spectrum(1), Image{}, {}), {1, 2, 3}, sphere_options(20, 40, 125)); });

    // --- emission directions: sample_Le against pdf_Le
    const SpotLight spot_hard = make_spot({0, 3, 0}, {0.2f, -1, 0.1f}, 30, -1, Spectrum(10));
    const SpotLight spot_soft = make_spot({0, 3, 0}, {-1, -1, 0.5f}, 45, 20, Spectrum(10));
    const SpotLight spot_narrow = make_spot({1, 2, 3}, {0, 0, 1}, 5, 2, Spectrum(10));
    timed("spot sample_Le, 30 deg hard edge", [&] { return chi2_le(spot_hard, cap_of(spot_hard), sphere_options(30, 60, 131)); });
    timed("spot sample_Le, 45 deg, falloff from 20", [&] { return chi2_le(spot_soft, cap_of(spot_soft), sphere_options(30, 60, 132)); });
    timed("spot sample_Le, 5 deg", [&] { return chi2_le(spot_narrow, cap_of(spot_narrow), sphere_options(30, 60, 133)); });
    timed("point sample_Le", [&] { return chi2_le(PointLight{{1, 2, 3}, Spectrum(5)}, std::nullopt, sphere_options(20, 40, 134)); });
    const TriangleLight tri = make_triangle_light({-0.5f, 1, -0.3f}, {0.6f, 1.2f, -0.4f}, {0.1f, 0.9f, 0.7f}, Spectrum(1), false, 0);
    timed("triangle sample_Le, one-sided", [&] { return chi2_le(tri, std::nullopt, sphere_options(20, 40, 135)); });
    TriangleLight tri2 = tri;
    tri2.two_sided = true;
    timed("triangle sample_Le, two-sided", [&] { return chi2_le(tri2, std::nullopt, sphere_options(20, 40, 136)); });
    const SphereLight ball{{1, -1, 2}, 0.6f, Spectrum(1), 0};
    SphereLight ball2 = ball;
    ball2.two_sided = true;
    timed("sphere sample_Le, one-sided", [&] { return chi2_le(ball, std::nullopt, sphere_options(20, 40, 137), true); });
    timed("sphere sample_Le, two-sided", [&] { return chi2_le(ball2, std::nullopt, sphere_options(20, 40, 138), true); });

    // --- light selection: power-proportional choice against the power shares computed here
    std::vector<Light> lights = {PointLight{{0, 1, 0}, Spectrum(3)}, spot_hard, tri, SphereLight{{0, 0, 0}, 0.2f, Spectrum(0), 0},
                                 SphereLight{{2, 0, 0}, 0.3f, Spectrum(4, 2, 1), 0}, spot_env()};
    Bounds3f bounds;
    bounds.extend(Vec3f(-1, -1, -1));
    bounds.extend(Vec3f(1, 1, 1));
    for (Light& l : lights) preprocess_light(l, bounds);
    LightSampler selector;
    selector.build(lights);
    std::vector<double> share(lights.size());
    double total = 0;
    for (size_t i = 0; i < lights.size(); ++i) total += share[i] = double(light_power(lights[i]).luminance());
    for (double& p : share) p /= total;
    timed("light selection by power", [&] {
        Chi2GridOptions o;
        o.samples = 200'000;
        o.seed = test_seed(141);
        return chi2_discrete([&](float u, float) -> std::optional<int> {
            float prob = 0;
            const int i = selector.sample(u, prob);
            return i < 0 ? std::nullopt : std::optional<int>(i);
        }, share, o);
    });

    EXPECT_TRUE(family.all_passed()) << family.summary();
    if (family.all_passed())
        std::printf("%zu hypotheses, Holm at alpha = %.2f:\n%s", family.size(), k_alpha, family.summary().c_str());
    for (size_t i = 0; i < family.size(); ++i) EXPECT_EQ(family[i].failed_samples, 0) << family[i].summary;
}

// Negative controls, each judged at the strictest Holm level of a family of the size above (25):
// a triangle pdf that drops |cos theta_light| and an environment pdf that forgets sin(theta), both
// renormalised so that only the shape is wrong.
TEST(LightChi2, RejectsBrokenPdfs) {
    const double strict = k_alpha / 25;

    const Light tri = k_oblique;
    const CapView view = cap_of(k_oblique, k_oblique_ref);
    const Chi2Options opt = sphere_options(30, 60, 201);
    // pdf_Li without the cosine is d^2 / A = pdf_Li * |cos theta_light|.
    DensityFn no_cos = [&](Vec3f w) { return direction_pdf(tri, k_oblique_ref, w) * std::abs(dot(w, k_oblique.n)); };
    const double z_tri = integrate_sphere([&](Vec3f v) { return double(no_cos(view.from_view(v))) * view.jacobian(); },
                                          opt.theta_bins, opt.phi_bins, 4);
    Chi2Result r_tri = chi2_li_cap(tri, k_oblique_ref, view, opt, [&](Vec3f w) { return float(no_cos(w) / z_tri); });
    EXPECT_LT(r_tri.p_value, strict) << r_tri.summary;

    const EnvironmentLight env = make_environment(Spectrum(1), gradient_image(), {});
    const Light env_light = env;
    const EquirectView eview(env.to_world);
    // The same pdf over (u, v) but divided by 2 pi^2 only: the map forgets the sin(theta) Jacobian.
    DensityFn no_sin = [&](Vec3f w) {
        double st = 0;
        eview.from_view(eview.to_view(w), &st);
        return float(pdf_Li(env_light, Vec3f(0), w, {}, {}) * st);
    };
    const double z_env = integrate_sphere([&](Vec3f v) { return double(no_sin(eview.from_view(v))) * eview.jacobian(v); },
                                          env.image.height, env.image.width, 2);
    Chi2Result r_env = chi2_env(env, 202, [&](Vec3f w) { return float(no_sin(w) / z_env); });
    EXPECT_LT(r_env.p_value, strict) << r_env.summary;

    std::printf("negative controls: drop-cos triangle p = %.3g (normaliser %.4f), no-sin env p = %.3g (normaliser %.4f); "
                "threshold %.3g\n", r_tri.p_value, z_tri, r_env.p_value, z_env, strict);
}
