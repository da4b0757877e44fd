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

namespace tomato::cloth {

class Integrator {
public:
    virtual ~Integrator() = default;
    virtual void step(ClothState& state, const ForceModel& forces, Real dt) = 0;
    virtual IntegratorKind kind() const = 0;
    // Statistics of the last step's linear solve (implicit methods; 0 otherwise), and
    // whether it succeeded (false: matrix not positive definite or the solve failed).
    virtual int lastIterations() const { return 0; }
    virtual bool lastSolveSucceeded() const { return true; }
};

std::unique_ptr<Integrator> makeIntegrator(const IntegratorSettings& settings, const ForceModel& forces);

}  // namespace tomato::cloth
