#pragma once
// Time integrators of the cloth (thesis ch. 2 and 4) behind one interface, chosen by
// IntegratorKind (cloth_settings.h):
//   explicit: forward Euler (eq. 4.9), symplectic (forward-backward) Euler, velocity
//             Verlet, RK4 (eq. 2.11); each optionally followed by the velocity filter
//             (sec. 4.4.2) when IntegratorSettings::filter > 0;
//   implicit: backward Euler with the Baraff-Witkin linearisation (eqs. 4.10, 4.11) and
//             BDF2 (Choi-Ko), solved by CG or CHOLMOD (cloth/linear_solver.h).
// Pinned vertices keep v = 0 and their position: explicit methods through a zero inverse
// mass, implicit ones by constraint filtering of the linear system.
//
// An integrator is bound to the ForceModel it was made for (it keeps a workspace sized
// and patterned for it); step() must be called with that model.
#include <memory>

#include "cloth/cloth_settings.h"
#include "cloth/cloth_state.h"
#include "cloth/force_model.h"
#include "core/binary_stream.h"

namespace tomato::cloth {

// Per-vertex sums that Cloth::step's instability check needs (cloth.cpp), gathered by an
// integrator's own last vertex loop so that the check costs no pass over the vertices of
// its own. F_i = m_i g + external_i + air_friction wind (the applied forces).
struct StepSums {
    Real finite = 0;             // non-finite if any component of x1 or v1 is (a sum of them)
    Real work = 0;               // sum F_i . (x1_i - x0_i)
    Real kinetic0 = 0;           // sum m_i |v0_i|^2 (twice the kinetic energy before)
    Real kinetic1 = 0;           // sum m_i |v1_i|^2 (after)
    Real force_sq_per_mass = 0;  // sum |F_i|^2 / m_i over free vertices
    Real moved = 0;              // sum K_i |x1_i - x0_i|^2, K_i = ForceModel::incidentStiffness
};

class Integrator {
  public:
    virtual ~Integrator() = default;
    virtual void step(ClothState& state, const ForceModel& forces, Real dt) = 0;
    // Double-buffered step: writes the new x and v into out (warm buffers of the same
    // size; `in` is not modified, its history fields are not touched) and fills `sums`.
    // Bitwise the same x and v as step(). Returns false, doing nothing, where the
    // integrator has no such path (the caller then copies and calls step()).
    virtual bool stepInto(const ClothState& /*in*/, ClothState& /*out*/,
                          const ForceModel& /*forces*/, Real /*dt*/, StepSums& /*sums*/) {
        return false;
    }
    virtual IntegratorKind kind() const = 0;
    // Statistics of the last step's linear solve (implicit methods; 0 otherwise), and
    // whether it succeeded (false: matrix not positive definite or the solve failed).
    virtual int lastIterations() const { return 0; }
    virtual bool lastSolveSucceeded() const { return true; }
    // What the integrator carries from one step to the next beyond ClothState (the
    // filter's measured modes, a warm start), for checkpoints (scene/checkpoint.h): a run
    // resumed from them takes bitwise the same steps. Stateless integrators write nothing.
    virtual void saveState(BinaryWriter& /*out*/) const {}
    virtual void loadState(BinaryReader& /*in*/) {}
};

std::unique_ptr<Integrator> makeIntegrator(const IntegratorSettings& settings,
                                           const ForceModel& forces);

}  // namespace tomato::cloth
