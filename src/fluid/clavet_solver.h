#pragma once
// Double-density relaxation of Clavet et al. 2005, the prediction-relaxation scheme the
// thesis uses for fluids in contact (3.2.3.4, fig. 3.12): positions are predicted from
// velocities, then relaxed by a pressure and a near-pressure displacement computed
// from two kernel sums, (1 - r/h)^2 and (1 - r/h)^3; velocities follow from the
// displacement. The near pressure keeps particles apart and gives surface tension
// (drops form and separate). Relaxation is done Jacobi-style with the pair terms
// symmetrised, so it is deterministic and conserves linear momentum.
// Units: P = (k/h)(rho/rho0 - 1), so `stiffness` has the m^2/s^2 of Müller's k and a
// sound speed about sqrt(2 k). Reported density is rho0 * (kernel sum / its rest value).
#include "fluid/fluid_solver.h"
#include "fluid/kernels.h"

namespace tomato::fluid {

class ClavetSolver final : public FluidSolver {
  public:
    explicit ClavetSolver(const FluidSettings& s);
    void setup(const WallSet& walls, Real spacing) override;
    Real particleMass(Real spacing) const override;
    void boundaryPsi(BoundarySamples& samples, const spatial::NeighbourLists& nl) const override;
    StepResult step(const StepContext& c) override;
    Real cflDt(const FluidParticles& p, Real cfl, const Vec3& gravity) const override;
    void resize(Index n) override;

  private:
    FluidSettings s_;
    Real h_, k_, k_near_, rest_ = 1;  // rest_: far kernel sum of the lattice, self excluded
    WallField walls_, walls_near_;
    std::vector<Real> rho_, rho_near_;
    Vec3Array x_prev_, dx_, wall_g_, wall_gn_;
};

}  // namespace tomato::fluid
