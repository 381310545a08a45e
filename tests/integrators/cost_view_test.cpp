// The cost view (--integrator cost): its layers are the per-pixel means of the counts the
// traversal kernels make, for the very camera rays the driver traces; summed over the image they
// are the totals neumann-bench-accel --count finds for the same rays; brute force tests every
// triangle for every pixel; the path mode counts every bounce; threads change nothing.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <unistd.h>
#include "process_scratch.h"

#include "accel/test_meshes.h"
#include "film/filter.h"
#include "film/heat_map.h"
#include "film/io/image_io.h"
#include "integrators/cost_view.h"
#include "render_helpers.h"
#include "samplers/sampler.h"

using namespace neumann;
using namespace neumann::test;
namespace fs = std::filesystem;

namespace {

const char* const k_layers[] = {"cost.nodes", "cost.boxes", "cost.triangles", "cost.cells"};

fs::path scratch_dir() { return test::process_scratch_dir("neu_cost_view"); }

/// An icosphere of 1280 triangles over a floor of two, as an OBJ file the scene and the bench
/// both read (vertices written with nine significant digits: they read back bit for bit).
std::string write_mesh(const fs::path& dir) {
    Mesh m = icosphere(3, 0.8f, {0, 0.8f, 0});
    const uint32_t base = uint32_t(m.positions.size());
    for (Vec3f p : {Vec3f{-3, 0, -3}, Vec3f{3, 0, -3}, Vec3f{3, 0, 3}, Vec3f{-3, 0, 3}}) m.positions.push_back(p);
    for (uint32_t k : {0u, 2u, 1u, 0u, 3u, 2u}) m.indices.push_back(base + k);
    const fs::path path = dir / "mesh.obj";
    std::ofstream f(path);
    char line[128];
    for (const Vec3f& p : m.positions) {
        std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\n", double(p.x), double(p.y), double(p.z));
        f << line;
    }
    for (size_t t = 0; t < m.triangles(); ++t)
        f << "f " << m.indices[3 * t] + 1 << ' ' << m.indices[3 * t + 1] + 1 << ' ' << m.indices[3 * t + 2] + 1 << '\n';
    return path.string();
}

std::string scene_json(const std::string& mesh, int w = 40, int h = 30) {
    return R"({"camera": {"position": [0.6, 1.6, 3.2], "look_at": [0, 0.6, 0], "fov": 45, "resolution": [)" +
           std::to_string(w) + ", " + std::to_string(h) + R"(]},
      "sampler": {"type": "independent"},
      "materials": {"m": {"type": "diffuse", "albedo": 0.6}},
      "shapes": [{"type": "mesh", "file": ")" + mesh + R"(", "material": "m"}],
      "lights": [{"type": "point", "position": [1, 3, 2], "intensity": 10}]})";
}

LoadedScene load_with(const std::string& json, AccelKind kind) {
    Diagnostics diag;
    SceneLoadOptions o;
    o.accel = kind;
    LoadedScene l = load_scene_from_string(json, "cost.json", NEU_SOURCE_DIR, diag, o);
    EXPECT_TRUE(l) << diag.to_string();
    return l;
}

RenderResult render_cost(const LoadedScene& scene, int spp, ParamSet p = ParamSet(CostIntegrator::params()),
                         int max_depth = 4) {
    RenderOptions opt = options_for(scene);
    opt.spp = spp;
    opt.seed = 9;
    opt.max_depth = max_depth;
    return CostIntegrator(p).render(*scene.scene, opt);
}

const ImageChannel& layer(const RenderResult& r, const std::string& name) {
    for (const ImageChannel& c : r.layers)
        if (c.name == name) return c;
    ADD_FAILURE() << "no layer " << name;
    static const ImageChannel none;
    return none;
}

/// Sum over the image of a layer times the samples per pixel: the total count.
uint64_t layer_total(const RenderResult& r, const std::string& name, int spp) {
    uint64_t total = 0;
    for (float v : layer(r, name).values) total += uint64_t(std::llround(double(v) * spp));
    return total;
}

/// The camera rays of the render, as the driver makes them: sampler keyed by (pixel, sample).
std::vector<Ray> camera_rays(const LoadedScene& scene, int spp) {
    const RenderOptions opt = options_for(scene);
    const PixelFilter filter(opt.filter);
    Sampler sampler(opt.sampler, spp, 9);
    std::vector<Ray> rays;
    for (int y = 0; y < scene.scene->camera.height(); ++y)
        for (int x = 0; x < scene.scene->camera.width(); ++x)
            for (int s = 0; s < spp; ++s) {
                sampler.start_pixel_sample(x, y, s);
                rays.push_back(CostIntegrator::camera_ray(*scene.scene, filter, x, y, sampler));
            }
    return rays;
}

/// The bench's NRAYS1 format: magic, count, then origin, direction, tmin, tmax as floats.
void write_rays(const std::string& path, const std::vector<Ray>& rays) {
    std::ofstream f(path, std::ios::binary);
    f.write("NRAYS1\0\0", 8);
    const uint64_t n = rays.size();
    f.write(reinterpret_cast<const char*>(&n), 8);
    for (const Ray& r : rays) {
        const float v[8] = {r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z, r.tmin, r.tmax};
        f.write(reinterpret_cast<const char*>(v), sizeof v);
    }
}

}  // namespace

TEST(CostView, BruteForceTestsEveryTriangleInEveryPixel) {
    const fs::path dir = scratch_dir();
    auto scene = load_with(scene_json(write_mesh(dir)), AccelKind::BruteForce);
    ASSERT_TRUE(scene);
    const size_t n = scene.scene->triangle_count();
    ASSERT_EQ(n, 1282u);
    const RenderResult r = render_cost(scene, 2);
    ASSERT_TRUE(r.error.empty()) << r.error;
    ASSERT_EQ(r.layers.size(), 4u);
    for (const char* name : k_layers) ASSERT_EQ(layer(r, name).values.size(), r.image.pixels.size()) << name;
    for (size_t i = 0; i < r.image.pixels.size(); ++i) {
        EXPECT_EQ(layer(r, "cost.triangles").values[i], float(n));
        EXPECT_EQ(layer(r, "cost.nodes").values[i], 0.0f);
        EXPECT_EQ(layer(r, "cost.boxes").values[i], 0.0f);
        EXPECT_EQ(layer(r, "cost.cells").values[i], 0.0f);
    }
    fs::remove_all(dir);
}

// The image's total of each counter is the total of counting the regenerated camera rays one by
// one, and the total neumann-bench-accel --count reports for those rays written to a rays file.
TEST(CostView, ImageTotalsAreTheBenchTotalsOfTheSameRays) {
    const fs::path dir = scratch_dir();
    const std::string mesh = write_mesh(dir);
    constexpr int spp = 3;
    const std::string bench = std::string(NEU_BINARY_DIR) + "/neumann-bench-accel";
    const bool have_bench = fs::exists(bench);
    if (!have_bench) std::printf("no %s: the bench half of this test is skipped\n", bench.c_str());
    const std::vector<std::pair<AccelKind, std::string>> kinds = {
        {AccelKind::Bvh, "bvh"}, {AccelKind::BvhSpatialSplits, "bvh-sbvh"}, {AccelKind::KdTree, "kdtree"}, {AccelKind::BruteForce, "bruteforce"}};
    std::map<std::string, std::map<std::string, uint64_t>> image_totals;
    const std::string rays_file = (dir / "rays.bin").string();
    for (const auto& [kind, name] : kinds) {
        auto scene = load_with(scene_json(mesh), kind);
        ASSERT_TRUE(scene);
        const RenderResult r = render_cost(scene, spp);
        ASSERT_TRUE(r.error.empty()) << r.error;
        const std::vector<Ray> rays = camera_rays(scene, spp);
        TraversalCounts direct;
        for (const Ray& ray : rays) {
            Hit h;
            scene.scene->accel()->intersect_counted(ray, h, direct);
        }
        EXPECT_GT(direct.triangles, 0u) << name;
        EXPECT_EQ(layer_total(r, "cost.nodes", spp), direct.nodes) << name;
        EXPECT_EQ(layer_total(r, "cost.boxes", spp), direct.boxes) << name;
        EXPECT_EQ(layer_total(r, "cost.triangles", spp), direct.triangles) << name;
        EXPECT_EQ(layer_total(r, "cost.cells", spp), direct.cells) << name;
        for (const char* l : k_layers) image_totals[name][std::string(l).substr(5)] = layer_total(r, l, spp);
        if (kind == AccelKind::Bvh) {
            // And they are the rays the driver traces for every camera-path integrator: its depth
            // layer, from its own camera rays, is the depth along these.
            RenderOptions opt = options_for(scene);
            opt.spp = spp;
            opt.seed = 9;
            opt.layers.depth = true;
            const RenderResult with_depth = CostIntegrator().render(*scene.scene, opt);
            const auto& z = layer(with_depth, "Z").values;
            for (size_t p = 0; p < z.size(); ++p) {
                double sum = 0;
                for (int s = 0; s < spp; ++s) {
                    SurfaceHit hit;
                    const Ray& ray = rays[p * spp + size_t(s)];
                    if (scene.scene->intersect(ray, hit)) sum += double(hit.t) * double(length(ray.d));
                }
                ASSERT_EQ(z[p], float(sum / spp)) << "pixel " << p;
            }
        }
        if (kind == AccelKind::Bvh) write_rays(rays_file, rays);
    }
    if (!have_bench) return;
    const std::string out = (dir / "counts.txt").string();
    const std::string cmd = bench + " --mesh " + mesh + " --rays-file " + rays_file +
                            " --count --accel bvh,bvh-sbvh,kdtree,bruteforce --threads 2 > " + out;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::ifstream f(out);
    std::string line;
    int lines = 0;
    while (std::getline(f, line)) {
        // counts NAME file rays R nodes N boxes B triangles T cells C
        std::istringstream in(line);
        std::string word, name, set, key;
        uint64_t value = 0, ray_count = 0;
        in >> word >> name >> set >> key >> ray_count;
        if (word != "counts") continue;
        ++lines;
        EXPECT_EQ(ray_count, uint64_t(40 * 30 * spp)) << line;
        while (in >> key >> value) EXPECT_EQ(value, image_totals[name][key]) << name << " " << key << ": " << line;
    }
    EXPECT_EQ(lines, 4) << "bench output: " << out;
    fs::remove_all(dir);
}

// path=true adds every bounce and shadow ray to the camera ray; with max_depth 0 the walk is the
// camera ray alone.
TEST(CostView, PathModeCountsTheWholeWalk) {
    const fs::path dir = scratch_dir();
    auto scene = load_with(scene_json(write_mesh(dir)), AccelKind::Bvh);
    ASSERT_TRUE(scene);
    ParamSet path(CostIntegrator::params());
    path.set("path", true);
    const RenderResult camera = render_cost(scene, 2);
    const RenderResult walk = render_cost(scene, 2, path, 4);
    const RenderResult walk0 = render_cost(scene, 2, path, 0);
    const auto& c = layer(camera, "cost.triangles").values;
    const auto& w = layer(walk, "cost.triangles").values;
    const auto& w0 = layer(walk0, "cost.triangles").values;
    size_t more = 0;
    for (size_t i = 0; i < c.size(); ++i) {
        EXPECT_GE(w[i], c[i]);
        EXPECT_EQ(w0[i], c[i]);
        more += w[i] > c[i];
    }
    EXPECT_GT(more, c.size() / 4) << "the bounces must add work where the camera ray hits";
    EXPECT_GT(walk.rays, camera.rays);
    fs::remove_all(dir);
}

// The layers and the heat map do not depend on the thread count.
TEST(CostView, BitIdenticalForAnyThreadCount) {
    const fs::path dir = scratch_dir();
    auto scene = load_with(scene_json(write_mesh(dir), 96, 72), AccelKind::KdTree);
    ASSERT_TRUE(scene);
    ParamSet path(CostIntegrator::params());
    path.set("path", true);
    set_thread_count(1);
    const RenderResult a = render_cost(scene, 3, path);
    set_thread_count(3);
    const RenderResult b = render_cost(scene, 3, path);
    set_thread_count(0);
    ASSERT_EQ(a.layers.size(), b.layers.size());
    for (size_t k = 0; k < a.layers.size(); ++k) EXPECT_EQ(a.layers[k].values, b.layers[k].values) << a.layers[k].name;
    EXPECT_TRUE(a.image.pixels == b.image.pixels);
    fs::remove_all(dir);
}

// The parameters reach the picture: another counter, a fixed scale.
TEST(CostView, ParametersChangeThePicture) {
    const fs::path dir = scratch_dir();
    auto scene = load_with(scene_json(write_mesh(dir), 96, 72), AccelKind::Bvh);
    ASSERT_TRUE(scene);
    ParamSet nodes(CostIntegrator::params()), fixed(CostIntegrator::params());
    nodes.set("counter", std::string("nodes"));
    fixed.set("scale_max", 1e6f);
    const RenderResult plain = render_cost(scene, 1);
    EXPECT_NE(plain.image.pixels, render_cost(scene, 1, nodes).image.pixels);
    // A scale far above every count: all pixels above the colour bar get (almost) the colour of 0.
    const RenderResult f = render_cost(scene, 1, fixed);
    const Spectrum zero(srgb_to_linear(heat_color(0).r), srgb_to_linear(heat_color(0).g), srgb_to_linear(heat_color(0).b));
    for (int y = 0; y < 50; ++y)
        for (int x = 0; x < 96; ++x)
            for (int c = 0; c < 3; ++c) ASSERT_NEAR(f.image.at(x, y)[c], zero[c], 1e-3f) << x << ", " << y;
    fs::remove_all(dir);
}

#if defined(NEU_HAVE_EMBREE)
TEST(CostView, EmbreeIsRefusedWithAReason) {
    const fs::path dir = scratch_dir();
    auto scene = load_with(scene_json(write_mesh(dir)), AccelKind::Embree);
    ASSERT_TRUE(scene);
    const RenderResult r = render_cost(scene, 1);
    EXPECT_NE(r.error.find("embree does not"), std::string::npos) << r.error;
    fs::remove_all(dir);
}
#endif
