#include "harness/bench_pour.h"

#include <cmath>
#include <map>
#include <sstream>

#include "core/error.h"
#include "scene/scene_parser.h"
#include "scene/world.h"

namespace tomato::bench {

namespace {

// The pour scene's cloth under a square column of about n particles (spacing s, SPH radius
// 2 s) whose bottom is a spacing above the cloth, falling at 1 m/s. A spacing: the
// cloth's boundary samples hold the liquid there at rest (docs/fluid.md "Moving
// samples"); a column starting a tenth of a spacing above them begins compressed to
// about twice the rest density, which DFSPH at 4 dt does not survive.
std::string pourText(long n, Real dt) {
    const Real side = 0.3;
    const Real s = side / std::round(std::cbrt(Real(n)));  // a column as tall as wide
    const long per_layer = long(std::floor(side / s + 1e-9)) * long(std::floor(side / s + 1e-9));
    const long layers = std::max<long>(1, long(std::round(Real(n) / Real(per_layer))));
    const Real y0 = 1 + s, y1 = y0 + layers * s;
    std::ostringstream o;
    o.precision(17);
    o << "scene \"pour_bench\" {\n  duration 10 fps " << 1 / dt << " gravity 0 -9.81 0\n"
      << "  cloth \"hanky\" { grid 32 32 size 0.6 0.6 center 0 1 0 mass 0.2 stretch 2000 "
         "shear 200 bend 20 damping projected 0.05 air_friction 0.002 friction 0.2 0.1 pin "
         "corners integrator symplectic_euler dt 0.00015 }\n"
      << "  fluid \"water\" { block min " << -side / 2 << " " << y0 << " " << -side / 2 << " max "
      << side / 2 - 1e-9 << " " << y1 - 1e-9 << " " << side / 2 - 1e-9 << " spacing " << s
      << " velocity 0 -1 0\n"
      << "    solver dfsph rest_density 1000 viscosity 0.05 radius " << 2 * s << " xsph 0.05 dt "
      << dt << " }\n}\n";
    return o.str();
}

struct PourRun {
    long particles = 0, cloth_vertices = 0;
    long long contacts = 0, leaks = 0;
    std::map<std::string, double> seconds;  // timed steps only
};

PourRun runPour(long n, Real dt, int warmup, int steps) {
    World w(parseSceneString(pourText(n, dt)));
    PourRun r;
    for (int k = 0; k < warmup; ++k) r.leaks += *w.advanceFrame().leaks;
    std::map<std::string, double> before;
    for (const auto& e : w.stages().entries()) before[e.name] = e.seconds;
    for (int k = 0; k < steps; ++k) {
        const FrameRecord f = w.advanceFrame();
        r.contacts += *f.contacts;
        r.leaks += *f.leaks;
    }
    for (const auto& e : w.stages().entries()) r.seconds[e.name] = e.seconds - before[e.name];
    r.particles = w.fluids()[0].fluid->particleCount();
    r.cloth_vertices = w.cloths()[0].cloth().vertexCount();
    return r;
}

}  // namespace

nlohmann::json benchPour(const BenchPourOptions& options) {
    std::vector<long> sizes = options.sizes;
    if (sizes.empty())
        sizes = options.quick ? std::vector<long>{2000} : std::vector<long>{10000, 100000};
    const int warmup = options.quick ? 6 : options.warmup;
    const int steps = options.quick ? 2 : options.steps;
    nlohmann::json out = nlohmann::json::array();
    for (long n : sizes) {
        if (options.progress) options.progress("pour " + countLabel(n), int(sizes.size()));
        // The step of the scene's CFL condition for a 1 m/s impact at this spacing.
        const Real dt = n > 50000 ? 0.001 : 0.002;
        const PourRun r = runPour(n, dt, warmup, steps);
        // At 4 dt the liquid may blow up against the cloth's boundary samples (1e4
        // particles: 8 ms, a particle crossing half the SPH radius per step at the
        // impact): the row then says so instead of counting leaks.
        PourRun big;
        std::string big_error;
        try {
            big = runPour(n, 4 * dt, warmup, steps);
        } catch (const InstabilityError& e) {
            big_error = e.what();
        }
        nlohmann::json us;
        for (const char* stage : {"cloth", "neighbours", "fluid", "broad_phase", "contact"})
            us[stage] = 1e6 * (r.seconds.count(stage) ? r.seconds.at(stage) : 0) / steps;
        const double fluid = r.seconds.count("fluid") ? r.seconds.at("fluid") : 0;
        const double contact = r.seconds.at("broad_phase") + r.seconds.at("contact");
        out.push_back({{"particles", r.particles},
                       {"cloth_vertices", r.cloth_vertices},
                       {"dt", dt},
                       {"steps", steps},
                       {"us_per_step", us},
                       {"contacts_per_step", double(r.contacts) / steps},
                       {"us_per_contact",
                        r.contacts ? 1e6 * r.seconds.at("contact") / double(r.contacts) : 0.0},
                       {"contact_over_fluid", fluid > 0 ? contact / fluid : 0.0},
                       {"leaks_dt", r.leaks},
                       {"leaks_4dt",
                        big_error.empty() ? nlohmann::json(big.leaks) : nlohmann::json(nullptr)}});
        if (!big_error.empty()) out.back()["unstable_4dt"] = big_error;
    }
    return out;
}

}  // namespace tomato::bench
