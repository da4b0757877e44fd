#pragma once
// `tomato stability SCENE --json` (thesis sec. 4.4.3): for one cloth of a scene, k0 of
// M^-1 K, the Boxerman bound (eq. 4.6), and per explicit integrator and filter lambda the
// largest stable dt predicted from the linearised step map (cloth/stability.h:
// predictMaxDt) beside the undamped bound from k0 (eq. 4.18, the RK4 bound; Algorithm 2
// with the filter) and the empirical one found by bisection, with the seconds each took.
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/scene_desc.h"

namespace tomato::app {

struct StabilityOptions {
    std::string scene;
    std::string cloth;                // empty: the first cloth
    std::vector<Real> lambdas{0, 1};  // filter strengths to analyse (0 = no filter)
    int steps = 1000;                 // steps per bisection trial (cloth::EmpiricalOptions)
    int jobs = 1;                     // bisections side by side, each on one thread
    bool progress = false;            // a live progress line on `err` (only on a terminal)
};

class Progress;

// `progress`, when given, advances once per bisection (integrator and lambda).
nlohmann::json stabilityReport(const SceneDesc& scene, const ClothDesc& desc,
                               const StabilityOptions& options, Progress* progress = nullptr);
int stabilityCommand(const StabilityOptions& options, std::ostream& out, std::ostream& err);

}  // namespace tomato::app
