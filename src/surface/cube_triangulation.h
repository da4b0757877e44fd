#pragma once
// The triangles of one marching cube (Lorensen & Cline 1987), with the faces whose sign
// pattern is ambiguous (two diagonal corners inside, the other two outside) resolved by the
// asymptotic decider (Nielson & Hamann 1991): the bilinear interpolant of the face's four
// values has a saddle, and the inside corners are joined across the face when the saddle
// value is inside. The decision uses the face's four values only, so the two cubes that
// share a face always cut it the same way: the surface has no holes, and every vertex lies
// on a cube edge shared by the cubes around it (a closed 2-manifold wherever the grid has
// samples). Inside a cube, each contour loop that the faces imply is cut into triangles
// whose inner edges never join two vertices of one cube face (the cube across that face
// could make the same edge); where a loop has no such triangulation (an ambiguous face
// with both of its segments in one short loop, as in MC33's extra-vertex cases), it is
// fanned around a vertex at the loop's centroid instead. The interior ambiguity of the
// cube (a tunnel through it) is not resolved; it does not break watertightness.
//
// Conventions: corner n = i + 2j + 4k sits at offset (i, j, k); edge e joins corner
// kCubeEdgeCorner[e] to that corner + unit vector kCubeEdgeAxis[e]. Triangles come as
// triples of edges, wound counter-clockwise seen from outside (from the side where g <= 0);
// an index 12 + c names the centroid of the edges in centre_edges[c] (a bit per edge).
#include <array>
#include <cstdint>

#include "core/types.h"

namespace tomato::surface {

inline constexpr int kCubeEdgeCorner[12] = {0, 2, 4, 6, 0, 1, 4, 5, 0, 1, 2, 3};
inline constexpr int kCubeEdgeAxis[12] = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2};

struct CubeTriangles {
    int count = 0;
    std::array<std::array<std::int8_t, 3>, 12> edges{};
    int centres = 0;
    std::array<std::uint16_t, 4> centre_edges{};
};

// g: the values at the 8 corners, inside where g > 0.
const CubeTriangles& cubeTriangles(const Real g[8]);

}  // namespace tomato::surface
