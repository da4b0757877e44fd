#include "contact/triangle_intersection.h"

#include <algorithm>
#include <cmath>

#include "core/aabb.h"
#include "spatial/box_pairs.h"

namespace tomato::contact {

namespace {

using Vec2 = Eigen::Matrix<Real, 2, 1>;

Real cross2(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// Closed segments in the plane.
bool segmentsIntersect2(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
    const Real d1 = cross2(b - a, p - a), d2 = cross2(b - a, q - a);
    const Real d3 = cross2(q - p, a - p), d4 = cross2(q - p, b - p);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
        return true;
    auto on = [](const Vec2& x, const Vec2& y, const Vec2& z, Real d) {
        return d == 0 && std::min(x.x(), y.x()) <= z.x() && z.x() <= std::max(x.x(), y.x()) &&
               std::min(x.y(), y.y()) <= z.y() && z.y() <= std::max(x.y(), y.y());
    };
    return on(a, b, p, d1) || on(a, b, q, d2) || on(p, q, a, d3) || on(p, q, b, d4);
}

bool pointInTriangle2(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
    const Real d1 = cross2(b - a, p - a), d2 = cross2(c - b, p - b), d3 = cross2(a - c, p - c);
    const bool neg = d1 < 0 || d2 < 0 || d3<0, pos = d1> 0 || d2 > 0 || d3 > 0;
    return !(neg && pos);
}

bool coplanarIntersect(const Vec3& n, const Vec3 v[3], const Vec3 u[3]) {
    // Project on the axis plane where the triangles' area is largest.
    int drop = 0;
    const Vec3 an = n.cwiseAbs();
    if (an.y() > an[drop]) drop = 1;
    if (an.z() > an[drop]) drop = 2;
    const int i0 = drop == 0 ? 1 : 0, i1 = drop == 2 ? 1 : 2;
    Vec2 a[3], b[3];
    for (int k = 0; k < 3; ++k) a[k] = {v[k][i0], v[k][i1]}, b[k] = {u[k][i0], u[k][i1]};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (segmentsIntersect2(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3])) return true;
    return pointInTriangle2(a[0], b[0], b[1], b[2]) || pointInTriangle2(b[0], a[0], a[1], a[2]);
}

// The interval of the line of intersection (parametrised by projection on the axis of
// the largest component of its direction) that triangle (p, d) covers: p the three
// projected vertices, d their signed distances to the other plane, not all of one sign.
bool lineInterval(const Real p[3], const Real d[3], Real* lo, Real* hi) {
    // The vertex alone on its side of the plane is the apex k.
    int k;
    if (d[0] * d[1] > 0)
        k = 2;
    else if (d[0] * d[2] > 0)
        k = 1;
    else if (d[1] * d[2] > 0 || d[0] != 0)
        k = 0;
    else if (d[1] != 0)
        k = 1;
    else if (d[2] != 0)
        k = 2;
    else
        return false;  // coplanar
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    auto cut = [&](int a) {
        // The edge from the apex to vertex a meets the plane at this parameter value.
        return d[k] == d[a] ? p[k] : p[k] + (p[a] - p[k]) * d[k] / (d[k] - d[a]);
    };
    const Real t1 = cut(i), t2 = cut(j);
    *lo = std::min(t1, t2), *hi = std::max(t1, t2);
    return true;
}

}  // namespace

bool trianglesIntersect(const Vec3& v0, const Vec3& v1, const Vec3& v2, const Vec3& u0,
                        const Vec3& u1, const Vec3& u2) {
    const Vec3 v[3] = {v0, v1, v2}, u[3] = {u0, u1, u2};
    const Vec3 n1 = (v1 - v0).cross(v2 - v0);
    Real du[3];
    for (int k = 0; k < 3; ++k) du[k] = n1.dot(u[k] - v0);
    if ((du[0] > 0 && du[1] > 0 && du[2] > 0) || (du[0] < 0 && du[1] < 0 && du[2] < 0))
        return false;
    const Vec3 n2 = (u1 - u0).cross(u2 - u0);
    Real dv[3];
    for (int k = 0; k < 3; ++k) dv[k] = n2.dot(v[k] - u0);
    if ((dv[0] > 0 && dv[1] > 0 && dv[2] > 0) || (dv[0] < 0 && dv[1] < 0 && dv[2] < 0))
        return false;
    // Values below rounding of either plane test read as "in the plane".
    const Real scale1 =
        n1.norm() * std::max({(u0 - v0).norm(), (u1 - v0).norm(), (u2 - v0).norm()});
    const Real scale2 =
        n2.norm() * std::max({(v0 - u0).norm(), (v1 - u0).norm(), (v2 - u0).norm()});
    for (int k = 0; k < 3; ++k) {
        if (std::abs(du[k]) <= 1e-14 * scale1) du[k] = 0;
        if (std::abs(dv[k]) <= 1e-14 * scale2) dv[k] = 0;
    }
    if (du[0] == 0 && du[1] == 0 && du[2] == 0) return coplanarIntersect(n1, v, u);
    if (dv[0] == 0 && dv[1] == 0 && dv[2] == 0) return coplanarIntersect(n2, v, u);
    const Vec3 dir = n1.cross(n2);
    int axis = 0;
    if (std::abs(dir.y()) > std::abs(dir[axis])) axis = 1;
    if (std::abs(dir.z()) > std::abs(dir[axis])) axis = 2;
    const Real pv[3] = {v0[axis], v1[axis], v2[axis]}, pu[3] = {u0[axis], u1[axis], u2[axis]};
    Real a0, a1, b0, b1;
    if (!lineInterval(pv, dv, &a0, &a1) || !lineInterval(pu, du, &b0, &b1))
        return coplanarIntersect(n1, v, u);
    return a0 <= b1 && b0 <= a1;
}

std::vector<long long> countIntersections(const std::vector<TriangleMeshView>& meshes,
                                          const std::vector<char>& self) {
    std::vector<long long> counts(meshes.size(), 0);
    std::vector<AABB> boxes;
    std::vector<std::pair<Index, Index>> owner;  // (mesh, triangle) of each box
    Real cell = 0;
    for (std::size_t m = 0; m < meshes.size(); ++m) {
        const Vec3Array& x = *meshes[m].positions;
        for (std::size_t t = 0; t < meshes[m].triangles->size(); ++t) {
            AABB b;
            for (Index v : (*meshes[m].triangles)[t]) b.expand(x[std::size_t(v)]);
            cell = std::max(cell, b.size().maxCoeff());
            boxes.push_back(b);
            owner.push_back({Index(m), Index(t)});
        }
    }
    if (boxes.empty()) return counts;
    std::vector<std::pair<Index, Index>> pairs;
    spatial::overlappingBoxPairs(boxes, nullptr, cell > 0 ? cell : 1, pairs);
    for (const auto& [i, j] : pairs) {
        const auto [mi, ti] = owner[std::size_t(i)];
        const auto [mj, tj] = owner[std::size_t(j)];
        const auto& a = (*meshes[std::size_t(mi)].triangles)[std::size_t(ti)];
        const auto& b = (*meshes[std::size_t(mj)].triangles)[std::size_t(tj)];
        if (mi == mj) {
            if (!self[std::size_t(mi)]) continue;
            bool adjacent = false;
            for (Index p : a)
                for (Index q : b) adjacent |= p == q;
            if (adjacent) continue;
        }
        const Vec3Array &xa = *meshes[std::size_t(mi)].positions,
                        &xb = *meshes[std::size_t(mj)].positions;
        if (!trianglesIntersect(xa[std::size_t(a[0])], xa[std::size_t(a[1])], xa[std::size_t(a[2])],
                                xb[std::size_t(b[0])], xb[std::size_t(b[1])],
                                xb[std::size_t(b[2])]))
            continue;
        ++counts[std::size_t(mi)];
        if (mj != mi) ++counts[std::size_t(mj)];
    }
    return counts;
}

}  // namespace tomato::contact
