#include "fluid/fluid.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "spatial/hierarchical_hash.h"

namespace tomato::fluid {
namespace {

// Mean compression (fraction of rho0) past which a step counts as blown up (advance()).
constexpr Real kBlownUpDensityError = 1.0;

void require(bool ok, const FluidSettings& s, const std::string& what) {
    if (!ok) throw InputError("fluid '" + s.name + "': " + what);
}

std::string num(Real v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

}  // namespace

Fluid::Fluid(const FluidSettings& settings, std::vector<EmitterSettings> emitters,
             std::vector<Boundary> boundaries)
    : settings_(settings), boundaries_(std::move(boundaries)) {
    const FluidSettings& s = settings_;
    // The same checks as the scene validation (validateFluid), all reported at once.
    if (const auto issues = validateFluid(s, emitters); !issues.empty()) {
        std::vector<Diagnostic> ds;
        for (const SettingIssue& i : issues)
            ds.push_back(
                {SourceLocation{},
                 "fluid '" + s.name + "': " +
                     (i.emitter >= 0 ? "emitter " + std::to_string(i.emitter + 1) + ": " : "") +
                     i.message});
        throw InputError(std::move(ds));
    }
    for (std::size_t k = 0; k < emitters.size(); ++k) emitters_.emplace_back(emitters[k], s.name, int(k));
    spacing_ = emitters.front().spacing;
    for (const Boundary& b : boundaries_) {
        if (b.kind == Boundary::Kind::Box)
            require((b.max - b.min).minCoeff() > 0, s, "boundary box '" + b.name + "' has an empty extent");
        if (b.kind == Boundary::Kind::Plane)
            require(b.normal.norm() > 0, s, "boundary plane '" + b.name + "' has a zero normal");
    }

    walls_ = WallSet(boundaries_);
    meshes_ = MeshBoundary(boundaries_, spacing_, s.radius);
    // Fluid may not start in a solid: rejected with the offending boundary named.
    for (const Emitter& e : emitters_) {
        Index bad = 0;
        const std::string* where = nullptr;
        std::string mesh_hit;
        for (const Vec3& x : e.birthPositions()) {
            if (const std::string* w = walls_.violated(x)) ++bad, where = w;
            else if (!meshes_.empty() && meshes_.distance(x, 0.25 * spacing_) < 0.25 * spacing_) ++bad, mesh_hit = "a boundary mesh";
        }
        if (bad)
            throw InputError(e.label() + ": " + std::to_string(bad) + " particles start " +
                             (where ? "outside the fluid side of boundary '" + *where + "'" : "on " + mesh_hit) +
                             "; move or shrink the emitter so the fluid starts in free space");
    }

    solver_ = makeSolver(s);
    solver_->setup(walls_, spacing_);
    mass_ = solver_->particleMass(spacing_);
    // DESIGN.md: one hierarchical hash answers every neighbour query (its cell order
    // also drives the particle reordering). It replaced the fluid's own sorted grid on
    // 2026-12-13 once it passed the 1-vs-2-thread test, 5x faster on dam-break clouds.
    search_ = std::make_unique<spatial::HierarchicalHash>();
    if (!meshes_.empty()) {
        BoundarySamples& bs = meshes_.samples();
        spatial::NeighbourLists nl;
        search_->build(bs.x, s.radius, nl);
        solver_->boundaryPsi(bs, nl);
    }
    Index total = 0;
    for (const Emitter& e : emitters_) total += e.totalCount();
    p_.reserve(total);
    combined_.reserve(total + meshes_.samples().size());
    x_old_.reserve(total);
    emitUntil(0);
}

Fluid::~Fluid() = default;

void Fluid::setNeighbourSearch(std::unique_ptr<spatial::NeighbourSearch> search) {
    if (search) search_ = std::move(search);
}

void Fluid::emitUntil(Real t) {
    const Index before = p_.size();
    for (const Emitter& e : emitters_) e.emit(emitted_until_, t, p_.x, p_.v);
    emitted_until_ = t;
    const Index n = p_.size();
    if (n == before) return;
    p_.mass.resize(n, mass_);
    p_.density.resize(n, settings_.rest_density);
    p_.pressure.resize(n, 0);
    solver_->resize(n);
    order_.clear();  // indices changed
}

void Fluid::reorder() {
    const Index n = p_.size();
    // Keep fluid entries of the last build's spatial order.
    std::vector<Index>& fluid_order = order_;
    if (Index(fluid_order.size()) != n) return;
    auto permute3 = [&](Vec3Array& a) {
        scratch_v3_.resize(n);
        for (Index k = 0; k < n; ++k) scratch_v3_[k] = a[fluid_order[k]];
        std::swap(a, scratch_v3_);
    };
    auto permute1 = [&](std::vector<Real>& a) {
        scratch_r_.resize(n);
        for (Index k = 0; k < n; ++k) scratch_r_[k] = a[fluid_order[k]];
        std::swap(a, scratch_r_);
    };
    permute3(p_.x), permute3(p_.v);
    permute1(p_.mass), permute1(p_.density), permute1(p_.pressure), permute1(pressure_sum_);
    solver_->permute(fluid_order);
}

void Fluid::buildNeighbours() {
    const Index n = p_.size();
    const BoundarySamples& bs = meshes_.samples();
    const Vec3Array* pts = &p_.x;
    if (bs.size() > 0) {
        combined_.resize(n + bs.size());
        std::copy(p_.x.begin(), p_.x.end(), combined_.begin());
        std::copy(bs.x.begin(), bs.x.end(), combined_.begin() + n);
        pts = &combined_;
    }
    search_->build(*pts, settings_.radius, lists_);
    order_.clear();
    const std::vector<Index>* order = nullptr;
    if (auto* hh = dynamic_cast<spatial::HierarchicalHash*>(search_.get())) order = &hh->order();
    if (order) {
        order_.reserve(n);
        for (Index k : *order)
            if (k < n) order_.push_back(k);
    }
}

void Fluid::enforceBoundaries(Real dt) {
    const Index n = p_.size();
    const Real dmin = 0.25 * spacing_;
    const bool walls = !walls_.empty(), meshes = !meshes_.empty();
    if (!walls && !meshes) return;
    const Real friction = settings_.wall_friction;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (meshes) meshes_.sweep(x_old_[i], p_.x[i], p_.v[i]);
        if (walls) {
            if (friction > 0) walls_.damp(p_.x[i], p_.v[i], settings_.radius, friction * dt);
            walls_.clamp(p_.x[i], p_.v[i], dmin);
        }
    }
}

void Fluid::checkFinite(Real t, Real dt) const {
    for (Index i = 0; i < p_.size(); ++i)
        if (!p_.x[i].allFinite() || !p_.v[i].allFinite() || !std::isfinite(p_.density[i]) ||
            !std::isfinite(p_.pressure[i]))
            throw InstabilityError("fluid '" + settings_.name + "' (" + solverName(settings_.solver) +
                                   "): particle " + std::to_string(i) + " became non-finite at t = " + num(t) +
                                   " s with dt = " + num(dt) + " s; lower dt or cfl, or raise viscosity");
}

FrameStats Fluid::advance(Real frame_dt, const Vec3& gravity, Real time) {
    FrameStats st;
    if (!(frame_dt > 0)) return st;
    const FluidSettings& s = settings_;
    const Real end = time + frame_dt;
    Real t = time;
    // Fixed stepping: equal sub-steps that land on the frame end.
    const int fixed_steps = int(std::ceil(frame_dt / s.dt - 1e-9));
    Real err_sum = 0, iter_sum = 0;
    while (t < end - 1e-12 * std::max<Real>(1, std::abs(end))) {
        emitUntil(t);
        Real dt;
        if (s.cfl > 0) {
            const Real cfl_dt = solver_->cflDt(p_, s.cfl, gravity);
            // A CFL step below min_dt means some particle has run away: report it as an
            // instability (exit 3) instead of crawling on at min_dt for hours.
            if (!(cfl_dt >= s.min_dt))
                throw InstabilityError("fluid '" + settings_.name + "' (" + solverName(settings_.solver) +
                                       "): the CFL time step fell to " + num(cfl_dt) + " s, below min_dt " +
                                       num(s.min_dt) + " s, at t = " + num(t) +
                                       " s (a particle ran away); lower cfl or dt, or raise viscosity");
            dt = std::min(cfl_dt, s.dt);
            const Real left = end - t;
            if (dt >= left) dt = left;
            else if (dt > 0.5 * left) dt = 0.5 * left;  // no sliver at the frame end
        } else {
            dt = frame_dt / fixed_steps;
            if (st.steps + 1 == fixed_steps) dt = end - t;
        }
        if (s.reorder_interval > 0 && steps_ > 0 && steps_ % s.reorder_interval == 0) reorder();
        buildNeighbours();
        x_old_.assign(p_.x.begin(), p_.x.end());
        StepContext ctx{p_, lists_, meshes_.samples(), dt, gravity};
        const StepResult r = solver_->step(ctx);
        // The frame's pressure is the mean over its sub-steps: DFSPH's per-step value
        // (rho times the step's kappa sum) swings by +-10 % from step to step at rest
        // as the Jacobi solves leave and then remove compression; its mean is rho g h.
        pressure_sum_.resize(p_.size(), 0);
        for (Index i = 0; i < p_.size(); ++i) pressure_sum_[i] += p_.pressure[i];
        enforceBoundaries(dt);
        checkFinite(t + dt, dt);
        // A blown-up state can stay finite: WCSPH past its step limit (the bench's dam
        // break at 1.5 h / (c + vmax)) ran on at a mean compression of 220 %. No liquid
        // setting reaches a mean of 100 % (density doubled) by itself, so that is an
        // instability, unless the fluid started that compressed (overlapping emitters:
        // FluidFree.CoincidentParticlesStayFinite starts at 200 %) and only relaxes.
        if (steps_ == 0) first_density_error_ = r.mean_density_error;
        if (r.mean_density_error > std::max(kBlownUpDensityError, 2 * first_density_error_))
            throw InstabilityError("fluid '" + settings_.name + "' (" + solverName(settings_.solver) +
                                   "): the mean density error reached " + num(100 * r.mean_density_error) +
                                   " % at t = " + num(t + dt) + " s with dt = " + num(dt) +
                                   " s (the solver blew up); lower dt or cfl");
        t += dt;
        ++steps_;
        ++st.steps;
        st.dts.push_back(dt);
        st.max_density_error = std::max(st.max_density_error, r.max_density_error);
        err_sum += r.mean_density_error;
        iter_sum += r.iterations;
        st.capped_solves += r.capped;
    }
    if (st.steps) {
        for (Index i = 0; i < p_.size(); ++i) p_.pressure[i] = pressure_sum_[i] / st.steps, pressure_sum_[i] = 0;
    }
    emitUntil(end);
    if (st.steps) {
        st.dt_min = *std::min_element(st.dts.begin(), st.dts.end());
        st.dt_max = *std::max_element(st.dts.begin(), st.dts.end());
        st.dt_mean = frame_dt / st.steps;
        st.mean_density_error = err_sum / st.steps;
        st.mean_iterations = iter_sum / st.steps;
    }
    st.particles = p_.size();
    return st;
}

Real Fluid::kineticEnergy() const {
    Real e = 0;
    for (Index i = 0; i < p_.size(); ++i) e += 0.5 * p_.mass[i] * p_.v[i].squaredNorm();
    return e;
}

Real Fluid::potentialEnergy(const Vec3& g) const {
    Real e = 0;
    for (Index i = 0; i < p_.size(); ++i) e -= p_.mass[i] * g.dot(p_.x[i]);
    return e;
}

Real Fluid::mass() const {
    Real m = 0;
    for (Real mi : p_.mass) m += mi;
    return m;
}

Vec3 Fluid::momentum() const {
    Vec3 m = Vec3::Zero();
    for (Index i = 0; i < p_.size(); ++i) m += p_.mass[i] * p_.v[i];
    return m;
}

}  // namespace tomato::fluid
