#include "harness/bench_fold.h"

#include <cmath>
#include <map>
#include <sstream>

#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato::bench {

namespace {

// scenes/folding_cloth.tomato on an n x n grid at 100 frames per second, held along
// column 3n/8, with the given dt. The thickness keeps the scene's ratio to the edge
// length (3 mm at 32^2): a thickness of several edges would pair every element with its
// neighbours in the plane.
std::string foldText(int n, Real dt) {
    const Real thickness = 0.003 * 31 / (n - 1);
    std::ostringstream o;
    o.precision(17);
    o << "scene \"fold_bench\" {\n  duration 10 fps 100 gravity 0 -9.81 0\n"
      << "  cloth \"sheet\" { grid " << n << " " << n
      << " size 0.6 0.6 center 0 1 0 mass 0.2 stretch 2000 shear 200 bend 20 damping projected "
         "0.05 air_friction 0.002 friction 0.3 0.2 thickness "
      << thickness << " self_contact on pin";
    for (int j = 0; j < n; ++j) o << " " << n * 3 / 8 + n * j;
    o << " integrator symplectic_euler dt " << dt << " }\n}\n";
    return o.str();
}

}  // namespace

nlohmann::json benchFold(const BenchFoldOptions& options) {
    std::vector<int> sizes = options.sizes;
    if (sizes.empty()) sizes = options.quick ? std::vector<int>{16} : std::vector<int>{64, 128};
    const int frames = options.quick ? 2 : options.frames;
    nlohmann::json out = nlohmann::json::array();
    for (int n : sizes) {
        if (options.progress) options.progress("fold " + std::to_string(n) + "^2", int(sizes.size()));
        // The stable dt of this grid, from the cloth's own prediction.
        Real dt = 0;
        {
            World probe(parseSceneString(foldText(n, 1e-4)));
            dt = 0.9 * probe.cloths()[0].cloth().predictedMaxDt();
        }
        World w(parseSceneString(foldText(n, dt)));
        // Up to the first contact (at most 1 s: the sides meet after about 0.3 s).
        int warm = 0;
        while (warm < 100) {
            ++warm;
            if (w.advanceFrame().cloths[0].contacts.value_or(0) > 0) break;
        }
        const long long steps0 = w.selfContactStage()->steps();
        const long long contacts0 = w.selfContactStage()->contacts();
        const long long fail0 = w.selfContactStage()->failSafeSteps();
        std::map<std::string, double> before;
        for (const auto& e : w.stages().entries()) before[e.name] = e.seconds;
        long long intersections = 0;
        for (int k = 0; k < frames; ++k)
            intersections += w.advanceFrame().cloths[0].intersections.value_or(0);
        std::map<std::string, double> sec;
        for (const auto& e : w.stages().entries()) sec[e.name] = e.seconds - before[e.name];
        const SelfContactStage& st = *w.selfContactStage();
        const double steps = double(st.steps() - steps0);
        const double contacts = double(st.contacts() - contacts0);
        const double cloth_us = 1e6 * sec["cloth"] / steps;
        const double self_us = 1e6 * sec["self_contact"] / steps;
        out.push_back({{"grid", n},
                       {"vertices", w.cloths()[0].cloth().vertexCount()},
                       {"dt", dt},
                       {"steps", long(steps)},
                       {"warmup_steps", long(steps0)},
                       {"us_per_step", {{"cloth", cloth_us}, {"self_contact", self_us}}},
                       {"contacts_per_step", contacts / steps},
                       {"us_per_contact", contacts > 0 ? 1e6 * sec["self_contact"] / contacts : 0.0},
                       {"fail_safe_share", double(st.failSafeSteps() - fail0) / steps},
                       {"self_contact_over_cloth", cloth_us > 0 ? self_us / cloth_us : 0.0},
                       {"intersections", intersections}});
    }
    return out;
}

}  // namespace tomato::bench
