#pragma once
// The run-time cloth the World steps (thesis ch. 4 and 9.2): a mass-spring membrane built
// from a ClothMesh and a Material, advanced by the integrator of its IntegratorSettings
// (+ the velocity filter), with instability detection.
//
// What a caller may touch at run time: externalForces() (cleared by the caller, added to
// every step: contact responses, picking), the drag forces, the settings (a new
// integrator is made; BDF2 restarts from a backward-Euler step) and the state through
// saveState/restoreState. Positions and velocities are read-only outside.
#include <memory>
#include <vector>

#include "cloth/cloth_mesh.h"
#include "cloth/cloth_settings.h"
#include "cloth/cloth_state.h"
#include "cloth/force_model.h"
#include "cloth/integrator.h"
#include "core/binary_stream.h"

namespace tomato::cloth {

class Cloth {
  public:
    // Throws InputError for a bad mesh, material, settings or pinned index.
    Cloth(ClothMesh mesh, const Material& material, std::vector<Index> pinned,
          const IntegratorSettings& settings);
    ~Cloth();
    Cloth(Cloth&&) noexcept;
    Cloth& operator=(Cloth&&) noexcept;

    // One step of the integrator (+ filter if settings.filter > 0) under gravity and the
    // external force buffer. Returns false, and leaves the state as it was before the
    // step, when the step produced a non-finite value, the linear solve failed, or the
    // energy grew more than 10x without external work (see cloth.cpp for the measure).
    bool step(Real dt, const Vec3& gravity);

    const Vec3Array& positions() const { return state_.x; }
    const Vec3Array& velocities() const { return state_.v; }
    const std::vector<std::array<Index, 3>>& triangles() const { return mesh_.triangles; }
    const ClothMesh& mesh() const { return mesh_; }
    Index vertexCount() const { return static_cast<Index>(state_.x.size()); }
    const std::vector<Index>& pinned() const { return pinned_; }
    const Material& material() const { return forces_->material(); }
    const ForceModel& forceModel() const { return *forces_; }
    const std::vector<Spring>& springs() const { return forces_->springs(); }

    Vec3Array& externalForces() { return forces_->externalForces(); }
    void setDragForce(Index vertex, const Vec3& target, Real stiffness) {
        forces_->setDragForce(vertex, target, stiffness);
    }
    void clearDrag() { forces_->clearDrag(); }

    // Contact response (thesis ch. 6): after a step, replaces the predicted position and
    // velocity of vertex i. Pinned vertices are never corrected (the call is ignored).
    void correctVertex(Index i, const Vec3& x, const Vec3& v);

    Real kineticEnergy() const;
    Real potentialEnergy(const Vec3& gravity) const;  // springs + gravity (-sum m g.x)
    Real maxStrain() const;                           // max |l - L| / L over springs with L > 0
    // Step doubling: RMS over vertices of |one dt step - two dt/2 steps|; the state is not
    // modified. Returns +infinity when either run fails.
    Real errorEstimate(Real dt, const Vec3& gravity) const;

    const IntegratorSettings& settings() const { return settings_; }
    void setSettings(const IntegratorSettings& settings);
    // The largest stable dt of the current integrator and filter predicted from the
    // linearised step map (stability.h: predictMaxDt) at the state of the first call;
    // +infinity for implicit integrators. Computed on demand (a few hundred steps' worth of
    // work), never by step(); cached until setSettings.
    Real predictedMaxDt() const;
    // Eq. 4.18 (the RK4 bound) from k0, filtered k0 with the filter (Algorithm 2): the
    // bound of the undamped oscillation, blind to the damping and to forward Euler's own
    // growth. Cached until the filter changes.
    Real undampedBound() const;
    Real k0() const;  // unfiltered largest eigenvalue of M^-1 K (cached)
    int lastSolverIterations() const { return integrator_->lastIterations(); }

    struct State {
        Vec3Array x, v;
        Vec3Array x_prev, v_prev;  // BDF2 history
        bool has_history = false;
    };
    State saveState() const;
    void restoreState(const State& s);

    // Everything a later step depends on, bit for bit (scene/checkpoint.h): the state and
    // its history, the settings (a policy may have switched the integrator), the energy
    // balance of the instability check, the integrator's own state and the external
    // force buffer. loadCheckpoint throws CorruptData when the data does not fit this cloth.
    void saveCheckpoint(BinaryWriter& out) const;
    void loadCheckpoint(BinaryReader& in);

  private:
    Real freeEnergy() const;  // kinetic + springs + drag (no gravity)
    // The instability check of step() on the step x0 -> (x1, v1): true to accept; on
    // acceptance it advances the cumulative energy balance.
    bool acceptStep(const Vec3Array& x0, const Vec3Array& x1, const Vec3Array& v1, Real dt, Real e0,
                    Real spring0, const StepSums& sums);

    ClothMesh mesh_;
    std::vector<Index> pinned_;
    IntegratorSettings settings_;
    std::unique_ptr<ForceModel> forces_;  // stable address: integrators keep a reference
    std::unique_ptr<Integrator> integrator_;
    ClothState state_, backup_;  // backup_: the new state of a double-buffered step
    mutable std::unique_ptr<Integrator> estimator_;  // separate workspace for errorEstimate
    mutable ClothState estimate_one_, estimate_two_;
    mutable Real k0_ = -1, k0_filtered_ = -1, k0_filter_lambda_ = -1, filter_factor_ = 1;
    mutable Real predicted_dt_ = -1;  // < 0: not computed for the current settings
    // Cumulative energy balance of Cloth::step: free energy of the reference state (< 0:
    // the next step's start), work and absolute work put in since. Reset by
    // restoreState and setSettings.
    Real energy_ref_ = -1, work_since_ref_ = 0, abs_work_since_ref_ = 0;
    void resetEnergyReference();
};

}  // namespace tomato::cloth
