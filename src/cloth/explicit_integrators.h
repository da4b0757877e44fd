#pragma once
// The explicit integrators (thesis eq. 4.9, symplectic Euler, velocity Verlet, RK4
// eq. 2.11). Use makeIntegrator (integrator.h); declared here for tests and benchmarks.
#include <memory>

#include "cloth/integrator.h"
#include "cloth/velocity_filter.h"

namespace tomato::cloth {

// `form` (cloth_settings.h): Thesis applies Algorithm 1 at full strength every step (the
// default here, what tests and benchmarks of the filter itself measure); Consistent sets
// its strength from dt (filter_schedule.h), what a scene's `filter L` gets.
std::unique_ptr<Integrator> makeExplicitIntegrator(
    IntegratorKind kind, const ForceModel& forces, Real filter_lambda,
    FilterNeighbours neighbours = FilterNeighbours::AllSprings,
    FilterForm form = FilterForm::Thesis);

}  // namespace tomato::cloth
