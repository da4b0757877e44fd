#pragma once
// Weakly compressible SPH after Müller et al. 2003 (thesis 9.1, eqs. 9.4-9.6): density
// by the poly6 kernel (eq. 9.6), pressure from the state equation p = k (rho - rho0)
// (clamped at 0 against tensile clumping), pressure force with the spiky gradient in
// the symmetric form of eq. 9.5 (so pairs exchange equal and opposite momentum),
// viscosity with the viscosity kernel's Laplacian, surface tension, optional XSPH,
// symplectic Euler. Surface tension is Akinci et al. 2013's cohesion + curvature pair
// force (equal and opposite, so momentum is kept); the colour-field force of Müller
// 2003 was tried first and ejects particles that drift beyond 0.65 h of the surface
// (its poly6 Laplacian changes sign there), so a free drop evaporated.
#include "fluid/fluid_solver.h"
#include "fluid/kernels.h"
#include "fluid/sph_pair_loops.h"

namespace tomato::fluid {

class SphSolver final : public FluidSolver {
  public:
    // loops: the pair loops' version (tests compare them; by default the fastest).
    explicit SphSolver(const FluidSettings& s, const SphPairLoops& loops = bestSphPairLoops());
    void setup(const WallSet& walls, Real spacing) override;
    Real particleMass(Real spacing) const override;
    void boundaryPsi(BoundarySamples& samples, const spatial::NeighbourLists& nl) const override;
    StepResult step(const StepContext& c) override;
    bool takesSampleLists() const override { return true; }
    Real cflDt(const FluidParticles& p, Real cfl, const Vec3& gravity) const override;
    void resize(Index n) override;

  private:
    FluidSettings s_;
    Poly6Kernel poly6_;
    SpikyKernel spiky_;
    ViscosityKernel visc_;
    SphPairLoops loops_;
    SphConstants k_;
    WallField walls_;
    Real mass_ = 0;
    Real cohesion_k_;
    Real cohesion(Real r) const;
    Vec3Array acc_, boundary_grad_, smoothed_, normal_;
    std::vector<Real> error_, pr2_, mr_;  // pr2_ = p / rho^2, mr_ = m / rho
};

}  // namespace tomato::fluid
