#pragma once
// The exact reference of the edge–edge CCD tests: whether two segments, their four end
// points moving linearly, touch at some time of [0, 1], decided in rational arithmetic
// (GMP) on the double inputs with the root isolation of exact_ccd_oracle.h.
//
// With e1 = b - a, e2 = d - c, e3 = c - a and n = e1 x e2, the four points are coplanar
// at the roots of f = n . e3. There, when n != 0, the lines meet at a + s e1 = c + u e2
// with s |n|^2 = (e3 x e2) . n and u |n|^2 = (e3 x e1) . n: the segments touch when both
// are in [0, |n|^2]. When n = 0 (parallel or degenerate edges) they touch when an end
// point of one lies on the other. When f vanishes identically, the first contact is at 0
// or at a root of one of the polynomials above, so those candidates are tested.
#include <vector>

#include "contact/edge_edge_ccd.h"
#include "exact_ccd_oracle.h"

namespace tomato::exact {

class EdgeOracle {
  public:
    explicit EdgeOracle(const contact::EdgeEdgeMotion& m)
        : a_(linear(m.a0, m.a1)),
          b_(linear(m.b0, m.b1)),
          c_(linear(m.c0, m.c1)),
          d_(linear(m.d0, m.d1)) {
        const PVec e1 = b_ - a_, e2 = d_ - c_, e3 = c_ - a_;
        n_ = cross(e1, e2);
        f_ = dot(n_, e3);
        nn_ = dot(n_, n_);
        gs_ = dot(cross(e3, e2), n_);
        gu_ = dot(cross(e3, e1), n_);
    }

    bool touches() {
        std::vector<Root> candidates;
        if (!f_.zero()) {
            candidates = rootsInUnitInterval(f_);
        } else {
            candidates.push_back({Poly({Q(0), Q(1)}), Q(0), Q(0), true});
            std::vector<Poly> boundaries{gs_, nn_ - gs_, gu_, nn_ - gu_, nn_};
            addEndpointPolys(a_, c_, d_, boundaries);
            addEndpointPolys(b_, c_, d_, boundaries);
            addEndpointPolys(c_, a_, b_, boundaries);
            addEndpointPolys(d_, a_, b_, boundaries);
            for (const Poly& g : boundaries)
                if (!g.zero())
                    for (Root& r : rootsInUnitInterval(g)) candidates.push_back(r);
        }
        for (Root& r : candidates)
            if (touchAt(r)) return true;
        return false;
    }

  private:
    static void addEndpointPolys(const PVec& p, const PVec& x, const PVec& y,
                                 std::vector<Poly>& out) {
        const PVec dv = y - x, q = p - x;
        for (const Poly& k : cross(dv, q)) out.push_back(k);
        const Poly along = dot(q, dv);
        out.push_back(along);
        out.push_back(dot(dv, dv) - along);
    }
    // At a root of f (the points are coplanar).
    bool touchAt(Root& r) {
        if (signAt(nn_, r) > 0)
            return signAt(gs_, r) >= 0 && signAt(nn_ - gs_, r) >= 0 && signAt(gu_, r) >= 0 &&
                   signAt(nn_ - gu_, r) >= 0;
        return onSegment(a_, c_, d_, r) || onSegment(b_, c_, d_, r) || onSegment(c_, a_, b_, r) ||
               onSegment(d_, a_, b_, r);
    }
    static bool onSegment(const PVec& p, const PVec& x, const PVec& y, Root& r) {
        const PVec dv = y - x, q = p - x;
        for (const Poly& k : cross(dv, q))
            if (signAt(k, r) != 0) return false;
        const Poly along = dot(q, dv);
        if (dot(dv, dv).zero() || signAt(dot(dv, dv), r) == 0)  // x = y: p must be x
            return signAt(dot(q, q), r) == 0;
        return signAt(along, r) >= 0 && signAt(dot(dv, dv) - along, r) >= 0;
    }

    PVec a_, b_, c_, d_, n_;
    Poly f_, nn_, gs_, gu_;
};

// Exact box filter first, then the full decision.
inline bool touches(const contact::EdgeEdgeMotion& m) {
    for (int i = 0; i < 3; ++i) {
        const double elo = std::min({m.a0[i], m.b0[i], m.a1[i], m.b1[i]});
        const double ehi = std::max({m.a0[i], m.b0[i], m.a1[i], m.b1[i]});
        const double flo = std::min({m.c0[i], m.d0[i], m.c1[i], m.d1[i]});
        const double fhi = std::max({m.c0[i], m.d0[i], m.c1[i], m.d1[i]});
        if (elo > fhi || ehi < flo) return false;
    }
    EdgeOracle oracle(m);
    return oracle.touches();
}

}  // namespace tomato::exact
