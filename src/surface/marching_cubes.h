#pragma once
// MarchingCubes over the sparse sample grid (Lorensen & Cline 1987; thesis sec. 7.1 and
// Algorithm 3 lines 8-13), with the consistent per-cube triangulation of
// cube_triangulation.h. Each crossing grid edge gives one vertex, shared by the four cubes
// around the edge, placed by linear interpolation of g between the edge's two samples (at
// their positions, which the visibility correction may have moved onto a membrane). Vertex
// normals come from the gradient of the uncorrected field (central differences on the
// grid, interpolated along the edge), pointing out of the liquid.
//
// Vertices and triangles come in block order, so the mesh does not depend on the number
// of threads (blocks are processed in parallel, OpenMP).
#include <vector>

#include "core/types.h"
#include "spatial/swept_triangles.h"
#include "surface/sample_grid.h"

namespace tomato::surface {

struct SurfaceMesh {
    Vec3Array positions, normals;
    std::vector<spatial::TriangleIndices> triangles;
};

class MarchingCubes {
  public:
    // The mesh of grid.value (normals from grid.raw when it is filled, else grid.value).
    void extract(const SampleGrid& grid, SurfaceMesh& out);
    // Enclosed volume of the surface of `field` (a per-sample array like grid.value),
    // without building the mesh: the divergence theorem over each cube's triangles.
    static Real enclosedVolume(const SampleGrid& grid, const std::vector<Real>& field);
    // The same for the cubes owned by `blocks` only (the cubes whose lowest corner is in
    // one of them); with every block it is enclosedVolume.
    static Real volumeOfBlocks(const SampleGrid& grid, const std::vector<Real>& field,
                               const std::vector<Index>& blocks);

  private:
    std::vector<Index> vertex_base_, triangle_base_;
    std::vector<Index> lattice_count_;  // per block: its edge vertices (then its centroids)
    std::vector<int> vertex_code_;      // per vertex: local * 3 + axis in its owner block
};

// Closed-mesh measures (divergence theorem; a mesh with holes gives a meaningless volume).
Real meshVolume(const SurfaceMesh& mesh);
Real meshArea(const SurfaceMesh& mesh);

}  // namespace tomato::surface
