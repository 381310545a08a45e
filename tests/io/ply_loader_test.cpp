// PLY reader: ascii and both binary byte orders give the same mesh; skipped data; golden errors.
#include <gtest/gtest.h>
#include <cstring>
#include "scene/loaders/mesh_loader.h"
#include "scene/loaders/ply_loader.h"
#include "test_paths.h"

using namespace neumann;

namespace {

// Builds binary PLY bodies value by value in either byte order.
class Bytes {
  public:
    explicit Bytes(bool big_endian) : big_(big_endian) {}
    template <class T> Bytes& put(T v) {
        unsigned char b[sizeof(T)];
        std::memcpy(b, &v, sizeof(T));
        if (big_)
            for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
        s_.append(reinterpret_cast<const char*>(b), sizeof(T));
        return *this;
    }
    const std::string& str() const { return s_; }

  private:
    bool big_;
    std::string s_;
};

// One mesh in three encodings: a unit quad (as one 4-gon) plus a triangle, with normals, uvs, an
// extra per-vertex property, an extra list property, and an extra element between vertex and face.
const char* header_body =
    "element vertex 5\n"
    "property double x\nproperty double y\nproperty double z\n"
    "property float nx\nproperty float ny\nproperty float nz\n"
    "property uchar confidence\n"
    "property float s\nproperty float t\n"
    "element material 2\nproperty list ushort float values\nproperty int id\n"
    "element face 2\nproperty uchar flags\nproperty list uchar uint vertex_indices\n"
    "end_header\n";

struct V { double x, y, z; float nx, ny, nz; uint8_t c; float s, t; };
const V verts[5] = {{0, 0, 0, 0, 0, 1, 7, 0, 0},     {1, 0, 0, 0, 0, 1, 7, 1, 0}, {1, 1, 0, 0, 0, 1, 7, 1, 1},
                    {0, 1, 0, 0, 0, 1, 7, 0, 1},     {0.25, -2.5, 1e-3, 1, 0, 0, 9, 0.5, 0.25}};

std::string ascii_ply() {
    std::string s = std::string("ply\nformat ascii 1.0\ncomment made by hand\n") + header_body;
    s += "0 0 0 0 0 1 7 0 0\n1 0 0 0 0 1 7 1 0\n1 1 0 0 0 1 7 1 1\n0 1 0 0 0 1 7 0 1\n0.25 -2.5 1e-3 1 0 0 9 0.5 0.25\n";
    s += "3 1.5 2 3.5 11\n0 12\n";
    s += "0 4 0 1 2 3\n1 3 4 0 2\n";
    return s;
}

std::string binary_ply(bool big) {
    std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" + header_body;
    Bytes b(big);
    for (const V& v : verts) b.put(v.x).put(v.y).put(v.z).put(v.nx).put(v.ny).put(v.nz).put(v.c).put(v.s).put(v.t);
    b.put(uint16_t(3)).put(1.5f).put(2.0f).put(3.5f).put(int32_t(11));
    b.put(uint16_t(0)).put(int32_t(12));
    b.put(uint8_t(0)).put(uint8_t(4)).put(uint32_t(0)).put(uint32_t(1)).put(uint32_t(2)).put(uint32_t(3));
    b.put(uint8_t(1)).put(uint8_t(3)).put(uint32_t(4)).put(uint32_t(0)).put(uint32_t(2));
    return s + b.str();
}

void expect_reference_mesh(const TriangleMesh& m) {
    ASSERT_EQ(m.positions.size(), 5u);
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 4, 0, 2}));
    ASSERT_EQ(m.normals.size(), 5u);
    ASSERT_EQ(m.uvs.size(), 5u);
    for (int i = 0; i < 5; ++i) {
        EXPECT_EQ(m.positions[size_t(i)], Vec3f(float(verts[i].x), float(verts[i].y), float(verts[i].z)));
        EXPECT_EQ(m.normals[size_t(i)], Vec3f(verts[i].nx, verts[i].ny, verts[i].nz));
        EXPECT_EQ(m.uvs[size_t(i)].x, verts[i].s);
        EXPECT_EQ(m.uvs[size_t(i)].y, verts[i].t);
    }
    EXPECT_TRUE(m.face_material.empty());
}

std::string ply_errors(std::string_view bytes) {
    Diagnostics d;
    auto m = load_ply_from_memory(bytes, "t.ply", d);
    EXPECT_FALSE(m.has_value());
    return d.to_string();
}

const char* tri_header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                         "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

}  // namespace

TEST(Ply, AsciiAndBothBinaryOrdersAgree) {
    for (const std::string& bytes : {ascii_ply(), binary_ply(false), binary_ply(true)}) {
        Diagnostics d;
        auto m = load_ply_from_memory(bytes, "t.ply", d);
        ASSERT_TRUE(m) << d.to_string();
        EXPECT_TRUE(d.entries().empty()) << d.to_string();
        expect_reference_mesh(*m);
    }
}

TEST(Ply, AlternativeNamesAndTypes) {
    // vertex_index, int8/uint16 indices, float positions, u/v names, CRLF header lines.
    std::string s = "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
                    "property float z\r\nproperty float u\r\nproperty float v\r\nelement face 1\r\n"
                    "property list int ushort vertex_index\r\nend_header\r\n";
    Bytes b(false);
    b.put(0.f).put(0.f).put(0.f).put(0.1f).put(0.2f);
    b.put(1.f).put(0.f).put(0.f).put(0.3f).put(0.4f);
    b.put(0.f).put(1.f).put(0.f).put(0.5f).put(0.6f);
    b.put(int32_t(3)).put(uint16_t(2)).put(uint16_t(1)).put(uint16_t(0));
    Diagnostics d;
    auto m = load_ply_from_memory(s + b.str(), "t.ply", d);
    ASSERT_TRUE(m) << d.to_string();
    EXPECT_EQ(m->indices, (std::vector<uint32_t>{2, 1, 0}));
    EXPECT_TRUE(m->normals.empty());
    ASSERT_EQ(m->uvs.size(), 3u);
    EXPECT_EQ(m->uvs[2].y, 0.6f);
}

TEST(Ply, LoadMeshDispatchesByExtensionCaseInsensitively) {
    test::ScratchDir dir("ply_dispatch");
    dir.write("a.PLY", ascii_ply());
    dir.write("b.Obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    dir.write("c.stl", "solid");
    Diagnostics d;
    auto a = load_mesh(dir.file("a.PLY"), d);
    ASSERT_TRUE(a) << d.to_string();
    expect_reference_mesh(*a);
    auto b = load_mesh(dir.file("b.Obj"), d);
    ASSERT_TRUE(b) << d.to_string();
    EXPECT_EQ(b->triangle_count(), 1u);
    EXPECT_FALSE(d.has_errors());
    EXPECT_FALSE(load_mesh(dir.file("c.stl"), d));
    EXPECT_EQ(d.to_string(), dir.file("c.stl") + ": error: unsupported mesh format '.stl' (supported: .obj, .ply)\n");
    d.clear();
    EXPECT_FALSE(load_mesh(dir.file("missing.ply"), d));
    EXPECT_EQ(d.to_string(), dir.file("missing.ply") + ": error: cannot open '" + dir.file("missing.ply") +
                                 "': No such file or directory\n");
}

// ---- golden error messages ----

TEST(PlyErrors, HeaderCountsAreBoundedByTheFileSize) {
    std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n"
                    "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    s += std::string(64, '\0');
    EXPECT_EQ(ply_errors(s), "t.ply:3: error: element 'vertex' claims 1000000000000 records, more than the 64 bytes of "
                             "data after the header can hold\n");
    EXPECT_EQ(ply_errors("ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nend_header\n"),
              "t.ply:3:16: error: expected 'element <name> <count>'\n");
}

TEST(PlyErrors, HeaderProblems) {
    EXPECT_EQ(ply_errors("PLY\n"), "t.ply:1:1: error: not a PLY file (the first line must be 'ply')\n");
    EXPECT_EQ(ply_errors("ply\nformat ascii 1.0\nelement vertex 3\n"), "t.ply:3: error: PLY header has no 'end_header' line\n");
    EXPECT_EQ(ply_errors("ply\nformat binary_middle_endian 1.0\nend_header\n"),
              "t.ply:2:8: error: unknown PLY format 'binary_middle_endian' (expected ascii, binary_little_endian or binary_big_endian)\n");
    EXPECT_EQ(ply_errors("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n"),
              "t.ply:4:10: error: unknown property type 'float128'\n");
    EXPECT_EQ(ply_errors("ply\nformat ascii 1.0\nelement vertex 1\nproperty list float int x\nend_header\n"),
              "t.ply:4:15: error: invalid list count type 'float'\n");
    EXPECT_EQ(ply_errors("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n"),
              "t.ply:3: error: element 'vertex' needs properties x, y and z\n");
    EXPECT_EQ(ply_errors("ply\nformat ascii 1.0\nbogus 1\nend_header\n"), "t.ply:3:1: error: unknown PLY header line 'bogus'\n");
    EXPECT_EQ(ply_errors("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                         "end_header\n0 0 0\n"),
              "t.ply:1: error: PLY file has no faces (expected element 'face' with a 'vertex_indices' list)\n");
}

TEST(PlyErrors, AsciiDataErrorsNameLineAndColumn) {
    const std::string h = tri_header;  // data starts on line 10
    EXPECT_EQ(ply_errors(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n"),
              "t.ply:13:7: error: vertex index 5 out of range (the file has 3 vertices) (face 0 of 1)\n");
    EXPECT_EQ(ply_errors(h + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n"),
              "t.ply:11:3: error: invalid number 'zero' (vertex 1 of 3)\n");
    EXPECT_EQ(ply_errors(h + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n"),
              "t.ply:11:5: error: non-finite vertex coordinate (vertex 1 of 3)\n");
    EXPECT_EQ(ply_errors(h + "0 0 0\n1 0 1e39\n0 1 0\n3 0 1 2\n"),
              "t.ply:11:5: error: non-finite vertex coordinate (vertex 1 of 3)\n");
    EXPECT_EQ(ply_errors(h + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n"),
              "t.ply:13:5: error: face with 2 vertices (a face needs at least 3) (face 0 of 1)\n");
    EXPECT_EQ(ply_errors(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n"),
              "t.ply:13:5: error: invalid integer '1.5' (face 0 of 1)\n");
    EXPECT_EQ(ply_errors(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n"),
              "t.ply:14:1: error: unexpected end of data (face 0 of 1)\n");
    EXPECT_EQ(ply_errors(h + "0 0 0\n1 0 0\n0 1 0\n-1 0 1\n"),
              "t.ply:13:1: error: invalid list length -1 (face 0 of 1)\n");
}

TEST(PlyErrors, BinaryErrorsNameTheByteOffset) {
    const std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                          "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    Bytes b(false);
    for (int i = 0; i < 9; ++i) b.put(float(i));
    const std::string verts = b.str();
    {
        Bytes f(false);
        f.put(uint8_t(3)).put(int32_t(0)).put(int32_t(1)).put(int32_t(3));
        EXPECT_EQ(ply_errors(h + verts + f.str()),
                  "t.ply: error: vertex index 3 out of range (the file has 3 vertices) at byte offset " +
                      std::to_string(h.size() + 36 + 9) + " (face 0 of 1)\n");
    }
    {
        Bytes f(false);
        f.put(uint8_t(3)).put(int32_t(0)).put(int32_t(1));  // truncated
        EXPECT_EQ(ply_errors(h + verts + f.str()),
                  "t.ply: error: unexpected end of file at byte offset " + std::to_string(h.size() + 36 + 9) + " (face 0 of 1)\n");
    }
    {
        Bytes v(false);
        v.put(0.f).put(0.f).put(0.f).put(1.f).put(std::numeric_limits<float>::infinity()).put(0.f);
        for (int i = 0; i < 3; ++i) v.put(0.f);
        v.put(uint8_t(3)).put(int32_t(0)).put(int32_t(1)).put(int32_t(2));
        EXPECT_EQ(ply_errors(h + v.str()),
                  "t.ply: error: non-finite vertex coordinate at byte offset " + std::to_string(h.size() + 16) + " (vertex 1 of 3)\n");
    }
}

TEST(PlyErrors, DoublesBeyondTheFloatRangeAreNonFiniteLikeNaN) {
    // Double properties hold 1e39 exactly; as a float vertex it would be infinity.
    const std::string h = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                          "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (double bad : {1e39, -4e38, std::numeric_limits<double>::quiet_NaN()}) {
        Bytes v(false);
        v.put(0.0).put(0.0).put(0.0).put(1.0).put(0.0).put(bad);
        for (int i = 0; i < 3; ++i) v.put(0.0);
        v.put(uint8_t(3)).put(int32_t(0)).put(int32_t(1)).put(int32_t(2));
        EXPECT_EQ(ply_errors(h + v.str()),
                  "t.ply: error: non-finite vertex coordinate at byte offset " + std::to_string(h.size() + 40) + " (vertex 1 of 3)\n")
            << bad;
    }
    // The largest double that still rounds to FLT_MAX is accepted.
    Bytes v(false);
    v.put(0.0).put(0.0).put(0.0).put(1.0).put(0.0).put(3.4028235e38);
    v.put(0.0).put(1.0).put(0.0);
    v.put(uint8_t(3)).put(int32_t(0)).put(int32_t(1)).put(int32_t(2));
    Diagnostics d;
    auto m = load_ply_from_memory(h + v.str(), "t.ply", d);
    ASSERT_TRUE(m) << d.to_string();
    EXPECT_EQ(m->positions[1].z, std::numeric_limits<float>::max());
    // ASCII double properties the same way.
    const std::string ha = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                           "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    EXPECT_EQ(ply_errors(ha + "0 0 0\n1 0 -1e39\n0 1 0\n3 0 1 2\n"),
              "t.ply:11:5: error: non-finite vertex coordinate (vertex 1 of 3)\n");
}

TEST(PlyErrors, EveryTruncationOfABinaryFileIsReportedCleanly) {
    // Each prefix of a valid file must give an error (or, for the full file, the mesh); never a crash.
    for (bool big : {false, true}) {
        const std::string full = binary_ply(big);
        int accepted = 0;
        for (size_t n = 0; n < full.size(); ++n) {
            Diagnostics d;
            if (load_ply_from_memory(std::string_view(full).substr(0, n), "t.ply", d)) ++accepted;
            else EXPECT_TRUE(d.has_errors());
        }
        EXPECT_EQ(accepted, 0);
        Diagnostics d;
        EXPECT_TRUE(load_ply_from_memory(full, "t.ply", d));
    }
}
