#pragma once
// Triangle-mesh import through assimp (OBJ, PLY, STL, and whatever else assimp reads)
// for cloths and obstacles. Polygons are triangulated and vertices at one position
// welded, so a cloth made from an OBJ gets one vertex per position and its springs
// connect across faces, even across a UV seam or a crease with split normals. The
// file's texture coordinates (its first UV channel) are kept per triangle corner, so a
// seam (one position, two UVs) needs no second vertex. A file that is missing,
// unreadable, corrupt, empty, or holds only points or lines is an InputError naming the
// file and what to do.
#include <array>
#include <string>
#include <vector>

#include "core/types.h"

namespace tomato {

// Texture coordinates (u, v) of a triangle's three corners, in the order of its vertex
// indices; v grows up the image, as OBJ, PLY and glTF store it.
using CornerUvs = std::array<std::array<Real, 2>, 3>;

struct TriangleMesh {
    Vec3Array vertices;
    std::vector<std::array<Index, 3>> triangles;
    // One entry per triangle when every mesh of the file carries UVs; empty otherwise.
    std::vector<CornerUvs> corner_uvs;
    bool hasUvs() const { return !corner_uvs.empty(); }
};

// Reads every mesh in the file (all of its nodes' meshes, merged, in file coordinates).
// Vertices are numbered in the order the faces first use them.
TriangleMesh importMesh(const std::string& path);

}  // namespace tomato
