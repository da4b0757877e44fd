#pragma once
// The voxels a fixed-radius query around p must visit, for structures queried point by
// point (uniform hash, sorted cell list). The radius is widened by more than the rounding
// of the distance test, so a point that distance.h counts as a neighbour is never in an
// unvisited voxel.
#include <algorithm>
#include <cfloat>

#include "core/types.h"
#include "spatial/cell_hash.h"

namespace tomato::spatial {

inline Real searchSlack(Real radius, Real max_abs_coordinate) {
    return radius * (1 + 1e-9) + 32 * DBL_EPSILON * (max_abs_coordinate + radius);
}

inline void searchVoxels(const Vec3& p, Real slack_radius, Real inverse_cell, Voxel& lo,
                         Voxel& hi) {
    lo = voxelOf(p - Vec3::Constant(slack_radius), inverse_cell);
    hi = voxelOf(p + Vec3::Constant(slack_radius), inverse_cell);
}

inline Real maxAbsCoordinate(const Vec3Array& points) {
    Real m = 0;
    for (const Vec3& p : points) m = std::max(m, p.cwiseAbs().maxCoeff());
    return m;
}

}  // namespace tomato::spatial
