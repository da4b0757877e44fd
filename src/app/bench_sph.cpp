#include "app/bench_sph.h"

#include <omp.h>

#include <cmath>

#include "core/error.h"
#include "core/timer.h"
#include "fluid/fluid.h"

namespace tomato::app {
namespace {

fluid::SolverKind kindOf(const std::string& name) {
    if (name == "sph") return fluid::SolverKind::SPH;
    if (name == "dfsph") return fluid::SolverKind::DFSPH;
    if (name == "clavet") return fluid::SolverKind::Clavet;
    if (name == "iisph") return fluid::SolverKind::IISPH;
    throw InputError("bench sph: unknown solver '" + name + "' (sph, dfsph, clavet)");
}

}  // namespace

nlohmann::json benchSph(const BenchSphOptions& o) {
    std::vector<long> sizes = o.sizes;
    if (sizes.empty()) sizes = o.quick ? std::vector<long>{1500} : std::vector<long>{10000, 100000};
    std::vector<std::string> solvers = o.solvers;
    if (solvers.empty()) solvers = {"sph", "dfsph", "clavet"};
    std::vector<int> threads = o.threads;
    if (threads.empty()) threads = {1, 2};
    const int steps = o.steps > 0 ? o.steps : (o.quick ? 2 : 10);
    const int saved_threads = omp_get_max_threads();

    nlohmann::json runs = nlohmann::json::array();
    const Real a = 0.25, g = 9.81;
    for (long n : sizes) {
        // Column a x 2a x a holds 2 (a/s)^3 particles.
        const Real s = a / std::cbrt(Real(n) / 2);
        for (const std::string& name : solvers) {
            for (int t : threads) {
                fluid::FluidSettings fs;
                fs.name = "dam";
                fs.solver = kindOf(name);
                fs.radius = 2 * s;
                fs.viscosity = 0.01;
                fs.reorder_interval = 16;
                // Weakly compressible: sound speed ~10x the largest flow speed sqrt(2 g 2a).
                const Real vmax = std::sqrt(4 * g * a);
                fs.stiffness = fs.solver == fluid::SolverKind::Clavet ? 0.5 * 100 * vmax * vmax : 100 * vmax * vmax;
                const Real c = std::sqrt(fs.stiffness) * (fs.solver == fluid::SolverKind::Clavet ? std::sqrt(2.0) : 1.0);
                fs.dt = fs.solver == fluid::SolverKind::DFSPH ? 0.4 * fs.radius / vmax : 0.4 * fs.radius / (c + vmax);
                fs.xsph = fs.solver == fluid::SolverKind::SPH ? 0.1 : 0;
                fluid::EmitterSettings e;
                e.min = Vec3(0, 0, 0), e.max = Vec3(a, 2 * a, a), e.spacing = s;
                fluid::Boundary tank;
                tank.kind = fluid::Boundary::Kind::Box, tank.name = "tank", tank.inside = true;
                tank.min = Vec3(0, 0, 0), tank.max = Vec3(4 * a, 2.5 * a, a);
                omp_set_num_threads(t);
                fluid::Fluid f(fs, {e}, {tank});
                const Vec3 grav(0, -g, 0);
                f.advance(2 * fs.dt, grav, 0);  // warm-up: buffers allocated
                Stopwatch w;
                const fluid::FrameStats st = f.advance(steps * fs.dt, grav, 2 * fs.dt);
                const double wall = w.seconds();
                const double np = f.particleCount();
                runs.push_back({{"solver", name},
                                {"particles", f.particleCount()},
                                {"threads", t},
                                {"steps", st.steps},
                                {"dt", fs.dt},
                                {"us_per_particle_step", 1e6 * wall / (np * st.steps)},
                                {"sim_seconds_per_wall_second", steps * fs.dt / wall},
                                {"wall_seconds", wall},
                                {"mean_density_error", st.mean_density_error},
                                {"max_density_error", st.max_density_error},
                                {"mean_iterations", st.mean_iterations},
                                {"neighbour_search", f.neighbourSearchName()}});
            }
        }
    }
    omp_set_num_threads(saved_threads);
    return {{"runs", runs}};
}

}  // namespace tomato::app
