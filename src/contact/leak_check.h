#pragma once
// LeakCheck: the independent check of the contact stage (issue: "zero leaks"). After the
// response, it counts the particles whose final path over the coupling step crosses a
// membrane triangle, with its own code path: a uniform grid of its own over the
// triangles' swept boxes and a plain segment-triangle crossing test, never the CCD of
// ccd.h nor the hierarchical hash.
//
// The crossing test: the signed volume f(t) = ((b - a) x (c - a)) . (p - a) of the point
// against its triangle, all moving linearly over the step, has a strict change of sign
// between t and t + h: the point ends on the other side of the triangle's plane. Each
// sign change on a grid of 32 times is narrowed by bisection to the passage time, and a
// passage whose point lies in the triangle there (barycentric coordinates >= -1e-9) is a
// crossing. A particle touching the triangle and leaving on its own side is none. On a
// membrane with a surface map, a passage through a hole (sec. 6.4.2.1: green 0, no
// membrane there) is none either: holes are read from the map at the passage point (with
// a tolerance of 1e-6 in texture coordinates, so that a passage the response let through
// is never counted for a point rounded across a texel's border).
#include <cstdint>
#include <vector>

#include "contact/contact_solver.h"

namespace tomato::contact {

class LeakCheck {
  public:
    // Particles of p (start -> end) whose path crosses a triangle of `membranes`.
    long long count(const Vec3Array& x_start, const Vec3Array& x_end,
                    const std::vector<Membrane>& membranes);
    // The particles the last count() found, in increasing order.
    const std::vector<Index>& leaked() const { return leaked_; }

  private:
    struct Tri {
        int membrane;
        Index triangle;
    };
    std::vector<Tri> tris_;
    std::vector<std::pair<std::uint64_t, Index>> cells_;  // (cell key, index in tris_), sorted
    std::vector<Index> large_;                            // triangles over too many cells
    std::vector<char> leak_flag_;
    std::vector<Index> leaked_;
};

// The crossing test above, exposed for tests. On a crossing, `where` (when not null)
// receives the barycentric coordinates (u, v, w) of the passage on the triangle.
bool pathCrossesTriangle(const Vec3& p0, const Vec3& p1, const Vec3& a0, const Vec3& b0,
                         const Vec3& c0, const Vec3& a1, const Vec3& b1, const Vec3& c1,
                         Vec3* where = nullptr);

}  // namespace tomato::contact
