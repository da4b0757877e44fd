#pragma once
// The interface every SPH pressure solver implements (thesis 9.1): one time step over
// the particles, given full neighbour lists over [fluid particles | boundary samples]
// (an index j >= n names boundary sample j - n). Solvers gather per particle and never
// scatter, so one and two threads give the same result.
#include <functional>
#include <memory>

#include "core/binary_stream.h"
#include "fluid/fluid_particles.h"
#include "fluid/fluid_settings.h"
#include "fluid/walls.h"
#include "spatial/neighbour_lists.h"

namespace tomato::fluid {

struct StepContext {
    FluidParticles& p;
    const spatial::NeighbourLists& nl;
    const BoundarySamples& boundary;
    Real dt;
    Vec3 gravity;
    // When set: the impulse (N s) the particles' pressure gives each boundary sample
    // from index impulse_first on over the step, the reaction to the boundary term the
    // particles received (Akinci 2012 eq. 10), added into (*impulses)[b - impulse_first]
    // in particle order (sized and zeroed by the caller). Moving membranes need it.
    Vec3Array* impulses = nullptr;
    Index impulse_first = 0;
    // When set (solvers whose takesSampleLists() is true): row i lists the boundary
    // samples within the radius of particle i (indices into boundary), and nl holds the
    // fluid particles alone. Null: the samples are nl's entries j >= n.
    const spatial::NeighbourLists* samples = nullptr;
};

// Calls f(b) for each boundary sample b within the radius of particle i, in list order.
template <class F>
void forEachSampleOf(const StepContext& c, Index i, F&& f) {
    if (c.samples) {
        for (Index e = c.samples->begin(i); e < c.samples->end(i); ++e) f(c.samples->indices[e]);
        return;
    }
    const Index n = c.p.size();
    for (Index e = c.nl.begin(i); e < c.nl.end(i); ++e)
        if (c.nl.indices[e] >= n) f(c.nl.indices[e] - n);
}

struct StepResult {
    Real max_density_error = 0;   // max_i max(rho_i - rho0, 0) / rho0
    Real mean_density_error = 0;  // mean of the same
    int iterations = 0;           // pressure-solver iterations (0 for explicit solvers)
    int capped = 0;               // solves (of 2 per DFSPH step) that hit max_iterations
};

class FluidSolver {
  public:
    virtual ~FluidSolver() = default;
    // Called once the walls and particle spacing are known, before any step.
    virtual void setup(const WallSet& walls, Real spacing) = 0;
    // Mass of one particle of a lattice at this spacing, so that an interior particle
    // of a block emitter starts exactly at the rest density.
    virtual Real particleMass(Real spacing) const = 0;
    // psi of boundary samples (Akinci 2012 eq. 4): rho0 / sum_k W(x_b - x_k).
    virtual void boundaryPsi(BoundarySamples& samples, const spatial::NeighbourLists& nl) const = 0;
    virtual StepResult step(const StepContext& c) = 0;
    // True if step() reads the boundary samples from StepContext::samples when given
    // (nl then holds no sample): their zero entries stay out of the pair loops.
    virtual bool takesSampleLists() const { return false; }
    // Largest step allowed by the CFL condition with factor cfl.
    virtual Real cflDt(const FluidParticles& p, Real cfl, const Vec3& gravity) const = 0;
    // Particle count changed (emission) or order changed: resize / permute own state.
    virtual void resize(Index n) { (void)n; }
    virtual void permute(const std::vector<Index>& order) { (void)order; }
    // What the solver carries from one step to the next (DFSPH's warm start), for
    // checkpoints: a resumed run takes bitwise the same steps. Stateless solvers write
    // nothing; loadState throws CorruptData when the data does not fit n particles.
    virtual void saveState(BinaryWriter& /*out*/) const {}
    virtual void loadState(BinaryReader& /*in*/, Index /*n*/) {}
};

// Throws InputError for pair loops (settings.pair_loops) this processor does not run.
std::unique_ptr<FluidSolver> makeSolver(const FluidSettings& settings);
// The name of the pair loops makeSolver picks ("none": a solver without them).
const char* pairLoopsName(const FluidSettings& settings);

// Helpers shared by the solvers.
Real latticeKernelSum(Real h, Real spacing, const std::function<Real(Real)>& W);
Real maxSpeed(const FluidParticles& p);

}  // namespace tomato::fluid
