#pragma once
// The closest points of two segments (thesis sec. 5.3.3.2: edge–edge contact locates the
// contact by the closest points of the two edges and weights the edges' vertices by
// their parameters). Robust to degenerate segments (points) and parallel ones.
#include "core/types.h"

namespace tomato::contact {

// Closest points p + s (q - p) and a + u (b - a), s and u in [0, 1].
struct SegmentPoints {
    Real s = 0, u = 0;
    Vec3 on_first = Vec3::Zero(), on_second = Vec3::Zero();
    Real squaredDistance() const { return (on_first - on_second).squaredNorm(); }
};

// Ericson, Real-Time Collision Detection, sec. 5.1.9.
SegmentPoints closestSegmentPoints(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b);

}  // namespace tomato::contact
