#include "cloth/cloth.h"

#include <cmath>
#include <limits>
#include <string>

#include "cloth/springs.h"
#include "cloth/stability.h"
#include "core/error.h"

namespace tomato::cloth {

namespace {

void validate(const Material& m) {
    const auto need = [](bool ok, const std::string& what) {
        if (!ok) throw InputError(what);
    };
    need(m.mass > 0 && std::isfinite(m.mass),
         "cloth mass must be > 0, got " + std::to_string(m.mass));
    need(m.stretch >= 0 && std::isfinite(m.stretch), "cloth stretch stiffness must be >= 0");
    need(m.shear >= 0 && std::isfinite(m.shear), "cloth shear stiffness must be >= 0");
    need(m.bend >= 0 && std::isfinite(m.bend), "cloth bend stiffness must be >= 0");
    need(m.damping >= 0 && std::isfinite(m.damping), "cloth damping must be >= 0");
    need(m.air_friction >= 0 && std::isfinite(m.air_friction), "cloth air friction must be >= 0");
    need(m.wind.allFinite(), "cloth wind must be finite");
}

void validate(const IntegratorSettings& s) {
    if (!(s.dt > 0) || !std::isfinite(s.dt))
        throw InputError("cloth dt must be > 0, got " + std::to_string(s.dt));
    if (!(s.filter >= 0))
        throw InputError("velocity filter lambda must be >= 0, got " + std::to_string(s.filter));
    if (!(s.cg_tolerance > 0)) throw InputError("cg tolerance must be > 0");
    if (s.cg_max_iterations < 1) throw InputError("cg max iterations must be >= 1");
}

bool finite(const Vec3Array& a) {
    for (const Vec3& p : a)
        if (!p.allFinite()) return false;
    return true;
}

}  // namespace

Cloth::Cloth(ClothMesh mesh, const Material& material, std::vector<Index> pinned,
             const IntegratorSettings& settings)
    : mesh_(std::move(mesh)), pinned_(std::move(pinned)), settings_(settings) {
    validate(material);
    validate(settings_);
    auto masses = lumpedMasses(mesh_, material.mass);  // validates the mesh
    const Index n = static_cast<Index>(mesh_.rest.size());
    std::vector<char> mask(n, 0);
    for (Index p : pinned_) {
        if (p < 0 || p >= n)
            throw InputError("pinned vertex " + std::to_string(p) + " outside 0.." +
                             std::to_string(n - 1));
        mask[p] = 1;
    }
    forces_ = std::make_unique<ForceModel>(buildSprings(mesh_, material), std::move(masses),
                                           std::move(mask), material);
    state_.x = mesh_.rest;
    state_.v.assign(n, Vec3::Zero());
    integrator_ = makeIntegrator(settings_, *forces_);
}

Cloth::~Cloth() = default;
Cloth::Cloth(Cloth&&) noexcept = default;
Cloth& Cloth::operator=(Cloth&&) noexcept = default;

void Cloth::setSettings(const IntegratorSettings& settings) {
    validate(settings);
    settings_ = settings;
    predicted_dt_ = -1;
    integrator_ = makeIntegrator(settings_, *forces_);
    estimator_.reset();
    state_.has_history = false;
    resetEnergyReference();
}

Real Cloth::freeEnergy() const {
    return forces_->kineticEnergy(state_.v) + forces_->springEnergy(state_.x) +
           forces_->dragEnergy(state_.x);
}

bool Cloth::step(Real dt, const Vec3& gravity) {
    if (!(dt > 0) || !std::isfinite(dt))
        throw InputError("cloth time step must be > 0, got " + std::to_string(dt));
    forces_->setGravity(gravity);
    // e0 = kinetic + springs + drag at the step's start. The spring part (one length per
    // spring, the costly term) comes from the step's first force pass when that pass
    // records it (ForceModel::armSpringEnergyRecord), else from a separate pass.
    const Vec3* x0 = state_.x.data();
    forces_->armSpringEnergyRecord();
    StepSums sums;
    // Double-buffered path (explicit integrators that have one): the new x, v go to
    // backup_'s arrays, state_ is untouched, and a rejected step leaves it as it was with
    // no copy at all; the check sums come from the integrator's last vertex loop.
    if (integrator_->stepInto(state_, backup_, *forces_, dt, sums)) {
        Real spring0 = 0;
        if (!forces_->recordedSpringEnergy(x0, spring0)) spring0 = forces_->springEnergy(state_.x);
        const Real e0 = 0.5 * sums.kinetic0 + forces_->dragEnergy(state_.x) + spring0;
        if (!acceptStep(state_.x, backup_.x, backup_.v, dt, e0, spring0, sums)) return false;
        state_.x.swap(backup_.x), state_.v.swap(backup_.v);  // O(1); the history stays in state_
        return true;
    }
    backup_.x = state_.x, backup_.v = state_.v;  // copies into warm buffers: no allocation
    backup_.x_prev = state_.x_prev, backup_.v_prev = state_.v_prev;
    backup_.has_history = state_.has_history;
    const Real e0_vertex = forces_->kineticEnergy(state_.v) + forces_->dragEnergy(state_.x);
    integrator_->step(state_, *forces_, dt);
    Real spring0 = 0;
    if (!forces_->recordedSpringEnergy(x0, spring0)) spring0 = forces_->springEnergy(backup_.x);
    const Real e0 = e0_vertex + spring0;
    bool ok = integrator_->lastSolveSucceeded();
    if (ok) {
        // One pass over the vertices: finiteness, work and kinetic energy together (the
        // double-buffered path gets the same sums from the integrator's loop).
        const auto& m = forces_->masses();
        const auto& inv_m = forces_->inverseMasses();
        const Vec3Array& ext = forces_->externalForces();
        const Vec3 wind_force = forces_->material().air_friction * forces_->material().wind;
        for (Index i = 0; i < vertexCount(); ++i) {
            const Vec3& x1 = state_.x[i];
            const Vec3& v1 = state_.v[i];
            sums.finite += x1.sum() + v1.sum();  // NaN/inf anywhere makes the sum non-finite
            const Vec3 dx = x1 - backup_.x[i];
            const Vec3 force = m[i] * gravity + ext[i] + wind_force;
            sums.work += force.dot(dx);
            sums.kinetic1 += m[i] * v1.squaredNorm();
            sums.force_sq_per_mass += force.squaredNorm() * inv_m[i];  // pinned: 0, and v = 0 there
            sums.moved += forces_->incidentStiffness(i) * dx.squaredNorm();
        }
        ok = acceptStep(backup_.x, state_.x, state_.v, dt, e0, spring0, sums);
    }
    if (!ok) {
        std::swap(state_, backup_);
        return false;
    }
    return true;
}

bool Cloth::acceptStep(const Vec3Array& x0, const Vec3Array& x1, const Vec3Array& v1, Real dt,
                       Real e0, Real spring0, const StepSums& sums) {
    // Energy balance over the step: free energy (kinetic + springs + drag) after, minus the
    // work of gravity, of the external buffer and of the wind's push on the displacement.
    // Air friction and damping only take energy out, so on a stable step this stays near
    // e0; an explosion multiplies it by orders of magnitude. The exchanged work is added
    // to the reference so a cloth starting at rest is fine.
    // A finite overflow in the sum (|x| ~ 1e308) is caught by the finite() fallback.
    if (!(std::isfinite(sums.finite) || (finite(x1) && finite(v1)))) return false;
    const Real work = sums.work, kinetic = sums.kinetic1;
    // Accept on cheap bounds when they settle it, else decide on the exact terms: the
    // spring energy after the step is bounded without a pass over the springs,
    // |l1 - L| <= |l0 - L| + |dx_i| + |dx_j| giving
    //   E1 <= 2 E0 + 2 sum_i K_i |dx_i|^2   (K_i: stiffness sum at vertex i),
    // and the exchanged work (below) from below by 0. Accepting on the bounds accepts
    // only steps the exact test accepts: same decisions, cheaper.
    const Real tiny = std::numeric_limits<Real>::min();
    const Real e1_vertex = 0.5 * kinetic + forces_->dragEnergy(x1);
    const Real bound = e1_vertex + 2 * spring0 + 2 * sums.moved;
    if (!(std::isfinite(bound) && bound - work <= 10 * e0 + tiny)) {
        // Forward Euler gains speed before it moves: count the work over h |v1| too.
        const auto& m = forces_->masses();
        const Vec3Array& ext = forces_->externalForces();
        const Vec3 wind_force = forces_->material().air_friction * forces_->material().wind;
        const Vec3 gravity = forces_->gravity();
        Real exchanged = 0;
        for (Index i = 0; i < vertexCount(); ++i) {
            const Vec3 force = m[i] * gravity + ext[i] + wind_force;
            const Real fn = force.squaredNorm();
            if (fn != 0) exchanged += std::sqrt(fn) * ((x1[i] - x0[i]).norm() + dt * v1[i].norm());
        }
        const Real e1 = e1_vertex + forces_->springEnergy(x1);
        if (!(std::isfinite(e1) && (e1 - work) <= 10 * (e0 + exchanged) + tiny)) return false;
    }
    // Cumulative balance: an exponential instability (forward Euler's energy grows by
    // 1 + dt^2 k0 per step) never jumps 10x within one step, so the kinetic energy is
    // also held against the free energy of the reference state plus all the work put
    // in since (the instability criterion: energy growth by more than 10x without
    // external work). Only terms the step computed anyway: O(1) extra.
    if (!(energy_ref_ >= 0)) energy_ref_ = e0;
    // Exchanged work also counts dt * sum |F_i| |v1_i| (forward Euler gains speed before
    // it moves), bounded by Cauchy-Schwarz: sum |F||v| <= sqrt(sum |F|^2/m * sum m |v|^2).
    const Real cum_work = work_since_ref_ + work;
    const Real cum_abs =
        abs_work_since_ref_ + std::abs(work) + dt * std::sqrt(sums.force_sq_per_mass * kinetic);
    if (!(0.5 * kinetic - cum_work <= 10 * (energy_ref_ + cum_abs) + tiny)) return false;
    work_since_ref_ = cum_work, abs_work_since_ref_ = cum_abs;
    return true;
}

void Cloth::resetEnergyReference() {
    energy_ref_ = -1;
    work_since_ref_ = 0;
    abs_work_since_ref_ = 0;
}

void Cloth::correctVertex(Index i, const Vec3& x, const Vec3& v) {
    // The inverse mass is 0 exactly at pinned vertices (ForceModel), which keep their place.
    if (i < 0 || i >= vertexCount() || forces_->inverseMasses()[std::size_t(i)] == 0) return;
    state_.x[std::size_t(i)] = x;
    state_.v[std::size_t(i)] = v;
}

Real Cloth::kineticEnergy() const { return forces_->kineticEnergy(state_.v); }

Real Cloth::potentialEnergy(const Vec3& gravity) const {
    Real e = forces_->springEnergy(state_.x);
    const auto& m = forces_->masses();
    for (Index i = 0; i < vertexCount(); ++i) e -= m[i] * gravity.dot(state_.x[i]);
    return e;
}

Real Cloth::maxStrain() const {
    Real s = 0;
    for (const Spring& sp : forces_->springs())
        if (sp.rest > 0)
            s = std::max(s, std::abs((state_.x[sp.j] - state_.x[sp.i]).norm() - sp.rest) / sp.rest);
    return s;
}

Real Cloth::errorEstimate(Real dt, const Vec3& gravity) const {
    if (!(dt > 0)) throw InputError("error estimate needs dt > 0");
    if (!estimator_) estimator_ = makeIntegrator(settings_, *forces_);
    const Vec3 g_saved = forces_->gravity();
    forces_->setGravity(gravity);
    estimate_one_ = state_;
    estimate_two_ = state_;
    estimator_->step(estimate_one_, *forces_, dt);
    const bool ok1 = estimator_->lastSolveSucceeded();
    estimator_->step(estimate_two_, *forces_, dt / 2);
    estimator_->step(estimate_two_, *forces_, dt / 2);
    const bool ok2 = estimator_->lastSolveSucceeded();
    forces_->setGravity(g_saved);
    if (!ok1 || !ok2) return std::numeric_limits<Real>::infinity();
    Real sum = 0;
    for (Index i = 0; i < vertexCount(); ++i)
        sum += (estimate_one_.x[i] - estimate_two_.x[i]).squaredNorm();
    const Real e = std::sqrt(sum / std::max<Index>(vertexCount(), 1));
    return std::isfinite(e) ? e : std::numeric_limits<Real>::infinity();
}

Real Cloth::k0() const {
    if (k0_ < 0) k0_ = largestEigenvalue(*forces_, state_.x, 0);
    return k0_;
}

Real Cloth::predictedMaxDt() const {
    if (isImplicit(settings_.kind)) return std::numeric_limits<Real>::infinity();
    if (predicted_dt_ < 0) {
        // The analysis steps a separate integrator on the cloth's own force model; the
        // cloth's state and integrator workspace are untouched.
        predicted_dt_ = predictMaxDt(*forces_, settings_, state_.x, state_.v).dt_max;
    }
    return predicted_dt_;
}

Real Cloth::undampedBound() const {
    if (isImplicit(settings_.kind)) return std::numeric_limits<Real>::infinity();
    if (settings_.filter > 0) {
        if (k0_filter_lambda_ != settings_.filter) {
            const FilteredSpectrum sp = filteredSpectrum(*forces_, state_.x, settings_.filter);
            k0_filtered_ = sp.k0, filter_factor_ = sp.filter_factor;
            k0_filter_lambda_ = settings_.filter;
        }
        return cloth::undampedBound(settings_.kind, k0_filtered_, filter_factor_);
    }
    return cloth::undampedBound(settings_.kind, k0());
}

Cloth::State Cloth::saveState() const {
    return State{state_.x, state_.v, state_.x_prev, state_.v_prev, state_.has_history};
}

void Cloth::restoreState(const State& s) {
    if (s.x.size() != state_.x.size() || s.v.size() != state_.v.size())
        throw InputError("cloth state has " + std::to_string(s.x.size()) + " vertices, the cloth " +
                         std::to_string(state_.x.size()));
    state_.x = s.x, state_.v = s.v;
    state_.x_prev = s.x_prev, state_.v_prev = s.v_prev;
    state_.has_history = s.has_history && s.x_prev.size() == s.x.size();
    resetEnergyReference();
}

}  // namespace tomato::cloth

namespace tomato::cloth {

void Cloth::saveCheckpoint(BinaryWriter& out) const {
    out.pod(settings_);
    out.vec3s(state_.x), out.vec3s(state_.v);
    out.vec3s(state_.x_prev), out.vec3s(state_.v_prev);
    out.boolean(state_.has_history);
    out.real(energy_ref_), out.real(work_since_ref_), out.real(abs_work_since_ref_);
    out.boolean(forces_->externalForcesUsed());
    out.vec3s(forces_->externalForces());
    integrator_->saveState(out);
    // The step-doubling estimator has state of its own (the filter modes it measured at
    // its first use): the error estimates after a resume depend on it.
    out.boolean(estimator_ != nullptr);
    if (estimator_) estimator_->saveState(out);
    // The cached spectra: the predicted dt in an instability message is the one measured
    // at the first call, not at the resumed state.
    out.real(k0_), out.real(k0_filtered_), out.real(k0_filter_lambda_), out.real(filter_factor_);
    out.real(predicted_dt_);
}

void Cloth::loadCheckpoint(BinaryReader& in) {
    const auto settings = in.pod<IntegratorSettings>();
    if (!(settings == settings_)) setSettings(settings);  // validates; a new integrator
    ClothState s;
    s.x = in.vec3s(), s.v = in.vec3s(), s.x_prev = in.vec3s(), s.v_prev = in.vec3s();
    s.has_history = in.boolean();
    const std::size_t n = state_.x.size();
    if (s.x.size() != n || s.v.size() != n ||
        (s.has_history && (s.x_prev.size() != n || s.v_prev.size() != n)))
        throw corruptData("the checkpoint's cloth has ", s.x.size(), " vertices, the scene's ", n);
    state_ = std::move(s);
    energy_ref_ = in.real(), work_since_ref_ = in.real(), abs_work_since_ref_ = in.real();
    const bool external_used = in.boolean();
    Vec3Array external = in.vec3s();
    if (external.size() != forces_->externalForces().size())
        throw CorruptData("the checkpoint's external force buffer does not fit the cloth");
    if (external_used) forces_->externalForces() = std::move(external);
    integrator_->loadState(in);
    estimator_.reset();
    if (in.boolean()) {
        estimator_ = makeIntegrator(settings_, *forces_);
        estimator_->loadState(in);
    }
    k0_ = in.real(), k0_filtered_ = in.real(), k0_filter_lambda_ = in.real();
    filter_factor_ = in.real(), predicted_dt_ = in.real();
}

}  // namespace tomato::cloth
