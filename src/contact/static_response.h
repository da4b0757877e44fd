#pragma once
// A particle moving among fixed triangles, never passing through them: frictionless
// elastic reflection at every impact found by the vertex-face CCD (thesis sec. 6.2,
// the rig of fig. 6.4). Triangles that move and feel the particle (the two-way
// momentum exchange of sec. 6.3) are the job of the coupled contact step, which can use
// the pieces here: the CCD (ccd.h), the contact normal of fig. 6.3 (contact_mesh.h) and
// reflect().
#include <vector>

#include "contact/ccd.h"
#include "contact/contact_mesh.h"

namespace tomato::contact {

struct StaticResponseSettings {
    CcdSettings ccd;
    // Barycentric coordinates below this put a contact on an edge or a vertex (fig. 6.3).
    Real feature_tolerance = 1e-6;
    // Distance at which an impact leaves the particle from the surface, on the side it
    // came from (length units; small against the mesh, large against rounding).
    Real offset = 1e-7;
    // Impacts resolved in one step before the particle is stopped at its last safe point.
    int max_impacts = 16;
};

// v reflected about the plane of unit normal n (elastic, frictionless).
inline Vec3 reflect(const Vec3& v, const Vec3& n) { return v - 2 * v.dot(n) * n; }

struct ParticleMotion {
    Vec3 position = Vec3::Zero();
    Vec3 velocity = Vec3::Zero();
    int impacts = 0;       // impacts resolved during the step
    bool stopped = false;  // max_impacts reached: left at the last safe point
};

// Moves a particle from x at velocity v for dt among the fixed triangles `candidates` of
// `mesh` (all of them when empty). At the earliest impact of what remains of the step
// the particle is put at the impact point, moved `offset` off the surface to the side
// it came from along the contact normal, its velocity reflected about that normal, and
// the rest of the step goes on from there with a new CCD over the candidates.
ParticleMotion moveParticleAmongStaticTriangles(const ContactMesh& mesh,
                                                const std::vector<Index>& candidates, const Vec3& x,
                                                const Vec3& v, Real dt,
                                                const StaticResponseSettings& settings);

}  // namespace tomato::contact
