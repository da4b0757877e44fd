#pragma once
// Conservative continuous collision detection of two moving edges (the edge–edge test;
// thesis sec. 5.3.3.2 reduces triangle–triangle contact to vertex–face, contact/ccd.h, and
// edge–edge). Over one step the four end points move linearly, time running from 0 to 1.
// The test never misses a contact: whenever the two closed segments touch at some time
// in [0, 1] (exactly, for the double inputs given), it reports a hit at a time no later
// than the first contact. It may report a near miss (closer than about eps relative to
// the edges' size) as a hit.
//
// How (docs/contact.md "Self-contact"), in the scheme of the vertex–face test:
//  1. the four points are coplanar exactly at the roots of the cubic
//     f(t) = ((b - a) x (d - c)) . (c - a) (eq. 6.9 with the edges' directions in place
//     of the triangle's sides); its Bernstein coefficients on [0, 1], with a certified
//     rounding bound, discard a step where f keeps one sign;
//  2. the roots are isolated as in ccd.h (contact/bernstein_cubic.h);
//  3. on each interval that may hold a root, the distance between the two segments at
//     its middle, less what the points can move in half of it, must not exceed the
//     tolerance. Parallel edges make f vanish identically: then only this distance test
//     decides, on ever smaller intervals, so they are never missed.
#include "contact/ccd.h"
#include "core/types.h"

namespace tomato::contact {

// Edge (a, b) and edge (c, d) at the start (t = 0) and the end (t = 1) of the step.
struct EdgeEdgeMotion {
    Vec3 a0, b0, c0, d0;
    Vec3 a1, b1, c1, d1;
};

// A contact: time of impact t in [0, 1], never later than the true first contact (by at
// most the time resolution, for a simple crossing), and the parameters of the closest
// points at the estimated contact time: a + s (b - a) and c + u (d - c), s, u in [0, 1].
struct EdgeEdgeHit {
    Real t = 0;
    Real s = 0, u = 0;
};

// Conservative edge–edge CCD; eps is relative to the size of the box of the eight
// positions. Fills *hit (when not null) on a contact.
bool edgeEdgeCcd(const EdgeEdgeMotion& m, const CcdSettings& settings, EdgeEdgeHit* hit);

}  // namespace tomato::contact
