#include "contact/edge_edge_ccd.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "contact/bernstein_cubic.h"
#include "contact/segment_distance.h"

namespace tomato::contact {

using namespace bernstein;

bool edgeEdgeCcd(const EdgeEdgeMotion& m, const CcdSettings& settings, EdgeEdgeHit* hit) {
    // Box filter: each edge lies in the box of its four positions at every time (convex
    // hull); two edges whose boxes are apart by more than the tolerance never meet.
    const Vec3 e_lo = m.a0.cwiseMin(m.b0).cwiseMin(m.a1.cwiseMin(m.b1));
    const Vec3 e_hi = m.a0.cwiseMax(m.b0).cwiseMax(m.a1.cwiseMax(m.b1));
    const Vec3 f_lo = m.c0.cwiseMin(m.d0).cwiseMin(m.c1.cwiseMin(m.d1));
    const Vec3 f_hi = m.c0.cwiseMax(m.d0).cwiseMax(m.c1.cwiseMax(m.d1));
    const Real scale = std::max({e_lo.cwiseAbs().maxCoeff(), e_hi.cwiseAbs().maxCoeff(),
                                 f_lo.cwiseAbs().maxCoeff(), f_hi.cwiseAbs().maxCoeff()});
    const Real size = (e_hi.cwiseMax(f_hi) - e_lo.cwiseMin(f_lo)).maxCoeff();
    // Rounding of the interpolated positions and of the distance computed from them (as
    // in ccd.cpp); the smallest normal number keeps it positive at the origin.
    const Real rounding = 4096 * kUnitRoundoff * scale + std::numeric_limits<Real>::min();
    const Real tolerance = settings.eps * size + rounding;
    if ((e_lo.array() > f_hi.array() + tolerance).any() ||
        (e_hi.array() < f_lo.array() - tolerance).any())
        return false;

    // f(t) = det(b - a, d - c, c - a): zero exactly when the four points are coplanar,
    // which two touching segments are.
    const Vec3 e1[2] = {m.b0 - m.a0, m.b1 - m.a1};
    const Vec3 e2[2] = {m.d0 - m.c0, m.d1 - m.c1};
    const Vec3 e3[2] = {m.c0 - m.a0, m.c1 - m.a1};
    Interval root{0, 1, {}};
    Real coeff_bound, magnitude;
    tripleProductCoefficients(e1, e2, e3, root.b, &coeff_bound, &magnitude);
    if (noRootIn(root.b, coeff_bound)) return false;
    const Real eval_bound = coeff_bound + 16 * kUnitRoundoff * magnitude;

    const Vec3 va = m.a1 - m.a0, vb = m.b1 - m.b0, vc = m.c1 - m.c0, vd = m.d1 - m.d0;
    // The distance between the segments is unchanged by a common translation and moves
    // by at most the largest motion of each segment's ends relative to it (the closest
    // points are convex combinations of the ends).
    const Vec3 mean = (va + vb + vc + vd) / 4;
    const Real lipschitz = (std::max((va - mean).norm(), (vb - mean).norm()) +
                            std::max((vc - mean).norm(), (vd - mean).norm())) *
                           (1 + 1e-12);
    auto at = [&](Real t) {
        return closestSegmentPoints(m.a0 + t * va, m.b0 + t * vb, m.c0 + t * vc, m.d0 + t * vd);
    };
    return searchRoots(
        root, coeff_bound, eval_bound, settings.time_resolution, settings.max_intervals,
        [&](Real l, Real r) {
            const Real reach = 0.5 * (r - l) * lipschitz + tolerance;
            return at(0.5 * (l + r)).squaredDistance() <= reach * reach;
        },
        [&](Real t, Real estimate) {
            if (!hit) return;
            const SegmentPoints p = at(estimate);
            *hit = {t, p.s, p.u};
        });
}

}  // namespace tomato::contact
