// OBJ/MTL reader: face forms, re-indexing, materials, and one golden message per error class.
#include <gtest/gtest.h>
#include "scene/loaders/obj_loader.h"
#include "core/read_file.h"
#include "test_paths.h"

using namespace neumann;

namespace {

std::optional<ObjLoadResult> obj_ok(std::string_view text, const std::string& base_dir = "") {
    Diagnostics d;
    auto r = load_obj_from_string(text, "t.obj", d, base_dir);
    EXPECT_TRUE(r.has_value()) << d.to_string();
    EXPECT_FALSE(d.has_errors()) << d.to_string();
    return r;
}

std::string obj_errors(std::string_view text) {
    Diagnostics d;
    auto r = load_obj_from_string(text, "t.obj", d);
    EXPECT_FALSE(r.has_value()) << "accepted:\n" << text;
    return d.to_string();
}

const char* quad_positions = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

}  // namespace

TEST(Obj, QuadIsFanTriangulatedInFaceOrder) {
    auto r = obj_ok(std::string(quad_positions) + "f 1 2 3 4\nv 2 0 0\nf 2 5 3\n");
    ASSERT_TRUE(r);
    const TriangleMesh& m = r->mesh;
    EXPECT_EQ(m.triangle_count(), 3u);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 1, 4, 2}));
    ASSERT_EQ(m.positions.size(), 5u);  // positions only: the file's v list, in order
    EXPECT_EQ(m.positions[4], Vec3f(2, 0, 0));
    EXPECT_TRUE(m.normals.empty());
    EXPECT_TRUE(m.uvs.empty());
    EXPECT_TRUE(m.face_material.empty());
    EXPECT_TRUE(m.material_names.empty());
}

TEST(Obj, PentagonFan) {
    auto r = obj_ok("v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 1 2 3 4 5\n");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
}

TEST(Obj, NegativeIndicesCountBackFromTheLastDefinition) {
    auto a = obj_ok(std::string(quad_positions) + "f -4 -3 -2 -1\n");
    auto b = obj_ok(std::string(quad_positions) + "f 1 2 3 4\n");
    ASSERT_TRUE(a && b);
    EXPECT_EQ(a->mesh.indices, b->mesh.indices);
    // Relative to what was defined before the face, not to the end of the file.
    auto c = obj_ok("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\n");
    ASSERT_TRUE(c);
    EXPECT_EQ(c->mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(Obj, AllCornerForms) {
    const std::string head = std::string(quad_positions) + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n";
    auto vt = obj_ok(head + "f 1/1 2/2 3/3\n");
    auto vn = obj_ok(head + "f 1//1 2//1 3//1\n");
    auto both = obj_ok(head + "f 1/1/1 2/2/1 3/3/1 4/4/1\n");
    ASSERT_TRUE(vt && vn && both);
    EXPECT_EQ(vt->mesh.uvs.size(), 3u);
    EXPECT_TRUE(vt->mesh.normals.empty());
    EXPECT_EQ(vn->mesh.normals.size(), 3u);
    EXPECT_TRUE(vn->mesh.uvs.empty());
    const TriangleMesh& m = both->mesh;
    ASSERT_EQ(m.positions.size(), 4u);
    ASSERT_EQ(m.uvs.size(), 4u);
    ASSERT_EQ(m.normals.size(), 4u);
    for (uint32_t i : m.indices) {
        // Each output vertex carries the uv that the file paired with its position.
        EXPECT_EQ(m.uvs[i].x, m.positions[i].x);
        EXPECT_EQ(m.uvs[i].y, m.positions[i].y);
        EXPECT_EQ(m.normals[i], Vec3f(0, 0, 1));
    }
}

TEST(Obj, VerticesSplitWhereTuplesDiffer) {
    // Position 2 and 3 are shared by both triangles, but with different uvs in the second one:
    // a uv seam. Position 1 is unused and must not appear.
    auto r = obj_ok("v 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.5\n"
                    "f 2/1 3/2 4/3\nf 3/2 5/4 4/4\n");
    ASSERT_TRUE(r);
    const TriangleMesh& m = r->mesh;
    EXPECT_EQ(m.positions.size(), 5u);  // (2,1) (3,2) (4,3) (5,4) (4,4); (3,2) is reused
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 4}));
    EXPECT_EQ(m.positions[2], m.positions[4]);
    EXPECT_EQ(m.uvs[2].y, 1.0f);
    EXPECT_EQ(m.uvs[4].x, 0.5f);
    for (const Vec3f& p : m.positions) EXPECT_NE(p.x, 9.0f);
}

TEST(Obj, MissingNormalsAreFilledFromTheGeometry) {
    // First face has normals, second does not: its vertices get the face normal (+z here).
    auto r = obj_ok("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\nvn 1 0 0\nf 1//1 2//1 3//1\nf 4 5 6\n");
    ASSERT_TRUE(r);
    const TriangleMesh& m = r->mesh;
    ASSERT_EQ(m.normals.size(), 6u);
    EXPECT_EQ(m.normals[m.indices[0]], Vec3f(1, 0, 0));
    for (int k = 3; k < 6; ++k) EXPECT_EQ(m.normals[m.indices[size_t(k)]], Vec3f(0, 0, 1));
}

TEST(Obj, CommentsGroupsAndExtraComponents) {
    auto r = obj_ok("# header\no thing\ng group1 group2\ns 1\nv 0 0 0 1  # w component\nv 1 0 0 0.5 0.5 0.5\n"
                    "v +0 1 0\ns off\nf 1 2 3 # trailing comment\r\n");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->mesh.triangle_count(), 1u);
    EXPECT_EQ(r->mesh.positions[2], Vec3f(0, 1, 0));
}

TEST(Obj, ZeroAreaTrianglesAreKept) {
    auto r = obj_ok("v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 1\n");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->mesh.triangle_count(), 2u);
}

TEST(Obj, UsemtlAssignsPerTriangleMaterials) {
    auto r = obj_ok(std::string(quad_positions) + "f 1 2 3\nusemtl red\nf 1 2 3 4\nusemtl blue\nf 1 3 4\nusemtl red\nf 2 3 4\n");
    ASSERT_TRUE(r);
    const TriangleMesh& m = r->mesh;
    EXPECT_EQ(m.material_names, (std::vector<std::string>{"", "red", "blue"}));
    EXPECT_EQ(m.face_material, (std::vector<uint32_t>{0, 1, 1, 2, 1}));
    // Without faces before the first usemtl there is no "" entry.
    auto s = obj_ok(std::string(quad_positions) + "usemtl a\nf 1 2 3\n");
    ASSERT_TRUE(s);
    EXPECT_EQ(s->mesh.material_names, (std::vector<std::string>{"a"}));
    EXPECT_EQ(s->mesh.face_material, (std::vector<uint32_t>{0}));
}

TEST(Obj, MtllibIsParsedRelativeToTheObjFolder) {
    test::ScratchDir dir("obj_mtl");
    dir.write("m.mtl",
              "# library\nnewmtl red\n  Kd 0.8 0.1 0.05 # comment\n  Ks 0.2\n  Ke 0 0 0\n  Ns 25\n  Ni 1.33\n"
              "  illum 7\n  map_Kd -s 2 2 1 -bm 0.5 tex\\red.png\nnewmtl lamp\nKe 17 12 4\nd 1\nmap_bump b.png\n");
    dir.write("scene.obj", std::string("mtllib m.mtl\n") + quad_positions + "usemtl red\nf 1 2 3\nusemtl lamp\nf 1 3 4\n");
    Diagnostics d;
    auto r = load_obj(dir.file("scene.obj"), d);
    ASSERT_TRUE(r) << d.to_string();
    EXPECT_TRUE(d.entries().empty()) << d.to_string();
    ASSERT_EQ(r->materials.size(), 2u);
    const ObjMaterial& red = r->materials[0];
    EXPECT_EQ(red.name, "red");
    EXPECT_EQ(red.kd, Spectrum(0.8f, 0.1f, 0.05f));
    EXPECT_EQ(red.ks, Spectrum(0.2f));
    EXPECT_EQ(red.ns, 25.0f);
    EXPECT_EQ(red.ni, 1.33f);
    EXPECT_EQ(red.illum, 7);
    EXPECT_EQ(red.map_kd.file, dir.str() + "/tex/red.png");
    EXPECT_EQ(red.loc.file, dir.file("m.mtl"));
    EXPECT_EQ(red.loc.line, 2u);
    const ObjMaterial& lamp = r->materials[1];
    EXPECT_EQ(lamp.kd, Spectrum(0.5f));  // defaults
    EXPECT_EQ(lamp.ke, Spectrum(17, 12, 4));
    EXPECT_EQ(lamp.ni, 1.5f);
    EXPECT_EQ(lamp.illum, 2);
    EXPECT_TRUE(lamp.map_kd.empty());
    EXPECT_EQ(r->mesh.material_names, (std::vector<std::string>{"red", "lamp"}));
}

TEST(Obj, MissingMtllibIsAWarningWithTheResolvedPath) {
    test::ScratchDir dir("obj_nomtl");
    dir.write("a.obj", std::string("mtllib nothere.mtl\n") + quad_positions + "usemtl red\nf 1 2 3\n");
    Diagnostics d;
    auto r = load_obj(dir.file("a.obj"), d);
    ASSERT_TRUE(r);
    EXPECT_FALSE(d.has_errors());
    ASSERT_EQ(d.entries().size(), 2u) << d.to_string();
    EXPECT_EQ(d.entries()[0].to_string(), dir.file("a.obj") + ":1:8: warning: material library not loaded: cannot open '" +
                                              dir.file("nothere.mtl") + "': No such file or directory");
    EXPECT_EQ(d.entries()[1].to_string(), dir.file("a.obj") + ":6:8: warning: material 'red' is not defined in any mtllib");
    EXPECT_EQ(r->mesh.triangle_count(), 1u);
}

TEST(Obj, UndefinedMaterialSuggestsTheClosestName) {
    test::ScratchDir dir("obj_hint");
    dir.write("m.mtl", "newmtl glass\nnewmtl white\n");
    Diagnostics d;
    auto r = load_obj_from_string(std::string("mtllib m.mtl\n") + quad_positions + "usemtl glas\nf 1 2 3\n", "t.obj", d, dir.str());
    ASSERT_TRUE(r);
    EXPECT_EQ(d.to_string(), "t.obj:6:8: warning: material 'glas' is not defined in any mtllib; did you mean 'glass'?\n");
}

TEST(Obj, MissingFileNamesTheResolvedPath) {
    Diagnostics d;
    EXPECT_FALSE(load_obj("no_such_dir/missing.obj", d));
    EXPECT_EQ(d.to_string(), "no_such_dir/missing.obj: error: cannot open '" + resolved_path("no_such_dir/missing.obj") +
                                 "': No such file or directory\n");
    EXPECT_EQ(resolved_path("no_such_dir/missing.obj").front(), '/');
}

// ---- golden error messages ----

TEST(ObjErrors, BadNumber) {
    EXPECT_EQ(obj_errors("v 0 0 0\nv 1 abc 0\n"), "t.obj:2:5: error: invalid number 'abc' in 'v' statement\n");
    EXPECT_EQ(obj_errors("vt 0.5 1..0\n"), "t.obj:1:8: error: invalid number '1..0' in 'vt' statement\n");
    EXPECT_EQ(obj_errors("vn 0 0\n"), "t.obj:1: error: 'vn' statement needs at least 3 numbers, found 2\n");
}

TEST(ObjErrors, NonFiniteVertex) {
    EXPECT_EQ(obj_errors("v 1 nan 0\n"), "t.obj:1:5: error: non-finite vertex coordinate 'nan' in 'v' statement\n");
    EXPECT_EQ(obj_errors("v 1 0 -inf\n"), "t.obj:1:7: error: non-finite vertex coordinate '-inf' in 'v' statement\n");
    EXPECT_EQ(obj_errors("v 1e39 0 0\n"), "t.obj:1:3: error: non-finite vertex coordinate '1e39' in 'v' statement\n");
    // Underflow is just zero.
    auto r = obj_ok("v 1e-50 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->mesh.positions[0].x, 0.0f);
}

TEST(ObjErrors, IndexOutOfRange) {
    const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    EXPECT_EQ(obj_errors(v3 + "f 1 2 9\n"), "t.obj:4:7: error: position index 9 out of range (3 positions defined so far)\n");
    EXPECT_EQ(obj_errors(v3 + "f 0 1 2\n"), "t.obj:4:3: error: position index 0 out of range (3 positions defined so far)\n");
    EXPECT_EQ(obj_errors(v3 + "f -4 1 2\n"), "t.obj:4:3: error: position index -4 out of range (3 positions defined so far)\n");
    EXPECT_EQ(obj_errors(v3 + "vt 0 0\nf 1/1 2/2 3/1\n"),
              "t.obj:5:7: error: texture coordinate index 2 out of range (1 defined so far)\n");
    EXPECT_EQ(obj_errors(v3 + "f 1//1 2//1 3//1\n"), "t.obj:4:3: error: normal index 1 out of range (0 defined so far)\n");
}

TEST(ObjErrors, TooFewFaceVertices) {
    EXPECT_EQ(obj_errors("v 0 0 0\nv 1 0 0\nf 1 2\n"), "t.obj:3:1: error: face with 2 vertices (a face needs at least 3)\n");
    EXPECT_EQ(obj_errors("f\n"), "t.obj:1:1: error: face with 0 vertices (a face needs at least 3)\n");
}

TEST(ObjErrors, MalformedFaceVertex) {
    const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    const std::string tail = " (expected v, v/vt, v//vn or v/vt/vn)\n";
    EXPECT_EQ(obj_errors(v3 + "f 1 2 x\n"), "t.obj:4:7: error: invalid face vertex 'x'" + tail);
    EXPECT_EQ(obj_errors(v3 + "f 1/1/1/1 2 3\n"), "t.obj:4:3: error: invalid face vertex '1/1/1/1'" + tail);
    EXPECT_EQ(obj_errors(v3 + "f 1// 2 3\n"), "t.obj:4:3: error: invalid face vertex '1//'" + tail);
    EXPECT_EQ(obj_errors(v3 + "f /1 2 3\n"), "t.obj:4:3: error: invalid face vertex '/1'" + tail);
}

TEST(ObjErrors, AllErrorsAreReportedNotJustTheFirst) {
    EXPECT_EQ(obj_errors("v 0 0 x\nv 1 0 0\nv 0 1 0\nf 1 2 7\nf 1 2\n"),
              "t.obj:1:7: error: invalid number 'x' in 'v' statement\n"
              "t.obj:4:7: error: position index 7 out of range (3 positions defined so far)\n"
              "t.obj:5:1: error: face with 2 vertices (a face needs at least 3)\n");
}

TEST(ObjErrors, MtlErrorsNameTheMtlFile) {
    test::ScratchDir dir("obj_badmtl");
    dir.write("m.mtl", "newmtl a\nKd 0.5 x 0.5\nKs 1 1\nillum q\n");
    Diagnostics d;
    EXPECT_FALSE(load_obj_from_string("mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "t.obj", d, dir.str()));
    const std::string m = dir.file("m.mtl");
    EXPECT_EQ(d.to_string(), m + ":2:8: error: invalid number 'x' in 'Kd' statement\n" + m +
                                 ":3:1: error: 'Ks' needs 1 or 3 numbers, found 2\n" + m +
                                 ":4:7: error: invalid illum model 'q' (expected 0..10)\n");
}

TEST(ObjErrors, UnknownStatementsWarnOnce) {
    Diagnostics d;
    auto r = load_obj_from_string("v 0 0 0\nv 1 0 0\nv 0 1 0\ncstype bezier\ncstype bezier\nf 1 2 3\n", "t.obj", d);
    ASSERT_TRUE(r);
    EXPECT_EQ(d.to_string(), "t.obj:4:1: warning: unsupported OBJ statement 'cstype' ignored\n");
}

TEST(ObjErrors, TruncationNeverCrashes) {
    const std::string doc = "mtllib none.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 1\nvn 0 0 1\n"
                            "usemtl a\nf 1/1/1 2/2/1 3/1/1\nf -3//1 -2//1 -1//1\n";
    for (size_t n = 0; n <= doc.size(); ++n) {
        Diagnostics d;
        auto r = load_obj_from_string(std::string_view(doc).substr(0, n), "t.obj", d, "/nonexistent");
        if (r) {
            for (uint32_t i : r->mesh.indices) EXPECT_LT(i, r->mesh.positions.size());
            EXPECT_EQ(r->mesh.face_material.size(), r->mesh.face_material.empty() ? 0 : r->mesh.triangle_count());
        } else {
            EXPECT_TRUE(d.has_errors());
        }
    }
}

// ---- MTL maps, opacity and the statements still unsupported ----

namespace {

::testing::AssertionResult same_uv(Vec2f a, Vec2f b) {
    if (a.x == b.x && a.y == b.y) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "(" << a.x << ", " << a.y << ") != (" << b.x << ", " << b.y << ")";
}

std::vector<ObjMaterial> mtl_ok(std::string_view text, Diagnostics& d) {
    std::vector<ObjMaterial> mats;
    EXPECT_TRUE(parse_mtl(text, "m.mtl", "/tex", mats, d)) << d.to_string();
    return mats;
}

}  // namespace

TEST(Mtl, MapsWithTheirOptions) {
    Diagnostics d;
    auto mats = mtl_ok("newmtl a\n"
                       "map_Ks -o 0.25 0.5 0 spec.png\n"
                       "map_Ns -s 2 3 1 -clamp off -blendu on -blendv off -boost 2 -texres 512 exp.png\n"
                       "map_d -o 0.1 leaf mask.png\n"
                       "bump -bm 0.2 height.png\n"
                       "norm -s 4 normal map.png\n"
                       "map_Kd -imfchan r -cc off -o 0.5 col.png\n",
                       d);
    ASSERT_EQ(mats.size(), 1u);
    const ObjMaterial& m = mats[0];
    EXPECT_EQ(m.map_ks.file, "/tex/spec.png");
    EXPECT_TRUE(same_uv(m.map_ks.offset, Vec2f(0.25f, 0.5f)));
    EXPECT_TRUE(same_uv(m.map_ks.scale, Vec2f(1, 1)));
    EXPECT_EQ(m.map_ks.loc.line, 2u);
    EXPECT_EQ(m.map_ns.file, "/tex/exp.png");
    EXPECT_TRUE(same_uv(m.map_ns.scale, Vec2f(2, 3)));
    // One -o number: v keeps its default; the file name may contain spaces.
    EXPECT_EQ(m.map_d.file, "/tex/leaf mask.png");
    EXPECT_TRUE(same_uv(m.map_d.offset, Vec2f(0.1f, 0)));
    EXPECT_EQ(m.bump.file, "/tex/height.png");
    EXPECT_EQ(m.bump.bump_multiplier, 0.2f);
    // One -s number scales both axes.
    EXPECT_EQ(m.normal.file, "/tex/normal map.png");
    EXPECT_TRUE(same_uv(m.normal.scale, Vec2f(4, 4)));
    EXPECT_EQ(m.map_kd.file, "/tex/col.png");
    EXPECT_TRUE(same_uv(m.map_kd.offset, Vec2f(0.5f, 0)));
    // -imfchan on a colour map is the only option above that changes anything and is not honoured.
    EXPECT_EQ(d.to_string(), "m.mtl:7:8: warning: unsupported MTL 'map_Kd' option '-imfchan' (ignored)\n");
}

TEST(Mtl, BumpSpellingsAndCase) {
    Diagnostics d;
    auto mats = mtl_ok("newmtl a\nmap_Bump -bm 3 a.png\nnewmtl b\nmap_bump b.png\nnewmtl c\nMAP_KD c.png\nbump -imfchan l d.png\n", d);
    ASSERT_EQ(mats.size(), 3u);
    EXPECT_EQ(mats[0].bump.file, "/tex/a.png");
    EXPECT_EQ(mats[0].bump.bump_multiplier, 3.0f);
    EXPECT_EQ(mats[1].bump.file, "/tex/b.png");
    EXPECT_EQ(mats[1].bump.bump_multiplier, 1.0f);
    EXPECT_EQ(mats[2].map_kd.file, "/tex/c.png");
    EXPECT_EQ(mats[2].bump.file, "/tex/d.png");  // luminance is what bump maps read: no warning
    EXPECT_TRUE(d.entries().empty()) << d.to_string();
}

TEST(Mtl, DissolveAndTransparency) {
    Diagnostics d;
    auto mats = mtl_ok("newmtl a\nd 0.25\nnewmtl b\nTr 0.75\nnewmtl c\nTr 1\nd 1\nnewmtl d\nd 0.5\nTr 0.9\nnewmtl e\n", d);
    ASSERT_EQ(mats.size(), 5u);
    EXPECT_EQ(mats[0].d, 0.25f);
    EXPECT_EQ(mats[1].d, 0.25f);  // Tr = 1 - d
    EXPECT_EQ(mats[2].d, 1.0f);   // d wins over Tr (exporters that write Tr 1 for opaque)
    EXPECT_EQ(mats[3].d, 0.5f);
    EXPECT_EQ(mats[4].d, 1.0f);
    EXPECT_TRUE(d.entries().empty()) << d.to_string();
    Diagnostics d2;
    auto clamped = mtl_ok("newmtl a\nd 1.5\n", d2);
    EXPECT_EQ(clamped[0].d, 1.0f);
    EXPECT_EQ(d2.to_string(), "m.mtl:2:1: warning: 'd' 1.500000 outside [0, 1]; clamped\n");
}

TEST(Mtl, UnsupportedStatementsWarnOncePerFileWithTheirLine) {
    Diagnostics d;
    auto mats = mtl_ok("newmtl a\n"
                       "Ka 0.1 0.1 0.1\n"       // ambient: meaningless to a path tracer, silent
                       "map_Ka amb.png\n"
                       "Tf 1 1 1\n"             // white filter: no effect, silent
                       "map_refl sky.png\n"
                       "  Pr 0.5\n"
                       "newmtl b\n"
                       "map_refl sky.png\n"     // same statement again: no second warning
                       "Tf 0.1 0.2 0.3\n"
                       "map_Kd -mm 0 1 -t 1 1 c.png\n"
                       "d -halo 0.7\n",
                       d);
    ASSERT_EQ(mats.size(), 2u);
    EXPECT_EQ(mats[1].map_kd.file, "/tex/c.png");
    EXPECT_EQ(mats[1].d, 0.7f);
    EXPECT_EQ(d.to_string(),
              "m.mtl:5:1: warning: unsupported MTL statement 'map_refl' (ignored)\n"
              "m.mtl:6:3: warning: unsupported MTL statement 'Pr' (ignored)\n"
              "m.mtl:9:1: warning: unsupported MTL statement 'Tf' (ignored)\n"
              "m.mtl:10:8: warning: unsupported MTL 'map_Kd' option '-mm' (ignored)\n"
              "m.mtl:10:16: warning: unsupported MTL 'map_Kd' option '-t' (ignored)\n"
              "m.mtl:11:3: warning: unsupported MTL statement 'd -halo' (ignored)\n");
    // Another file warns again.
    Diagnostics d2;
    mtl_ok("newmtl a\nmap_refl sky.png\n", d2);
    EXPECT_EQ(d2.to_string(), "m.mtl:2:1: warning: unsupported MTL statement 'map_refl' (ignored)\n");
}

TEST(MtlErrors, MapStatements) {
    Diagnostics d;
    std::vector<ObjMaterial> mats;
    EXPECT_FALSE(parse_mtl("newmtl a\nmap_d\nbump -bm\nnorm -bm x n.png\nmap_Ks -o 1e40 s.png\n", "m.mtl", "", mats, d));
    EXPECT_EQ(d.to_string(), "m.mtl:2:1: error: 'map_d' needs a file name\n"
                             "m.mtl:3:6: error: option '-bm' in 'bump' needs a number\n"
                             "m.mtl:4:6: error: option '-bm' in 'norm' needs a number\n"
                             "m.mtl:5:11: error: non-finite value '1e40' for option '-o' in 'map_Ks'\n");
    EXPECT_TRUE(mats[0].normal.empty());
}
