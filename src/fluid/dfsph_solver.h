#pragma once
// Divergence-free SPH (Bender & Koschier 2015), an incompressible solver for thesis
// 9.1's fluid: each step makes the velocity field divergence-free, adds the
// non-pressure accelerations, then iterates the constant-density solver until the mean
// predicted compression is under density_tolerance. Cubic-spline kernel for density
// and gradient, so the solver's linearisation is exact. Boundaries enter through the
// per-particle sum of psi grad W (Akinci 2012), from samples and walls alike.
// Reported pressure p_i = rho_i * sum of the stiffness terms kappa_i over the step's
// iterations (the DFSPH pressure).
#include "fluid/fluid_solver.h"
#include "fluid/kernels.h"

namespace tomato::fluid {

class DfsphSolver final : public FluidSolver {
public:
    explicit DfsphSolver(const FluidSettings& s);
    void setup(const WallSet& walls, Real spacing) override;
    Real particleMass(Real spacing) const override;
    void boundaryPsi(BoundarySamples& samples, const spatial::NeighbourLists& nl) const override;
    StepResult step(const StepContext& c) override;
    Real cflDt(const FluidParticles& p, Real cfl, const Vec3& gravity) const override;
    void resize(Index n) override;
    void permute(const std::vector<Index>& order) override;

private:
    // One Jacobi sweep of either solver: source_i from velocities, kappa_i, velocity
    // update. Returns the mean of the (clamped) source over particles.
    template <bool Density>
    Real iterate(const StepContext& c);
    void applyKappa(const StepContext& c, const std::vector<Real>& kappa, Real dt);

    FluidSettings s_;
    CubicSplineKernel W_;
    WallField walls_;
    std::vector<Real> alpha_, kappa_, kappa_v_, kappa_sum_, kappa_v_sum_, error_;
    Vec3Array boundary_grad_, acc_;
};

}  // namespace tomato::fluid
