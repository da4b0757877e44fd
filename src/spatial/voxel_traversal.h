#pragma once
// Voxel traversal of a segment (Amanatides & Woo 1987), used for the path of a particle
// or a vertex over one time step (thesis sec. 5.3.3.2; the thesis used 3D Bresenham,
// which can skip voxels the segment only grazes, so collisions were missed).
//
// Every voxel whose interior the segment crosses is visited, face-connected, from the
// voxel of `from` to the voxel of `to`. The walk takes exactly |dx|+|dy|+|dz| steps
// between those two voxels: each step moves one axis toward the end voxel, so rounding
// in the crossing times can reorder steps but never overshoot or miss the end.
#include <cmath>
#include <limits>

#include "core/types.h"
#include "spatial/cell_hash.h"

namespace tomato::spatial {

template <class Visit>
void traverseVoxels(const Vec3& from, const Vec3& to, Real cell, Visit&& visit) {
    const Real inv = 1 / cell;
    Voxel v = voxelOf(from, inv);
    const Voxel last = voxelOf(to, inv);
    VoxelIndex cur[3] = {v.x, v.y, v.z};
    const VoxelIndex end[3] = {last.x, last.y, last.z};
    VoxelIndex remaining[3];
    int step[3];
    Real t_max[3], t_delta[3];
    const Real inf = std::numeric_limits<Real>::infinity();
    for (int a = 0; a < 3; ++a) {
        const Real d = to[a] - from[a];
        remaining[a] = end[a] > cur[a] ? end[a] - cur[a] : cur[a] - end[a];
        step[a] = end[a] > cur[a] ? 1 : -1;
        if (remaining[a] == 0 || d == 0) {
            t_max[a] = inf;
            t_delta[a] = inf;
            continue;
        }
        const Real boundary = Real(step[a] > 0 ? cur[a] + 1 : cur[a]) * cell;
        t_max[a] = (boundary - from[a]) / d;
        t_delta[a] = cell / std::abs(d);
    }
    visit(Voxel{cur[0], cur[1], cur[2]});
    while (remaining[0] + remaining[1] + remaining[2] > 0) {
        int a = -1;
        for (int k = 0; k < 3; ++k)
            if (remaining[k] > 0 && (a < 0 || t_max[k] < t_max[a])) a = k;
        cur[a] += step[a];
        --remaining[a];
        t_max[a] += t_delta[a];
        visit(Voxel{cur[0], cur[1], cur[2]});
    }
}

}  // namespace tomato::spatial
