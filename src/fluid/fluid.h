#pragma once
// One fluid at run time (thesis 9.1): its particles, emitters, boundaries, pressure
// solver and neighbour search, advanced frame by frame with fixed or CFL-adaptive
// sub-steps. What the World calls. Callers may read the particle arrays between calls;
// only advance() writes them. Particle order may change (spatial reordering every
// settings.reorder_interval steps), so indices are not identities across frames.
#include <memory>
#include <vector>

#include "fluid/emitter.h"
#include "fluid/fluid_particles.h"
#include "fluid/fluid_settings.h"
#include "fluid/fluid_solver.h"
#include "fluid/mesh_boundary.h"
#include "fluid/walls.h"
#include "spatial/neighbour_lists.h"

namespace tomato::fluid {

class Fluid {
public:
    // Throws InputError (naming the fluid) on bad settings, an emitter producing no
    // particle, mixed emitter spacings, or fluid starting outside a tank, below a
    // plane, inside a solid box or on a boundary mesh.
    Fluid(const FluidSettings& settings, std::vector<EmitterSettings> emitters,
          std::vector<Boundary> boundaries);
    ~Fluid();

    // Advances by frame_dt from `time` (the scene time at the frame start), in as many
    // sub-steps as dt or the CFL condition need. Throws InstabilityError on a
    // non-finite state.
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
    const BoundarySamples& boundarySamples() const { return meshes_.samples(); }

    // Swap the neighbour search (benchmarks, comparisons). Default:
    // spatial::HierarchicalHash, whose cell order also drives the particle reordering;
    // any other spatial::NeighbourSearch works without reordering.
    void setNeighbourSearch(std::unique_ptr<spatial::NeighbourSearch> search);
    const char* neighbourSearchName() const { return search_->name(); }

private:
    void emitUntil(Real t);
    void reorder();
    void buildNeighbours();
    void enforceBoundaries(Real dt);
    void checkFinite(Real t, Real dt) const;

    FluidSettings settings_;
    std::vector<Emitter> emitters_;
    std::vector<Boundary> boundaries_;
    WallSet walls_;
    MeshBoundary meshes_;
    std::unique_ptr<FluidSolver> solver_;
    std::unique_ptr<spatial::NeighbourSearch> search_;
    FluidParticles p_;
    spatial::NeighbourLists lists_;
    Vec3Array combined_, x_old_;
    Real spacing_ = 0, mass_ = 0;
    Real emitted_until_ = -1;
    long long steps_ = 0;
    Real first_density_error_ = 0;  // the first step's mean density error (advance())
    std::vector<Index> order_;
    Vec3Array scratch_v3_;
    std::vector<Real> scratch_r_;
    std::vector<Real> pressure_sum_;  // per particle, over the frame's sub-steps
};

}  // namespace tomato::fluid
