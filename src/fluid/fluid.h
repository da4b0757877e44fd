#pragma once
// One fluid at run time (thesis 9.1): its particles, emitters, boundaries, pressure
// solver and neighbour search, advanced with fixed or CFL-adaptive steps.
//
// The World drives it through the coupled step (docs/architecture.md "The pipeline"):
//   beginFrame();  per coupling step: proposeDt(); predict(); [contact corrects the
//   predicted positions() / velocities(), the step's start is startPositions()];
//   commit();  endFrame() at the frame end.
// advance() runs that sequence alone for one frame (tests, benchmarks).
//
// Callers may read the particle arrays between calls; only predict() writes them, and
// the contact stage may correct positions and velocities between predict() and
// commit(). Particle order may change (spatial reordering every
// settings.reorder_interval steps), so indices are not identities across steps.
#include <memory>
#include <vector>

#include "core/step_status.h"
#include "fluid/emitter.h"
#include "fluid/fluid_particles.h"
#include "fluid/fluid_settings.h"
#include "fluid/fluid_solver.h"
#include "fluid/mesh_boundary.h"
#include "fluid/sample_grid.h"
#include "fluid/walls.h"
#include "spatial/neighbour_lists.h"

namespace tomato::fluid {

class Fluid {
  public:
    // Throws InputError (naming the fluid) on bad settings, an emitter producing no
    // particle, mixed emitter spacings, or fluid starting outside a tank, below a
    // plane, inside a solid box or on a boundary mesh. `search` answers the neighbour
    // queries (the World's hierarchical hash, shared by every fluid; it must outlive the
    // fluid); null: the fluid owns a hierarchical hash of its own.
    Fluid(const FluidSettings& settings, std::vector<EmitterSettings> emitters,
          std::vector<Boundary> boundaries, spatial::NeighbourSearch* search = nullptr);
    ~Fluid();

    // --- the coupled step ---
    // Starts a frame [time, time + frame_dt] and the fluid's clock at `time`.
    void beginFrame(Real time, Real frame_dt);
    // This fluid's next step on its clock: the fixed dt (equal steps that land on the
    // frame end) or the CFL step (never a sliver before the frame end). Not ok when the
    // CFL step fell below min_dt (a particle ran away).
    StepStatus proposeDt(const Vec3& gravity, Real& dt);
    // Emits what is due, then neighbours, density, pressure and viscosity, and the
    // predicted x(t + dt), v(t + dt) against the fluid's own static boundaries. dt may be
    // shorter than proposeDt's (another object's step).
    void predict(Real dt, const Vec3& gravity);
    // Accepts the (possibly corrected) prediction and advances the clock: not ok on a
    // non-finite or blown-up state, which is left as it is for the report.
    StepStatus commit();
    // Ends the frame: emits what is due at its end, averages the frame's pressures.
    FrameStats endFrame();
    Real time() const { return t_; }                            // the fluid's clock
    const Vec3Array& startPositions() const { return x_old_; }  // the step's x(t)
    // The predicted x(t + dt), v(t + dt), for the contact stage to correct between
    // predict() and commit() (and only then).
    Vec3Array& predictedPositions() { return p_.x; }
    Vec3Array& predictedVelocities() { return p_.v; }
    long long steps() const { return steps_; }

    // --- moving boundary samples (a membrane's, docs/fluid.md "Moving samples") ---
    // Samples that move with a membrane, at the coming step's start x(t) with their
    // velocities over it: they join the mesh samples in the density and the pressure
    // (Akinci 2012), their psi = rho0 / sum_k W_bk computed among themselves. Call
    // before each predict() (they stay as set otherwise); empty x removes them.
    void setMovingSamples(const Vec3Array& x, const Vec3Array& v);
    // The same with psi given (e.g. scaled from boundaryPsiAt() by the membrane's
    // stretch): no neighbour search among the samples.
    void setMovingSamples(const Vec3Array& x, const Vec3Array& v, const std::vector<Real>& psi);
    // psi = rho0 / sum_k W_bk of boundary samples at x among themselves (Akinci 2012
    // eq. 4), with this fluid's kernel.
    std::vector<Real> boundaryPsiAt(const Vec3Array& x);
    // After predict(): what the particles' pressure pushed on each moving sample over
    // the step (N s), in setMovingSamples' order (WCSPH and DFSPH; zero for Clavet).
    const Vec3Array& movingSampleImpulses() const { return moving_impulses_; }
    Index movingSampleCount() const { return Index(moving_impulses_.size()); }
    // Seconds spent building neighbour lists since the fluid was made (the World's
    // "neighbours" stage).
    double neighbourSeconds() const { return neighbour_seconds_; }

    // Advances by frame_dt from `time` (the scene time at the frame start), in as many
    // steps as dt or the CFL condition need, through the coupled step above. Throws
    // InstabilityError with the failed step's message.
    FrameStats advance(Real frame_dt, const Vec3& gravity, Real time);

    const Vec3Array& positions() const { return p_.x; }
    const Vec3Array& velocities() const { return p_.v; }
    const std::vector<Real>& densities() const { return p_.density; }
    const std::vector<Real>& pressures() const { return p_.pressure; }
    Index particleCount() const { return p_.size(); }
    Real particleMass() const { return mass_; }
    Real kineticEnergy() const;
    Real potentialEnergy(const Vec3& gravity) const;  // sum m (-g . x)
    Real mass() const;
    Vec3 momentum() const;
    const FluidSettings& settings() const { return settings_; }
    // The mesh samples, then the moving ones when there are any.
    const BoundarySamples& boundarySamples() const {
        return moving_impulses_.empty() ? meshes_.samples() : all_samples_;
    }

    // Swap the neighbour search (benchmarks, comparisons); the fluid then owns it.
    // Default: spatial::HierarchicalHash, whose cell order also drives the particle
    // reordering; any other spatial::NeighbourSearch works without reordering.
    void setNeighbourSearch(std::unique_ptr<spatial::NeighbourSearch> search);
    const char* neighbourSearchName() const { return search_->name(); }

    // The state between frames that later steps depend on, bit for bit (checkpoints,
    // scene/checkpoint.h): every particle array, the emission clock, the step count (it
    // schedules the reordering), the last neighbour build's order and the solver's warm
    // start. Call between endFrame() and the next beginFrame(). loadCheckpoint throws
    // CorruptData when the data does not fit this fluid.
    void saveCheckpoint(BinaryWriter& out) const;
    void loadCheckpoint(BinaryReader& in);

  private:
    void emitUntil(Real t);
    void reorder();
    void buildNeighbours();
    void enforceBoundaries(Real dt);
    StepStatus failure(std::string reason, std::string advice) const;

    FluidSettings settings_;
    std::vector<Emitter> emitters_;
    std::vector<Boundary> boundaries_;
    WallSet walls_;
    MeshBoundary meshes_;
    std::unique_ptr<FluidSolver> solver_;
    std::unique_ptr<spatial::NeighbourSearch> owned_search_;  // null when the World's is used
    spatial::NeighbourSearch* search_ = nullptr;
    FluidParticles p_;
    spatial::NeighbourLists lists_;
    spatial::NeighbourLists fluid_lists_;   // the fluid particles alone (mesh samples apart)
    SampleGrid sample_grid_;                // the mesh samples, for the particles' lists
    spatial::NeighbourLists sample_lists_;  // per particle, its samples (takesSampleLists)
    bool use_sample_lists_ = false;
    bool static_grid_built_ = false, static_grid_ok_ = false;
    BoundarySamples all_samples_;  // mesh samples, then moving ones (when any)
    SampleGrid moving_grid_;
    spatial::NeighbourLists moving_lists_;
    Vec3Array moving_impulses_;
    std::vector<Index> sample_counts_, sample_room_, sample_rows_;
    Vec3Array combined_, x_old_;
    Real spacing_ = 0, mass_ = 0;
    Real emitted_until_ = -1;
    long long steps_ = 0;
    Real first_density_error_ = 0;  // the first step's mean density error (advance())
    std::vector<Index> order_;
    Vec3Array scratch_v3_;
    std::vector<Real> scratch_r_;
    std::vector<Real> pressure_sum_;  // per particle, over the frame's steps
    // The step between predict() and commit(), and the frame's running statistics.
    Real t_ = 0, end_ = 0, frame_dt_ = 0;  // the clock and the frame it is in
    int fixed_steps_ = 1;                  // equal fixed steps of the frame (cfl == 0)
    Real step_dt_ = 0;
    StepResult step_result_;
    FrameStats frame_;
    Real frame_err_sum_ = 0, frame_iter_sum_ = 0;
    double neighbour_seconds_ = 0;
};

}  // namespace tomato::fluid
