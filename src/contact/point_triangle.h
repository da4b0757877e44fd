#pragma once
// The point of a triangle closest to a given point, with its barycentric coordinates
// (thesis sec. 6.2.3: the barycentric coordinates locate a contact on the triangle and
// weight the triangle vertices' share of the response). Robust to degenerate triangles
// (a segment or a point): the answer is then the closest point of the degenerate shape.
#include "core/types.h"

namespace tomato::contact {

// point = u a + v b + w c, with u, v, w >= 0 and u + v + w = 1.
struct TrianglePoint {
    Vec3 point = Vec3::Zero();
    Real u = 1, v = 0, w = 0;
};

// The closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection,
// sec. 5.1.5, by Voronoi regions of the vertices, edges and face).
TrianglePoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// The squared distance from p to triangle (a, b, c).
inline Real squaredDistanceToTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    return (closestPointOnTriangle(p, a, b, c).point - p).squaredNorm();
}

}  // namespace tomato::contact
