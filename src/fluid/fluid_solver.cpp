#include "fluid/fluid_solver.h"

#include <cmath>
#include <iterator>
#include <sstream>

#include "core/error.h"
#include "fluid/clavet_solver.h"
#include "fluid/dfsph_solver.h"
#include "fluid/sph_solver.h"

namespace tomato::fluid {

namespace {
// The pair loops named by s.pair_loops among those this processor runs.
template <class Loops>
Loops pickLoops(const FluidSettings& s, const std::vector<Loops>& all) {
    if (s.pair_loops.empty()) return all.back();
    std::string names;
    for (const Loops& l : all) {
        if (s.pair_loops == l.name) return l;
        names += std::string(names.empty() ? "" : ", ") + l.name;
    }
    throw InputError("fluid '" + s.name + "': pair loops '" + s.pair_loops +
                     "' are not available on this processor; use one of: " + names);
}
}  // namespace

const char* pairLoopsName(const FluidSettings& s) {
    switch (s.solver) {
        case SolverKind::SPH:
            return pickLoops(s, sphPairLoops()).name;
        case SolverKind::DFSPH:
            return pickLoops(s, dfsphPairLoops()).name;
        default:
            return "none";
    }
}

std::unique_ptr<FluidSolver> makeSolver(const FluidSettings& s) {
    switch (s.solver) {
        case SolverKind::SPH:
            return std::make_unique<SphSolver>(s, pickLoops(s, sphPairLoops()));
        case SolverKind::Clavet:
            return std::make_unique<ClavetSolver>(s);
        case SolverKind::DFSPH:
            return std::make_unique<DfsphSolver>(s, pickLoops(s, dfsphPairLoops()));
    }
    throw InputError("fluid '" + s.name + "': unknown solver; use " + solverNames());
}

Real latticeKernelSum(Real h, Real spacing, const std::function<Real(Real)>& W) {
    const int m = int(std::ceil(h / spacing));
    Real sum = 0;
    for (int k = -m; k <= m; ++k)
        for (int j = -m; j <= m; ++j)
            for (int i = -m; i <= m; ++i)
                sum += W(spacing * std::sqrt(Real(i * i + j * j + k * k)));
    return sum;
}

Real maxSpeed(const FluidParticles& p) {
    Real v2 = 0;
    for (const Vec3& v : p.v) v2 = std::max(v2, v.squaredNorm());
    return std::sqrt(v2);
}

}  // namespace tomato::fluid
