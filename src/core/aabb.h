#pragma once
// Axis-aligned bounding box, used by the spatial hash (thesis ch. 5, eq. 5.1 takes the
// class of an element from its box size) and by scene validation.
#include <algorithm>
#include <limits>

#include "core/types.h"

namespace tomato {

struct AABB {
    Vec3 min = Vec3::Constant(std::numeric_limits<Real>::infinity());
    Vec3 max = Vec3::Constant(-std::numeric_limits<Real>::infinity());

    bool empty() const { return (min.array() > max.array()).any(); }
    void expand(const Vec3& p) {
        min = min.cwiseMin(p);
        max = max.cwiseMax(p);
    }
    void expand(const AABB& b) {
        min = min.cwiseMin(b.min);
        max = max.cwiseMax(b.max);
    }
    void inflate(Real eps) {
        min.array() -= eps;
        max.array() += eps;
    }
    Vec3 size() const { return empty() ? Vec3::Zero() : Vec3(max - min); }
    Vec3 center() const { return Real(0.5) * (min + max); }
    bool contains(const Vec3& p) const {
        return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
    }
    bool overlaps(const AABB& o) const {
        return (min.array() <= o.max.array()).all() && (o.min.array() <= max.array()).all();
    }
};

}  // namespace tomato
