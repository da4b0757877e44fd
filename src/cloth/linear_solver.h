#pragma once
// Sparse symmetric positive definite solvers for the implicit integrators (thesis
// eq. 4.11, A dv = b): Eigen's conjugate gradient with a Jacobi preconditioner, or
// SuiteSparse CHOLMOD (supernodal Cholesky, eqs. 4.12-4.15) whose symbolic analysis
// (ordering + elimination tree) is done once for the fixed sparsity pattern and reused.
//
// CHOLMOD and slowly changing matrices: a cloth's A = M - h df/dv - h^2 df/dx changes little
// from one step to the next, and a numeric factorisation costs far more than a solve. With
// reuse enabled (CholmodOptions::refactor_iterations > 0) the solver keeps the last factor
// L L^T ~ A_old and runs conjugate gradient on A_new preconditioned by it (warm-started from
// the caller's guess) to the relative tolerance; when that takes more than
// refactor_iterations iterations (or fails), it refactors now and solves directly, so the
// next steps again start from a fresh factor. The first solve always factors.
#include <memory>

#include "cloth/cloth_settings.h"
#include "cloth/jacobian_assembly.h"

namespace tomato::cloth {

// Fill-reducing ordering for CHOLMOD. Metis: nested dissection (fewer non-zeros in L on
// 2-D meshes); Amd: approximate minimum degree (CHOLMOD's usual first choice).
enum class CholmodOrdering { Metis, Amd };

struct CholmodOptions {
    CholmodOrdering ordering = CholmodOrdering::Metis;
    int refactor_iterations = 0;  // 0: factor every solve (direct); > 0: reuse, see above
    Real tolerance = 1e-10;       // relative residual of the preconditioned CG (reuse only)
};

class LinearSolver {
  public:
    virtual ~LinearSolver() = default;
    // Solves A x = b; x holds the initial guess on entry (used by CG). Returns false when
    // the solve failed (not positive definite, or CG did not reach the tolerance).
    virtual bool solve(const SparseMatrix& A, const VectorX& b, VectorX& x) = 0;
    virtual int iterations() const { return 0; }      // of the last solve (CG; CHOLMOD reuse: PCG)
    virtual int factorizations() const { return 0; }  // numeric factorisations so far (CHOLMOD)
    virtual Real residual() const { return 0; }       // relative, of the last solve (CG)
};

std::unique_ptr<LinearSolver> makeCgSolver(Real tolerance, int max_iterations);
std::unique_ptr<LinearSolver> makeCholmodSolver(CholmodOrdering ordering = CholmodOrdering::Metis);
std::unique_ptr<LinearSolver> makeCholmodSolver(const CholmodOptions& options);
// Scene `solver cholmod`: METIS, factor reused as CG preconditioner (refactor past 8
// iterations), tolerance min(settings.cg_tolerance, 1e-8) so it stays a near-direct solve.
std::unique_ptr<LinearSolver> makeLinearSolver(const IntegratorSettings& settings);
// Conjugate gradient preconditioned by an aggregation multigrid V-cycle built from the
// cloth's topology (cloth/multigrid.h): for stiff, light cloths where Jacobi-CG needs
// thousands of iterations. Same stopping rule as makeCgSolver.
std::unique_ptr<LinearSolver> makeMultigridCgSolver(const ForceModel& forces, Real tolerance,
                                                    int max_iterations);
// As above, plus `solver multigrid` (LinearSolverKind::Multigrid), which needs the topology.
std::unique_ptr<LinearSolver> makeLinearSolver(const IntegratorSettings& settings,
                                               const ForceModel& forces);

}  // namespace tomato::cloth
