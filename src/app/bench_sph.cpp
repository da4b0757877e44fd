#include "app/bench_sph.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <ctime>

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
    for (const std::string& name : solvers) kindOf(name);  // reject unknown names first
    std::vector<int> threads = o.threads;
    if (threads.empty()) threads = {1, 2};
    const int steps = o.steps > 0 ? o.steps : (o.quick ? 2 : 0);
    if (steps == 0 && !(o.duration > 0 && o.large_duration > 0))
        throw InputError("bench sph: duration must be > 0");
    if (!(o.density_tolerance > 0)) throw InputError("bench sph: density tolerance must be > 0");
    if (o.fixed_dt < 0) throw InputError("bench sph: fixed dt must be >= 0");
    if (!(o.sound_speed_factor > 0) || !(o.cfl > 0 && o.cfl <= 1))
        throw InputError("bench sph: sound speed factor must be > 0 and cfl in (0, 1]");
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
                fs.density_tolerance = o.density_tolerance;
                const bool clavet = fs.solver == fluid::SolverKind::Clavet;
                const Real vmax = std::sqrt(4 * g * a);  // front speed scale
                const Real c = o.sound_speed_factor * vmax;
                // Sound speed sqrt(k) for sph, about sqrt(2 k) for clavet.
                fs.stiffness = clavet ? 0.5 * c * c : c * c;
                if (o.fixed_dt > 0) {
                    fs.dt = o.fixed_dt;
                } else if (fs.solver == fluid::SolverKind::DFSPH && steps > 0) {
                    fs.dt = o.cfl * fs.radius / vmax;  // counted steps: its CFL step at the front speed
                } else if (fs.solver == fluid::SolverKind::DFSPH) {
                    fs.cfl = o.cfl;
                    fs.dt = fs.radius / vmax;
                } else {
                    fs.dt = 0.4 * fs.radius / (c + vmax);
                }
                // XSPH as in the scenes: sph 0.1, dfsph 0.05 (without it DFSPH's Jacobi
                // solves need ~30 sweeps per step on this dam break instead of ~5).
                fs.xsph = fs.solver == fluid::SolverKind::SPH ? 0.1 : fs.solver == fluid::SolverKind::DFSPH ? 0.05 : 0;
                fluid::EmitterSettings e;
                e.min = Vec3(0, 0, 0), e.max = Vec3(a, 2 * a, a), e.spacing = s;
                fluid::Boundary tank;
                tank.kind = fluid::Boundary::Kind::Box, tank.name = "tank", tank.inside = true;
                tank.min = Vec3(0, 0, 0), tank.max = Vec3(4 * a, 2.5 * a, a);
                omp_set_num_threads(t);
                fluid::Fluid f(fs, {e}, {tank});
                const Vec3 grav(0, -g, 0);
                Real time = 0;
                // Warm-up (buffers allocated), then the untimed lead-in.
                f.advance(2 * fs.dt, grav, time), time += 2 * fs.dt;
                if (o.start > time) f.advance(o.start - time, grav, time), time = o.start;
                // Timed: frames of 1/60 s (or single steps when a step count is asked).
                const Real frame = steps > 0 ? fs.dt : 1.0 / 60;
                const double duration = n > 50000 ? o.large_duration : o.duration;
                const Real end = steps > 0 ? time + steps * fs.dt : time + duration;
                int count = 0;
                Real err_sum = 0, err_max = 0, iter_sum = 0, dt_min = 1e30, dt_max = 0;
                long capped = 0;
                Stopwatch w;
                const std::clock_t cpu0 = std::clock();
                while (time < end - 1e-12) {
                    const Real dt = std::min(frame, end - time);
                    const fluid::FrameStats st = f.advance(dt, grav, time);
                    time += dt;
                    count += st.steps;
                    err_sum += st.mean_density_error * st.steps;
                    iter_sum += st.mean_iterations * st.steps;
                    err_max = std::max(err_max, st.max_density_error);
                    dt_min = std::min(dt_min, st.dt_min), dt_max = std::max(dt_max, st.dt_max);
                    capped += st.capped_solves;
                }
                const double wall = w.seconds();
                const double cpu = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
                const double sim = steps > 0 ? steps * fs.dt : duration;
                const double np = f.particleCount();
                runs.push_back({{"solver", name},
                                {"particles", f.particleCount()},
                                {"threads", t},
                                {"steps", count},
                                {"dt", sim / count},
                                {"dt_min", dt_min},
                                {"dt_max", dt_max},
                                {"start", time - sim},
                                {"sim_seconds", sim},
                                {"us_per_particle_step", 1e6 * wall / (np * count)},
                                {"sim_seconds_per_wall_second", sim / wall},
                                {"wall_seconds", wall},
                                {"cpu_seconds", cpu},
                                {"cpu_us_per_particle_step", 1e6 * cpu / (np * count)},
                                {"mean_density_error", err_sum / count},
                                {"max_density_error", err_max},
                                {"mean_iterations", iter_sum / count},
                                {"capped_solves", capped},
                                {"sound_speed", fs.solver == fluid::SolverKind::DFSPH ? 0.0 : c},
                                {"density_tolerance", fs.solver == fluid::SolverKind::DFSPH ? fs.density_tolerance : 0.0},
                                {"neighbour_search", f.neighbourSearchName()}});
            }
        }
    }
    omp_set_num_threads(saved_threads);
    return {{"runs", runs}};
}

}  // namespace tomato::app
