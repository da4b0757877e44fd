#pragma once
// Conservative continuous collision detection of a moving point against a moving
// triangle (the vertex–face test; thesis sec. 6.2.1 and 6.2.3, eqs. 6.1, 6.9, 6.11).
// Over one step the four points move linearly, time running from 0 to 1. The test
// never misses a contact: whenever the point touches the triangle at some time in
// [0, 1] (exactly, for the double inputs given), it reports a hit at a time no later
// than the first contact. It may report a near miss as a hit (a false positive) when
// the point passes within about eps (relative to the triangle's size) of it.
//
// How (docs/contact.md "CCD"):
//  1. the signed volume f(t) = (b-a) x (c-a) . (p-a) of eq. 6.9 is a cubic in t; its
//     four Bernstein coefficients on [0, 1] are the sign tests of eq. 6.1 made
//     conservative (start and end volumes, and the two mixed ones between them): when
//     all have one sign beyond their rounding-error bound, the point never meets the
//     triangle's plane and there is no contact;
//  2. otherwise the roots of the cubic are isolated: where the Bernstein coefficients
//     on an interval show a single sign change beyond their error bound, the one root
//     there is found by Newton's method on the cubic (its power form, degenerate cubic
//     -> quadratic -> linear as the leading coefficients vanish) and bracketed to a
//     tiny interval by two certified sign evaluations; elsewhere [0, 1] is split in
//     halves, each half discarded when its coefficients show no root;
//  3. on each interval that may hold a root, the point is tested against the triangle
//     (eq. 6.11's eps-enlarged barycentric test, as a distance): the distance between
//     them at the interval's middle, less what the four points can move in half the
//     interval, must not exceed eps times the triangle's size (plus rounding). A
//     near-coplanar or grazing motion, where f stays within its error bound, is
//     decided by this distance test on ever smaller intervals, so it is never missed.
#include "core/types.h"

namespace tomato::contact {

// The four points at the start (t = 0) and the end (t = 1) of the step; each moves
// linearly between them.
struct VertexFaceMotion {
    Vec3 p0, a0, b0, c0;
    Vec3 p1, a1, b1, c1;
};

// A contact: time of impact t in [0, 1], never later than the true first contact (by
// at most the time resolution, for a simple crossing), and the barycentric coordinates
// (u, v, w) of the triangle point closest to the point at the estimated contact time
// (the root of eq. 6.9 within rounding, for a simple crossing): u a + v b + w c,
// u + v + w = 1, each in [0, 1].
struct VertexFaceHit {
    Real t = 0;
    Real u = 1, v = 0, w = 0;
};

struct CcdSettings {
    // Enlargement of the triangle (eq. 6.11), as a fraction of its size (the largest
    // extent of the box around its two positions).
    Real eps = 1e-6;
    // Intervals of time shorter than this that may hold a contact are reported as one.
    Real time_resolution = 1.0 / (1 << 20);
    // Intervals examined before the test gives up and reports a contact (a grazing
    // motion that stays very close to the triangle for the whole step).
    int max_intervals = 256;
};

// Conservative vertex–face CCD; fills *hit (when not null) on a contact.
bool vertexFaceCcd(const VertexFaceMotion& m, const CcdSettings& settings, VertexFaceHit* hit);

// The same with the default settings and the given eps (eq. 6.11).
bool vertexFaceCcd(const VertexFaceMotion& m, Real eps, VertexFaceHit* hit);

}  // namespace tomato::contact
