#include "cloth/explicit_integrators.h"
#include "cloth/parallel.h"

#include "core/error.h"

namespace tomato::cloth {

namespace {

// Shared workspace and the optional filter.
class ExplicitIntegrator : public Integrator {
public:
    ExplicitIntegrator(const ForceModel& forces, Real lambda) {
        if (lambda > 0) filter_ = std::make_unique<VelocityFilter>(forces, lambda);
        const std::size_t n = forces.vertexCount();
        for (Vec3Array* b : {&a_, &a2_, &x2_, &v2_, &dx_, &dv_}) b->assign(n, Vec3::Zero());
    }

protected:
    void filter(Vec3Array& v) const {
        if (filter_) filter_->apply(v);
    }
    std::unique_ptr<VelocityFilter> filter_;
    Vec3Array a_, a2_, x2_, v2_, dx_, dv_;
};

Index count(const Vec3Array& v) { return static_cast<Index>(v.size()); }

class ForwardEuler final : public ExplicitIntegrator {
public:
    using ExplicitIntegrator::ExplicitIntegrator;
    IntegratorKind kind() const override { return IntegratorKind::ForwardEuler; }
    void step(ClothState& s, const ForceModel& f, Real h) override {
        f.computeAccelerations(s.x, s.v, a_);  // eq. 4.9: everything from time t
        const Index n = count(s.x);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) {
            s.x[i] += h * s.v[i];
            s.v[i] += h * a_[i];
        }
        filter(s.v);
    }
};

class SymplecticEuler final : public ExplicitIntegrator {
public:
    using ExplicitIntegrator::ExplicitIntegrator;
    IntegratorKind kind() const override { return IntegratorKind::SymplecticEuler; }
    void step(ClothState& s, const ForceModel& f, Real h) override {
        const Index n = count(s.x);
        if (!filter_) {
            // Forces, then a = f m^-1 inside the update loop (one pass less than
            // computeAccelerations; the same products in the same order).
            f.computeForces(s.x, s.v, a_);
            const auto& inv_m = f.inverseMasses();
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
            for (Index i = 0; i < n; ++i) {
                s.v[i] += h * (a_[i] * inv_m[i]);
                s.x[i] += h * s.v[i];  // the new velocity: forward-backward Euler
            }
            return;
        }
        // Sec. 4.4.2: new velocity, then filter, then positions with the filtered velocity.
        f.computeAccelerations(s.x, s.v, a_);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) s.v[i] += h * a_[i];
        filter(s.v);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) s.x[i] += h * s.v[i];
    }
};

class VelocityVerlet final : public ExplicitIntegrator {
public:
    using ExplicitIntegrator::ExplicitIntegrator;
    IntegratorKind kind() const override { return IntegratorKind::Verlet; }
    void step(ClothState& s, const ForceModel& f, Real h) override {
        // Kick-drift-kick; the second kick evaluates the forces at the new positions with
        // the half-step velocity (velocity-dependent forces make a cached value inexact).
        const Index n = count(s.x);
        f.computeAccelerations(s.x, s.v, a_);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) {
            s.v[i] += 0.5 * h * a_[i];
            s.x[i] += h * s.v[i];
        }
        f.computeAccelerations(s.x, s.v, a_);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) s.v[i] += 0.5 * h * a_[i];
        filter(s.v);
    }
};

class RungeKutta4 final : public ExplicitIntegrator {
public:
    using ExplicitIntegrator::ExplicitIntegrator;
    IntegratorKind kind() const override { return IntegratorKind::RK4; }
    void step(ClothState& s, const ForceModel& f, Real h) override {
        // Eq. 2.11 on y = (x, v), y' = (v, M^-1 f(x, v)). dx_/dv_ accumulate the weighted
        // slopes; x2_/v2_ hold the stage state; a_ the stage acceleration.
        const Index n = count(s.x);
        const Real stage_step[3] = {0.5 * h, 0.5 * h, h};
        const Real weight[4] = {1, 2, 2, 1};
        f.computeAccelerations(s.x, s.v, a_);
        for (int k = 0; k < 4; ++k) {
            // Slope k is (v2, a) where v2 is the stage velocity (s.v for k = 0).
            const Vec3Array& vk = (k == 0) ? s.v : v2_;
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
            for (Index i = 0; i < n; ++i) {
                const Vec3 kv = vk[i], ka = a_[i];
                if (k == 0) dx_[i] = kv, dv_[i] = ka;
                else dx_[i] += weight[k] * kv, dv_[i] += weight[k] * ka;
                if (k < 3) {
                    x2_[i] = s.x[i] + stage_step[k] * kv;
                    a2_[i] = s.v[i] + stage_step[k] * ka;  // next stage velocity
                }
            }
            if (k < 3) {
                v2_.swap(a2_);
                f.computeAccelerations(x2_, v2_, a_);
            }
        }
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) {
            s.x[i] += (h / 6) * dx_[i];
            s.v[i] += (h / 6) * dv_[i];
        }
        filter(s.v);
    }
};

}  // namespace

std::unique_ptr<Integrator> makeExplicitIntegrator(IntegratorKind kind, const ForceModel& forces, Real lambda) {
    switch (kind) {
        case IntegratorKind::ForwardEuler: return std::make_unique<ForwardEuler>(forces, lambda);
        case IntegratorKind::SymplecticEuler: return std::make_unique<SymplecticEuler>(forces, lambda);
        case IntegratorKind::Verlet: return std::make_unique<VelocityVerlet>(forces, lambda);
        case IntegratorKind::RK4: return std::make_unique<RungeKutta4>(forces, lambda);
        default: throw InputError("not an explicit integrator: " + std::string(toString(kind)));
    }
}

}  // namespace tomato::cloth
