#include "contact/ccd.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "contact/bernstein_cubic.h"
#include "contact/point_triangle.h"

namespace tomato::contact {

namespace {

using namespace bernstein;

struct Query {
    const VertexFaceMotion& m;
    Vec3 vp, va, vb, vc;  // displacements over the step
    Real lipschitz;       // bound on |d/dt distance(point, triangle)|
    Real tolerance;       // eq. 6.11's enlargement plus rounding, as a distance
    Real coeff_bound;     // error bound of every computed Bernstein coefficient
    Real eval_bound;      // error bound of a computed value of f

    // Whether the point may touch the triangle at some time of [l, r]: the distance at
    // the middle of the interval, less what the points can move in half of it, against
    // the tolerance. Never false for an interval that holds a contact.
    bool mayTouch(Real l, Real r) const {
        const Real tm = 0.5 * (l + r);
        const Vec3 p = m.p0 + tm * vp, a = m.a0 + tm * va, b = m.b0 + tm * vb, c = m.c0 + tm * vc;
        const Real reach = 0.5 * (r - l) * lipschitz + tolerance;
        return squaredDistanceToTriangle(p, a, b, c) <= reach * reach;
    }

    // The hit at time of impact t; the barycentric coordinates are those at `contact`,
    // the best estimate of the contact time (t is never later, by up to the resolution),
    // so that a contact on an edge or a vertex is seen there (fig. 6.3).
    void fill(Real t, Real contact, VertexFaceHit* hit) const {
        if (!hit) return;
        const Real s = contact;
        const Vec3 p = m.p0 + s * vp, a = m.a0 + s * va, b = m.b0 + s * vb, c = m.c0 + s * vc;
        const TrianglePoint q = closestPointOnTriangle(p, a, b, c);
        *hit = {t, q.u, q.v, q.w};
    }
};

}  // namespace

bool vertexFaceCcd(const VertexFaceMotion& m, const CcdSettings& settings, VertexFaceHit* hit) {
    // Box filter: the point's path against the box of the triangle's two positions, which
    // holds the triangle at every time (convex hull), enlarged by the tolerance.
    const Vec3 tri_lo =
        m.a0.cwiseMin(m.b0).cwiseMin(m.c0).cwiseMin(m.a1.cwiseMin(m.b1).cwiseMin(m.c1));
    const Vec3 tri_hi =
        m.a0.cwiseMax(m.b0).cwiseMax(m.c0).cwiseMax(m.a1.cwiseMax(m.b1).cwiseMax(m.c1));
    const Vec3 p_lo = m.p0.cwiseMin(m.p1), p_hi = m.p0.cwiseMax(m.p1);
    const Real scale = std::max({tri_lo.cwiseAbs().maxCoeff(), tri_hi.cwiseAbs().maxCoeff(),
                                 p_lo.cwiseAbs().maxCoeff(), p_hi.cwiseAbs().maxCoeff()});
    const Real size = (tri_hi - tri_lo).maxCoeff();
    // Rounding of the positions interpolated in time and of the distance computed from
    // them, a few hundred units in the last place of the coordinates; the smallest
    // normal number keeps it positive at the origin.
    const Real rounding = 4096 * kUnitRoundoff * scale + std::numeric_limits<Real>::min();
    const Real tolerance = settings.eps * size + rounding;
    if ((p_lo.array() > tri_hi.array() + tolerance).any() ||
        (p_hi.array() < tri_lo.array() - tolerance).any())
        return false;

    // Eq. 6.9: f(t) = det(e1(t), e2(t), e3(t)) with e1 = b - a, e2 = c - a, e3 = p - a,
    // each linear in t. Expanding the determinant, which is linear in each argument,
    // gives the Bernstein coefficients on [0, 1] as averages of the eight determinants
    // that mix start and end vectors; b[0] and b[3] are eq. 6.1's start and end signed
    // distances, b[1] and b[2] the mixed ones.
    const Vec3 e1[2] = {m.b0 - m.a0, m.b1 - m.a1};
    const Vec3 e2[2] = {m.c0 - m.a0, m.c1 - m.a1};
    const Vec3 e3[2] = {m.p0 - m.a0, m.p1 - m.a1};
    Interval root{0, 1, {}};
    Real coeff_bound, magnitude;
    tripleProductCoefficients(e1, e2, e3, root.b, &coeff_bound, &magnitude);
    if (noRootIn(root.b, coeff_bound)) return false;

    Query q{m,           m.p1 - m.p0, m.a1 - m.a0,
            m.b1 - m.b0, m.c1 - m.c0, 0,
            tolerance,   coeff_bound, coeff_bound + 16 * kUnitRoundoff * magnitude};
    // The distance is unchanged by a common translation, so only the motions relative to
    // the triangle's mean motion count.
    const Vec3 mean = (q.va + q.vb + q.vc) / 3;
    q.lipschitz = ((q.vp - mean).norm() +
                   std::max({(q.va - mean).norm(), (q.vb - mean).norm(), (q.vc - mean).norm()})) *
                  (1 + 1e-12);

    return searchRoots(
        root, coeff_bound, q.eval_bound, settings.time_resolution, settings.max_intervals,
        [&](Real l, Real r) { return q.mayTouch(l, r); },
        [&](Real t, Real estimate) { q.fill(t, estimate, hit); });
}

bool vertexFaceCcd(const VertexFaceMotion& m, Real eps, VertexFaceHit* hit) {
    CcdSettings settings;
    settings.eps = eps;
    return vertexFaceCcd(m, settings, hit);
}

}  // namespace tomato::contact
