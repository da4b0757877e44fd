#include "contact/point_triangle.h"

#include <algorithm>

namespace tomato::contact {

namespace {

// The closest point of segment [a, b] to p, as the weight s of b (point = (1-s) a + s b).
Real closestOnSegment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const Real len2 = ab.squaredNorm();
    if (!(len2 > 0)) return 0;  // a point
    return std::clamp((p - a).dot(ab) / len2, Real(0), Real(1));
}

// A degenerate triangle is covered by its three edges: the closest of their closest points.
TrianglePoint closestOnEdges(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Real s_ab = closestOnSegment(p, a, b);
    const Real s_bc = closestOnSegment(p, b, c);
    const Real s_ca = closestOnSegment(p, c, a);
    const TrianglePoint cand[3] = {{a + s_ab * (b - a), 1 - s_ab, s_ab, 0},
                                   {b + s_bc * (c - b), 0, 1 - s_bc, s_bc},
                                   {c + s_ca * (a - c), s_ca, 0, 1 - s_ca}};
    int best = 0;
    Real best_d2 = (cand[0].point - p).squaredNorm();
    for (int i = 1; i < 3; ++i) {
        const Real d2 = (cand[i].point - p).squaredNorm();
        if (d2 < best_d2) best_d2 = d2, best = i;
    }
    return cand[best];
}

}  // namespace

TrianglePoint closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return {a, 1, 0, 0};
    const Vec3 bp = p - b;
    const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return {b, 0, 1, 0};
    const Real vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const Real den = d1 - d3;
        const Real s = den > 0 ? d1 / den : 0;
        return {a + s * ab, 1 - s, s, 0};
    }
    const Vec3 cp = p - c;
    const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return {c, 0, 0, 1};
    const Real vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const Real den = d2 - d6;
        const Real s = den > 0 ? d2 / den : 0;
        return {a + s * ac, 1 - s, 0, s};
    }
    const Real va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const Real den = (d4 - d3) + (d5 - d6);
        const Real s = den > 0 ? (d4 - d3) / den : 0;
        return {b + s * (c - b), 0, 1 - s, s};
    }
    // Face region. va + vb + vc is |ab x ac|^2 in exact arithmetic; when it is not
    // clearly positive the triangle is (numerically) a segment or a point.
    const Real sum = va + vb + vc;
    const Real area2 = ab.cross(ac).squaredNorm();
    if (!(sum > 0) || !(area2 > 1e-24 * ab.squaredNorm() * ac.squaredNorm()))
        return closestOnEdges(p, a, b, c);
    const Real v = vb / sum, w = vc / sum;
    return {a + v * ab + w * ac, 1 - v - w, v, w};
}

}  // namespace tomato::contact
