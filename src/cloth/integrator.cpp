#include "cloth/integrator.h"

#include "cloth/explicit_integrators.h"
#include "cloth/implicit_integrators.h"

namespace tomato::cloth {

std::unique_ptr<Integrator> makeIntegrator(const IntegratorSettings& settings,
                                           const ForceModel& forces) {
    if (isImplicit(settings.kind))
        return makeImplicitIntegrator(settings.kind, forces, makeLinearSolver(settings, forces));
    return makeExplicitIntegrator(settings.kind, forces, settings.filter,
                                  FilterNeighbours::AllSprings, settings.filter_form);
}

}  // namespace tomato::cloth
