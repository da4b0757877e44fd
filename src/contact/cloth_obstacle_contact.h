#pragma once
// Cloth vertices against static obstacles (thesis sec. 6.2, 6.3 and 6.4). Over one
// coupling step every cloth vertex moves in a straight line from its position at t to its
// predicted position at t + h; the obstacles do not move. The surface a vertex must stay
// outside of is the obstacle's own surface thickened by `offset` (the cloth's thickness,
// sec. 6.4: a membrane has no thickness of its own, so one is given to it):
//   - mesh obstacles: the conservative vertex-face CCD (ccd.h) of the path against each
//     broad-phase candidate triangle finds a crossing of the surface itself; a predicted
//     position closer than `offset` to a triangle (its closest point, point_triangle.h)
//     is a contact too;
//   - boxes (outside or `inside`), planes and spheres: exact tests on the analytic shape
//     (a segment-box slab test, the segment's closest approach to the sphere's centre, the
//     signed distance to a plane or to a box's faces).
// The response of one contact: the vertex is put on the thickened surface on the side it
// came from; its velocity relative to the (static) obstacle loses its normal part
// (inelastic, restitution 0) and its tangential part follows the Coulomb cone of
// coulomb_impulse.h with the obstacle's friction (eq. 6.13's tangential term); the
// tangential displacement over the step then follows the corrected tangential velocity.
// A vertex that is already on the surface and pushed into it (a cloth resting on a
// table) meets it again every step: its normal impulse is the one that cancels what
// pushes it (gravity, springs) over the step, so static friction holds it exactly when
// Coulomb's law says it holds, and it neither jitters nor creeps. A corrected path is
// checked again (a vertex pushed from one face onto another), a few passes at most.
//
// What a hit looks like at the contact point (friction, offset) comes from one lookup,
// responseAt(). On a mesh obstacle with a map (sec. 6.4, mapped_surface.h) it samples the
// map at the hit's barycentric weights: a hole texel (green 0) is no surface, so the vertex
// goes through there; blue scales the Coulomb cone; red lifts the contact surface, the
// offset becoming the thickness plus the height, along the map's normal there (the
// carrier's tilted by the normal map). Restitution is 0 for cloth, so green's scale of
// it changes nothing. Analytic shapes carry no map.
//
// Deterministic: vertices are resolved independently (in parallel); the corrections are
// listed in vertex order.
#include <array>
#include <vector>

#include "contact/mapped_surface.h"
#include "core/aabb.h"
#include "core/types.h"
#include "spatial/swept_triangles.h"

namespace tomato::contact {

enum class ObstacleKind { Mesh, Box, Plane, Sphere };

// One obstacle as cloth contact sees it.
struct ObstacleSurface {
    ObstacleKind kind = ObstacleKind::Plane;
    Vec3 min = Vec3::Zero(), max = Vec3::Zero();        // Box
    bool inside = false;                                // Box: the cloth stays inside it
    Vec3 point = Vec3::Zero(), normal = Vec3(0, 1, 0);  // Plane: free side along normal
    Vec3 center = Vec3::Zero();                         // Sphere
    Real radius = 0;
    // Mesh: its triangles and the broad-phase id of the first one.
    const Vec3Array* vertices = nullptr;
    const std::vector<std::array<Index, 3>>* triangles = nullptr;
    Index first_triangle = -1;
    // Mesh: its map on its triangles (null: none) and the largest height it gives (m).
    const MappedSurface* map = nullptr;
    Real max_lift = 0;
    Real static_friction = 0, dynamic_friction = 0;
};

// Where a vertex meets an obstacle: the obstacle, the triangle (-1 on an analytic shape),
// the barycentric weights of the contact point on it (a map's texture coordinates come
// from them) and the point.
struct ObstacleHit {
    int obstacle = -1;
    Index triangle = -1;
    Real u = 1, v = 0, w = 0;
    Vec3 point = Vec3::Zero();
};

// What the response uses at one hit.
struct SurfaceResponse {
    Real static_friction = 0, dynamic_friction = 0;
    Real offset = 0;             // m kept between the vertex and the obstacle's surface
    bool hole = false;           // a map's hole: no surface there, no contact
    Vec3 normal = Vec3::Zero();  // a map's normal on the side the vertex is (zero: none)
};

// One cloth's vertices between predict and commit.
struct VertexPaths {
    const Vec3Array* x_start = nullptr;                 // at t
    const Vec3Array* x_end = nullptr;                   // predicted at t + h
    const Vec3Array* v = nullptr;                       // predicted at t + h
    const std::vector<Real>* inverse_masses = nullptr;  // 0: pinned, never corrected
    Real thickness = 0.001;                             // m
};

// A corrected vertex: its new predicted position and velocity.
struct VertexCorrection {
    Index vertex;
    Vec3 x, v;
};

struct ClothObstacleSettings {
    Real epsilon = 1e-6;  // barycentric enlargement of eq. 6.11 passed to the CCD
    int passes = 4;       // checks of a path after it was corrected
};

class ClothObstacleContact {
  public:
    explicit ClothObstacleContact(const ClothObstacleSettings& settings = {})
        : settings_(settings) {}

    void setObstacles(std::vector<ObstacleSurface> obstacles);
    const std::vector<ObstacleSurface>& obstacles() const { return obstacles_; }

    // The per-hit lookup: friction and offset at a hit of a cloth of thickness
    // `thickness`: the obstacle's `friction` and the thickness, or, on a mapped mesh
    // triangle, what its map asks there; n_side: the triangle's unit normal on the side
    // the vertex is (used by a map only).
    SurfaceResponse responseAt(const ObstacleHit& hit, Real thickness,
                               const Vec3& n_side = Vec3::Zero()) const;

    // The box around obstacle k within which a vertex can meet it (grown by `margin` and
    // a mesh's map's largest height);
    // an empty box for planes and inside boxes (they bound an unbounded region).
    AABB reach(int k, Real margin) const;
    // Whether a vertex whose path lies in `box` can meet obstacle k (offset `margin`).
    bool mayMeet(int k, const AABB& box, Real margin) const;

    // Resolves every vertex of `p` over a step of length h > 0 against the obstacles
    // listed in `active` (indices into obstacles()); `pairs` are the broad-phase candidates
    // (vertex, global triangle id) of the mesh obstacles, any order. Appends the corrected
    // vertices to `out` in vertex order and returns the contacts resolved (one per vertex
    // and pass that met something).
    long long resolve(const VertexPaths& p, const std::vector<int>& active,
                      const std::vector<spatial::CandidatePair>& pairs, Real h,
                      std::vector<VertexCorrection>& out);
    // Vertices still in contact after every pass (left at their start, at rest).
    long long unresolved() const { return unresolved_; }

  private:
    // One contact to apply: the vertex must end at or beyond the plane n . x = level.
    struct Constraint {
        bool found = false;
        bool crossing = false;  // the path crossed the surface itself (at time t)
        Real t = 2;             // crossing time, for the earliest-first order
        Real depth = 0;         // how far inside the thickened surface the end is
        Vec3 n = Vec3::Zero();
        Real level = 0;
        ObstacleHit hit;
        SurfaceResponse response;
    };
    void consider(Constraint& best, const Constraint& c) const;
    void analytic(int k, const Vec3& x0, const Vec3& x1, Real thickness, Constraint& best) const;
    void meshTriangle(int k, Index tri, const Vec3& x0, const Vec3& x1, Real thickness,
                      Constraint& best) const;
    std::pair<int, Index> locate(Index g) const;

    ClothObstacleSettings settings_;
    std::vector<ObstacleSurface> obstacles_;
    std::vector<std::pair<Index, int>> ranges_;  // (first global id, obstacle), sorted
    std::vector<spatial::CandidatePair> sorted_;
    std::vector<std::size_t> first_;
    std::vector<char> corrected_;
    std::vector<Index> candidates_;  // vertices that may meet something this step
    std::vector<VertexCorrection> scratch_;
    long long unresolved_ = 0;
};

}  // namespace tomato::contact
