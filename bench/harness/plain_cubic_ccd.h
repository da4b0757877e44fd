#pragma once
// The baseline of `tomato bench contact`'s CCD rows: the vertex-face test as the thesis
// describes it (sec. 6.2.1), in plain floating point with no error bounds: eq. 6.1's
// sign tests on the three plane distances, the cubic of eq. 6.9 solved on [0, 1] (its
// derivative's roots split it into monotone pieces, each bisected), and eq. 6.11's
// barycentric test at each root. Fast, and not conservative: it misses grazing and
// near-coplanar contacts, which the benchmark counts.
#include <algorithm>
#include <cmath>

#include "contact/ccd.h"

namespace tomato::bench {

inline bool plainCubicCcd(const contact::VertexFaceMotion& m, Real eps, Real* toi) {
    const Vec3 e1_0 = m.b0 - m.a0, e2_0 = m.c0 - m.a0, e3_0 = m.p0 - m.a0;
    const Vec3 e1_1 = m.b1 - m.a1, e2_1 = m.c1 - m.a1, e3_1 = m.p1 - m.a1;
    const Vec3 n0 = e1_0.cross(e2_0), n1 = e1_1.cross(e2_1);
    // Eq. 6.1: the start point against the start and end planes, the end point against
    // the end plane.
    const Real sa = n0.dot(e3_0), sb = n1.dot(m.p0 - m.a1), sc = n1.dot(e3_1);
    if (!((sa >= 0 && sb <= 0) || (sb >= 0 && sc < 0) || (sa <= 0 && sb >= 0) ||
          (sb <= 0 && sc > 0)))
        return false;
    // Eq. 6.9, evaluated from the interpolated vectors.
    auto f = [&](Real t) {
        const Vec3 e1 = e1_0 + t * (e1_1 - e1_0), e2 = e2_0 + t * (e2_1 - e2_0),
                   e3 = e3_0 + t * (e3_1 - e3_0);
        return e1.cross(e2).dot(e3);
    };
    const Real f0 = f(0), f1 = f(1.0 / 3), f2 = f(2.0 / 3), f3 = f(1);
    // Monotone pieces: the roots of f' in (0, 1), from the quadratic through the three
    // differences (degenerate quadratic -> linear -> none).
    Real cuts[4] = {0, 1, 1, 1};
    int n_cuts = 1;
    {
        // f' = qa t^2 + qb t + qc, from the cubic through the four values.
        const Real c3 = 4.5 * (f3 - 3 * f2 + 3 * f1 - f0);
        const Real c2 = 4.5 * (f2 - 2 * f1 + f0) - c3;
        const Real c1 = 3 * (f1 - f0) - c2 / 3 - c3 / 9;
        const Real qa = 3 * c3, qb = 2 * c2, qc = c1;
        if (std::abs(qa) > 1e-300) {
            const Real disc = qb * qb - 4 * qa * qc;
            if (disc >= 0) {
                const Real r = std::sqrt(disc);
                Real r1 = (-qb - r) / (2 * qa), r2 = (-qb + r) / (2 * qa);
                if (r1 > r2) std::swap(r1, r2);
                if (r1 > 0 && r1 < 1) cuts[n_cuts++] = r1;
                if (r2 > 0 && r2 < 1) cuts[n_cuts++] = r2;
            }
        } else if (std::abs(qb) > 1e-300) {
            const Real r = -qc / qb;
            if (r > 0 && r < 1) cuts[n_cuts++] = r;
        }
        cuts[n_cuts++] = 1;
    }
    for (int k = 0; k + 1 < n_cuts; ++k) {
        Real lo = cuts[k], hi = cuts[k + 1];
        Real flo = f(lo), fhi = f(hi);
        if ((flo > 0 && fhi > 0) || (flo < 0 && fhi < 0)) continue;
        for (int it = 0; it < 50 && hi - lo > 1e-12; ++it) {
            const Real mid = 0.5 * (lo + hi), fm = f(mid);
            if ((fm > 0) == (flo > 0))
                lo = mid, flo = fm;
            else
                hi = mid;
        }
        const Real t = 0.5 * (lo + hi);
        // Eq. 6.11 at the root.
        const Vec3 a = m.a0 + t * (m.a1 - m.a0), b = m.b0 + t * (m.b1 - m.b0),
                   c = m.c0 + t * (m.c1 - m.c0), p = m.p0 + t * (m.p1 - m.p0);
        const Vec3 v0 = b - a, v1 = c - a, v2 = p - a;
        const Real d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0),
                   d21 = v2.dot(v1);
        const Real den = d00 * d11 - d01 * d01;
        if (den == 0) continue;
        const Real w1 = (d11 * d20 - d01 * d21) / den, w2 = (d00 * d21 - d01 * d20) / den;
        if (w1 >= -eps && w2 >= -eps && w1 + w2 <= 1 + eps) {
            *toi = t;
            return true;
        }
    }
    return false;
}

}  // namespace tomato::bench
