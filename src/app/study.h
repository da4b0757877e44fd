#pragma once
// Error against run time for the cloth integrators (issue 3, item 6): every integrator,
// with and without the velocity filter, over a ladder of dt values, compared with an
// RK4 reference run at a dt far below the ladder. The error is the RMS vertex distance
// to the reference at the end of the run.
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cloth/cloth_mesh.h"
#include "cloth/cloth_settings.h"
#include "scene/scene_desc.h"

namespace tomato::app {

struct StudyOptions {
    Real duration = 0;         // simulated seconds; 0 = the scene's duration
    int ladder_low = -4;       // dt = anchor * 2^k for k in [low, high], anchor = predicted
    int ladder_high = 2;       //   largest stable dt of symplectic Euler
    Real reference_divisor = 16;  // reference dt = smallest ladder dt / divisor
    Real lambda = 1;           // filter strength of the filtered runs
    int jobs = 1;              // runs side by side, each on one thread (same numbers for any N)
};

struct StudyRun {
    cloth::IntegratorSettings settings;
    Real dt = 0;
    Real error = 0;
    double seconds = 0;
    bool stable = true;
    Vec3Array positions;  // final positions (reference; cleared for ladder runs)
};

struct StudyResult {
    std::string cloth;
    Real duration = 0;
    Real dt_anchor = 0;
    StudyRun reference;
    std::vector<StudyRun> runs;
};

class Progress;

// Simulates one cloth alone (its mesh from buildClothMesh) for `duration` with the given
// settings.
StudyRun simulateCloth(const SceneDesc& scene, const ClothDesc& desc, const cloth::ClothMesh& mesh,
                       const cloth::IntegratorSettings& settings, Real duration);
// The reference and the ladder; `progress`, when given, advances once per run.
StudyResult studyCloth(const SceneDesc& scene, const ClothDesc& desc, const StudyOptions& options,
                       Progress* progress = nullptr);
nlohmann::json toJson(const StudyResult& result);

struct StudyCommandOptions {
    std::string scene;
    std::string cloth;  // empty: the first cloth
    std::string plot;   // PNG path; empty: no plot
    bool progress = false;  // a live progress line on `err` (only on a terminal)
    StudyOptions study;
};
int studyScene(const StudyCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace tomato::app
