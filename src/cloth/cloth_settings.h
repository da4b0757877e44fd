#pragma once
// What a user chooses for one cloth (thesis ch. 4 and 9.2): material, damping model,
// integrator, velocity filter and the reaction to instability. Plain values, owned by
// the scene description (scene/scene_desc.h) and read by the cloth solver; the solver's
// run-time state lives elsewhere (cloth/cloth_model.h).
#include <string_view>

#include "core/types.h"

namespace tomato::cloth {

// Damping models of the springs (thesis 9.2).
enum class DampingModel {
    None,
    Spring,     // eq. 9.8: f_ij = d (v_j - v_i)
    Point,      // eq. 9.9: f_i = -d v_i (absolute, like a viscous medium)
    Projected,  // eq. 9.10: damping along the spring direction only
};

// Time integrators (thesis ch. 2 and 4).
enum class IntegratorKind {
    ForwardEuler,     // eq. 4.9
    SymplecticEuler,  // forward-backward Euler: v first, then x with the new v
    Verlet,           // position Verlet
    RK4,              // eq. 2.11
    BackwardEuler,    // eq. 4.10, Baraff-Witkin linearisation eq. 4.11
    BDF2,             // Choi-Ko second-order backward differences
};

// CG: Jacobi-preconditioned conjugate gradient; Cholmod: sparse Cholesky (factor reused as
// CG preconditioner); Multigrid: CG preconditioned by an aggregation multigrid V-cycle.
enum class LinearSolverKind { CG, Cholmod, Multigrid };

enum class OnInstability { Stop, HalveDt, Implicit };

// How the velocity filter's strength depends on dt (cloth/filter_schedule.h).
//   Consistent: each step applies the least fraction of the filter that keeps the step's
//     modal amplification <= 1 at that dt, so below the unfiltered stability limit the
//     filter does nothing and the filtered run converges to the unfiltered one.
//   Thesis: Algorithm 1 at full strength after every step (sec. 4.4.2), whatever dt; it
//     smooths more often as dt shrinks and converges to no physical solution.
enum class FilterForm { Consistent, Thesis };

struct Material {
    Real mass = 0.2;      // total mass, kg, spread over vertices by lumped area
    Real stretch = 2000;  // structural spring stiffness, N/m
    Real shear = 200;     // shear (diagonal) spring stiffness, N/m
    Real bend = 20;       // bend (two-apart) spring stiffness, N/m
    DampingModel damping_model = DampingModel::Projected;
    Real damping = 0.05;       // N s/m
    Real air_friction = 0.0;   // N s/m per vertex, against the medium velocity
    Vec3 wind = Vec3::Zero();  // velocity of the surrounding medium, m/s
    bool operator==(const Material&) const = default;
};

struct IntegratorSettings {
    IntegratorKind kind = IntegratorKind::SymplecticEuler;
    Real dt = 0.0005;   // s
    Real filter = 0.0;  // velocity-filter lambda (sec. 4.4.2); 0 = no filter
    FilterForm filter_form = FilterForm::Consistent;
    LinearSolverKind solver = LinearSolverKind::CG;
    Real cg_tolerance = 1e-6;  // relative residual
    int cg_max_iterations = 200;
    OnInstability on_instability = OnInstability::Stop;
    bool operator==(const IntegratorSettings&) const = default;
};

// Keyword spelling used by the scene language, the writer and report.json.
std::string_view toString(DampingModel m);
std::string_view toString(IntegratorKind k);
std::string_view toString(LinearSolverKind s);
std::string_view toString(OnInstability o);
std::string_view toString(FilterForm f);
bool isImplicit(IntegratorKind k);

}  // namespace tomato::cloth
