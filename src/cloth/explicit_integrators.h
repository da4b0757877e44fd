#pragma once
// The explicit integrators (thesis eq. 4.9, symplectic Euler, velocity Verlet, RK4
// eq. 2.11). Use makeIntegrator (integrator.h); declared here for tests and benchmarks.
#include <memory>

#include "cloth/integrator.h"
#include "cloth/velocity_filter.h"

namespace tomato::cloth {

std::unique_ptr<Integrator> makeExplicitIntegrator(IntegratorKind kind, const ForceModel& forces, Real filter_lambda,
                                                   FilterNeighbours neighbours = FilterNeighbours::AllSprings);

}  // namespace tomato::cloth
