#include "cloth/implicit_integrators.h"

#include <cmath>

#include "cloth/parallel.h"
#include "core/error.h"

namespace tomato::cloth {

namespace {

class ImplicitIntegrator final : public Integrator {
  public:
    ImplicitIntegrator(IntegratorKind kind, const ForceModel& forces,
                       std::unique_ptr<LinearSolver> solver)
        : kind_(kind), assembly_(forces), solver_(std::move(solver)) {
        const Index n = forces.vertexCount();
        f0_.assign(n, Vec3::Zero()), w_.assign(n, Vec3::Zero()), jw_.assign(n, Vec3::Zero());
        b_.setZero(3 * n), dv_.setZero(3 * n);
    }
    IntegratorKind kind() const override { return kind_; }
    int lastIterations() const override { return solver_->iterations(); }
    bool lastSolveSucceeded() const override { return ok_; }
    // dv_ is CG's warm start and last_dt_ decides whether BDF2 may use its history.
    void saveState(BinaryWriter& out) const override {
        out.real(last_dt_);
        out.vector(std::vector<Real>(dv_.data(), dv_.data() + dv_.size()));
    }
    void loadState(BinaryReader& in) override {
        last_dt_ = in.real();
        const std::vector<Real> dv = in.vector<Real>();
        if (Index(dv.size()) != Index(dv_.size()))
            throw corruptData("the implicit integrator's warm start has ", dv.size(),
                              " values, the cloth needs ", dv_.size());
        for (Index k = 0; k < Index(dv.size()); ++k) dv_[k] = dv[std::size_t(k)];
    }

    void step(ClothState& s, const ForceModel& f, Real h) override {
        const Index n = f.vertexCount();
        // The history is of a step of the same h, up to round-off: a World's sub-steps of
        // a frame are equal only to the last bits (each is the time left over the steps
        // left), and a strict == made its BDF2 a backward Euler on most steps.
        const bool bdf2 =
            kind_ == IntegratorKind::BDF2 && s.has_history && std::abs(h - last_dt_) <= 1e-12 * h;
        const Real hh = bdf2 ? 2 * h / 3 : h;
        f.computeForces(s.x, s.v, f0_);
        // BDF2 takes the exact position Jacobian on the right-hand side (second order);
        // backward Euler, first order anyway, keeps the definite one there too, which
        // keeps its step unconditionally stable on compressed cloth.
        assembly_.fill(s.x, s.v, 1, -hh, -hh * hh, JacobianMode::Definite, true,
                       kind_ == IntegratorKind::BDF2);
        // w = the velocity-like vector multiplied by df/dx on the right-hand side.
        if (bdf2) {
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
            for (Index i = 0; i < n; ++i) w_[i] = (s.x[i] - s.x_prev[i]) / 3 + hh * s.v[i];
        } else {
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
            for (Index i = 0; i < n; ++i) w_[i] = hh * s.v[i];  // rhs h (f0 + df/dx h v0)
        }
        assembly_.applyPositionJacobian(w_, jw_);
        const auto& m = f.masses();
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) {
            Vec3 r = Vec3::Zero();
            if (!f.isPinned(i)) {
                r = hh * (f0_[i] + jw_[i]);
                if (bdf2) r += m[i] * (s.v[i] - s.v_prev[i]) / 3;
            }
            b_.segment<3>(3 * i) = r;
        }
        // dv_ keeps the previous step's solution: a warm start for CG.
        ok_ = solver_->solve(assembly_.matrix(), b_, dv_);
        if (!ok_) dv_.setZero();  // the caller (Cloth::step) rejects the step
            // New state into the scratch buffers first: BDF2 still needs x_-1 here.
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) {
            if (f.isPinned(i)) {
                w_[i] = s.x[i], jw_[i] = s.v[i];
                continue;
            }
            const Vec3 v1 = s.v[i] + dv_.segment<3>(3 * i);
            w_[i] = bdf2 ? Vec3((4 * s.x[i] - s.x_prev[i]) / 3 + hh * v1) : Vec3(s.x[i] + h * v1);
            jw_[i] = v1;
        }
        if (kind_ == IntegratorKind::BDF2) {
            s.x_prev.swap(s.x), s.v_prev.swap(s.v);  // history = the state at the step's start
            s.has_history = true;
            s.x = w_, s.v = jw_;
        } else {
            s.x.swap(w_), s.v.swap(jw_);
        }
        last_dt_ = h;
    }

  private:
    IntegratorKind kind_;
    JacobianAssembly assembly_;
    std::unique_ptr<LinearSolver> solver_;
    Vec3Array f0_, w_, jw_;
    VectorX b_, dv_;
    Real last_dt_ = 0;
    bool ok_ = true;
};

}  // namespace

std::unique_ptr<Integrator> makeImplicitIntegrator(IntegratorKind kind, const ForceModel& forces,
                                                   std::unique_ptr<LinearSolver> solver) {
    if (!isImplicit(kind))
        throw InputError("not an implicit integrator: " + std::string(toString(kind)));
    return std::make_unique<ImplicitIntegrator>(kind, forces, std::move(solver));
}

}  // namespace tomato::cloth
