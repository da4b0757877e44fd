#pragma once
// What a user asks of one fluid (thesis 9.1, 3.2.3.4): the solver and its parameters,
// the emitters that create particles and the boundaries that hold them. Plain values in
// SI units. The scene module embeds FluidSettings and EmitterSettings in its FluidDesc
// and EmitterDesc, so the defaults here are the scene language's defaults (the fluid
// module must not include scene/). Run-time state lives in fluid::Fluid.
#include <string>
#include <vector>

#include "core/types.h"

namespace tomato::fluid {

enum class SolverKind {
    SPH,     // Müller et al. 2003, weakly compressible (poly6 / spiky / viscosity kernels)
    Clavet,  // Clavet et al. 2005, double-density relaxation (prediction-relaxation)
    DFSPH,   // Bender & Koschier 2015, divergence-free + constant-density solvers
};

// The solvers by the names the scene language and `tomato bench sph` use.
const char* solverName(SolverKind kind);
// The solver named `name`, false when there is none by that name.
bool solverByName(const std::string& name, SolverKind& kind);
// "sph, clavet or dfsph": every solver this build has, for messages.
std::string solverNames();

struct FluidSettings {
    std::string name = "fluid";
    SolverKind solver = SolverKind::SPH;
    Real rest_density = 1000;  // kg/m^3
    // SPH: p = k (rho - rho0), k in m^2/s^2 (speed of sound sqrt(k)).
    // Clavet: displacement stiffness, same units (divided by h internally).
    Real stiffness = 20;
    Real near_stiffness = 0;   // Clavet near-pressure stiffness; 0 = 2.5 x stiffness
    Real viscosity = 0.05;     // dynamic viscosity, Pa s (Clavet: linear impulse coefficient)
    Real surface_tension = 0;  // colour-field coefficient sigma, N/m (SPH only)
    Real radius = 0.04;        // smoothing (support) radius h, m
    Real dt = 0.0005;          // fixed step (cfl == 0), or the largest step (cfl > 0)
    Real cfl = 0;              // > 0: adaptive dt = cfl * h / (vmax [+ sound speed])
    Real min_dt = 1e-6;        // adaptive stepping never goes below this
    Real xsph = 0;             // XSPH velocity smoothing coefficient, 0 = off
    Real wall_friction = 0;    // boundary viscosity near boxes/planes, 1/s (0 = free slip)
    // DFSPH: mean compression tolerated by the constant-density solver (fraction of
    // rho0) and by the divergence-free solver (per step), and the iteration cap.
    Real density_tolerance = 0.0005;
    Real divergence_tolerance = 0.001;
    // > 0: the density solve also iterates until the worst particle's predicted
    // compression is at most this (the mean alone lets single particles reach tens of
    // percent during the 1e5 dam break's collapse); 0 = mean only.
    Real max_density_tolerance = 0;
    int max_iterations = 100;
    // Reorder particle arrays along the neighbour search's spatial order every this
    // many steps (memory locality); 0 = never. Reordering changes particle indices.
    int reorder_interval = 32;
    // The pair loops of sph and dfsph by name: "" = the fastest this processor runs
    // (avx512 where present), "portable" = the loops every processor runs; the vector
    // loops only sum in another order (dfsph_pair_loops.h, sph_pair_loops.h). Not in
    // the scene language on purpose: it changes speed and round-off, never the physics,
    // and a scene naming avx512 would fail on a processor without it.
    std::string pair_loops;

    bool operator==(const FluidSettings&) const = default;
};

enum class EmitterKind { Block, Sphere, Nozzle };

const char* emitterName(EmitterKind kind);  // "block", "sphere", "nozzle": the scene keyword

struct EmitterSettings {
    EmitterKind kind = EmitterKind::Block;
    Vec3 min = Vec3::Zero(), max = Vec3::Zero();  // block: particles fill [min, max]
    Vec3 center = Vec3::Zero();                   // sphere centre / nozzle outlet
    Real radius = 0;                              // sphere / nozzle radius
    Vec3 direction = Vec3(0, -1, 0);              // nozzle axis (normalised inside)
    Real speed = 0;                               // nozzle exit speed, m/s
    Real from = 0, to = 0;                        // nozzle pouring interval, s
    Real spacing = 0.01;                          // particle spacing, m (equal for all emitters)
    Vec3 velocity = Vec3::Zero();                 // initial velocity (block, sphere)

    bool operator==(const EmitterSettings&) const = default;
};

// A setting out of range: `key` is the scene-language keyword of the setting (so the
// scene module can point at where it was written), `message` says what is wrong
// ("radius must be > 0, got -1"). `emitter` >= 0 names the emitter it concerns.
struct SettingIssue {
    std::string key;
    std::string message;
    int emitter = -1;
};

// Every range check on a fluid's settings; empty when they are usable.
std::vector<SettingIssue> validateSettings(const FluidSettings& s);
// validateSettings plus what depends on the emitters: at least one, one spacing shared
// by all, and a smoothing radius of 1.5 to 6 particle spacings. Fluid's constructor
// and the scene validation both use it, so they accept and reject the same fluids.
std::vector<SettingIssue> validateFluid(const FluidSettings& s,
                                        const std::vector<EmitterSettings>& emitters);

// A static solid the fluid cannot cross. Boxes and planes are handled analytically
// (a tabulated wall density, equivalent to a half-space of Akinci 2012 boundary
// particles, plus a position clamp so nothing leaks); meshes are sampled with Akinci
// boundary particles and guarded by a swept-particle/triangle test. Moving and
// deforming membranes (contact issue) will enter as meshes whose vertices and vertex
// velocities change between steps: Fluid::setBoundaryMesh().
struct Boundary {
    enum class Kind { Box, Plane, Mesh };
    Kind kind = Kind::Plane;
    std::string name;
    Vec3 min = Vec3::Zero(), max = Vec3::Zero();        // Box
    bool inside = false;                                // Box: keep the fluid inside it
    Vec3 point = Vec3::Zero(), normal = Vec3(0, 1, 0);  // Plane: fluid on the normal side
    Vec3Array vertices;                                 // Mesh
    std::vector<Vec3i> triangles;                       // Mesh: vertex indices
};

// What one Fluid::advance() did.
struct FrameStats {
    int steps = 0;
    Real dt_min = 0, dt_max = 0, dt_mean = 0;
    std::vector<Real> dts;        // every sub-step, in order
    Real max_density_error = 0;   // max over steps and particles of max(rho-rho0,0)/rho0
    Real mean_density_error = 0;  // mean over steps of the per-step particle mean
    Real mean_iterations = 0;     // pressure-solver iterations per step (DFSPH)
    int capped_solves = 0;        // DFSPH solves stopped by max_iterations, not the tolerance
    Index particles = 0;
};

}  // namespace tomato::fluid
