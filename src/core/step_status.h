#pragma once
// StepStatus: what every simulated object (cloth, fluid) reports about one of its steps,
// so that the World applies the scene's `on_instability` policy in one place (docs/architecture.md
// "The pipeline", commit). A failed status names the object, its own step, the time and
// dt of that step and, where the object can predict one, its largest stable dt; the
// World turns it into the report's message (exit status 3) or into an event.
#include <limits>
#include <sstream>
#include <string>

#include "core/types.h"

namespace tomato {

struct StepStatus {
    bool ok = true;
    std::string object;  // e.g. cloth "hanky", fluid "water" (dfsph)
    long long step = 0;  // the object's own step that failed, 1-based
    Real time = 0;       // simulated time at the start of that step, s
    Real dt = 0;         // the step's length, s
    Real predicted_dt = std::numeric_limits<Real>::infinity();  // largest stable dt; inf: none
    std::string reason;  // what went wrong ("went unstable", "particle 12 became non-finite")
    std::string advice;  // what the user can do

    static StepStatus success() { return {}; }

    // "cloth "hanky" went unstable at step 12 (t = 0.0018 s) with dt = 0.00015 s against a
    // predicted largest stable dt of 0.0001 s"; the advice is appended by the World, since
    // it depends on the policy that failed.
    std::string message() const {
        std::ostringstream s;
        s.precision(4);
        s << object << ' ' << reason << " at step " << step << " (t = " << time
          << " s) with dt = " << dt << " s";
        if (predicted_dt < std::numeric_limits<Real>::infinity())
            s << " against a predicted largest stable dt of " << predicted_dt << " s";
        return s.str();
    }
};

}  // namespace tomato
