#pragma once
// What a run measured, as plain values: filled by the World and the runner, written as
// report.json by io/report_writer.h (format: docs/user-guide.md, `tomato run`).
#include <optional>
#include <string>
#include <vector>

#include "core/types.h"

namespace tomato {

// One fluid's account of a frame: particles, sub-steps and the density error the
// solver left (max and mean of max(rho - rho0, 0) / rho0).
struct FluidFrameRecord {
    std::string name;
    int particles = 0;
    int steps = 0;
    Real dt_min = 0, dt_max = 0;
    Real max_density_error = 0, mean_density_error = 0;
};

// One cloth's account of a frame: its own sub-steps inside the coupling steps, and the
// vertex contacts resolved (absent when the scene has no cloth contact stage).
struct ClothFrameRecord {
    std::string name;
    int steps = 0;
    Real dt_min = 0, dt_max = 0;
    // Cloth contacts resolved in the frame (every vertex or edge contact this cloth took
    // part in) and the intersecting pairs of its non-adjacent triangles, with itself or
    // another cloth, at the frame's end (target 0). Absent when no cloth contact stage
    // fills them.
    std::optional<long long> contacts, intersections;
};

// The fluid surface of a frame (output { surface }, thesis ch. 7; docs/surface.md).
struct SurfaceFrameRecord {
    int triangles = 0;
    Real volume = 0;              // enclosed by surface_<frame>.obj, m^3
    Real volume_uncorrected = 0;  // before the visibility correction, m^3
    long long samples_evaluated = 0;
    long long samples_corrected = 0;
};

struct FrameRecord {
    int index = 0;  // 1-based
    Real time = 0;  // simulated seconds at the end of the frame
    Real kinetic_energy = 0;
    Real potential_energy = 0;
    Real error_estimate = 0;  // step doubling on the frame's first step, max over cloths
    Real max_strain = 0;      // max |l - L| / L over every spring of every cloth
    int coupling_steps = 0;   // coupling steps of the World in this frame
    Real wall_seconds = 0;    // wall time spent on this frame
    // Drawing the frame and encoding its PNG; absent when no PNG frames were written.
    std::optional<Real> render_seconds;
    // The contact stage's impacts resolved in this frame and its leaks: particles whose
    // final path over a coupling step crossed a membrane triangle (contact/leak_check.h).
    // Absent when the scene has no contact stage.
    std::optional<long long> contacts, leaks;
    std::vector<ClothFrameRecord> cloths;
    std::vector<FluidFrameRecord> fluids;
    std::optional<SurfaceFrameRecord> surface;  // only when the surface is extracted
};

struct StageRecord {
    std::string name;
    double seconds = 0;
};

struct RunReport {
    std::string scene;
    std::string status = "ok";  // "ok" | "unstable" | "error"
    std::string message;
    long long steps = 0;           // steps of the finest object
    long long coupling_steps = 0;  // coupling steps of the World
    Real simulated_seconds = 0;
    double wall_seconds = 0;
    int threads = 1;
    std::vector<StageRecord> stages;
    std::vector<FrameRecord> frames;
    std::vector<std::string> events;  // what the solver changed on its own (halve_dt, implicit)
};

}  // namespace tomato
