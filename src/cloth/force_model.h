#pragma once
// All the forces on one cloth's vertices (thesis 9.2 and sec. 4.4.2.3): springs (eq. 9.7)
// with the chosen damping model (eqs. 9.8-9.10), air friction against a still or moving
// medium, gravity, user drag forces (the studio's vertex picking) and an external
// per-vertex force buffer (contact responses). The force Jacobians used by the implicit
// integrators are assembled by cloth/jacobian_assembly.h from the same terms.
//
// Callers may touch, between steps: externalForces() (cleared by the caller, added every
// evaluation), the drag forces and the gravity. Springs, masses and pins are fixed at
// construction. computeForces is not re-entrant on one object (it uses a scratch buffer).
//
// Determinism: with one OpenMP thread the springs scatter into the vertices; with more,
// per-spring forces are computed in parallel and gathered per vertex in spring order.
// Both add the same terms in the same order, so results are bitwise equal.
#include <vector>

#include "cloth/cloth_settings.h"
#include "cloth/springs.h"

namespace tomato::cloth {

struct DragForce {
    Index vertex = 0;
    Vec3 target = Vec3::Zero();
    Real stiffness = 0;  // N/m: f = k (target - x)
};

class ForceModel {
  public:
    ForceModel(std::vector<Spring> springs, std::vector<Real> masses, std::vector<char> pinned,
               const Material& material);

    Index vertexCount() const { return static_cast<Index>(masses_.size()); }
    const std::vector<Spring>& springs() const { return springs_; }
    const std::vector<Real>& masses() const { return masses_; }
    const std::vector<Real>& inverseMasses() const { return inv_masses_; }  // 0 when pinned
    bool isPinned(Index i) const { return pinned_[i] != 0; }
    const std::vector<char>& pinnedMask() const { return pinned_; }
    const Material& material() const { return material_; }

    void setGravity(const Vec3& g) { gravity_ = g; }
    const Vec3& gravity() const { return gravity_; }
    // The mutable accessor marks the buffer as in use (sticky): until then it is known to
    // be all zero and the force passes and Cloth::step's check skip reading it.
    Vec3Array& externalForces() { return external_used_ = true, external_; }
    const Vec3Array& externalForces() const { return external_; }
    bool externalForcesUsed() const { return external_used_; }
    void setDragForce(Index vertex, const Vec3& target, Real stiffness);
    void clearDrag() { drags_.clear(); }
    const std::vector<DragForce>& drags() const { return drags_; }

    // Total force on every vertex (pinned ones included; integrators ignore them).
    void computeForces(const Vec3Array& x, const Vec3Array& v, Vec3Array& f) const;
    // Only the internal spring + spring-damping forces (they sum to zero).
    void computeInternalForces(const Vec3Array& x, const Vec3Array& v, Vec3Array& f) const;
    // a = M^-1 f, zero for pinned vertices.
    void computeAccelerations(const Vec3Array& x, const Vec3Array& v, Vec3Array& a) const;

    Real kineticEnergy(const Vec3Array& v) const;
    Real springEnergy(const Vec3Array& x) const;
    Real gravityEnergy(const Vec3Array& x) const;  // -sum m g.x
    Real dragEnergy(const Vec3Array& x) const;

    // Spring energy recorded as a by-product of a force pass (the one-thread projected
    // pass computes every length anyway): armSpringEnergyRecord() makes the next pass
    // record it; recordedSpringEnergy tells whether that pass ran on the array `x`
    // (same buffer) and gives the energy. Cloth::step uses it for its energy check.
    void armSpringEnergyRecord() const { record_armed_ = true, recorded_x_ = nullptr; }
    bool recordedSpringEnergy(const Vec3* x, Real& energy) const {
        energy = recorded_energy_;
        return recorded_x_ != nullptr && recorded_x_ == x;
    }
    // sum over free vertices of |m_i g + w|^2 / m_i (g: the current gravity), from sums
    // of m, 1 and 1/m kept since construction: O(1).
    Real appliedForceSquaredPerMass(const Vec3& w) const {
        return gravity_.squaredNorm() * free_mass_ + 2 * gravity_.dot(w) * free_count_ +
               w.squaredNorm() * free_inv_mass_;
    }
    // Sum of the stiffnesses of the springs at vertex i (bounds the energy change).
    Real incidentStiffness(Index i) const { return incident_stiffness_[i]; }

    // Springs incident to each vertex, in increasing spring order: entry e of vertex i
    // (incidentBegin(i) <= e < incidentBegin(i+1)) is 2*s + (i is the spring's j end).
    Index incidentBegin(Index i) const { return incident_offsets_[i]; }
    Index incidentEntry(Index e) const { return incident_[e]; }

  private:
    void accumulate(const Vec3Array& x, const Vec3Array& v, Vec3Array& f, bool vertex_terms) const;
    // One-thread spring pass for the projected model (the hot loop of every explicit step).
    // scatterProjectedFast returns false when a spring had collapsed (f is then garbage).
    bool scatterProjectedFast(const Vec3Array& x, const Vec3Array& v, Vec3Array& f) const;
    void scatterProjected(const Vec3Array& x, const Vec3Array& v, Vec3Array& f) const;

    // Springs as the hot loops read them: 24 bytes, no kind.
    struct PackedSpring {
        Index i, j;
        Real stiffness, rest;
    };

    std::vector<Spring> springs_;
    std::vector<Real> masses_, inv_masses_;
    std::vector<char> pinned_;
    Material material_;
    Vec3 gravity_ = Vec3::Zero();
    Vec3Array external_;
    bool external_used_ = false;
    std::vector<DragForce> drags_;
    std::vector<Index> incident_offsets_, incident_;
    std::vector<PackedSpring> packed_;
    std::vector<Real> incident_stiffness_;
    Real free_mass_ = 0, free_count_ = 0, free_inv_mass_ = 0;  // over vertices not pinned
    mutable bool record_armed_ = false;
    mutable const Vec3* recorded_x_ = nullptr;
    mutable Real recorded_energy_ = 0;
    mutable Vec3Array spring_force_;  // scratch for the parallel gather
};

}  // namespace tomato::cloth
