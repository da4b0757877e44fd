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
    throw InputError("bench sph: unknown solver '" + name + "' (sph, dfsph, clavet)");
}

// One timed dam-break run (see bench_sph.h). The solver's settings come from `o`
// (sound_speed_factor, density_tolerance), so the matched ladder can vary them.
nlohmann::json runOne(const BenchSphOptions& o, long n, const std::string& name, int t, int steps) {
    const Real a = 0.25, g = 9.81;
    // Column a x 2a x a holds 2 (a/s)^3 particles.
    const Real s = a / std::cbrt(Real(n) / 2);
    fluid::FluidSettings fs;
    fs.name = "dam";
    fs.solver = kindOf(name);
    fs.radius = 2 * s;
    fs.viscosity = 0.01;
    fs.reorder_interval = 16;
    fs.density_tolerance = o.density_tolerance;
    fs.max_density_tolerance = o.max_density_tolerance;
    fs.divergence_tolerance = o.divergence_tolerance;
    fs.pair_loops = o.pair_loops;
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
        fs.dt = (clavet ? 0.4 : o.sph_cfl) * fs.radius / (c + vmax);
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
    return nlohmann::json{{"solver", name},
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
                    {"sph_cfl", fs.solver == fluid::SolverKind::SPH && o.fixed_dt == 0 ? o.sph_cfl : 0.0},
                    {"density_tolerance", fs.solver == fluid::SolverKind::DFSPH ? fs.density_tolerance : 0.0},
                    {"max_density_tolerance", fs.solver == fluid::SolverKind::DFSPH ? fs.max_density_tolerance : 0.0},
                    {"neighbour_search", f.neighbourSearchName()},
                    {"pair_loops", fluid::pairLoopsName(fs)}};
}

// The matched ladder (issue 5's target): per DFSPH tolerance, WCSPH's sound speed
// is searched until its mean density error over the same interval is within
// match_within of DFSPH's measured one. WCSPH's compression scales about as
// (vmax / c)^2, so the search is a secant on log(error) against log(c), started
// from the two measured WCSPH runs closest to the target (the first guess from
// c = sound_speed_factor and the c^-2 law). Every WCSPH run keeps its own largest
// stable step for its c (dt = 0.4 h / (c + vmax)): WCSPH is not slowed to lose.
nlohmann::json matchedLadder(const BenchSphOptions& o, long n, int steps) {
    struct Probe {
        double c, err;
        nlohmann::json run;
    };
    std::vector<Probe> probes;
    auto wcsph = [&](double c) -> const Probe& {
        BenchSphOptions q = o;
        q.sound_speed_factor = c;
        nlohmann::json r = runOne(q, n, "sph", 1, steps);
        const double err = r["mean_density_error"].get<double>();
        probes.push_back({c, err, std::move(r)});
        return probes.back();
    };
    nlohmann::json levels = nlohmann::json::array();
    for (std::size_t k = 0; k < o.match_tolerances.size(); ++k) {
        const double tol = o.match_tolerances[k];
        BenchSphOptions q = o;
        q.density_tolerance = tol;
        if (!o.match_cfls.empty()) q.cfl = o.match_cfls[k];
        nlohmann::json d = runOne(q, n, "dfsph", 1, steps);
        const double target = d["mean_density_error"].get<double>();
        if (probes.empty()) wcsph(o.sound_speed_factor);
        auto miss = [&](const Probe& p) { return std::abs(p.err / target - 1); };
        int searched = 0;
        for (; searched < o.match_max_runs; ++searched) {
            std::vector<const Probe*> by(probes.size());
            for (std::size_t k = 0; k < probes.size(); ++k) by[k] = &probes[k];
            std::sort(by.begin(), by.end(), [&](const Probe* x, const Probe* y) { return miss(*x) < miss(*y); });
            if (miss(*by[0]) <= o.match_within) break;
            double c;
            if (by.size() < 2 || std::abs(std::log(by[0]->err / by[1]->err)) < 1e-9) {
                c = by[0]->c * std::sqrt(by[0]->err / target);  // error ~ c^-2
            } else {
                const double x0 = std::log(by[0]->c), x1 = std::log(by[1]->c);
                const double f0 = std::log(by[0]->err / target), f1 = std::log(by[1]->err / target);
                c = std::exp(x0 - f0 * (x0 - x1) / (f0 - f1));
            }
            c = std::clamp(c, 0.5 * by[0]->c, 2.0 * by[0]->c);  // a noisy secant stays near
            wcsph(c);
        }
        const Probe* best = &probes[0];
        for (const Probe& p : probes)
            if (miss(p) < miss(*best)) best = &p;
        const nlohmann::json& w = best->run;
        const double dw = d["wall_seconds"].get<double>() / d["sim_seconds"].get<double>();
        const double dc = d["cpu_seconds"].get<double>() / d["sim_seconds"].get<double>();
        const double ww = w["wall_seconds"].get<double>() / w["sim_seconds"].get<double>();
        const double wc = w["cpu_seconds"].get<double>() / w["sim_seconds"].get<double>();
        levels.push_back({{"density_tolerance", tol},
                          {"dfsph_mean_density_error", target},
                          {"sph_mean_density_error", best->err},
                          {"sound_speed_factor", best->c},
                          {"matched", miss(*best) <= o.match_within},
                          {"search_runs", searched},
                          {"dfsph_wall_per_sim_second", dw},
                          {"dfsph_cpu_per_sim_second", dc},
                          {"sph_wall_per_sim_second", ww},
                          {"sph_cpu_per_sim_second", wc},
                          {"wall_ratio", ww / dw},
                          {"cpu_ratio", wc / dc},
                          {"cfl", q.cfl},
                          {"dfsph", d},
                          {"sph", w}});
    }
    return levels;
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
    if (!(o.sph_cfl > 0 && o.sph_cfl <= 2))
        throw InputError("bench sph: the sph CFL factor must be in (0, 2]");
    const int saved_threads = omp_get_max_threads();

    nlohmann::json runs = nlohmann::json::array();
    if (!o.match_tolerances.empty()) {
        for (double tol : o.match_tolerances)
            if (!(tol > 0)) throw InputError("bench sph: match tolerances must be > 0");
        if (!o.match_cfls.empty() && o.match_cfls.size() != o.match_tolerances.size())
            throw InputError("bench sph: give one match CFL per match tolerance (" +
                             std::to_string(o.match_tolerances.size()) + "), or none");
        for (double cfl : o.match_cfls)
            if (!(cfl > 0)) throw InputError("bench sph: match CFL factors must be > 0");
        nlohmann::json matched = nlohmann::json::array();
        for (long n : sizes) matched.push_back({{"particles_requested", n}, {"levels", matchedLadder(o, n, steps)}});
        omp_set_num_threads(saved_threads);
        return {{"runs", runs}, {"matched", matched}};
    }
    for (long n : sizes)
        for (const std::string& name : solvers)
            for (int t : threads) {
                omp_set_num_threads(t);
                runs.push_back(runOne(o, n, name, t, steps));
            }
    omp_set_num_threads(saved_threads);
    return {{"runs", runs}};
}

}  // namespace tomato::app
