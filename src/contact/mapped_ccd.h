#pragma once
// Continuous collision detection of a moving point against a mapped triangle (thesis sec.
// 6.4.1 with the CCD of sec. 6.2.1): the contact surface is the triangle lifted by the
// map's height along its normal, on the side the point comes from, with no surface where
// the map has a hole.
//
// Conservative as the base CCD allows (docs/contact.md "Maps"):
//  1. the side s the point comes from: the sign of its distance to the triangle at the
//     step's start (or, starting on the plane, of its relative motion);
//  2. the base CCD against the triangle itself gives t0, the time the point reaches the
//     carrier (height 0); the point can meet the thickened surface only before it;
//  3. the base CCD against the triangle lifted by the largest height H of the map over it
//     (every corner moved by s H along the triangle's normal at the step's start and at its
//     end) gives the time the point enters the slab, from which the surface is searched:
//     a point that starts inside the slab searches from 0;
//  4. on [t_entry, t0] (or to 1 without a base hit), the clearance g(t) = s d(t) - h(point's
//     projection) is sampled at 17 times and the first contact (g <= 0 at a point of the
//     triangle that is no hole, on side s) narrowed by bisection. A base hit off a hole is a
//     contact at t0 at the latest, so the point never reaches the carrier where it is solid.
// With H = 0 (a map of holes and friction only) step 3 and 4 are skipped: the base hit is
// the contact unless it lies in a hole.
#include "contact/ccd.h"
#include "contact/mapped_surface.h"

namespace tomato::contact {

struct MappedHit {
    Real t = 0;                // time of impact in [0, 1]
    Real u = 1, v = 0, w = 0;  // the triangle point under the contact
    Real side = 1;             // +1: the point comes from the triangle normal's side
    MapContact contact;        // the map there (normal turned to the side, at time t)
};

// Point-triangle CCD against triangle `tri` of `surface`; eps as in vertexFaceCcd.
bool mappedVertexFaceCcd(const VertexFaceMotion& m, const MappedSurface& surface, Index tri,
                         Real eps, MappedHit* hit);

}  // namespace tomato::contact
