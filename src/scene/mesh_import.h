#pragma once
// Triangle-mesh import through assimp (OBJ, PLY, STL, and whatever else assimp reads)
// for cloths and obstacles. Polygons are triangulated and identical
// vertices joined, so a cloth made from an OBJ gets one vertex per position and its
// springs connect across faces. A file that is missing, unreadable, corrupt, empty, or
// holds only points or lines is an InputError naming the file and what to do.
#include <array>
#include <string>
#include <vector>

#include "core/types.h"

namespace tomato {

struct TriangleMesh {
    Vec3Array vertices;
    std::vector<std::array<Index, 3>> triangles;
};

// Reads every mesh in the file (all of its nodes' meshes, merged, in file coordinates).
TriangleMesh importMesh(const std::string& path);

}  // namespace tomato
