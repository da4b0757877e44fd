#pragma once
// Stability analysis of explicit cloth integration (thesis sec. 4.4.3): the largest
// eigenvalue k0 of M^-1 K (K = -df/dx, the stiffness matrix) by the power method, with
// the velocity filter inside the iteration (Algorithm 2); the largest stable time step it
// predicts (eq. 4.18 for forward/symplectic Euler and Verlet, the RK4 bound); the
// Boxerman criterion (eq. 4.6); and an empirical largest stable dt found by bisection,
// used by `tomato stability`.
#include <limits>
#include <vector>

#include "cloth/cloth_mesh.h"
#include "cloth/cloth_settings.h"
#include "cloth/force_model.h"

namespace tomato::cloth {

struct PowerMethodOptions {
    int max_iterations = 3000;
    Real tolerance = 1e-9;  // relative change of the estimate between iterations
};

// k0 of M^-1 K at positions x over the free (unpinned) DOFs, K from the definite
// Jacobian (compressed springs clamped). With filter_lambda > 0 the iterate is filtered
// after every product (Algorithm 2) and the returned k0 is the filtered one. Without the
// filter the estimate is the Rayleigh quotient v.Kv / v.Mv of the iterate, which
// converges faster than Algorithm 2's max-norm ratio; with it, the max-norm ratio.
// Returns 0 when every vertex is pinned or there are no springs.
Real largestEigenvalue(const ForceModel& forces, const Vec3Array& x, Real filter_lambda = 0,
                       const PowerMethodOptions& options = {});

// Algorithm 2 with the filter, and the filter's factor on the dominant mode:
// filter_factor = (u . M F u) / (u . M u) for the converged u = M^-1 K v (1 without filter).
struct FilteredSpectrum {
    Real k0 = 0;             // largest eigenvalue of F M^-1 K (Algorithm 2's alpha)
    Real filter_factor = 1;  // g of that mode, in (0, 1]
};
FilteredSpectrum filteredSpectrum(const ForceModel& forces, const Vec3Array& x, Real filter_lambda,
                                  const PowerMethodOptions& options = {});

// Reference: dense symmetric eigen-solve of M^-1/2 K M^-1/2 (small meshes only).
Real denseLargestEigenvalue(const ForceModel& forces, const Vec3Array& x);

// Largest stable dt predicted from k0: 2/sqrt(k0) (eq. 4.18) for forward Euler,
// symplectic Euler and Verlet; 2 sqrt(2)/sqrt(k0) for RK4 (the reach of its stability
// region along the imaginary axis; the thesis quotes Shinya's sqrt(8.75)/sqrt(k0) for
// damped systems); +infinity for the implicit methods and for k0 = 0. Note: undamped
// forward Euler is unstable at every dt (its amplitude grows by sqrt(1 + dt^2 k0) per
// step); eq. 4.18 is the bound of the oscillation, not of energy growth.
//
// With the filter, k0 is the filtered one (Algorithm 2) and g its mode's filter factor.
// Symplectic Euler filters the new velocity before the position update: on a mode
// (stiffness w^2, factor g) the step v' = g (v - h w^2 x), x' = x + h v' has
// trace 1 + g - g h^2 w^2 and determinant g, stable while g h^2 w^2 <= 2 (1 + g); with
// k0 = g w^2 that is dt <= sqrt(2 (1 + g) / k0), eq. 4.18 again at g = 1 (eq. 4.18
// applied to the filtered k0 alone over-predicts by up to sqrt(2 / (1 + g))). The other
// explicit methods filter after the step: eq. 4.18 / the RK4 bound on the filtered k0.
Real predictedMaxDt(IntegratorKind kind, Real k0, Real filter_factor = 1);

// Boxerman criterion (eq. 4.6): (dt/m)(dt k + 2 d) <= 0.5, written with k/m = k0 and
// d/m = damping_per_mass (s^-1). boxermanMaxDt is its largest dt.
bool boxermanStable(Real dt, Real k0, Real damping_per_mass);
Real boxermanMaxDt(Real k0, Real damping_per_mass);

struct EmpiricalOptions {
    int steps = 400;               // steps per trial run
    Real perturbation = 1e-3;      // random initial displacement, fraction of the mean rest length
    Real relative_tolerance = 0.01;  // bisection stops when (hi - lo) < tol * lo
    Real dt_low = 0, dt_high = 0;  // bracket; 0 = derived from the predicted dt
    unsigned seed = 1;
};

// Empirical largest stable dt of `settings` (kind, filter, solver) by bisection. Each
// trial starts from the rest shape with a small random displacement of the free
// vertices, no gravity and no external forces, and runs options.steps steps with
// Cloth::step; a trial is unstable when a step fails (non-finite value, or energy more
// than 10x up with no external work) or the total energy ends above 10x its start.
Real empiricalMaxDt(const ClothMesh& mesh, const Material& material, const std::vector<Index>& pinned,
                    const IntegratorSettings& settings, const EmpiricalOptions& options = {});

}  // namespace tomato::cloth
