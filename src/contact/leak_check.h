#pragma once
// LeakCheck: the independent check of the contact stage (issue: "zero leaks"). After the
// response, it counts the particles whose final path over the coupling step crosses a
// membrane triangle, with its own code path: a uniform grid of its own over the
// triangles' swept boxes and a plain segment-triangle crossing test, never the CCD of
// ccd.h nor the hierarchical hash.
//
// The crossing test: the signed volume f = ((b - a) x (c - a)) . (p - a) of the point
// against its triangle at t (start positions) and at t + h (end positions); a strict
// change of sign is a net passage through the triangle's plane, and the passage point,
// interpolated at the time where f changes sign linearly, must lie in the triangle
// (barycentric coordinates >= -1e-9). For a static triangle this is the exact segment-
// triangle crossing; for a moving one it is the crossing in the triangle's frame to first
// order in the motion over one step.
#include <cstdint>
#include <vector>

#include "contact/contact_solver.h"

namespace tomato::contact {

class LeakCheck {
  public:
    // Particles of p (start -> end) whose path crosses a triangle of `membranes`.
    long long count(const Vec3Array& x_start, const Vec3Array& x_end,
                    const std::vector<Membrane>& membranes);

  private:
    struct Tri {
        int membrane;
        Index triangle;
    };
    std::vector<Tri> tris_;
    std::vector<std::pair<std::uint64_t, Index>> cells_;  // (cell key, index in tris_), sorted
    std::vector<Index> large_;                            // triangles over too many cells
};

// The crossing test above, exposed for tests.
bool pathCrossesTriangle(const Vec3& p0, const Vec3& p1, const Vec3& a0, const Vec3& b0,
                         const Vec3& c0, const Vec3& a1, const Vec3& b1, const Vec3& c1);

}  // namespace tomato::contact
