#pragma once
// Stability analysis of explicit cloth integration (thesis sec. 4.4.3):
//   - the largest eigenvalue k0 of M^-1 K (K = -df/dx, the stiffness matrix) by the power
//     method, with the velocity filter inside the iteration (Algorithm 2), and the
//     undamped bound it gives (eq. 4.18 for forward/symplectic Euler and Verlet, the RK4
//     bound);
//   - the Boxerman criterion (eq. 4.6);
//   - the predicted largest stable dt: the spectral radius of the linearised one-step map
//     (x, v) -> (x', v') of the integrator itself, filter included, by Arnoldi iteration
//     on Jacobian-vector products of the actual step, and a bisection on dt for
//     radius <= 1 + tolerance. It sees everything the step does (damping model and
//     coefficient, air friction, pins, drags, the filter, the integrator's own
//     amplification), where eq. 4.18 sees k0 only;
//   - an empirical largest stable dt found by bisection over simulated runs.
// All of it is used by `tomato stability`; the run-time guard uses the prediction.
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

// The iterate of the power method above (no filter): the stiffest mode of M^-1 K at x,
// per vertex, max-norm 1 (zero on pinned vertices and when nothing is free).
Vec3Array stiffestMode(const ForceModel& forces, const Vec3Array& x);

// Reference: dense symmetric eigen-solve of M^-1/2 K M^-1/2 (small meshes only).
Real denseLargestEigenvalue(const ForceModel& forces, const Vec3Array& x);

// The undamped bound: the largest stable dt from k0 alone: 2/sqrt(k0) (eq. 4.18) for forward Euler,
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
Real undampedBound(IntegratorKind kind, Real k0, Real filter_factor = 1);

// The linearised one-step map. The explicit step is affine in (x, v) up to the springs'
// nonlinearity: gravity, the wind and the external buffer add a constant and do not
// change its Jacobian J = d(x', v')/d(x, v), so the growth of a small perturbation is
// governed by J alone, and the step is stable at dt when the spectral radius of J is at
// most 1 (a Jordan block at 1, the free drift of modes with no stiffness, grows only
// linearly). J is applied without being formed: J d = (step(s + eps d) - step(s)) / eps
// with the integrator's own step function at the state s, one step per product. The
// velocity filter is linear in v (fixed weights at rest distances), so it is in J
// exactly. The products are taken in the mass-weighted, dt-scaled coordinates
// z = sqrt(m) (x, dt v): a similarity transform (the eigenvalues do not change) under
// which the blocks of J are O(1) and the masses' spread (1e3 and more) does not skew
// the Arnoldi basis.
struct StepMapOptions {
    int krylov_dimension = 80;  // Arnoldi steps per cycle (one step of the cloth each)
    int cycles = 2;             // Arnoldi cycles; each restarts from the last dominant Ritz vector
    // More cycles, up to this many, while an unconverged Ritz value lies outside
    // 1 + growth_tolerance; one still there at the end counts in the radius (stability.cpp).
    int max_cycles = 6;
    // Stable when radius <= 1 + growth_tolerance. The default is the per-step growth that
    // multiplies a mode's energy by 10 over 1000 steps, (1 + tol)^2000 = 10: the growth
    // the empirical side (EmpiricalOptions, same threshold and horizon) can just see.
    Real growth_tolerance = 1.1519e-3;
    Real relative_tolerance = 0.01;  // the dt bisection stops when hi / lo < 1 + tol
    unsigned seed = 12345;           // Arnoldi start vector (fixed: reproducible)
    // A Ritz value counts when its residual is below this, relative to max(1, |value|).
    Real residual_tolerance = 1e-4;
    Real slow_mode_distance = 0.03;  // Ritz values this close to 1 are not counted (stability.cpp)
    Real stop_above =
        std::numeric_limits<Real>::infinity();  // stop the cycles once the radius exceeds this
};

// Spectral radius of J at state (x, v) for the explicit integrator (and filter) of
// `settings`, at step dt: the largest modulus among the converged Ritz values of the
// Arnoldi cycles (the Hessenberg matrix's eigenvalues, by Eigen's dense real
// eigen-solver: the dominant eigenvalues of a step map are complex pairs, which plain
// power iteration cannot converge to). Converged ones count; an unconverged one counts
// when it is still outside 1 + growth_tolerance after max_cycles cycles (nothing is called
// stable because nothing converged): see stability.cpp. +inf when a step overflows; 0 when
// every vertex is pinned.
Real stepMapRadius(const ForceModel& forces, const IntegratorSettings& settings, Real dt,
                   const Vec3Array& x, const Vec3Array& v, const StepMapOptions& options = {},
                   long long* steps = nullptr);
// The same radius from J formed column by column (6n products) and a dense eigen-solve:
// the reference for tests, small meshes only.
Real denseStepMapRadius(const ForceModel& forces, const IntegratorSettings& settings, Real dt,
                        const Vec3Array& x, const Vec3Array& v);

struct StepMapPrediction {
    Real dt_max = std::numeric_limits<Real>::infinity();  // +inf: implicit, or nothing free
    int radius_evaluations = 0;                           // dts tried by the bisection
    long long steps = 0;  // steps of the cloth taken (one per product, one base step per dt)
};
// The predicted largest stable dt: bisection on dt (geometric) for
// stepMapRadius <= 1 + growth_tolerance, from a bracket around the Gershgorin bound of
// k0 (no power method needed). Implicit integrators: +infinity. 0 when even 1e-12 of the
// Gershgorin bound is unstable.
StepMapPrediction predictMaxDt(const ForceModel& forces, const IntegratorSettings& settings,
                               const Vec3Array& x, const Vec3Array& v,
                               const StepMapOptions& options = {});

// An upper bound of k0 (Gershgorin on M^-1/2 K M^-1/2 with |K_s| <= k_s per spring, and
// the drags' stiffness): 2/sqrt of it is a cheap lower estimate of eq. 4.18.
Real gershgorinK0(const ForceModel& forces);

// Boxerman criterion (eq. 4.6): (dt/m)(dt k + 2 d) <= 0.5, written with k/m = k0 and
// d/m = damping_per_mass (s^-1). boxermanMaxDt is its largest dt.
bool boxermanStable(Real dt, Real k0, Real damping_per_mass);
Real boxermanMaxDt(Real k0, Real damping_per_mass);

// The empirical side. A trial is unstable when a step fails (Cloth::step's own check) or
// the energy rises 10x above the least it has been so far (stability.cpp: with damping a
// growing mode can sit under decaying ones for most of the run), or grows at the rate of
// 10x per run (sqrt(10) between the envelopes half a run apart). A mode of amplification
// rho per step seen from its own level grows 10x in energy in n steps when rho^(2n) >= 10:
// over the default 1000 steps that is rho = 1 + StepMapOptions::growth_tolerance, and
// rho = 1.01 is seen within 116 steps of the energy's low point. Shorter runs flatter the
// integrator: at 100 steps rho = 1.01 gives 1.01^200 = 7.3, below the threshold.
struct EmpiricalOptions {
    int steps = 1000;          // steps per trial run
    Real perturbation = 1e-3;  // initial displacement, fraction of the mesh's shortest spring
    Real mode_share = 0.9;     // of it, along the stiffest mode (stiffestMode); the rest random
    Real relative_tolerance = 0.01;  // bisection stops when (hi - lo) < tol * lo
    Real dt_low = 0, dt_high = 0;    // bracket; 0 = derived from the predicted dt
    unsigned seed = 1;
};

// One trial of the bisection below: true when the run stays stable at dt.
bool empiricallyStable(const ClothMesh& mesh, const Material& material,
                       const std::vector<Index>& pinned, const IntegratorSettings& settings,
                       Real dt, const EmpiricalOptions& options = {});

// Empirical largest stable dt of `settings` (kind, filter, solver) by bisection. Each
// trial starts from the rest shape displaced mostly along the stiffest mode (the rest
// random), no gravity and no external forces, and runs options.steps steps of the
// integrator itself (not Cloth::step, whose energy guard fails symplectic Euler's stable
// orbit near its limit); a trial is unstable on a non-finite value or on the energy
// criteria above (stability.cpp). The bracket starts around 2/sqrt(gershgorinK0): it
// does not depend on the prediction.
Real empiricalMaxDt(const ClothMesh& mesh, const Material& material,
                    const std::vector<Index>& pinned, const IntegratorSettings& settings,
                    const EmpiricalOptions& options = {});

}  // namespace tomato::cloth
