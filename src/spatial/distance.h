#pragma once
// The one fixed-radius test every neighbour search of this module uses (thesis ch. 5:
// neighbours j of i with |x_i - x_j| <= r). Written out term by term, in one place, so
// that the fast structures and the brute-force reference round identically and their
// lists are equal as sets even for points exactly at distance r.
#include "core/types.h"

namespace tomato::spatial {

inline Real squaredDistance(Real ax, Real ay, Real az, Real bx, Real by, Real bz) {
    const Real dx = ax - bx;
    const Real dy = ay - by;
    const Real dz = az - bz;
    return dx * dx + dy * dy + dz * dz;
}

inline bool withinRadius(const Vec3& a, const Vec3& b, Real radius_squared) {
    return squaredDistance(a.x(), a.y(), a.z(), b.x(), b.y(), b.z()) <= radius_squared;
}

}  // namespace tomato::spatial
