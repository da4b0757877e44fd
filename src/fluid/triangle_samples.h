#pragma once
// Where boundary samples lie on one triangle (Akinci et al. 2012 boundary particles), as
// barycentric weights, so that a moving triangle (a cloth's) carries them along: about
// `spacing` apart on a grid along the two edges that meet at the corner opposite the
// longest edge, plus the longest edge itself, the pattern MeshBoundary lays on static
// triangles (mesh_boundary.cpp says why not a grid sized by the longest edge).
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/types.h"

namespace tomato::fluid {

// Appends to `out` the weights (w_a, w_b, w_c) of each sample of triangle abc; the
// corners and the edges' end points are included (neighbouring triangles share them).
inline void appendTriangleSampleWeights(const Vec3& a, const Vec3& b, const Vec3& c, Real spacing,
                                        std::vector<Vec3>& out) {
    const Vec3 corner[3] = {a, b, c};
    int o = 0;  // the corner opposite the longest edge
    Real longest = 0;
    for (int k = 0; k < 3; ++k) {
        const Real len = (corner[(k + 1) % 3] - corner[(k + 2) % 3]).norm();
        if (len > longest) longest = len, o = k;
    }
    const int o1 = (o + 1) % 3, o2 = (o + 2) % 3;
    const int m1 = std::max(1, int(std::ceil((corner[o1] - corner[o]).norm() / spacing)));
    const int m2 = std::max(1, int(std::ceil((corner[o2] - corner[o]).norm() / spacing)));
    auto push = [&](Real u, Real w) {  // the point corner[o] + u e1 + w e2
        Vec3 weights;
        weights[o] = 1 - u - w, weights[o1] = u, weights[o2] = w;
        out.push_back(weights);
    };
    for (int i = 0; i <= m1; ++i)
        for (int j = 0; j <= m2; ++j) {
            const Real u = Real(i) / m1, w = Real(j) / m2;
            if (u + w <= 1 + 1e-12) push(u, w);
        }
    const int m3 = std::max(1, int(std::ceil(longest / spacing)));
    for (int k = 1; k < m3; ++k) push(1 - Real(k) / m3, Real(k) / m3);
}

}  // namespace tomato::fluid
