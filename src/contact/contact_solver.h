#pragma once
// ContactSolver: the response of particles to membranes (thesis sec. 6.2.2, 6.2.3, 6.3).
// Over one coupling step of length h every membrane triangle moves linearly from its
// vertices at t to its predicted vertices at t + h and is then frozen there (sec. 6.2.2);
// every particle path x(t) -> predicted x(t + h) is checked against its broad-phase
// candidates with the conservative vertex-face CCD (ccd.h). A particle that hits:
//   - is put on the triangle's point at t + h, a small `offset` along the normal on the
//     side it came from (so a particle resting on a cloth rides with it: TOI ~ 0 costs one
//     more contact, never a smaller step);
//   - exchanges momentum with the triangle point (eq. 6.12), whose mass comes from the
//     barycentric weights of the vertex masses (1/m = sum w_i^2 / m_i; pinned vertices
//     and obstacles are immovable), each vertex mass split between the particles that
//     hit it in this step (so k particles landing together on a triangle end as one
//     inelastic collision of all of them would leave them). The normal part keeps `restitution` of
//     the approach speed (1: the elastic collision of eq. 6.12, 0: a liquid parcel that does not
//     bounce); the tangential part is eq. 6.13's friction, as a Coulomb cone: the
//     tangential slip is removed when it needs less than static friction times the normal
//     impulse, else reduced by dynamic friction times it;
//   - on a mapped membrane (mapped_surface.h, mapped_ccd.h; sec. 6.4) a hit in a hole is
//     none, the contact surface is the triangle lifted by the map's height along its normal
//     (the particle is put that much further out), the normal is the map's, and the
//     restitution and the friction cone are scaled by the map's green and blue there;
//   - when several triangles are hit at the same time (a shared edge or vertex, fig. 6.3)
//     the exchange uses their averaged normal and the impulse is shared between them.
// The triangle's share of the impulse goes into per-vertex impulse buffers (barycentric
// weights) that the caller turns into forces over the next coupling step, so any number
// of particles may hit one triangle in one step. A corrected path is checked again (a
// particle pushed out of one triangle into a neighbour), a few passes at most.
//
// Deterministic: particles are resolved independently (in parallel), and the impulses on
// the vertices are added afterwards in particle order, so any thread count gives the same
// bits.
#include <array>
#include <vector>

#include "contact/mapped_surface.h"
#include "core/types.h"
#include "spatial/swept_triangles.h"

namespace tomato::contact {

// One set of triangles particles may hit: a cloth (moving, finite vertex masses) or an
// obstacle (static: x_end == x_start, no masses, no impulses).
struct Membrane {
    const Vec3Array* x_start = nullptr;  // vertices at t
    const Vec3Array* x_end = nullptr;    // vertices at t + h (predicted)
    const std::vector<std::array<Index, 3>>* triangles = nullptr;
    const std::vector<Real>* inverse_masses =
        nullptr;  // per vertex, 0 when pinned; null: immovable
    Real static_friction = 0, dynamic_friction = 0;
    Index first_triangle = 0;       // broad-phase id of triangles->front()
    Vec3Array* impulses = nullptr;  // per vertex, N s added; null when immovable
    // Its surface map (sec. 6.4), or null: holes let particles through, the height lifts
    // the contact surface, the coefficients scale restitution and friction per hit.
    const MappedSurface* surface = nullptr;
};

// One fluid's particles between predict and commit.
struct ParticlePaths {
    const Vec3Array* x_start = nullptr;  // at t
    Vec3Array* x_end = nullptr;          // predicted x(t + h), corrected in place
    Vec3Array* v = nullptr;              // predicted v(t + h), corrected in place
    Real mass = 0;                       // every particle's mass
    Real offset = -1;                    // distance kept from a triangle hit; < 0: the settings'
};

struct ContactSettings {
    Real restitution = 0;  // share of the normal approach speed kept, in [0, 1]
    Real offset = 1e-5;    // m kept between a particle that hit and the triangle
    Real epsilon = 1e-6;   // barycentric enlargement of eq. 6.11 passed to the CCD
    // Hits whose times of impact differ by less than this (in units of the step) are one
    // contact on a shared edge or vertex (fig. 6.3).
    Real same_time = 1e-9;
    int passes = 4;  // checks of a path after it was corrected
};

class ContactSolver {
  public:
    explicit ContactSolver(const ContactSettings& settings = {}) : settings_(settings) {}
    const ContactSettings& settings() const { return settings_; }

    // The membranes of this step (their broad-phase ids must not overlap).
    void setMembranes(std::vector<Membrane> membranes);
    const std::vector<Membrane>& membranes() const { return membranes_; }

    // Resolves every particle of `p` against its candidate triangles `pairs` (global ids;
    // any order) over a step of length h > 0. Returns the contacts resolved (impacts: one
    // per particle and pass that hit). Impulses are added to the membranes' buffers.
    long long resolve(const ParticlePaths& p, const std::vector<spatial::CandidatePair>& pairs,
                      Real h);

    // Paths that still hit something after every pass (left at their start position).
    long long unresolved() const { return unresolved_; }

  private:
    struct Hit {
        int membrane = -1;
        Index triangle = 0;  // local to the membrane
        Real t = 0, u = 1, v = 0, w = 0;
        bool mapped = false;  // on a membrane with a surface map: side and map hold
        Real side = 1;
        MapContact map;
    };
    // One impulse on a triangle point: -J shared by the vertices with weights (u, v, w).
    struct VertexImpulse {
        int membrane;
        Index triangle;
        Real u, v, w;
        Vec3 impulse;
    };
    // Where global triangle id g lives: (membrane, local index), or membrane -1.
    std::pair<int, Index> locate(Index g) const;
    // Earliest hit(s) of the path a -> b among the candidate triangles [begin, end) of
    // `sorted_` not in `skip`; returns the hits at the earliest time.
    void earliestHits(const Vec3& a, const Vec3& b, std::size_t begin, std::size_t end,
                      const std::vector<Hit>& skip, std::vector<Hit>& out) const;
    // Applies one contact to particle (x, v); appends the triangles' impulses.
    void respond(const std::vector<Hit>& hits, const Vec3& a, Vec3& x, Vec3& v, Real mass, Real h,
                 Real offset, std::vector<VertexImpulse>& out) const;

    ContactSettings settings_;
    std::vector<Membrane> membranes_;
    std::vector<std::pair<Index, int>> ranges_;  // (first global id, membrane), sorted
    std::vector<spatial::CandidatePair> sorted_;
    std::vector<std::vector<VertexImpulse>> thread_impulses_;
    std::vector<Index> active_;                 // particles with candidates
    std::vector<std::vector<Hit>> first_hits_;  // per active particle
    std::vector<std::vector<int>> load_;        // per membrane vertex: particles hitting it
    long long unresolved_ = 0;
};

}  // namespace tomato::contact
