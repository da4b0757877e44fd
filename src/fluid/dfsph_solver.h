#pragma once
// Divergence-free SPH (Bender & Koschier 2015), an incompressible solver for thesis
// 9.1's fluid: each step makes the velocity field divergence-free, adds the
// non-pressure accelerations, then iterates the constant-density solver until the mean
// predicted compression is under density_tolerance. Cubic-spline kernel for density
// and gradient, so the solver's linearisation is exact. Boundaries enter through the
// per-particle sum of psi grad W (Akinci 2012), from samples and walls alike.
// Reported pressure p_i = rho_i * sum of the stiffness terms kappa_i over the step's
// iterations (the DFSPH pressure; Fluid averages it over a frame's sub-steps).
// Robustness: the density solve is warm-started only where the particle is
// compressed now, and deficient (splash) particles get no divergence solve. Warm start:
// 0.7 of last step's stiffness smoothed over the neighbours (at 0.85 water at rest
// keeps ringing); the divergence solve starts from zero; see step() and warmStart().
// Speed: the pair gradients m_j grad W_ij are computed once per step, in float, in one
// 16-byte record per neighbour-list entry together with the neighbour's index
// (boundary entries point at the particle itself with a zero gradient, so the Jacobi
// sweeps run without branches), and each sweep is two gathers: the density change
// from velocities, then the velocity update from kappa / rho (float), written in
// place. The density pass computes the kernels in float; the non-pressure pass also
// applies the density solve's warm start. These three loops run eight pairs per
// instruction where the processor has AVX-512 (dfsph_pair_loops.h).
#include "fluid/dfsph_pair_loops.h"
#include "fluid/fluid_solver.h"
#include "fluid/kernels.h"

namespace tomato::fluid {

class DfsphSolver final : public FluidSolver {
  public:
    // loops: the pair loops' version (tests compare them; by default the fastest).
    explicit DfsphSolver(const FluidSettings& s,
                         const DfsphPairLoops& loops = bestDfsphPairLoops());
    void setup(const WallSet& walls, Real spacing) override;
    Real particleMass(Real spacing) const override;
    void boundaryPsi(BoundarySamples& samples, const spatial::NeighbourLists& nl) const override;
    StepResult step(const StepContext& c) override;
    bool takesSampleLists() const override { return true; }
    Real cflDt(const FluidParticles& p, Real cfl, const Vec3& gravity) const override;
    void resize(Index n) override;
    void permute(const std::vector<Index>& order) override;
    void saveState(BinaryWriter& out) const override;
    void loadState(BinaryReader& in, Index n) override;

  private:
    // One Jacobi sweep of either solver: source_i from velocities, kappa_i, velocity
    // update. Returns the mean of the (clamped) source over particles.
    template <bool Density>
    Real iterate(const StepContext& c);
    // The density solve's warm start from last step's stiffness (see the .cpp for why
    // it is masked and smoothed): sets kappa_sum_ and kr_; false if all are zero.
    // drho_ holds D rho_i / Dt from the divergence solve's last sweep.
    bool warmStart(const StepContext& c);
    // D rho_i / Dt from the current velocities (fluid pairs, walls, moving samples).
    Real densityRate(const StepContext& c, Index i) const;
    // The moving boundary samples' part of it: - sum_b psi_b v_b . grad W_ib.
    Real movingSampleRate(const StepContext& c, Index i) const;
    // The step's pressure impulse on each sample of c.impulses (fluid_solver.h).
    void sampleImpulses(const StepContext& c) const;
    // v_i -= dt sum_j (kr_i + kr_j) m_j grad W_ij (+ boundary), kr_ = kappa / rho.
    void applyKr(const StepContext& c, Real dt);

    using Pair = DfsphPair;

    FluidSettings s_;
    CubicSplineKernel W_;
    DfsphPairLoops loops_;
    WallField walls_;
    std::vector<Real> alpha_, alpha_div_, inv_rho_, kappa_sum_, kappa_v_sum_, error_, drho_;
    std::vector<Real> moving_rate_;  // the moving samples' part of D rho_i / Dt this step
    std::vector<float> kr_;  // kappa_i / rho_i of the current sweep (float: half the gather)
    Real worst_error_ = 0;   // worst particle of the last sweep (predicted compression / rho0)
    // Last step's summed stiffness of the density solve, and smoothed (_s).
    std::vector<Real> warm_, warm_s_;
    Vec3Array boundary_grad_, acc_;
    std::vector<Pair> pair_;     // aligned with nl.indices
    std::vector<float> pair_w_;  // m_j W_ij (XSPH weights), aligned likewise
    bool moving_samples_ = false;
};

}  // namespace tomato::fluid
