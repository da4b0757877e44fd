#include "cloth/linear_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/IterativeLinearSolvers>
#include <algorithm>

#include "cloth/multigrid.h"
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
    Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower | Eigen::Upper,
                             Eigen::DiagonalPreconditioner<Real>>
        cg_;
    Real tolerance_;
    VectorX guess_;
    int iterations_ = 0;
    Real residual_ = 0;
};

class CholmodSolver final : public LinearSolver {
  public:
    explicit CholmodSolver(const CholmodOptions& o) : options_(o) {
        cholmod_common& c = llt_.cholmod();
        c.nmethods = 1;
        c.method[0].ordering = o.ordering == CholmodOrdering::Metis ? CHOLMOD_METIS : CHOLMOD_AMD;
        c.postorder = 1;
    }
    bool solve(const SparseMatrix& A, const VectorX& b, VectorX& x) override {
        if (!analysed_) {
            llt_.analyzePattern(A);  // once: the pattern never changes (JacobianAssembly)
            analysed_ = true;
        }
        iterations_ = 0;
        // After a failed reuse (the matrix moved too far) factor directly for a while
        // (1, 2, 4 .. 16 solves) before trying the kept factor again: a cloth in fast
        // motion then costs one factorisation per step, not one plus the wasted PCG.
        if (options_.refactor_iterations > 0 && factored_) {
            if (skip_ > 0) {
                --skip_;
            } else if (preconditionedCg(A, b, x)) {
                failures_ = 0;
                return true;
            } else {
                failures_ = std::min(failures_ + 1, 4);
                skip_ = (1 << failures_) - 1;
            }
        }
        return factorAndSolve(A, b, x);
    }
    int iterations() const override { return iterations_; }
    int factorizations() const override { return factorizations_; }

  private:
    bool factorAndSolve(const SparseMatrix& A, const VectorX& b, VectorX& x) {
        llt_.factorize(A);
        ++factorizations_;
        factored_ = llt_.info() == Eigen::Success;
        if (!factored_) return false;
        x = llt_.solve(b);
        return llt_.info() == Eigen::Success && x.allFinite();
    }
    // CG on A x = b preconditioned by the kept factor; false when it needs more than
    // refactor_iterations iterations (x is then left for factorAndSolve to overwrite).
    bool preconditionedCg(const SparseMatrix& A, const VectorX& b, VectorX& x) {
        const Real bnorm = b.norm();
        if (bnorm == 0) {
            x.setZero();
            return true;
        }
        // A is stored full (both triangles): A^T x = A x runs as a row-major product, which
        // Eigen parallelises with a fixed per-row sum (deterministic for any thread count).
        r_.noalias() = b - A.transpose() * x;
        const Real target =
            options_.tolerance * std::max(bnorm, Real((b - r_).norm()));  // as CgSolver
        if (r_.norm() <= target) return true;
        z_ = llt_.solve(r_);
        p_ = z_;
        Real rz = r_.dot(z_);
        for (int k = 1; k <= options_.refactor_iterations; ++k) {
            q_.noalias() = A.transpose() * p_;
            const Real pq = p_.dot(q_);
            if (!(pq > 0)) return false;
            const Real alpha = rz / pq;
            x += alpha * p_;
            r_ -= alpha * q_;
            iterations_ = k;
            if (r_.norm() <= target) return x.allFinite();
            z_ = llt_.solve(r_);
            const Real rz_next = r_.dot(z_);
            p_ = z_ + (rz_next / rz) * p_;
            rz = rz_next;
        }
        return false;
    }

    CholmodOptions options_;
    Eigen::CholmodSupernodalLLT<SparseMatrix, Eigen::Lower> llt_;
    VectorX r_, z_, p_, q_;
    bool analysed_ = false, factored_ = false;
    int iterations_ = 0, factorizations_ = 0;
    int failures_ = 0, skip_ = 0;  // consecutive failed reuses; direct solves left before retrying
};

// Conjugate gradient preconditioned by the aggregation multigrid V-cycle (multigrid.h),
// with the products by A in the same block form as the preconditioner. Stops as CgSolver
// does: |b - A x| <= tol max(|b|, |A x0|), x0 the caller's guess (warm start).
class MultigridCgSolver final : public LinearSolver {
  public:
    MultigridCgSolver(const ForceModel& forces, Real tolerance, int max_iterations)
        : mg_(forces), tolerance_(tolerance), max_iterations_(max_iterations) {}
    bool solve(const SparseMatrix& A, const VectorX& b, VectorX& x) override {
        iterations_ = 0, residual_ = 0;
        const Real bnorm = b.norm();
        if (bnorm == 0) {
            x.setZero();
            return true;
        }
        if (x.size() != b.size()) x.setZero(b.size());
        if (!mg_.update(A)) return false;
        mg_.multiply(x, q_);
        r_ = b - q_;
        const Real target = tolerance_ * std::max(bnorm, Real(q_.norm()));
        Real rnorm = r_.norm();
        if (rnorm <= target) return x.allFinite();
        mg_.apply(r_, z_);
        p_ = z_;
        Real rz = r_.dot(z_);
        for (int k = 1; k <= max_iterations_; ++k) {
            mg_.multiply(p_, q_);
            const Real pq = p_.dot(q_);
            if (!(pq > 0)) break;
            const Real alpha = rz / pq;
            x += alpha * p_;
            r_ -= alpha * q_;
            iterations_ = k;
            rnorm = r_.norm();
            if (rnorm <= target) break;
            mg_.apply(r_, z_);
            const Real rz_next = r_.dot(z_);
            p_ = z_ + (rz_next / rz) * p_;
            rz = rz_next;
        }
        residual_ = rnorm / bnorm;
        // As CgSolver: a solve stopped by the cap is an inexact step the caller checks.
        return x.allFinite();
    }
    int iterations() const override { return iterations_; }
    Real residual() const override { return residual_; }

  private:
    AggregationMultigrid mg_;
    Real tolerance_;
    int max_iterations_;
    VectorX r_, z_, p_, q_;
    int iterations_ = 0;
    Real residual_ = 0;
};

}  // namespace

std::unique_ptr<LinearSolver> makeCgSolver(Real tolerance, int max_iterations) {
    if (!(tolerance > 0)) throw InputError("cg tolerance must be > 0");
    if (max_iterations < 1) throw InputError("cg max iterations must be >= 1");
    return std::make_unique<CgSolver>(tolerance, max_iterations);
}

std::unique_ptr<LinearSolver> makeCholmodSolver(CholmodOrdering ordering) {
    CholmodOptions o;
    o.ordering = ordering;
    return std::make_unique<CholmodSolver>(o);
}

std::unique_ptr<LinearSolver> makeCholmodSolver(const CholmodOptions& options) {
    if (options.refactor_iterations < 0)
        throw InputError("cholmod refactor iterations must be >= 0");
    if (!(options.tolerance > 0)) throw InputError("cholmod tolerance must be > 0");
    return std::make_unique<CholmodSolver>(options);
}

std::unique_ptr<LinearSolver> makeMultigridCgSolver(const ForceModel& forces, Real tolerance,
                                                    int max_iterations) {
    if (!(tolerance > 0)) throw InputError("cg tolerance must be > 0");
    if (max_iterations < 1) throw InputError("cg max iterations must be >= 1");
    return std::make_unique<MultigridCgSolver>(forces, tolerance, max_iterations);
}

std::unique_ptr<LinearSolver> makeLinearSolver(const IntegratorSettings& s,
                                               const ForceModel& forces) {
    if (s.solver == LinearSolverKind::Multigrid)
        return makeMultigridCgSolver(forces, s.cg_tolerance, s.cg_max_iterations);
    return makeLinearSolver(s);
}

std::unique_ptr<LinearSolver> makeLinearSolver(const IntegratorSettings& s) {
    if (s.solver == LinearSolverKind::Multigrid)
        throw InputError("the multigrid solver needs the cloth's topology");
    if (s.solver == LinearSolverKind::Cholmod) {
        CholmodOptions o;
        o.refactor_iterations = 8;
        o.tolerance = std::min<Real>(s.cg_tolerance, 1e-8);
        return makeCholmodSolver(o);
    }
    return makeCgSolver(s.cg_tolerance, s.cg_max_iterations);
}

}  // namespace tomato::cloth
