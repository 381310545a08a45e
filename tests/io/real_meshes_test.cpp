// The shared third-party meshes: triangle counts and bounding boxes as documented in
// shared/scenes/README.md (counted there independently of this loader), and load times.
#include <gtest/gtest.h>
#include <chrono>
#include <cstdio>
#include <fstream>
#include "scene/loaders/mesh_loader.h"
#include "scene/loaders/obj_loader.h"
#include "test_paths.h"

using namespace neumann;

namespace {

void expect_box(const TriangleMesh& m, Vec3f lo, Vec3f hi, float tol) {
    const Bounds3f b = m.bounds();
    for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(b.lo[a], lo[a], tol) << "axis " << a;
        EXPECT_NEAR(b.hi[a], hi[a], tol) << "axis " << a;
    }
}

void expect_valid_indices(const TriangleMesh& m) {
    uint32_t max_index = 0;
    for (uint32_t i : m.indices) max_index = std::max(max_index, i);
    EXPECT_LT(max_index, m.positions.size());
    EXPECT_TRUE(m.normals.empty() || m.normals.size() == m.positions.size());
    EXPECT_TRUE(m.uvs.empty() || m.uvs.size() == m.positions.size());
}

struct Timed {
    std::optional<TriangleMesh> mesh;
    double seconds;
};

Timed timed_load(const std::string& path, Diagnostics& d) {
    const auto t0 = std::chrono::steady_clock::now();
    auto m = load_mesh(path, d);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("  %s: %.3f s\n", path.c_str(), s);
    return {std::move(m), s};
}

}  // namespace

TEST(RealMeshes, Bunny) {
    const std::string p = test::shared_scenes_dir() + "/bunny/stanford-bunny.obj";
    NEU_REQUIRE_FILE(p);
    Diagnostics d;
    auto r = timed_load(p, d);
    ASSERT_TRUE(r.mesh) << d.to_string();
    EXPECT_EQ(r.mesh->triangle_count(), 69451u);
    EXPECT_EQ(r.mesh->positions.size(), 35947u);
    expect_box(*r.mesh, {-0.09469f, 0.032987f, -0.061874f}, {0.061009f, 0.187321f, 0.0588f}, 1e-5f);
    expect_valid_indices(*r.mesh);
}

TEST(RealMeshes, Teapot) {
    const std::string p = test::shared_scenes_dir() + "/teapot/teapot.obj";
    NEU_REQUIRE_FILE(p);
    Diagnostics d;
    auto r = timed_load(p, d);
    ASSERT_TRUE(r.mesh) << d.to_string();
    EXPECT_EQ(r.mesh->triangle_count(), 6320u);
    EXPECT_EQ(r.mesh->positions.size(), 3644u);  // duplicates are kept, not welded
    expect_box(*r.mesh, {-3, 0, -2}, {3.434f, 3.15f, 2}, 1e-3f);
}

TEST(RealMeshes, DragonLadderAscii) {
    struct Case { const char* file; size_t tris, verts; Vec3f lo, hi; };
    const Case cases[] = {
        {"dragon_vrip_res4.ply", 11102, 5205, {-0.107585f, 0.0528441f, -0.049836f}, {0.0952357f, 0.196343f, 0.0408262f}},
        {"dragon_vrip_res3.ply", 47794, 22998, {-0.107673f, 0.0527743f, -0.050051f}, {0.0959825f, 0.196644f, 0.0408262f}},
    };
    for (const Case& c : cases) {
        const std::string p = test::shared_scenes_dir() + "/dragon/" + c.file;
        NEU_REQUIRE_FILE(p);
        Diagnostics d;
        auto r = timed_load(p, d);
        ASSERT_TRUE(r.mesh) << d.to_string();
        EXPECT_EQ(r.mesh->triangle_count(), c.tris) << c.file;
        EXPECT_EQ(r.mesh->positions.size(), c.verts) << c.file;
        expect_box(*r.mesh, c.lo, c.hi, 1e-6f);
        expect_valid_indices(*r.mesh);
    }
}

TEST(RealMeshes, DragonFullLoadsQuickly) {
    const std::string p = test::shared_scenes_dir() + "/dragon/dragon_vrip.ply";
    NEU_REQUIRE_FILE(p);
    Diagnostics d;
    auto r = timed_load(p, d);
    ASSERT_TRUE(r.mesh) << d.to_string();
    EXPECT_EQ(r.mesh->triangle_count(), 871414u);
    EXPECT_EQ(r.mesh->positions.size(), 437645u);
    expect_box(*r.mesh, {-0.108324f, 0.0527295f, -0.0504143f}, {0.0965662f, 0.197173f, 0.0412075f}, 1e-6f);
    expect_valid_indices(*r.mesh);
    // Generous so a busy 2-core machine does not flake; typical is a fraction of this.
    EXPECT_LT(r.seconds, 5.0);
}

TEST(RealMeshes, CornellBoxOriginalWithMaterials) {
    const std::string p = test::shared_scenes_dir() + "/cornell-box/CornellBox-Original.obj";
    NEU_REQUIRE_FILE(p);
    Diagnostics d;
    auto r = load_obj(p, d);
    ASSERT_TRUE(r) << d.to_string();
    EXPECT_FALSE(d.has_errors());
    const TriangleMesh& m = r->mesh;
    EXPECT_EQ(m.triangle_count(), 36u);
    // The README's vertex column says 24, but that counts only "v " lines: 48 more are written
    // "v<TAB>". Positions-only files keep the v list as it is, so count both kinds here.
    size_t v_lines = 0;
    {
        std::ifstream in(p);
        for (std::string line; std::getline(in, line);) v_lines += line.size() > 1 && line[0] == 'v' && (line[1] == ' ' || line[1] == '\t');
    }
    EXPECT_EQ(v_lines, 72u);
    EXPECT_EQ(m.positions.size(), v_lines);
    expect_box(m, {-1.02f, 0, -1.04f}, {1, 1.99f, 0.99f}, 1e-6f);
    ASSERT_EQ(m.face_material.size(), 36u);
    // The emitter: material 'light' with Ke 17 12 4 and Kd 0.78, on a quad at y = 1.98 of area 0.47 x 0.38.
    const ObjMaterial* light = nullptr;
    for (const auto& mat : r->materials)
        if (mat.name == "light") light = &mat;
    ASSERT_TRUE(light);
    EXPECT_EQ(light->ke, Spectrum(17, 12, 4));
    EXPECT_EQ(light->kd, Spectrum(0.78f));
    float light_area = 0;
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        if (m.material_names[m.face_material[t]] != "light") continue;
        const Vec3f a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        light_area += 0.5f * length(cross(b - a, c - a));
        EXPECT_NEAR(a.y, 1.98f, 1e-6f);
    }
    EXPECT_NEAR(light_area, 0.47f * 0.38f, 1e-4f);
}

TEST(RealMeshes, SponzaWithMaterialsAndTextures) {
    const std::string p = test::shared_scenes_dir() + "/sponza/sponza.obj";
    NEU_REQUIRE_FILE(p);
    Diagnostics d;
    const auto t0 = std::chrono::steady_clock::now();
    auto r = load_obj(p, d);
    std::printf("  %s: %.3f s\n", p.c_str(), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    ASSERT_TRUE(r) << d.to_string();
    EXPECT_TRUE(d.entries().empty()) << d.to_string();
    const TriangleMesh& m = r->mesh;
    EXPECT_EQ(m.triangle_count(), 66454u);
    expect_box(m, {-17.4028f, -0.906689f, -7.79851f}, {17.4172f, 15.6533f, 7.80149f}, 1e-4f);
    expect_valid_indices(m);
    EXPECT_EQ(r->materials.size(), 20u);
    ASSERT_EQ(m.face_material.size(), m.triangle_count());
    EXPECT_EQ(m.normals.size(), m.positions.size());
    EXPECT_EQ(m.uvs.size(), m.positions.size());
    // Per README: walls split sp_00_zid 2505 / sp_00_prozor 4 / sp_00_vrata_krug 813 faces; doors add
    // 813 more vrata_krug faces. Check that each name the OBJ uses exists in the MTL.
    for (const std::string& name : m.material_names) {
        bool found = false;
        for (const auto& mat : r->materials) found |= mat.name == name;
        EXPECT_TRUE(found) << name;
    }
    int textured = 0;
    for (const auto& mat : r->materials) {
        if (mat.map_kd.empty()) continue;
        ++textured;
        EXPECT_TRUE(std::filesystem::exists(mat.map_kd.file)) << mat.map_kd.file;
    }
    EXPECT_GT(textured, 10);
}
