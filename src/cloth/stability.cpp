#include "cloth/stability.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "cloth/cloth.h"
#include "cloth/integrator.h"
#include "cloth/jacobian_assembly.h"
#include "cloth/velocity_filter.h"
#include "core/error.h"

namespace tomato::cloth {

namespace {

constexpr Real kInfinity = std::numeric_limits<Real>::infinity();

bool anyFree(const ForceModel& f) {
    for (Index i = 0; i < f.vertexCount(); ++i)
        if (!f.isPinned(i)) return true;
    return false;
}

}  // namespace

Real largestEigenvalue(const ForceModel& forces, const Vec3Array& x, Real filter_lambda,
                       const PowerMethodOptions& options) {
    return filteredSpectrum(forces, x, filter_lambda, options).k0;
}

namespace {
FilteredSpectrum powerMethod(const ForceModel& forces, const Vec3Array& x, Real filter_lambda,
                             const PowerMethodOptions& options, VectorX* mode);
}

FilteredSpectrum filteredSpectrum(const ForceModel& forces, const Vec3Array& x, Real filter_lambda,
                                  const PowerMethodOptions& options) {
    return powerMethod(forces, x, filter_lambda, options, nullptr);
}

Vec3Array stiffestMode(const ForceModel& forces, const Vec3Array& x) {
    VectorX v;
    powerMethod(forces, x, 0, {}, &v);
    Vec3Array mode(forces.vertexCount(), Vec3::Zero());
    if (v.size() == 3 * forces.vertexCount())
        for (Index i = 0; i < forces.vertexCount(); ++i) mode[i] = v.segment<3>(3 * i);
    return mode;
}

namespace {
FilteredSpectrum powerMethod(const ForceModel& forces, const Vec3Array& x, Real filter_lambda,
                             const PowerMethodOptions& options, VectorX* mode) {
    if (!anyFree(forces) || forces.springs().empty()) return {};
    const Index n = forces.vertexCount();
    JacobianAssembly assembly(forces);
    // K = -df/dx (definite). Pinned rows/columns are cut; M^-1 is zero there.
    const Vec3Array v0(n, Vec3::Zero());
    assembly.fill(x, v0, 0, 0, -1, JacobianMode::Definite, true);
    const SparseMatrix& K = assembly.matrix();
    std::unique_ptr<VelocityFilter> filter;
    if (filter_lambda > 0) filter = std::make_unique<VelocityFilter>(forces, filter_lambda);
    const auto& inv_m = forces.inverseMasses();
    const auto& m = forces.masses();

    // Algorithm 2, line 1: a random start vector (fixed seed: reproducible).
    std::mt19937 rng(12345);
    std::uniform_real_distribution<Real> uni(-1, 1);
    VectorX v(3 * n), y(3 * n);
    for (Index i = 0; i < 3 * n; ++i) v[i] = inv_m[i / 3] > 0 ? uni(rng) : 0;
    Vec3Array as_vec3(n);
    Real estimate = 0, previous = -1, factor = 1;
    for (int it = 0; it < options.max_iterations; ++it) {
        y.noalias() = K * v;  // line 3: v <- A v, with A = M^-1 K
        Real quotient_num = v.dot(y), quotient_den = 0;
        for (Index i = 0; i < 3 * n; ++i) {
            quotient_den += m[i / 3] * v[i] * v[i] * (inv_m[i / 3] > 0 ? 1 : 0);
            y[i] *= inv_m[i / 3];
        }
        const Real alpha = y.cwiseAbs().maxCoeff();  // line 4
        if (!(alpha > 0)) return {};
        // Without the filter the Rayleigh quotient v.Kv / v.Mv (M^-1 K is symmetric in the
        // M inner product) is the sharper estimate; with it, Algorithm 2's alpha.
        estimate = filter ? alpha : quotient_num / quotient_den;
        v = y / alpha;  // line 5
        if (filter) {   // line 6
            for (Index i = 0; i < n; ++i) as_vec3[i] = v.segment<3>(3 * i);
            filter->apply(as_vec3);
            Real num = 0, den = 0;  // the filter's factor on this mode, M inner product
            for (Index i = 0; i < n; ++i) {
                const Vec3 u = v.segment<3>(3 * i);
                num += m[i] * u.dot(as_vec3[i]);
                den += m[i] * u.squaredNorm();
                v.segment<3>(3 * i) = as_vec3[i];
            }
            if (den > 0) factor = std::clamp<Real>(num / den, 1e-12, 1);
        }
        if (it > 10 && std::abs(estimate - previous) <= options.tolerance * estimate) break;
        previous = estimate;
    }
    if (mode) *mode = v;
    return {estimate, filter ? factor : 1};
}
}  // namespace

Real denseLargestEigenvalue(const ForceModel& forces, const Vec3Array& x) {
    const Index n = forces.vertexCount();
    if (n > 2000) throw InputError("dense eigen solve is for small meshes (<= 2000 vertices)");
    if (!anyFree(forces) || forces.springs().empty()) return 0;
    JacobianAssembly assembly(forces);
    assembly.fill(x, Vec3Array(n, Vec3::Zero()), 0, 0, -1, JacobianMode::Definite, true);
    Eigen::MatrixXd K = Eigen::MatrixXd(assembly.matrix());
    std::vector<Index> free;
    for (Index i = 0; i < 3 * n; ++i)
        if (!forces.isPinned(i / 3)) free.push_back(i);
    const Index nf = static_cast<Index>(free.size());
    Eigen::MatrixXd S(nf, nf);
    for (Index a = 0; a < nf; ++a)
        for (Index b = 0; b < nf; ++b)
            S(a, b) = K(free[a], free[b]) /
                      std::sqrt(forces.masses()[free[a] / 3] * forces.masses()[free[b] / 3]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S, Eigen::EigenvaluesOnly);
    return es.eigenvalues().maxCoeff();
}

Real undampedBound(IntegratorKind kind, Real k0, Real g) {
    if (isImplicit(kind) || !(k0 > 0)) return kInfinity;
    if (kind == IntegratorKind::RK4) return 2 * std::sqrt(2.0) / std::sqrt(k0);
    if (kind == IntegratorKind::SymplecticEuler && g < 1) return std::sqrt(2 * (1 + g) / k0);
    return 2 / std::sqrt(k0);  // eq. 4.18
}

Real gershgorinK0(const ForceModel& f) {
    // Row sums of |M^-1/2 K M^-1/2| over free vertices: a spring (i, j) puts a block of
    // norm <= k on the diagonal of i and of j and on the off-diagonal between them.
    const auto& m = f.masses();
    std::vector<Real> row(f.vertexCount(), 0);
    for (const Spring& s : f.springs()) {
        const Real k = std::abs(s.stiffness), cross = k / std::sqrt(m[s.i] * m[s.j]);
        row[s.i] += k / m[s.i] + cross;
        row[s.j] += k / m[s.j] + cross;
    }
    for (const DragForce& d : f.drags()) row[d.vertex] += std::abs(d.stiffness) / m[d.vertex];
    Real k0 = 0;
    for (Index i = 0; i < f.vertexCount(); ++i)
        if (!f.isPinned(i)) k0 = std::max(k0, row[i]);
    return k0;
}

namespace {

// J of one step of `settings` at (x, v) and dt, applied in the coordinates
// z = sqrt(m) (x, dt v) (stability.h): z = [x of every vertex, then v], pinned entries 0.
class StepMap {
  public:
    // `integrator`: the step to linearise, shared across the dts of one prediction (the
    // filter's modes are measured once, at its first step; only the strength follows dt).
    StepMap(const ForceModel& f, Integrator& integrator, Real dt, const Vec3Array& x,
            const Vec3Array& v)
        : f_(f), dt_(dt), x0_(x), v0_(v), n_(f.vertexCount()), integrator_(&integrator) {
        if (isImplicit(integrator.kind()))
            throw InputError("the step-map radius is for explicit integrators");
        ClothState base{x, v, {}, {}, false};
        integrator_->step(base, f, dt);
        base_x_ = std::move(base.x), base_v_ = std::move(base.v);
        sqrt_m_.resize(n_);
        for (Index i = 0; i < n_; ++i) sqrt_m_[i] = std::sqrt(f.masses()[i]);
        // Perturbation size: 1e-6 of the mean rest length. Rounding then costs ~1e-16/1e-6
        // relative and the springs' curvature ~1e-6: both far below the tolerances on the
        // radius (1e-3).
        Real rest = 0;
        std::size_t count = 0;
        for (const Spring& s : f.springs())
            if (s.rest > 0) rest += s.rest, ++count;
        delta_ = 1e-6 * (count ? rest / Real(count) : 1);
        state_.x.resize(n_), state_.v.resize(n_);
    }
    Index size() const { return 6 * n_; }
    bool free(Index dof) const { return !f_.isPinned((dof % (3 * n_)) / 3); }

    void apply(const VectorX& z, VectorX& out) {
        Real largest = 0;  // largest displacement the perturbation z makes, in metres
        for (Index i = 0; i < n_; ++i) {
            const Real inv = 1 / sqrt_m_[i];
            largest = std::max(largest, inv * z.segment<3>(3 * i).cwiseAbs().maxCoeff());
            largest = std::max(largest, inv * z.segment<3>(3 * (n_ + i)).cwiseAbs().maxCoeff());
        }
        out.setZero(z.size());
        if (!(largest > 0)) return;
        const Real eps = delta_ / largest;
        for (Index i = 0; i < n_; ++i) {
            const bool pinned = f_.isPinned(i);
            const Real inv = pinned ? 0 : eps / sqrt_m_[i];
            state_.x[i] = x0_[i] + inv * Vec3(z.segment<3>(3 * i));
            state_.v[i] = v0_[i] + (inv / dt_) * Vec3(z.segment<3>(3 * (n_ + i)));
        }
        state_.has_history = false;
        integrator_->step(state_, f_, dt_);
        for (Index i = 0; i < n_; ++i) {
            if (f_.isPinned(i)) continue;
            const Real s = sqrt_m_[i] / eps;
            out.segment<3>(3 * i) = s * (state_.x[i] - base_x_[i]);
            out.segment<3>(3 * (n_ + i)) = (s * dt_) * (state_.v[i] - base_v_[i]);
        }
    }

  private:
    const ForceModel& f_;
    Real dt_;
    const Vec3Array &x0_, &v0_;
    Index n_;
    Integrator* integrator_;
    Vec3Array base_x_, base_v_;
    std::vector<Real> sqrt_m_;
    Real delta_ = 1e-6;
    ClothState state_;
};

Real largestModulus(const Eigen::MatrixXd& H, Index& which, Eigen::VectorXcd* vector) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(H, vector != nullptr);
    const Eigen::VectorXcd ev = es.eigenvalues();
    Real radius = 0;
    which = 0;
    for (Index i = 0; i < ev.size(); ++i)
        if (std::abs(ev[i]) > radius) radius = std::abs(ev[i]), which = i;
    if (vector) *vector = es.eigenvectors().col(which);
    return radius;
}

// The largest modulus among the converged Ritz values of an Arnoldi factorisation
// S V_k = V_k H + beta v_{k+1} e_k^T: the pair (theta, V_k u) has residual
// beta |u_k| (|u| = 1). Unconverged Ritz values are not eigenvalues: with a non-normal
// S (a step map is: the free drift of a mode with no stiffness is a Jordan block at 1,
// and a low-frequency mode of symplectic Euler is nearly one in any simple norm) they lie
// anywhere in its field of values, which reaches outside the unit circle when no
// eigenvalue does. `restart` gets the Ritz vector (coefficients) of the value returned.
//
// Ritz values within `slow` of 1 are not counted either. They belong to the slow modes,
// where a consistent integrator is accurate: theta ~ e^(dt lambda) with Re lambda <= 0, so
// |theta| <= 1 + O(|theta - 1|^2) (about 4.5e-4 at 0.03, below the growth tolerance). They
// are also where the drift's Jordan blocks sit, and near a defective eigenvalue a Ritz
// value with residual r can be off by sqrt(r): counting them would report growth that is
// not there.
Real convergedRadius(const Eigen::MatrixXd& H, Real beta, Real residual_tolerance, Real slow,
                     Eigen::VectorXd& restart, Real& unconverged) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(H, true);
    const Eigen::VectorXcd ev = es.eigenvalues();
    // eigenvectors() builds the complex matrix anew at every call: once here.
    const Eigen::MatrixXcd vectors = es.eigenvectors();
    const Index k = H.rows();
    Real radius = 0;
    unconverged = 0;
    Index top = -1;
    for (Index i = 0; i < ev.size(); ++i) {
        if (std::abs(ev[i] - 1.0) < slow) continue;
        if (top < 0 || std::abs(ev[i]) > std::abs(ev[top])) top = i;
        const Real residual = beta * std::abs(vectors(k - 1, i)) / vectors.col(i).norm();
        if (residual <= residual_tolerance * std::max<Real>(1, std::abs(ev[i])))
            radius = std::max(radius, std::abs(ev[i]));
        else  // (theta, r): an eigenvalue of J + E with |E| = r lies at theta, so |theta| - r
            unconverged = std::max(unconverged, std::abs(ev[i]) - residual);
    }
    // Restart towards the dominant Ritz value, converged or not: where it is an outlier
    // still converging, the next cycle finishes it; its real and imaginary parts span the
    // pair's plane and their sum lies in it.
    if (top < 0) return restart.resize(0), radius;
    const Eigen::VectorXcd u = vectors.col(top);
    restart = u.real() + u.imag();
    return radius;
}

}  // namespace

namespace {

Real radiusOf(const ForceModel& forces, Integrator& integrator, Real dt, const Vec3Array& x,
              const Vec3Array& v, const StepMapOptions& o, long long* steps) {
    if (!anyFree(forces)) return 0;
    StepMap J(forces, integrator, dt, x, v);
    if (steps) ++*steps;  // the base step
    const Index N = J.size();
    std::mt19937 rng(o.seed);
    std::uniform_real_distribution<Real> uni(-1, 1);
    VectorX q(N);
    for (Index i = 0; i < N; ++i) q[i] = J.free(i) ? uni(rng) : 0;
    q.normalize();
    const int m = std::max(2, std::min<int>(o.krylov_dimension, int(N)));
    Eigen::MatrixXd V(N, m + 1), H;
    VectorX w(N);
    Real radius = 0, pending = 0;
    const Real outside = 1 + o.growth_tolerance;
    const int cycles = std::max(1, o.cycles), max_cycles = std::max(cycles, o.max_cycles);
    for (int cycle = 0; cycle < max_cycles; ++cycle) {
        V.col(0) = q;
        H.setZero(m + 1, m);
        int k = m;
        for (int j = 0; j < m; ++j) {
            J.apply(V.col(j), w);
            if (steps) ++*steps;
            // A step that overflows is as unstable as it gets (and NaN must not read as
            // "nothing grew").
            if (!w.allFinite()) return kInfinity;
            // Modified Gram-Schmidt, twice (the basis must stay orthogonal to the last bit).
            for (int pass = 0; pass < 2; ++pass)
                for (int i = 0; i <= j; ++i) {
                    const Real h = V.col(i).dot(w);
                    H(i, j) += h;
                    w -= h * V.col(i);
                }
            const Real norm = w.norm();
            H(j + 1, j) = norm;
            if (!(norm >
                  1e-12 * H.col(j).norm())) {  // invariant subspace: its Ritz values are exact
                k = j + 1;
                break;
            }
            V.col(j + 1) = w / norm;
        }
        Eigen::VectorXd u;
        const Real beta = k < m ? 0 : H(m, m - 1);
        radius = std::max(radius, convergedRadius(H.topLeftCorner(k, k), beta, o.residual_tolerance,
                                                  o.slow_mode_distance, u, pending));
        if (!std::isfinite(radius) || !std::isfinite(pending)) return kInfinity;
        if (k < m || u.size() == 0) break;  // exact (an invariant subspace), or nothing to refine
        if (radius > o.stop_above) break;   // the caller's question is answered
        // Past the planned cycles, go on only while an unconverged Ritz value lies outside
        // the stability limit: it is either growth not yet resolved (a dense cluster of
        // stiff modes on a large mesh: nothing converges near the limit) or a non-normal
        // artefact that further restarts dissolve.
        if (cycle + 1 >= cycles && !(pending > std::max(outside, radius))) break;
        q = V.leftCols(k) * u;
        if (!(q.norm() > 0)) break;
        q.normalize();
    }
    // Never call a dt stable because nothing converged: an unconverged Ritz value theta
    // with residual r still outside the limit after every restart counts as |theta| - r,
    // the least modulus an eigenvalue within r of it has. Far past the limit on a large
    // mesh (a dense cluster of stiff modes, nothing converges to 1e-4) that is the growth
    // itself; near the limit it is below |theta|, which keeps the non-normal artefacts
    // out (Ritz values lie in the field of values of J, which reaches outside the unit
    // circle where no eigenvalue does: undamped symplectic Euler and Verlet).
    if (pending > outside) radius = std::max(radius, pending);
    return radius;
}

std::unique_ptr<Integrator> explicitStep(const IntegratorSettings& settings, const ForceModel& f) {
    if (isImplicit(settings.kind))
        throw InputError("the step-map radius is for explicit integrators");
    return makeIntegrator(settings, f);
}

}  // namespace

Real stepMapRadius(const ForceModel& forces, const IntegratorSettings& settings, Real dt,
                   const Vec3Array& x, const Vec3Array& v, const StepMapOptions& o,
                   long long* steps) {
    if (!anyFree(forces)) return 0;
    const auto integrator = explicitStep(settings, forces);
    return radiusOf(forces, *integrator, dt, x, v, o, steps);
}

Real denseStepMapRadius(const ForceModel& forces, const IntegratorSettings& settings, Real dt,
                        const Vec3Array& x, const Vec3Array& v) {
    if (forces.vertexCount() > 400)
        throw InputError("dense step map is for small meshes (<= 400 vertices)");
    if (!anyFree(forces)) return 0;
    const auto integrator = explicitStep(settings, forces);
    StepMap J(forces, *integrator, dt, x, v);
    const Index N = J.size();
    std::vector<Index> free;
    for (Index i = 0; i < N; ++i)
        if (J.free(i)) free.push_back(i);
    const Index nf = Index(free.size());
    Eigen::MatrixXd A(nf, nf);
    VectorX e = VectorX::Zero(N), col(N);
    for (Index b = 0; b < nf; ++b) {
        e[free[b]] = 1;
        J.apply(e, col);
        e[free[b]] = 0;
        for (Index a = 0; a < nf; ++a) A(a, b) = col[free[a]];
    }
    Index which = 0;
    return largestModulus(A, which, nullptr);
}

StepMapPrediction predictMaxDt(const ForceModel& forces, const IntegratorSettings& settings,
                               const Vec3Array& x, const Vec3Array& v, const StepMapOptions& o) {
    StepMapPrediction p;
    if (isImplicit(settings.kind) || !anyFree(forces)) return p;
    StepMapOptions quick = o;
    quick.stop_above = 1 + o.growth_tolerance;  // a first cycle that sees growth settles it
    const auto integrator = explicitStep(settings, forces);
    const auto stable = [&](Real dt) {
        ++p.radius_evaluations;
        return radiusOf(forces, *integrator, dt, x, v, quick, &p.steps) <= 1 + o.growth_tolerance;
    };
    const Real kg = gershgorinK0(forces);
    const Real dt0 = kg > 0 ? 2 / std::sqrt(kg) : 1;
    Real lo = dt0, hi = dt0;
    if (stable(dt0)) {
        // Stable up to 2^40 dt0: no limit the analysis can see (nothing stiff, nothing growing).
        for (int k = 0; k < 40 && stable(hi *= 2); ++k) lo = hi;
        if (lo == hi) return p;
    } else {
        while (!stable(lo /= 2))
            if (lo < 1e-12 * dt0) return p.dt_max = 0, p;
        hi = 2 * lo;
    }
    while (hi > (1 + o.relative_tolerance) * lo) {
        const Real mid = std::sqrt(lo * hi);
        (stable(mid) ? lo : hi) = mid;
    }
    p.dt_max = lo;
    return p;
}

bool boxermanStable(Real dt, Real k0, Real damping_per_mass) {
    return dt * (dt * k0 + 2 * damping_per_mass) <= 0.5;  // eq. 4.6 divided through by m
}

Real boxermanMaxDt(Real k0, Real c) {
    // Positive root of k0 dt^2 + 2 c dt - 0.5 = 0.
    if (k0 <= 0) return c > 0 ? 0.25 / c : kInfinity;
    return (-2 * c + std::sqrt(4 * c * c + 2 * k0)) / (2 * k0);
}

namespace {

bool trialStable(const ClothMesh& mesh, const Material& material, const std::vector<Index>& pinned,
                 IntegratorSettings settings, Real dt, const EmpiricalOptions& o) {
    if (!(dt > 0) || !std::isfinite(dt)) return false;
    settings.dt = dt;
    Cloth cloth(mesh, material, pinned, settings);
    // Perturb the free vertices from rest so every mode carries some energy, all by the
    // same fraction of the mesh's shortest spring. Each spring then holds about the same
    // energy (k (dl)^2 with equal k and dl), whatever its length. A fraction of each
    // vertex's own shortest spring gave the big cells of a graded mesh (1e3 in mass)
    // 1e6 times the energy of the small ones, where the stiffest modes live: those grew
    // unseen under it and the bisection landed 1.8x above the dt of radius 1 + tol. A
    // fraction of the mean length would fold the small cells (not a small perturbation).
    Real shortest = kInfinity;
    for (const Spring& s : cloth.springs())
        if (s.rest > 0) shortest = std::min(shortest, s.rest);
    if (!std::isfinite(shortest)) shortest = 1;
    auto st = cloth.saveState();
    std::mt19937 rng(o.seed);
    std::uniform_real_distribution<Real> uni(-1, 1);
    std::vector<char> is_pinned(cloth.vertexCount(), 0);
    for (Index p : pinned) is_pinned[p] = 1;
    // Most of the displacement along the stiffest mode of M^-1 K (power method, no step
    // of the cloth): the mode whose growth sets the limit of every explicit integrator
    // here (forward Euler's rho^2 = (1 - dt c)^2 + dt^2 w^2 grows with w at a given
    // damping), the rest random, so that every mode is excited. A mode holding a share f
    // of the energy shows its growth only once f rho^(2 steps) >= 10: with half the
    // displacement random, forward Euler with weak damping (whose growth rises slowly
    // with dt) came out 10-13 % above the dt of radius 1 + tol.
    Vec3Array mode = stiffestMode(cloth.forceModel(), st.x);
    Real largest = 0;
    for (Index i = 0; i < cloth.vertexCount(); ++i)
        if (!is_pinned[i]) largest = std::max(largest, mode[i].cwiseAbs().maxCoeff());
    const Real along =
        o.mode_share > 0 && largest > 0 ? o.mode_share * o.perturbation * shortest / largest : 0;
    for (Index i = 0; i < cloth.vertexCount(); ++i)
        if (!is_pinned[i])
            st.x[i] += (1 - o.mode_share) * o.perturbation * shortest *
                           Vec3(uni(rng), uni(rng), uni(rng)) +
                       along * mode[i];
    // The integrator's own steps, without Cloth::step's guard: that rejects a step whose
    // energy rose 10x, and symplectic Euler near its limit swings the true energy of a
    // mode by (1 + h w / 2) / (1 - h w / 2) along its (stable) orbit, 13x at 0.86 of
    // eq. 4.18: from a start along the stiffest mode the guard failed trials that were
    // stable. What is tested is the integration; growth is judged on the energy below.
    // No gravity: the force model's is zero until a Cloth::step sets it.
    const ForceModel& f = cloth.forceModel();
    const auto integrator = makeIntegrator(settings, f);
    ClothState state{st.x, st.v, {}, {}, false};
    const auto energy = [&] {
        return f.kineticEnergy(state.v) + f.springEnergy(state.x) + f.dragEnergy(state.x);
    };
    const Real e0 = energy();
    // Unstable when the energy's envelope rises 10x above the least it has been, not only
    // above its start: damping takes energy out of every stable mode, while a growing mode
    // that held a tiny share at the start is hidden under the decaying ones for most of the
    // run (forward Euler with strong spring damping at radius 1.01: the energy falls 1e7 in
    // 300 steps, then the growing mode lifts it 1e5 by step 1000 and still ends below the
    // start). The envelope is the largest energy of each tenth of the run: a stable mode's
    // energy is not constant over its orbit (symplectic Euler near its limit conserves a
    // modified energy; the true one swings by large factors within a few steps), but its
    // maximum over a block is. The floor 1e-16 e0 keeps rounding noise (~1e-25 e0) out.
    //
    // Unstable also when the envelope grows at the rate that defines instability: 10x in
    // energy per o.steps steps, i.e. sqrt(10) between blocks half a run apart. That is the
    // prediction's threshold (radius 1 + growth_tolerance) read off the run, whatever
    // share of the start the growing mode held. The 10x-above-the-low-point test alone
    // needs f rho^(2 steps) >= 10 for a mode holding the share f: where the radius rises
    // slowly with dt (forward Euler, weak damping: rho^2 = 1 + h^2 w^2 - h c ..) that
    // put the bisection 10-30 % above the dt of radius 1 + tol.
    const int block = std::max(1, o.steps / 10);
    const Real floor = 1e-16 * e0;
    std::vector<Real> envelopes;
    Real least = kInfinity, envelope = 0;
    for (int k = 0; k < o.steps; ++k) {
        integrator->step(state, f, dt);
        if (!integrator->lastSolveSucceeded()) return false;
        const Real e = energy();
        if (!std::isfinite(e)) return false;  // NaN or inf anywhere in x or v reaches e
        envelope = std::max(envelope, e);
        if ((k + 1) % block && k + 1 < o.steps) continue;
        // Envelopes against envelopes: the start e0 may sit anywhere on a stable mode's
        // orbit (symplectic Euler at 0.9 of eq. 4.18 from a displaced rest shape: the
        // orbit's maximum is 19x e0), so the first block is held to 100x e0 only (an
        // orbit swing of 100 is hw = 1.96, 0.98 of eq. 4.18), the others to 10x the least
        // envelope before them. The 100x is what sees a fast blow-up that saturates in
        // the first block (forward Euler, spring damping 1 at radius 1.38: 2e7 e0 by step
        // 100, flat after).
        if (envelope > (envelopes.empty() ? 100 * e0 : 10 * std::max(least, floor))) return false;
        envelopes.push_back(envelope);
        const std::size_t b = envelopes.size();
        if (b > 5 && envelope > std::sqrt(10.0) * std::max(envelopes[b - 6], floor)) return false;
        least = std::min(least, envelope);
        envelope = 0;
    }
    return true;
}

}  // namespace

bool empiricallyStable(const ClothMesh& mesh, const Material& material,
                       const std::vector<Index>& pinned, const IntegratorSettings& settings,
                       Real dt, const EmpiricalOptions& o) {
    return trialStable(mesh, material, pinned, settings, dt, o);
}

Real empiricalMaxDt(const ClothMesh& mesh, const Material& material,
                    const std::vector<Index>& pinned, const IntegratorSettings& settings,
                    const EmpiricalOptions& o) {
    Real lo = o.dt_low, hi = o.dt_high;
    if (lo <= 0 || hi <= 0) {
        Cloth probe(mesh, material, pinned, settings);
        const Real kg = gershgorinK0(probe.forceModel());
        Real guess = kg > 0 ? 2 / std::sqrt(kg) : 1.0;
        if (lo <= 0) lo = guess / 8;
        if (hi <= 0) hi = guess * 8;
    }
    // Grow/shrink the bracket until lo is stable and hi unstable.
    for (int k = 0; k < 20 && !trialStable(mesh, material, pinned, settings, lo, o); ++k)
        hi = lo, lo /= 4;
    for (int k = 0; k < 20 && trialStable(mesh, material, pinned, settings, hi, o); ++k)
        lo = hi, hi *= 4;
    while (hi - lo > o.relative_tolerance * lo) {
        const Real mid = 0.5 * (lo + hi);
        (trialStable(mesh, material, pinned, settings, mid, o) ? lo : hi) = mid;
    }
    return lo;
}

}  // namespace tomato::cloth
