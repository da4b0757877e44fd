#include "cloth/explicit_integrators.h"

#include <algorithm>

#include "cloth/filter_schedule.h"
#include "cloth/parallel.h"
#include "core/error.h"

namespace tomato::cloth {

namespace {

// Shared workspace and the optional filter.
class ExplicitIntegrator : public Integrator {
  public:
    ExplicitIntegrator(const ForceModel& forces, Real lambda, FilterNeighbours neighbours,
                       FilterForm form)
        : form_(form) {
        if (lambda > 0) filter_ = std::make_unique<VelocityFilter>(forces, lambda, neighbours);
        const std::size_t n = forces.vertexCount();
        for (Vec3Array* b : {&a_, &a2_, &x2_, &v2_, &dx_, &dv_, &filter_dv_})
            b->assign(n, Vec3::Zero());
        partial_.resize(std::size_t((Index(n) + kSumBlock - 1) / kSumBlock));
    }

  protected:
    // The last vertex loop of a double-buffered step with the check sums of Cloth::step
    // folded in: update(i, x0, v0, x1, v1) computes the new state of vertex i. Partial
    // sums per fixed block of vertices, added in block order: the same sums for any
    // thread count.
    static constexpr Index kSumBlock = 2048;
    template <class Update>
    void updateWithSums(const ClothState& in, ClothState& out, const ForceModel& f, StepSums& sums,
                        const Update& update) {
        const Index n = f.vertexCount();
        const auto& m = f.masses();
        const auto& inv_m = f.inverseMasses();
        const Vec3 g = f.gravity();
        const Vec3 wind_force = f.material().air_friction * f.material().wind;
        const bool ext_used = f.externalForcesUsed();
        const Vec3* ext = f.externalForces().data();
        const Index blocks = Index(partial_.size());
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index b = 0; b < blocks; ++b) {
            StepSums p;
            const Index begin = b * kSumBlock, end = std::min(n, (b + 1) * kSumBlock);
            if (ext_used) {
                for (Index i = begin; i < end; ++i) {
                    const Vec3 x0 = in.x[i], v0 = in.v[i];
                    Vec3 x1, v1;
                    update(i, x0, v0, x1, v1);
                    out.x[i] = x1, out.v[i] = v1;
                    const Vec3 dx = x1 - x0;
                    const Vec3 force = m[i] * g + wind_force + ext[i];
                    p.work += force.dot(dx);
                    p.kinetic0 += m[i] * v0.squaredNorm();
                    p.kinetic1 += m[i] * v1.squaredNorm();
                    p.force_sq_per_mass += force.squaredNorm() * inv_m[i];  // pinned: 0
                    p.moved += f.incidentStiffness(i) * dx.squaredNorm();
                }
            } else {
                // No external buffer: F_i = m_i g + w, so sum F.dx = g.(sum m dx) + w.(sum dx),
                // and sum |F|^2 / m is a constant of the cloth (StepSums::force_sq_per_mass
                // is filled in below from the pin-free sums of m, 1 and 1/m).
                Vec3 mdx = Vec3::Zero(), sdx = Vec3::Zero();
                for (Index i = begin; i < end; ++i) {
                    const Vec3 x0 = in.x[i], v0 = in.v[i];
                    Vec3 x1, v1;
                    update(i, x0, v0, x1, v1);
                    out.x[i] = x1, out.v[i] = v1;
                    const Vec3 dx = x1 - x0;
                    mdx += m[i] * dx, sdx += dx;
                    p.kinetic0 += m[i] * v0.squaredNorm();
                    p.kinetic1 += m[i] * v1.squaredNorm();
                    p.moved += f.incidentStiffness(i) * dx.squaredNorm();
                }
                p.work = g.dot(mdx) + wind_force.dot(sdx);
            }
            partial_[b] = p;
        }
        sums = StepSums{};
        for (const StepSums& p : partial_) {
            sums.work += p.work;
            sums.kinetic0 += p.kinetic0, sums.kinetic1 += p.kinetic1;
            sums.force_sq_per_mass += p.force_sq_per_mass, sums.moved += p.moved;
        }
        if (!ext_used) sums.force_sq_per_mass = f.appliedForceSquaredPerMass(wind_force);
        // Non-finite x1 or v1 make kinetic1 or moved non-finite (both are sums of
        // non-negative terms: nothing cancels; K_i = 0 gives 0 * inf = NaN).
        sums.finite = sums.kinetic1 + sums.moved;
    }
    std::vector<StepSums> partial_;

    // The consistent form's strength for this h (filter_schedule.h): the top mode is
    // measured at the first step's positions, the strength recomputed when h changes.
    // Returns whether the filter acts in this step (false: the unfiltered step, bit for bit).
    bool prepareFilter(const Vec3Array& x, const ForceModel& f, Real h) {
        if (!filter_) return false;
        if (form_ == FilterForm::Thesis) return true;
        if (!modes_ready_) {
            modes_ = analyseFilterModes(f, x, *filter_);
            modes_ready_ = true;
        }
        if (h != strength_dt_) {
            filter_->setStrength(consistentStrength(kind(), h, modes_));
            strength_dt_ = h;
        }
        return filter_->strength() > 0;
    }

  public:
    void saveState(BinaryWriter& out) const override {
        out.boolean(modes_ready_);
        out.vector(modes_.modes);
        out.real(strength_dt_);
        out.real(filter_ ? filter_->strength() : 0);
    }
    void loadState(BinaryReader& in) override {
        modes_ready_ = in.boolean();
        modes_.modes = in.vector<FilterMode>();
        strength_dt_ = in.real();
        const Real strength = in.real();
        if (filter_) filter_->setStrength(strength);
    }

  protected:
    void filter(Vec3Array& v) const {
        if (filter_ && filter_->strength() > 0) filter_->apply(v);
    }
    std::unique_ptr<VelocityFilter> filter_;
    FilterForm form_;
    FilterModes modes_;
    bool modes_ready_ = false;
    Real strength_dt_ = -1;
    Vec3Array a_, a2_, x2_, v2_, dx_, dv_;
    Vec3Array filter_dv_;  // VelocityFilter::filteredInOrder's workspace: zero between sweeps
};

Index count(const Vec3Array& v) { return static_cast<Index>(v.size()); }

class ForwardEuler final : public ExplicitIntegrator {
  public:
    using ExplicitIntegrator::ExplicitIntegrator;
    IntegratorKind kind() const override { return IntegratorKind::ForwardEuler; }
    void step(ClothState& s, const ForceModel& f, Real h) override {
        prepareFilter(s.x, f, h);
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
        if (!prepareFilter(s.x, f, h)) {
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
        kick(s.x, s.v, f, h);
        const Vec3* w = a_.data();
        if (VelocityFilter::sequential(n)) {
            for (Index i = 0; i < n; ++i) {
                s.v[i] = filter_->filteredInOrder(i, w, filter_dv_.data());
                s.x[i] += h * s.v[i];
            }
        } else {
#pragma omp parallel for schedule(static)
            for (Index i = 0; i < n; ++i) {
                s.v[i] = filter_->filteredGather(i, w);
                s.x[i] += h * s.v[i];
            }
        }
    }
    // Algorithm 1's unfiltered velocity w = v + h f m^-1, into a_ (forces, then one vertex
    // pass). The filter's gather needs every neighbour's w, so this pass cannot join the
    // update loop; the filter itself does (no separate pass over the springs).
    void kick(const Vec3Array& x, const Vec3Array& v, const ForceModel& f, Real h) {
        f.computeForces(x, v, a_);
        const auto& inv_m = f.inverseMasses();
        const Index n = count(x);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) a_[i] = v[i] + h * (a_[i] * inv_m[i]);
    }
    // The same arithmetic as step(), with the new state written to `out` and the check
    // sums gathered by the last loop (Cloth::step: no backup copies, no check pass).
    bool stepInto(const ClothState& in, ClothState& out, const ForceModel& f, Real h,
                  StepSums& sums) override {
        const Index n = count(in.x);
        out.x.resize(n), out.v.resize(n);  // no-ops once warm
        if (!prepareFilter(in.x, f, h)) {
            f.computeForces(in.x, in.v, a_);
            const auto& inv_m = f.inverseMasses();
            updateWithSums(in, out, f, sums,
                           [&](Index i, const Vec3& x0, const Vec3& v0, Vec3& x1, Vec3& v1) {
                               v1 = v0 + h * (a_[i] * inv_m[i]);
                               x1 = x0 + h * v1;
                           });
            return true;
        }
        // Algorithm 1's exchange fused into the update loop: one thread sweeps the vertices
        // in order and evaluates each exchange once (filteredInOrder); with more threads
        // each vertex gathers its exchanges (the same terms in the same order).
        kick(in.x, in.v, f, h);
        const Vec3* w = a_.data();
        if (VelocityFilter::sequential(n)) {
            Vec3* dv = filter_dv_.data();
            updateWithSums(in, out, f, sums,
                           [&](Index i, const Vec3& x0, const Vec3&, Vec3& x1, Vec3& v1) {
                               v1 = filter_->filteredInOrder(i, w, dv);
                               x1 = x0 + h * v1;
                           });
        } else {
            updateWithSums(in, out, f, sums,
                           [&](Index i, const Vec3& x0, const Vec3&, Vec3& x1, Vec3& v1) {
                               v1 = filter_->filteredGather(i, w);
                               x1 = x0 + h * v1;
                           });
        }
        return true;
    }
};

class VelocityVerlet final : public ExplicitIntegrator {
  public:
    using ExplicitIntegrator::ExplicitIntegrator;
    IntegratorKind kind() const override { return IntegratorKind::Verlet; }
    void step(ClothState& s, const ForceModel& f, Real h) override {
        // Kick-drift-kick. The second kick needs a(x1, v1), and the damping forces depend
        // on v1, which is not known yet: they are evaluated at the Euler prediction
        // v0 + h a0, which is O(h^2) from v1, so the step stays second order on a damped
        // cloth (the half-step velocity, O(h) off, made it first order). Without damping
        // the forces ignore the velocity and the step is the plain velocity Verlet.
        const Index n = count(s.x);
        if (prepareFilter(s.x, f, h)) {
            filteredStep(s, f, h);
            return;
        }
        f.computeAccelerations(s.x, s.v, a_);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) {
            v2_[i] = s.v[i] + h * a_[i];
            s.v[i] += 0.5 * h * a_[i];
            s.x[i] += h * s.v[i];
        }
        f.computeAccelerations(s.x, v2_, a_);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) s.v[i] += 0.5 * h * a_[i];
    }

  private:
    // Kick, filter, drift, kick, filter: the filter acts on the half-step velocity that
    // moves the positions, as Algorithm 1 does for symplectic Euler, and on the new
    // velocity. Filtering after the step only bought nothing: on a mode (theta = h^2 w^2,
    // filter factor g) the step diag(1, g) S has trace (1 + g)(1 - theta/2) and
    // determinant g, stable while theta <= 4 whatever g. With the half-step velocity
    // filtered the trace is 1 + g - g theta (symplectic Euler's), stable while
    // g theta <= 2 (1 + g). The second filter is for strongly damped cloths, whose limit
    // the second kick's damping sets: on scenes/stiff_sheet.tomato (projected damping
    // 0.5) the half-step filter alone bought 1.03x, both 1.85x.
    void filteredStep(ClothState& s, const ForceModel& f, Real h) {
        const Index n = count(s.x);
        f.computeAccelerations(s.x, s.v, a_);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) s.v[i] += 0.5 * h * a_[i];
        filter(s.v);
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
        for (Index i = 0; i < n; ++i) {
            s.x[i] += h * s.v[i];
            v2_[i] = s.v[i] + 0.5 * h * a_[i];  // the damping forces' estimate of v1
        }
        f.computeAccelerations(s.x, v2_, a_);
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
        // With the filter, each stage's position slope is its filtered velocity F v_k and
        // the new velocity is filtered once more: on a mode with filter factor g the step
        // is RK4 on x' = g v, v' = -w^2 x - c v (a mode slowed by g), then diag(1, g). That
        // holds g h^2 w^2 <= 8 and more; filtering only after the step (diag(1, g) R, R the
        // RK4 map, whose diagonal entries are equal) held the undamped limit to 1.08x.
        const bool filtered = prepareFilter(s.x, f, h);
        f.computeAccelerations(s.x, s.v, a_);
        for (int k = 0; k < 4; ++k) {
            // Slope k is (v2, a) where v2 is the stage velocity (s.v for k = 0).
            const Vec3Array* vk = (k == 0) ? &s.v : &v2_;
            if (filtered) {
                filtered_v_ = *vk;
                filter(filtered_v_);
                vk = &filtered_v_;
            }
#pragma omp parallel for schedule(static) if (n >= kParallelMinimum)
            for (Index i = 0; i < n; ++i) {
                const Vec3 kv = (*vk)[i], ka = a_[i];
                if (k == 0)
                    dx_[i] = kv, dv_[i] = ka;
                else
                    dx_[i] += weight[k] * kv, dv_[i] += weight[k] * ka;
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
        if (filtered) filter(s.v);
    }

  private:
    Vec3Array filtered_v_;
};

}  // namespace

std::unique_ptr<Integrator> makeExplicitIntegrator(IntegratorKind kind, const ForceModel& forces,
                                                   Real lambda, FilterNeighbours neighbours,
                                                   FilterForm form) {
    switch (kind) {
        case IntegratorKind::ForwardEuler:
            return std::make_unique<ForwardEuler>(forces, lambda, neighbours, form);
        case IntegratorKind::SymplecticEuler:
            return std::make_unique<SymplecticEuler>(forces, lambda, neighbours, form);
        case IntegratorKind::Verlet:
            return std::make_unique<VelocityVerlet>(forces, lambda, neighbours, form);
        case IntegratorKind::RK4:
            return std::make_unique<RungeKutta4>(forces, lambda, neighbours, form);
        default:
            throw InputError("not an explicit integrator: " + std::string(toString(kind)));
    }
}

}  // namespace tomato::cloth
