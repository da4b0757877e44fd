#pragma once
// Cloth geometry (thesis 4.4.2.2, 9.2): the rest shape of a membrane as vertices and
// triangles, the regular grid generator used by most scenes, and lumped vertex masses.
// A ClothMesh is plain data; the springs built from it live in cloth/springs.h.
#include <array>
#include <vector>

#include "core/types.h"

namespace tomato::cloth {

struct ClothMesh {
    Vec3Array rest;                               // rest positions, m
    std::vector<std::array<Index, 3>> triangles;  // vertex indices, counter-clockwise
    // Set by makeGrid (vertex i + nx*j): springs then follow the grid topology
    // (structural, shear, bend). 0 for an imported mesh.
    int grid_nx = 0;
    int grid_ny = 0;
    bool isGrid() const { return grid_nx > 0 && grid_ny > 0; }
    // Texture coordinates (u, v) of each triangle's corners, from an imported file that
    // has them (scene/mesh_import.h); empty for a grid and for a file without UVs. Only
    // drawing uses them: the physics sees one vertex per position.
    std::vector<std::array<std::array<Real, 2>, 3>> corner_uvs;
    bool hasUvs() const { return !corner_uvs.empty(); }
};

// Horizontal sheet in the XZ plane centred at `center`, nx*ny vertices, x along i, z along
// j; vertex index i + nx*j, so the corners are 0, nx-1, nx*(ny-1), nx*ny-1. Each quad is
// split into two triangles along alternating diagonals. Throws InputError for nx or ny < 2
// or non-positive sizes.
ClothMesh makeGrid(int nx, int ny, Real size_x, Real size_y, const Vec3& center);

// The four corner indices of a makeGrid sheet, in the order 0, nx-1, nx*(ny-1), nx*ny-1.
std::vector<Index> gridCorners(int nx, int ny);

// Lumped masses: each triangle gives a third of its area to each of its vertices, scaled
// so the masses sum to total_mass. Degenerate (zero-area) triangles give nothing; vertices
// that end up with no area (isolated, or only on degenerate triangles) receive the mean
// vertex mass of the others, or total_mass / n when every triangle is degenerate, so no
// mass is ever zero. Throws InputError for total_mass <= 0 or an out-of-range index.
std::vector<Real> lumpedMasses(const ClothMesh& mesh, Real total_mass);

// Throws InputError when the mesh is empty, a triangle has an index out of range or a
// repeated vertex, or a rest position is not finite.
void validate(const ClothMesh& mesh);

}  // namespace tomato::cloth
