// Mesh import through assimp: each format reads to the same triangle mesh, and each kind
// of bad file gives an InputError naming the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "core/error.h"
#include "scene/mesh_import.h"

using namespace tomato;
namespace fs = std::filesystem;

namespace {

class MeshImport : public ::testing::Test {
  protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("tomato_mesh_" + std::to_string(::getpid()));
        fs::create_directories(dir_);
    }
    void TearDown() override { fs::remove_all(dir_); }
    std::string write(const std::string& name, const std::string& content) {
        const auto p = dir_ / name;
        std::ofstream(p, std::ios::binary) << content;
        return p.string();
    }
    fs::path dir_;
};

// A unit square in the XZ plane made of two triangles sharing the edge 0-2.
const char* kSquareObj =
    "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\n"
    "f 1 2 3\nf 1 3 4\n";

void expectSquare(const TriangleMesh& m) {
    ASSERT_EQ(m.vertices.size(), 4u);
    ASSERT_EQ(m.triangles.size(), 2u);
    Real area = 0;
    for (const auto& t : m.triangles)
        area +=
            0.5 *
            (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
    EXPECT_NEAR(area, 1.0, 1e-6);
    for (const Vec3& p : m.vertices) EXPECT_NEAR(p.y(), 0.0, 1e-7);
}

std::string binaryStl() {
    std::string s(80, ' ');
    auto put32 = [&](std::uint32_t v) { s.append(reinterpret_cast<const char*>(&v), 4); };
    auto putf = [&](float v) { s.append(reinterpret_cast<const char*>(&v), 4); };
    put32(2);
    const float tris[2][3][3] = {{{0, 0, 0}, {1, 0, 0}, {1, 0, 1}},
                                 {{0, 0, 0}, {1, 0, 1}, {0, 0, 1}}};
    for (const auto& t : tris) {
        putf(0);
        putf(-1);
        putf(0);
        for (const auto& p : t)
            for (float c : p) putf(c);
        s.append(2, '\0');
    }
    return s;
}

}  // namespace

TEST_F(MeshImport, ReadsObj) { expectSquare(importMesh(write("square.obj", kSquareObj))); }

TEST_F(MeshImport, TriangulatesObjQuads) {
    const auto m = importMesh(write("quad.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 2 3 4\n"));
    expectSquare(m);
}

TEST_F(MeshImport, ReadsAsciiPly) {
    const std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty "
        "float z\n"
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
        "0 0 0\n1 0 0\n1 0 1\n0 0 1\n3 0 1 2\n3 0 2 3\n";
    expectSquare(importMesh(write("square.ply", ply)));
}

TEST_F(MeshImport, ReadsAsciiStlAndJoinsVertices) {
    const std::string stl =
        "solid square\n"
        "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 0 "
        "1\nendloop\nendfacet\n"
        "facet normal 0 -1 0\nouter loop\nvertex 0 0 0\nvertex 1 0 1\nvertex 0 0 "
        "1\nendloop\nendfacet\n"
        "endsolid square\n";
    // STL stores three vertices per facet; joining identical vertices gives 4 back.
    expectSquare(importMesh(write("square.stl", stl)));
}

TEST_F(MeshImport, ReadsBinaryStl) {
    expectSquare(importMesh(write("square_bin.stl", binaryStl())));
}

TEST_F(MeshImport, ReadsSampleDisc) {
    const auto m = importMesh(std::string(TOMATO_SOURCE_DIR) + "/scenes/meshes/disc.obj");
    EXPECT_EQ(m.vertices.size(), 193u);
    // 24 fan triangles + 7 rings of 24 quads, each split in two.
    EXPECT_EQ(m.triangles.size(), 24u + 7u * 24u * 2u);
}

// The file's texture coordinates come with the triangle corners, and the seam (two UVs
// at one position) does not split the vertex: the square stays one connected surface.
TEST_F(MeshImport, ReadsUvsPerCornerAndWeldsAcrossASeam) {
    const auto m =
        importMesh(std::string(TOMATO_SOURCE_DIR) + "/tests/data/meshes/uv_seam_quad.obj");
    EXPECT_EQ(m.vertices.size(), 6u);
    ASSERT_EQ(m.triangles.size(), 4u);
    ASSERT_TRUE(m.hasUvs());
    ASSERT_EQ(m.corner_uvs.size(), m.triangles.size());
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
        const auto& tri = m.triangles[t];
        const Real cx =
            (m.vertices[tri[0]].x() + m.vertices[tri[1]].x() + m.vertices[tri[2]].x()) / 3;
        for (int k = 0; k < 3; ++k) {
            const Vec3& p = m.vertices[tri[k]];
            // The file: u = x on the left column, u = 1.5 - x (mirrored) on the right; v = y.
            EXPECT_NEAR(m.corner_uvs[t][k][0], cx < 0.5 ? p.x() : 1.5 - p.x(), 1e-6)
                << "triangle " << t << " corner " << k;
            EXPECT_NEAR(m.corner_uvs[t][k][1], p.y(), 1e-6) << "triangle " << t << " corner " << k;
        }
    }
    // The middle vertices are shared by both columns.
    std::set<Index> left, right;
    for (const auto& tri : m.triangles) {
        const Real cx =
            (m.vertices[tri[0]].x() + m.vertices[tri[1]].x() + m.vertices[tri[2]].x()) / 3;
        (cx < 0.5 ? left : right).insert(tri.begin(), tri.end());
    }
    std::vector<Index> shared;
    std::set_intersection(left.begin(), left.end(), right.begin(), right.end(),
                          std::back_inserter(shared));
    EXPECT_EQ(shared.size(), 2u);
}

// A file without texture coordinates says so (the renderer then maps it itself).
TEST_F(MeshImport, AMeshWithoutUvsHasNone) {
    const auto m = importMesh(write("square.obj", kSquareObj));
    EXPECT_FALSE(m.hasUvs());
    EXPECT_TRUE(m.corner_uvs.empty());
}

// Split normals (a crease) do not split the vertex either.
TEST_F(MeshImport, WeldsVerticesWhoseNormalsDiffer) {
    const auto m = importMesh(write("crease.obj",
                                    "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 1 1\nvn 0 1 0\nvn 1 0 1\n"
                                    "f 1//1 2//1 3//1\nf 1//2 3//2 4//2\n"));
    EXPECT_EQ(m.vertices.size(), 4u);
    EXPECT_EQ(m.triangles.size(), 2u);
}

namespace {
void expectError(const std::string& path, const std::string& fragment) {
    try {
        importMesh(path);
        FAIL() << "no error for " << path;
    } catch (const InputError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find(path), std::string::npos) << what;
        EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
}
}  // namespace

TEST_F(MeshImport, MissingFile) { expectError((dir_ / "nope.obj").string(), "not found"); }

TEST_F(MeshImport, EmptyFile) { expectError(write("empty.obj", ""), "empty"); }

TEST_F(MeshImport, LinesOnly) {
    expectError(write("lines.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nl 1 2\nl 2 3\n"), "no triangles");
}

TEST_F(MeshImport, PointsOnlyPly) {
    const std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty "
        "float z\n"
        "end_header\n0 0 0\n1 0 0\n0 1 0\n";
    expectError(write("points.ply", ply), "cannot read mesh");
}

TEST_F(MeshImport, CorruptBinary) {
    std::string junk(512, '\0');
    for (std::size_t i = 0; i < junk.size(); ++i) junk[i] = char((i * 7919) & 0xff);
    expectError(write("junk.stl", junk), "");
}

TEST_F(MeshImport, TruncatedPly) {
    const std::string ply =
        "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty "
        "float z\n"
        "element face 2\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0\n";
    expectError(write("truncated.ply", ply), "");
}

TEST_F(MeshImport, Directory) { expectError(dir_.string(), "not a regular file"); }
