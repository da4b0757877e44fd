#include "fluid/fluid.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/timer.h"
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
             std::vector<Boundary> boundaries, spatial::NeighbourSearch* search)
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
    for (std::size_t k = 0; k < emitters.size(); ++k)
        emitters_.emplace_back(emitters[k], s.name, int(k));
    spacing_ = emitters.front().spacing;
    for (const Boundary& b : boundaries_) {
        if (b.kind == Boundary::Kind::Box)
            require((b.max - b.min).minCoeff() > 0, s,
                    "boundary box '" + b.name + "' has an empty extent");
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
            if (const std::string* w = walls_.violated(x))
                ++bad, where = w;
            else if (!meshes_.empty() && meshes_.distance(x, 0.25 * spacing_) < 0.25 * spacing_)
                ++bad, mesh_hit = "a boundary mesh";
        }
        if (bad)
            throw InputError(
                e.label() + ": " + std::to_string(bad) + " particles start " +
                (where ? "outside the fluid side of boundary '" + *where + "'" : "on " + mesh_hit) +
                "; move or shrink the emitter so the fluid starts in free space");
    }

    solver_ = makeSolver(s);
    solver_->setup(walls_, spacing_);
    mass_ = solver_->particleMass(spacing_);
    // One hierarchical hash answers every neighbour query (its cell order also drives the
    // particle reordering): the World's when it passes one, else the fluid's own.
    if (search) {
        search_ = search;
    } else {
        owned_search_ = std::make_unique<spatial::HierarchicalHash>();
        search_ = owned_search_.get();
    }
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
    if (!search) return;
    owned_search_ = std::move(search);
    search_ = owned_search_.get();
    order_.clear();  // the old search's cell order no longer applies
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

void Fluid::setMovingSamples(const Vec3Array& x, const Vec3Array& v) {
    setMovingSamples(x, v, x.empty() ? std::vector<Real>{} : boundaryPsiAt(x));
}

std::vector<Real> Fluid::boundaryPsiAt(const Vec3Array& x) {
    BoundarySamples b;
    b.x = x;
    b.v.assign(x.size(), Vec3::Zero());
    b.psi.assign(x.size(), 0);
    if (x.empty()) return b.psi;
    // psi among the samples themselves (self included).
    spatial::NeighbourLists& nl = moving_lists_;
    if (moving_grid_.build(b.x, settings_.radius)) {
        const Index m = Index(x.size());
        nl.offsets.resize(std::size_t(m) + 1);
        nl.offsets[0] = 0;
        nl.indices.clear();
        for (Index k = 0; k < m; ++k) {
            moving_grid_.forEachNear(b.x[k], [&](Index j) { nl.indices.push_back(j); });
            nl.offsets[k + 1] = Index(nl.indices.size());
        }
    } else {
        search_->build(b.x, settings_.radius, nl);
    }
    solver_->boundaryPsi(b, nl);
    return b.psi;
}

void Fluid::setMovingSamples(const Vec3Array& x, const Vec3Array& v, const std::vector<Real>& psi) {
    moving_impulses_.assign(x.size(), Vec3::Zero());
    if (x.empty()) return;
    const BoundarySamples& st = meshes_.samples();
    all_samples_.x.assign(st.x.begin(), st.x.end());
    all_samples_.v.assign(st.v.begin(), st.v.end());
    all_samples_.psi.assign(st.psi.begin(), st.psi.end());
    all_samples_.x.insert(all_samples_.x.end(), x.begin(), x.end());
    all_samples_.v.insert(all_samples_.v.end(), v.begin(), v.end());
    all_samples_.psi.insert(all_samples_.psi.end(), psi.begin(), psi.end());
}

void Fluid::buildNeighbours() {
    const Index n = p_.size();
    const BoundarySamples& bs = boundarySamples();
    use_sample_lists_ = false;
    // Static samples alone (no membrane): the grid is built once, they never move.
    const bool moving = !moving_impulses_.empty();
    if (moving || !static_grid_built_) {
        static_grid_ok_ = bs.size() > 0 && sample_grid_.build(bs.x, settings_.radius);
        static_grid_built_ = !moving;
    }
    if (static_grid_ok_ && solver_->takesSampleLists()) {
        // The fluid alone through the search, straight into the lists the solver reads,
        // and the samples within the radius of each particle in lists of their own: no
        // copy of the fluid rows, and no sample entry in the solver's pair loops.
        search_->build(p_.x, settings_.radius, lists_);
        use_sample_lists_ = true;
        std::vector<Index>& count = sample_counts_;
        count.resize(std::size_t(n));
        std::vector<Index>& room = sample_room_;
        room.resize(std::size_t(n) + 1);
        room[0] = 0;
        // Room for each row's candidates and the vector kernel's 4 spare entries.
        for (Index i = 0; i < n; ++i) room[i + 1] = room[i] + sample_grid_.candidates(p_.x[i]) + 4;
        if (sample_rows_.size() < std::size_t(room[n])) sample_rows_.resize(std::size_t(room[n]));
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            Index* const first = sample_rows_.data() + room[i];
            count[i] = Index(sample_grid_.appendNear(p_.x[i], first) - first);
        }
        spatial::NeighbourLists& sl = sample_lists_;
        sl.offsets.resize(std::size_t(n) + 1);
        sl.offsets[0] = 0;
        for (Index i = 0; i < n; ++i) sl.offsets[i + 1] = sl.offsets[i] + count[i];
        sl.indices.resize(std::size_t(sl.offsets[n]));
        for (Index i = 0; i < n; ++i)
            std::copy(sample_rows_.begin() + room[i], sample_rows_.begin() + room[i] + count[i],
                      sl.indices.begin() + sl.offsets[i]);
    } else if (static_grid_ok_) {
        // The fluid alone through the search (the samples need no lists of their own),
        // then each list completed with the samples within the radius (index n + j):
        // each row written in parallel with room for every candidate, then packed.
        search_->build(p_.x, settings_.radius, fluid_lists_);
        std::vector<Index>& count = sample_counts_;
        count.resize(std::size_t(n));
        // Rows first go to a scratch array with room for every candidate sample (it only
        // grows, so it is never zero-filled again), then are packed into the lists.
        std::vector<Index>& room = sample_room_;
        room.resize(std::size_t(n) + 1);
        room[0] = 0;
        for (Index i = 0; i < n; ++i)
            room[i + 1] = room[i] + (fluid_lists_.end(i) - fluid_lists_.begin(i)) +
                          sample_grid_.candidates(p_.x[i]);
        if (sample_rows_.size() < std::size_t(room[n])) sample_rows_.resize(std::size_t(room[n]));
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i) {
            Index* const first = sample_rows_.data() + room[i];
            Index* out = first;
            for (Index k = fluid_lists_.begin(i); k < fluid_lists_.end(i); ++k)
                *out++ = fluid_lists_.indices[k];
            sample_grid_.forEachNear(p_.x[i], [&](Index j) { *out++ = n + j; });
            count[i] = Index(out - first);
        }
        lists_.offsets.resize(std::size_t(n) + 1);
        lists_.offsets[0] = 0;
        for (Index i = 0; i < n; ++i) lists_.offsets[i + 1] = lists_.offsets[i] + count[i];
        lists_.indices.resize(std::size_t(lists_.offsets[n]));
#pragma omp parallel for schedule(static)
        for (Index i = 0; i < n; ++i)
            std::copy(sample_rows_.begin() + room[i], sample_rows_.begin() + room[i] + count[i],
                      lists_.indices.begin() + lists_.offsets[i]);
    } else {
        const Vec3Array* pts = &p_.x;
        if (bs.size() > 0) {
            combined_.resize(n + bs.size());
            std::copy(p_.x.begin(), p_.x.end(), combined_.begin());
            std::copy(bs.x.begin(), bs.x.end(), combined_.begin() + n);
            pts = &combined_;
        }
        search_->build(*pts, settings_.radius, lists_);
    }
    order_.clear();
    const std::vector<Index>* order = nullptr;
    if (auto* hh = dynamic_cast<spatial::HierarchicalHash*>(search_)) order = &hh->order();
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
    // A particle with no sample within the radius r at the step's start is farther than
    // r - 1.5 spacing from every mesh triangle (the samples are at most a spacing apart
    // along the triangles' edges and legs, so every point of a triangle is within 1.5
    // spacings of one, generously): a shorter path cannot reach one, and needs no sweep.
    const Real reach = 0.9 * (settings_.radius - 1.5 * spacing_);
    const bool cull = meshes && use_sample_lists_ && reach > 0;
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
        if (meshes && !(cull && sample_lists_.begin(i) == sample_lists_.end(i) &&
                        (p_.x[i] - x_old_[i]).squaredNorm() < reach * reach))
            meshes_.sweep(x_old_[i], p_.x[i], p_.v[i]);
        if (walls) {
            if (friction > 0) walls_.damp(p_.x[i], p_.v[i], settings_.radius, friction * dt);
            walls_.clamp(p_.x[i], p_.v[i], dmin);
        }
    }
}

StepStatus Fluid::failure(std::string reason, std::string advice) const {
    StepStatus st;
    st.ok = false;
    st.object = "fluid \"" + settings_.name + "\" (" + solverName(settings_.solver) + ")";
    st.step = steps_ + 1;
    st.time = t_;
    st.dt = step_dt_;
    st.reason = std::move(reason);
    st.advice = std::move(advice);
    return st;
}

void Fluid::beginFrame(Real time, Real frame_dt) {
    t_ = time, frame_dt_ = frame_dt, end_ = time + frame_dt;
    fixed_steps_ = int(std::ceil(frame_dt / settings_.dt - 1e-9));
    frame_ = FrameStats{};
    frame_err_sum_ = frame_iter_sum_ = 0;
}

StepStatus Fluid::proposeDt(const Vec3& gravity, Real& dt) {
    const FluidSettings& s = settings_;
    const Real left = end_ - t_;
    emitUntil(t_);  // the CFL step sees the particles born by now
    if (s.cfl > 0) {
        const Real cfl_dt = solver_->cflDt(p_, s.cfl, gravity);
        // A CFL step below min_dt means some particle has run away: report it as an
        // instability (exit 3) instead of crawling on at min_dt for hours.
        if (!(cfl_dt >= s.min_dt)) {
            step_dt_ = cfl_dt;
            return failure("went unstable: the CFL time step fell below min_dt " + num(s.min_dt) +
                               " s (a particle ran away)",
                           "lower cfl or dt, or raise viscosity");
        }
        dt = std::min(cfl_dt, s.dt);
        if (dt >= left)
            dt = left;
        else if (dt > 0.5 * left)
            dt = 0.5 * left;  // no sliver at the frame end
    } else if (frame_.steps + 1 < fixed_steps_) {
        dt = frame_dt_ / fixed_steps_;  // equal steps that land on the frame end
    } else if (left <= s.dt * (1 + 1e-9)) {
        dt = left;
    } else {
        // Shorter steps than planned (another object's): equal steps to the frame end.
        dt = left / std::ceil(left / s.dt - 1e-9);
    }
    return StepStatus::success();
}

void Fluid::predict(Real dt, const Vec3& gravity) {
    step_dt_ = dt;
    emitUntil(t_);
    if (settings_.reorder_interval > 0 && steps_ > 0 && steps_ % settings_.reorder_interval == 0)
        reorder();
    {
        Stopwatch watch;
        buildNeighbours();
        neighbour_seconds_ += watch.seconds();
    }
    x_old_.assign(p_.x.begin(), p_.x.end());
    StepContext ctx{p_, lists_, boundarySamples(), dt, gravity};
    if (use_sample_lists_) ctx.samples = &sample_lists_;
    if (!moving_impulses_.empty()) {
        std::fill(moving_impulses_.begin(), moving_impulses_.end(), Vec3::Zero());
        ctx.impulses = &moving_impulses_;
        ctx.impulse_first = meshes_.samples().size();
    }
    step_result_ = solver_->step(ctx);
    // The frame's pressure is the mean over its steps: DFSPH's per-step value (rho times
    // the step's kappa sum) swings by +-10 % from step to step at rest as the Jacobi
    // solves leave and then remove compression; its mean is rho g h.
    pressure_sum_.resize(p_.size(), 0);
    for (Index i = 0; i < p_.size(); ++i) pressure_sum_[i] += p_.pressure[i];
    enforceBoundaries(dt);
}

StepStatus Fluid::commit() {
    for (Index i = 0; i < p_.size(); ++i)
        if (!p_.x[i].allFinite() || !p_.v[i].allFinite() || !std::isfinite(p_.density[i]) ||
            !std::isfinite(p_.pressure[i]))
            return failure("went unstable: particle " + std::to_string(i) + " became non-finite",
                           "lower dt or cfl, or raise viscosity");
    const StepResult& r = step_result_;
    // A blown-up state can stay finite: WCSPH past its step limit (the bench's dam break
    // at 1.5 h / (c + vmax)) runs on at a mean compression of 220 %. No liquid setting
    // reaches a mean of 100 % (density doubled) by itself, so that is an instability,
    // unless the fluid started that compressed (overlapping emitters:
    // FluidFree.CoincidentParticlesStayFinite starts at 200 %) and only relaxes.
    if (steps_ == 0) first_density_error_ = r.mean_density_error;
    if (r.mean_density_error > std::max(kBlownUpDensityError, 2 * first_density_error_))
        return failure(
            "blew up: the mean density error reached " + num(100 * r.mean_density_error) + " %",
            "lower dt or cfl");
    ++steps_;
    ++frame_.steps;
    frame_.dts.push_back(step_dt_);
    frame_.max_density_error = std::max(frame_.max_density_error, r.max_density_error);
    frame_err_sum_ += r.mean_density_error;
    frame_iter_sum_ += r.iterations;
    frame_.capped_solves += r.capped;
    t_ += step_dt_;
    return StepStatus::success();
}

FrameStats Fluid::endFrame() {
    FrameStats st = std::move(frame_);
    frame_ = FrameStats{};
    if (st.steps) {
        for (Index i = 0; i < p_.size(); ++i)
            p_.pressure[i] = pressure_sum_[i] / st.steps, pressure_sum_[i] = 0;
        st.dt_min = *std::min_element(st.dts.begin(), st.dts.end());
        st.dt_max = *std::max_element(st.dts.begin(), st.dts.end());
        st.dt_mean = frame_dt_ / st.steps;
        st.mean_density_error = frame_err_sum_ / st.steps;
        st.mean_iterations = frame_iter_sum_ / st.steps;
    }
    emitUntil(end_);
    st.particles = p_.size();
    return st;
}

FrameStats Fluid::advance(Real frame_dt, const Vec3& gravity, Real time) {
    if (!(frame_dt > 0)) return FrameStats{};
    beginFrame(time, frame_dt);
    while (t_ < end_ - 1e-12 * std::max<Real>(1, std::abs(end_))) {
        Real dt = 0;
        StepStatus status = proposeDt(gravity, dt);
        if (status.ok) {
            predict(dt, gravity);
            status = commit();
        }
        if (!status.ok) throw InstabilityError(status.message() + "; " + status.advice);
    }
    return endFrame();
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

void Fluid::saveCheckpoint(BinaryWriter& out) const {
    out.vec3s(p_.x), out.vec3s(p_.v);
    out.vector(p_.mass), out.vector(p_.density), out.vector(p_.pressure);
    out.vector(pressure_sum_);
    out.vec3s(x_old_);
    out.vector(order_);
    out.real(emitted_until_), out.real(first_density_error_), out.real(t_);
    out.i64(steps_);
    solver_->saveState(out);
}

void Fluid::loadCheckpoint(BinaryReader& in) {
    FluidParticles p;
    p.x = in.vec3s(), p.v = in.vec3s();
    p.mass = in.vector<Real>(), p.density = in.vector<Real>(), p.pressure = in.vector<Real>();
    const std::size_t n = p.x.size();
    Index total = 0;
    for (const Emitter& e : emitters_) total += e.totalCount();
    if (p.v.size() != n || p.mass.size() != n || p.density.size() != n || p.pressure.size() != n ||
        n > std::size_t(total))
        throw corruptData("the checkpoint's fluid '", settings_.name, "' has ", n,
                          " particles, which its emitters cannot make (", total, " at most)");
    std::vector<Real> pressure_sum = in.vector<Real>();
    Vec3Array x_old = in.vec3s();
    std::vector<Index> order = in.vector<Index>();
    for (Index k : order)
        if (k < 0 || std::size_t(k) >= n)
            throw CorruptData("a particle order index is out of range");
    const Real emitted_until = in.real(), first_error = in.real(), t = in.real();
    const long long steps = in.i64();
    // Copies into the reserved buffers, so that no step after the resume allocates
    // where the uninterrupted run did not.
    p_.x.assign(p.x.begin(), p.x.end()), p_.v.assign(p.v.begin(), p.v.end());
    p_.mass.assign(p.mass.begin(), p.mass.end());
    p_.density.assign(p.density.begin(), p.density.end());
    p_.pressure.assign(p.pressure.begin(), p.pressure.end());
    pressure_sum_ = std::move(pressure_sum);
    x_old_.assign(x_old.begin(), x_old.end());
    order_ = std::move(order);
    emitted_until_ = emitted_until, first_density_error_ = first_error, t_ = t;
    steps_ = steps;
    solver_->resize(Index(n));
    solver_->loadState(in, Index(n));
}

}  // namespace tomato::fluid
