#pragma once
// VisibilityCorrection: the liquid's surface is never seen through a membrane (thesis
// sec. 7.3, Algorithms 3 and 4). Every sample knows its reference point, its nearest
// particle (recorded while the field was evaluated). For the samples of the border cubes
// (cubes with corners on both sides of the iso level), the triangles between the sample
// and its reference point are found by walking the segment through a hierarchical hash
// of the membranes (the line traversal of sec. 5.3.3.2); the one nearest the reference
// point decides. A sample on its far side is moved onto it, where the segment meets it
// (a ray cast from the reference point), and its value set to the iso level: the surface
// then ends on the membrane. A border sample with no particle within h takes the
// reference point of a neighbouring sample that has one.
//
// Membranes come as triangle views (cloths and obstacles alike), re-inserted at every
// call (they move). The hash here holds the membranes only; the particles' hash is the
// World's (field_evaluation.h).
#include <vector>

#include "core/types.h"
#include "spatial/hierarchical_hash.h"
#include "surface/sample_grid.h"
#include "surface/triangle_view.h"

namespace tomato::surface {

class VisibilityCorrection {
  public:
    // Inserts the membranes; `cell` sets the traversal's voxel (the particle class of
    // the hash, about the SPH radius). Returns false when there is no triangle at all.
    bool setMembranes(const std::vector<TriangleView>& membranes, Real cell);
    // Algorithm 4 on every sample of a border cube of grid.value; returns the samples moved.
    long long correctBorder(SampleGrid& grid, const Vec3Array& particles);
    // The same test on every sample of `blocks` that has a reference point: far-side
    // samples are moved (counted in the return value); liquid_side[flat] is set to 1 for
    // the others (the volume restoration raises only those).
    long long correctBlocks(SampleGrid& grid, const Vec3Array& particles,
                            const std::vector<Index>& blocks,
                            std::vector<std::uint8_t>& liquid_side);

    std::size_t memoryBytes() const;

  private:
    struct Query {
        std::int64_t sample;  // flat index
        Index reference;      // particle
    };
    // Runs the queries; returns the samples moved and marks the others in liquid_side.
    long long run(SampleGrid& grid, const Vec3Array& particles, const std::vector<Query>& queries,
                  std::vector<std::uint8_t>* liquid_side);
    Index referenceOf(const SampleGrid& grid, Index b, int lx, int ly, int lz) const;

    spatial::HierarchicalHash hash_;
    std::vector<const Vec3Array*> positions_;                         // per view
    std::vector<const std::vector<spatial::TriangleIndices>*> tris_;  // per view
    std::vector<Index> first_;                                        // per view: first id
    Vec3Array from_, to_;
    std::vector<spatial::CandidatePair> pairs_;
};

// Where the segment from `a` to `b` meets the triangle (p0, p1, p2), as the parameter
// t in [0, 1] along it; false when it misses (edges and corners count as hits).
bool segmentMeetsTriangle(const Vec3& a, const Vec3& b, const Vec3& p0, const Vec3& p1,
                          const Vec3& p2, Real& t);

}  // namespace tomato::surface
