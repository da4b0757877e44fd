#pragma once
// Implicit integrators: backward Euler with the Baraff-Witkin linearisation (thesis
// eqs. 4.10, 4.11) and BDF2 (Choi-Ko). Use makeIntegrator (integrator.h); declared here
// for tests and benchmarks, which pick the linear solver and its ordering directly.
//
// Backward Euler, one Newton step of eq. 4.10 (Baraff-Witkin):
//   (M - h df/dv - h^2 df/dx) dv = h (f0 + h df/dx v0),  v1 = v0 + dv,  x1 = x0 + h v1.
// BDF2 (Choi-Ko), with h' = 2h/3:
//   x1 = (4 x0 - x_-1)/3 + h' v1,   v1 = (4 v0 - v_-1)/3 + h' M^-1 f(x1, v1)
// linearised the same way:
//   (M - h' df/dv - h'^2 df/dx) dv = M (v0 - v_-1)/3 + h' f0 + h' df/dx ((x0 - x_-1)/3 + h' v0).
// Its first step (no history, or dt changed) is a backward-Euler step.
// The system uses the definite Jacobian (jacobian_assembly.h) so A is symmetric positive
// definite for CG and Cholesky.
#include <memory>

#include "cloth/integrator.h"
#include "cloth/linear_solver.h"

namespace tomato::cloth {

std::unique_ptr<Integrator> makeImplicitIntegrator(IntegratorKind kind, const ForceModel& forces,
                                                   std::unique_ptr<LinearSolver> solver);

}  // namespace tomato::cloth
