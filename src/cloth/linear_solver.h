#pragma once
// Sparse symmetric positive definite solvers for the implicit integrators (thesis
// eq. 4.11, A dv = b): Eigen's conjugate gradient with a Jacobi preconditioner, or
// SuiteSparse CHOLMOD (supernodal Cholesky, eqs. 4.12-4.15) whose symbolic analysis
// (ordering + elimination tree) is done once for the fixed sparsity pattern and reused.
#include <memory>

#include "cloth/cloth_settings.h"
#include "cloth/jacobian_assembly.h"

namespace tomato::cloth {

// Fill-reducing ordering for CHOLMOD. Metis: nested dissection (fewer non-zeros in L on
// 2-D meshes); Amd: approximate minimum degree (CHOLMOD's usual first choice).
enum class CholmodOrdering { Metis, Amd };

class LinearSolver {
public:
    virtual ~LinearSolver() = default;
    // Solves A x = b; x holds the initial guess on entry (used by CG). Returns false when
    // the solve failed (not positive definite, or CG did not reach the tolerance).
    virtual bool solve(const SparseMatrix& A, const VectorX& b, VectorX& x) = 0;
    virtual int iterations() const { return 0; }   // of the last solve (CG)
    virtual Real residual() const { return 0; }    // relative, of the last solve (CG)
};

std::unique_ptr<LinearSolver> makeCgSolver(Real tolerance, int max_iterations);
std::unique_ptr<LinearSolver> makeCholmodSolver(CholmodOrdering ordering = CholmodOrdering::Metis);
std::unique_ptr<LinearSolver> makeLinearSolver(const IntegratorSettings& settings);

}  // namespace tomato::cloth
