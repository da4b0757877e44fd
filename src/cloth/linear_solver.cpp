#include "cloth/linear_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <algorithm>

#include "core/error.h"

namespace tomato::cloth {

namespace {

class CgSolver final : public LinearSolver {
public:
    CgSolver(Real tolerance, int max_iterations) : tolerance_(tolerance) {
        cg_.setTolerance(tolerance);
        cg_.setMaxIterations(max_iterations);
    }
    bool solve(const SparseMatrix& A, const VectorX& b, VectorX& x) override {
        if (b.squaredNorm() == 0) {
            x.setZero();
            iterations_ = 0, residual_ = 0;
            return true;
        }
        cg_.compute(A);  // only the Jacobi preconditioner: the pattern is not analysed
        // Eigen stops at |r| < tol |b|. With a warm start and a right-hand side near zero
        // (a step that changes nothing) that asks for round-off below |b| and CG wanders;
        // measure the tolerance against the larger of |b| and |A x0| instead.
        const Real bnorm = b.norm();
        const Real scale = std::max(bnorm, Real((A * x).norm()));
        cg_.setTolerance(tolerance_ * scale / bnorm);
        guess_ = x;
        x = cg_.solveWithGuess(b, guess_);
        iterations_ = int(cg_.iterations());
        residual_ = cg_.error();
        // A solve stopped by the iteration cap is still a valid (inexact) step unless it
        // is garbage; the caller checks the state for finiteness and energy.
        return x.allFinite();
    }
    int iterations() const override { return iterations_; }
    Real residual() const override { return residual_; }

private:
    // Lower|Upper on the full matrix lets Eigen run the product multithreaded (row-major
    // view of the symmetric matrix), with a deterministic per-row sum.
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper, Eigen::DiagonalPreconditioner<Real>> cg_;
    Real tolerance_;
    VectorX guess_;
    int iterations_ = 0;
    Real residual_ = 0;
};

class CholmodSolver final : public LinearSolver {
public:
    explicit CholmodSolver(CholmodOrdering ordering) {
        cholmod_common& c = llt_.cholmod();
        c.nmethods = 1;
        c.method[0].ordering = ordering == CholmodOrdering::Metis ? CHOLMOD_METIS : CHOLMOD_AMD;
        c.postorder = 1;
    }
    bool solve(const SparseMatrix& A, const VectorX& b, VectorX& x) override {
        if (!analysed_) {
            llt_.analyzePattern(A);  // once: the pattern never changes (JacobianAssembly)
            analysed_ = true;
        }
        llt_.factorize(A);
        if (llt_.info() != Eigen::Success) return false;
        x = llt_.solve(b);
        return llt_.info() == Eigen::Success && x.allFinite();
    }

private:
    Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt_;
    bool analysed_ = false;
};

}  // namespace

std::unique_ptr<LinearSolver> makeCgSolver(Real tolerance, int max_iterations) {
    if (!(tolerance > 0)) throw InputError("cg tolerance must be > 0");
    if (max_iterations < 1) throw InputError("cg max iterations must be >= 1");
    return std::make_unique<CgSolver>(tolerance, max_iterations);
}

std::unique_ptr<LinearSolver> makeCholmodSolver(CholmodOrdering ordering) {
    return std::make_unique<CholmodSolver>(ordering);
}

std::unique_ptr<LinearSolver> makeLinearSolver(const IntegratorSettings& s) {
    if (s.solver == LinearSolverKind::Cholmod) return makeCholmodSolver();
    return makeCgSolver(s.cg_tolerance, s.cg_max_iterations);
}

}  // namespace tomato::cloth
