#pragma once
// Cloth against cloth and against itself (thesis sec. 5.3.3.2 and 6.2; the response of
// Bridson, Fedkiw and Anderson 2002, the fail-safe of Harmon et al. 2008): over one step
// each vertex moves linearly from its start position to its predicted one; vertex–
// triangle (contact/ccd.h) and edge–edge (contact/edge_edge_ccd.h) CCD find where the
// paths meet, and the paths are corrected until none does, so that a cloth that starts
// the step without intersection ends it without.
//
// One step (solve), on the displacements dx = predicted - start:
//  1. candidates: the vertex–triangle and edge–edge pairs of elements closer than a
//     margin M (0.4 of the mean edge, at least two thicknesses) plus the thickness (overlapping
//     boxes, spatial/box_pairs.h, then the exact distance), kept from step to step while no vertex
//     has drifted more than M / 2 from where it was when they were found (a common translation of
//     everything does not count): two elements farther apart than M then cannot have met. Adjacent
//     elements (a vertex of the triangle, edges sharing a vertex) are never candidates; pairs of
//     one cloth only when its self-contact is on;
//  2. thickness (Bridson's repulsion): a pair closer than the thickness at the start has
//     its relative normal displacement raised so that it ends the step a thickness apart;
//  3. collisions, a few passes: every candidate's path is tested by CCD; each hit gets an
//     inelastic impulse along the normal at the time of contact, so that the pair ends
//     the step half a thickness apart, with Coulomb friction from the cloths' dynamic
//     friction; impulses are mass-weighted and act on both sides (momentum is kept);
//  4. fail-safe, when hits remain: rigid impact zones. The vertices of every unresolved
//     pair are merged into zones (union-find); each zone moves as one rigid body (its
//     linear and angular momentum kept), which no pair inside it can cross: the zone's
//     motion is an invertible affine map of its start. CCD is run again and zones merge
//     until no hit is left between two different zones.
// Every pass is deterministic (candidates in sorted order, hits applied in that order),
// so the result does not depend on the number of threads that run the CCD.
#include <array>
#include <vector>

#include "contact/ccd.h"
#include "contact/edge_edge_ccd.h"
#include "core/types.h"

namespace tomato::contact {

// One cloth as the solver sees it: its triangles and vertex inverse masses (0: pinned,
// never moved), its thickness (m) and dynamic friction, and whether it collides with
// itself. The solver keeps references: they must outlive it.
struct CollidingCloth {
    const std::vector<std::array<Index, 3>>* triangles = nullptr;
    const std::vector<Real>* inverse_masses = nullptr;
    Real thickness = 0.001;
    Real friction = 0;
    bool self_contact = false;
};

struct ClothCollisionSettings {
    int impulse_passes = 4;  // collision passes before the fail-safe
    CcdSettings ccd;
};

// What one step did.
struct ClothCollisionStats {
    long long candidates = 0;  // vertex–triangle + edge–edge pairs tested
    long long contacts = 0;    // impulses applied (thickness and collision)
    long long unresolved = 0;  // hits left to the fail-safe
    int zones = 0;             // impact zones made (0: no fail-safe)
    bool rebuilt = false;      // the candidate list was rebuilt
};

class ClothCollisions {
  public:
    ClothCollisions(std::vector<CollidingCloth> cloths, const ClothCollisionSettings& settings);

    // One step of length h. start[k] and predicted[k]: cloth k's vertices at the start
    // and end of the step; on return predicted[k] holds the corrected end positions and
    // velocity_change[k] what to add to the predicted velocities (both untouched for
    // pinned vertices). contacts_per_cloth[k] is raised by the contacts cloth k took part in.
    ClothCollisionStats solve(const std::vector<const Vec3Array*>& start,
                              const std::vector<Vec3Array*>& predicted, Real h,
                              std::vector<Vec3Array>& velocity_change,
                              std::vector<long long>& contacts_per_cloth);

  private:
    struct VertexFace {
        Index vertex, triangle;
    };
    struct EdgePair {
        Index first, second;
    };
    void buildTopology();
    // Rebuilds the candidates when a vertex has drifted beyond the budget since they
    // were found (start or current end position).
    void ensureCandidates();
    Real drift() const;
    void buildCandidates();
    // Thickness pass over the candidates at the start positions.
    void repulse();
    // One CCD pass: marks hits; returns their count.
    long long detect();
    // Applies the impulses of the marked hits, in candidate order.
    void respond();
    // The fail-safe; returns the zones made.
    int impactZones();
    // Changes the relative displacement sum_k alpha_k dx_k of up to four vertices by
    // `delta` with one mass-weighted impulse; false when every vertex is pinned.
    bool applyImpulse(const Index* v, const Real* alpha, int n, const Vec3& delta);
    // Inelastic normal response with friction on relative displacement `rel` along n,
    // raising the normal part to at least `target`. True when an impulse was applied.
    bool respondAlong(const Index* v, const Real* alpha, int n, const Vec3& normal, Real target,
                      Real friction);
    void countContact(const Index* v, int n);
    Vec3 startOf(Index i) const { return x0_[std::size_t(i)]; }
    Vec3 endOf(Index i) const { return x0_[std::size_t(i)] + dx_[std::size_t(i)]; }
    Real thicknessOf(Index vertex_a, Index vertex_b) const;
    Real frictionOf(Index vertex_a, Index vertex_b) const;

    std::vector<CollidingCloth> cloths_;
    ClothCollisionSettings settings_;
    // Global numbering: cloth k's vertex i is first_vertex_[k] + i.
    std::vector<Index> first_vertex_, cloth_of_vertex_;
    std::vector<std::array<Index, 3>> triangles_;  // global vertex ids
    std::vector<Index> cloth_of_triangle_;
    std::vector<std::array<Index, 2>> edges_;  // global vertex ids, each edge once
    std::vector<Real> inverse_mass_;
    Real margin_ = 0, max_thickness_ = 0;
    // This step.
    Vec3Array x0_, dx_, dx_predicted_;
    std::vector<long long>* contacts_ = nullptr;
    long long step_contacts_ = 0;
    // The candidates and the positions they were found at.
    std::vector<VertexFace> vf_;
    std::vector<EdgePair> ee_;
    Vec3Array x_built_;
    Vec3 mean_built_ = Vec3::Zero();
    Real budget_ = 0;  // the drift the candidates allow
    Real reach_ = 0;   // the distance they were found within
    bool built_ = false;
    long long builds_ = 0;
    // Per candidate: the hit of the last CCD pass (t < 0: none).
    std::vector<VertexFaceHit> vf_hit_;
    std::vector<EdgeEdgeHit> ee_hit_;
};

}  // namespace tomato::contact
